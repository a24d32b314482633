#pragma once
/// \file Error channels. Bad input throws InputError (file, line, message), caught once in app/
/// and printed as `fuselab: FILE:LINE: message` with exit code 2. A run that fails for another
/// reason throws RunError (exit 1). Invariants are assertions: one that fires is a bug.
#include <stdexcept>
#include <string>

namespace fuselab {

/// Bad input: a file, argument or value the user supplied is wrong.
class InputError : public std::runtime_error {
 public:
  /// \param file   the file (or `--flag` for an argument); may be empty
  /// \param line   1-based line, 0 when the format has no lines
  InputError(std::string file, int line, const std::string& message)
      : std::runtime_error(format(file, line, message)), file_(std::move(file)), line_(line), message_(message) {}
  explicit InputError(const std::string& message) : InputError("", 0, message) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& message() const { return message_; }

  static std::string format(const std::string& file, int line, const std::string& message) {
    if (file.empty()) return message;
    if (line > 0) return file + ":" + std::to_string(line) + ": " + message;
    return file + ": " + message;
  }

 private:
  std::string file_;
  int line_;
  std::string message_;
};

/// A run that failed for a reason other than bad input (numeric blow-up, I/O failure).
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace fuselab
