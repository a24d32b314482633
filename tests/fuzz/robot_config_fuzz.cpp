// libFuzzer harness: robot config YAML → load_robot_config (strict YamlMap schema). The loader reads a
// path, so each input is written to a per-process file under /tmp first.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "fuzz_common.h"
#include "sim/robot_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/fuselab_fuzz_robot_config." + std::to_string(::getpid()) + ".yaml";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  fuselab::fuzz::expect_input_error_only([&] { (void)fuselab::load_robot_config(path); });
  return 0;
}
