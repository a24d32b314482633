// libFuzzer harness: SDF world text → parse_sdf_world (libsdformat, then FuseLab's checks).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.h"
#include "world/sdf_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuselab::fuzz::expect_input_error_only([&] {
    // The file name resolves relative mesh URIs against tests/data/worlds (which has meshes/).
    (void)fuselab::parse_sdf_world(text, FUSELAB_SOURCE_DIR "/tests/data/worlds/fuzz.sdf");
  });
  return 0;
}
