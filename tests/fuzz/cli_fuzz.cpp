// libFuzzer harness: the command-line value parsers. The first byte picks the parser, the rest is the
// argument's text: parse_numbers with 1-4 values, parse_pose, parse_weights, parse_method.
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/common.h"
#include "behaviors/behavior_factory.h"
#include "behaviors/fusion.h"
#include "fuzz_common.h"
#include "learning/learner_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  using fuselab::fuzz::expect_input_error_only;
  switch (data[0] % 7) {
    case 0: expect_input_error_only([&] { (void)fuselab::app::parse_pose(text, "--start"); }); break;
    case 1: expect_input_error_only([&] { (void)fuselab::app::parse_numbers(text, 2, "--cmd", "V,OMEGA"); }); break;
    case 2: expect_input_error_only([&] { (void)fuselab::app::parse_numbers(text, 3, "--goal", "X,Y,R"); }); break;
    case 3: expect_input_error_only([&] { (void)fuselab::app::parse_numbers(text, 1, "--x", "X"); }); break;
    case 4:
      expect_input_error_only([&] { (void)fuselab::parse_weights(text, fuselab::known_behavior_names(), "--weights"); });
      break;
    case 5: expect_input_error_only([&] { (void)fuselab::parse_weights(text, {}, "--weights"); }); break;
    default: expect_input_error_only([&] { (void)fuselab::parse_method(text, "--method"); }); break;
  }
  return 0;
}
