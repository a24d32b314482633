// libFuzzer harness: recording CSV text → parse_recording, once with every behavior in the file and
// once asking for avoid,wander (the columns `fuselab learn --behaviors avoid,wander` reads).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.h"
#include "learning/recording.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuselab::fuzz::expect_input_error_only([&] { (void)fuselab::parse_recording(text, "fuzz.csv"); });
  fuselab::fuzz::expect_input_error_only([&] { (void)fuselab::parse_recording(text, "fuzz.csv", {"avoid", "wander"}); });
  return 0;
}
