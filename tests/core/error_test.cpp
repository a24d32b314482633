// InputError (core/error.h) keeps file, line and message apart and formats them as FILE:LINE: message,
// FILE: message without a line, or the message alone without a file.
#include "core/error.h"

#include <gtest/gtest.h>

#include <string>

#include "support/expect_input_error.h"

namespace fuselab {
namespace {

TEST(InputError, KeepsItsPartsAndFormatsThem) {
  const InputError e("w.sdf", 12, "box size must be positive");
  EXPECT_EQ(e.file(), "w.sdf");
  EXPECT_EQ(e.line(), 12);
  EXPECT_EQ(e.message(), "box size must be positive");
  EXPECT_EQ(std::string(e.what()), "w.sdf:12: box size must be positive");
  EXPECT_EQ(std::string(InputError("--seed", 0, "not a number").what()), "--seed: not a number");
  const InputError bare("something is wrong");
  EXPECT_EQ(bare.file(), "");
  EXPECT_EQ(bare.line(), 0);
  EXPECT_EQ(std::string(bare.what()), "something is wrong");
  EXPECT_EQ(InputError::format("", 7, "m"), "m");  // no file: the line is not shown either
}

TEST(ExpectInputError, PassesOnlyOnFileLineAndText) {
  const auto thrower = [](const char* file, int line, const char* msg) { throw InputError(file, line, msg); };
  EXPECT_INPUT_ERROR(thrower("a.csv", 3, "ragged row"), "a.csv", 3, "ragged");
  EXPECT_INPUT_ERROR(thrower("a.csv", 3, "ragged row"), "a.csv", 3, "");
  using test::throws_input_error;
  const auto call = [&](const char* file, int line, const char* msg) { return [=] { thrower(file, line, msg); }; };
  EXPECT_FALSE(throws_input_error("s", call("a.csv", 3, "x"), "b.csv", 3, "x"));        // another file
  EXPECT_FALSE(throws_input_error("s", call("dir/a.csv", 3, "x"), "a.csv", 3, "x"));    // a suffix is not enough
  EXPECT_FALSE(throws_input_error("s", call("a.csv", 3, "x"), "a.csv", 4, "x"));        // another line
  EXPECT_FALSE(throws_input_error("s", call("a.csv", 3, "abc"), "a.csv", 3, "abd"));    // another text
  EXPECT_FALSE(throws_input_error("s", call("a.csv", 3, "abc"), "a.csv", 3, "a.csv"));  // text is the message only
  EXPECT_FALSE(throws_input_error("s", [] {}, "a.csv", 3, ""));                         // nothing thrown
  EXPECT_FALSE(throws_input_error("s", [] { throw RunError("boom"); }, "", 0, ""));    // another exception
  EXPECT_FALSE(throws_input_error("s", [] { throw 3; }, "", 0, ""));
  const auto failure = throws_input_error("f()", call("a.csv", 3, "abc"), "a.csv", 4, "abc");
  EXPECT_NE(std::string(failure.message()).find("threw InputError(file \"a.csv\", line 3, message \"abc\")"), std::string::npos)
      << failure.message();
  const auto run_error = throws_input_error("g()", [] { throw RunError("boom"); }, "", 0, "");
  EXPECT_NE(std::string(run_error.message()).find("boom"), std::string::npos) << run_error.message();
}

}  // namespace
}  // namespace fuselab
