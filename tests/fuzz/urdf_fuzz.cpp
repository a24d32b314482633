// libFuzzer harness: URDF text → parse_urdf (urdfdom, then FuseLab's checks: joints, limits, inertias, meshes).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.h"
#include "robot/robot_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuselab::fuzz::expect_input_error_only([&] {
    (void)fuselab::parse_urdf(text, FUSELAB_SOURCE_DIR "/models/pioneer3dx/fuzz.urdf");
  });
  return 0;
}
