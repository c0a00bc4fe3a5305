#pragma once
/// Errors that name where they come from.
///
/// Every error a user can cause by what they wrote is an `InputError`: it carries the
/// source location (file, line, column; line and column 0 when unknown), the key or
/// grid line it concerns, and what is wrong, and formats as
/// `file:line:column: key: what is wrong`, on one line (control characters, which can only
/// come from the input, written as `\n`, `\r`, `\t` or `\xNN`). Write failures are
/// `OutputError`; a bad command line found after parsing is a `UsageError`.
/// The command line maps each class to its own exit code (see `ExitCode`).
#include <stdexcept>
#include <string>

namespace aeoss {

struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;

  /// `file:line:column`, or `file` alone when the position is unknown.
  [[nodiscard]] std::string str() const;
};

class InputError : public std::runtime_error {
 public:
  InputError(SourceLocation where, std::string key, std::string what);
  [[nodiscard]] const SourceLocation& where() const { return where_; }
  [[nodiscard]] const std::string& key() const { return key_; }

 private:
  SourceLocation where_;
  std::string key_;
};

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A command line that parses but asks for something impossible (an unknown preset or
/// format, a frame selection beyond the sequence).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Process exit codes: usage (bad command line), input (bad file), output (write failed).
enum class ExitCode : int { ok = 0, failure = 1, usage = 2, input = 3, output = 4 };

}  // namespace aeoss
