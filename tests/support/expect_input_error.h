#pragma once
/// \file EXPECT_INPUT_ERROR / ASSERT_INPUT_ERROR: a statement throws fuselab::InputError (core/error.h)
/// with the expected file, line and message.
///
///   EXPECT_INPUT_ERROR(load(text), "e.yaml", 3, "unknown key 'x'") << "extra context";
///
/// passes when the statement throws an InputError whose
///   - file() equals `file` exactly: the whole name, not a suffix (a test knows the name it passed in,
///     and a suffix would let a wrong folder through);
///   - line() equals `line` (0 for a command-line flag or a format without lines);
///   - message() (the text after "FILE:LINE: ") contains `text` ("" accepts any message).
/// On failure it says what happened instead: nothing thrown, or the InputError's file, line and
/// message, or another exception's type and what().
/// A statement with a comma outside parentheses goes in parentheses: EXPECT_INPUT_ERROR((f(a, {1, 2})), ...).
#include <gtest/gtest.h>

#include <exception>
#include <functional>
#include <string>
#include <typeinfo>

#include "core/error.h"

namespace fuselab::test {

inline ::testing::AssertionResult throws_input_error(const char* statement_text, const std::function<void()>& statement,
                                                     const std::string& file, int line, const std::string& text) {
  const auto expected = [&] {
    return "expected InputError(file \"" + file + "\", line " + std::to_string(line) + ", message containing \"" + text + "\")";
  };
  try {
    statement();
  } catch (const InputError& e) {
    if (e.file() == file && e.line() == line && e.message().find(text) != std::string::npos)
      return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << statement_text << "\n  threw InputError(file \"" << e.file() << "\", line "
                                         << e.line() << ", message \"" << e.message() << "\")\n  " << expected();
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << statement_text << "\n  threw " << typeid(e).name() << ": " << e.what() << "\n  "
                                         << expected();
  } catch (...) {
    return ::testing::AssertionFailure() << statement_text << "\n  threw something not derived from std::exception\n  "
                                         << expected();
  }
  return ::testing::AssertionFailure() << statement_text << "\n  threw nothing\n  " << expected();
}

}  // namespace fuselab::test

#define EXPECT_INPUT_ERROR(statement, file, line, text) \
  EXPECT_TRUE(::fuselab::test::throws_input_error(#statement, [&] { statement; }, (file), (line), (text)))
#define ASSERT_INPUT_ERROR(statement, file, line, text) \
  ASSERT_TRUE(::fuselab::test::throws_input_error(#statement, [&] { statement; }, (file), (line), (text)))
