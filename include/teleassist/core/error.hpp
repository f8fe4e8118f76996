#pragma once
/// @file
/// Error types at the boundaries, each tied to one process exit code (sysexits.h numbering).
///
/// | situation                          | type               | exit code |
/// |------------------------------------|--------------------|-----------|
/// | bad command line                   | UsageError         | 64        |
/// | bad data in an input file          | FileFormatError    | 65        |
/// | bad config file (a kind of above)  | ConfigError        | 65        |
/// | missing input file                 | MissingInputError  | 66        |
/// | internal error (a bug, a diverged simulation) | InternalError | 70   |
/// | I/O failure (disk full, rename failed) | IoError        | 74        |
/// | a claim of docs/RESULTS.md failed (`reproduce --check`) | — | 3 |
///
/// Only main() and tests catch. A message names the file, the place and the problem:
/// `demo_3.csv:57: column 'qw': not a number`; main() prints it as `error: <message>`.

#include <stdexcept>
#include <string>

namespace teleassist::core {

/// Process exit codes, documented in the README.
enum class ExitCode : int {
  kOk = 0,
  kClaimFailed = 3,  ///< `teleassist reproduce --check`: a claim's interval is not where it says
  kUsage = 64,
  kDataError = 65,
  kNoInput = 66,
  kInternal = 70,
  kIoError = 74,
};

/// Base of every teleassist error that carries an exit code.
class Error : public std::runtime_error {
 public:
  Error(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

/// Bad command-line usage (exit 64).
class UsageError : public Error {
 public:
  explicit UsageError(const std::string& message) : Error(ExitCode::kUsage, message) {}
};

/// Bad data in an input file (exit 65). `place` is a line number, `line:column`, a key path or a
/// named element; it may be empty when the whole file is at fault.
class FileFormatError : public Error {
 public:
  FileFormatError(const std::string& file, const std::string& place, const std::string& problem)
      : Error(ExitCode::kDataError, Compose(file, place, problem)),
        file_(file),
        place_(place),
        problem_(problem) {}
  const std::string& file() const { return file_; }
  const std::string& place() const { return place_; }
  const std::string& problem() const { return problem_; }

  static std::string Compose(const std::string& file, const std::string& place,
                             const std::string& problem) {
    std::string out = file;
    if (!place.empty()) out += ":" + place;
    out += ": " + problem;
    return out;
  }

 private:
  std::string file_, place_, problem_;
};

/// Bad config file (exit 65): an unknown key, a wrong type, a value out of range.
class ConfigError : public FileFormatError {
 public:
  using FileFormatError::FileFormatError;
};

/// An input file that does not exist or cannot be opened for reading (exit 66).
class MissingInputError : public Error {
 public:
  MissingInputError(const std::string& file, const std::string& problem)
      : Error(ExitCode::kNoInput, file + ": " + problem) {}
};

/// An internal error: a broken invariant, a diverged simulation (exit 70).
class InternalError : public Error {
 public:
  explicit InternalError(const std::string& message) : Error(ExitCode::kInternal, message) {}
};

/// An output that could not be written (exit 74).
class IoError : public Error {
 public:
  IoError(const std::string& file, const std::string& problem)
      : Error(ExitCode::kIoError, file + ": " + problem) {}
};

[[noreturn]] void FailCheck(const char* file, int line, const char* condition,
                            const std::string& what);

}  // namespace teleassist::core

/// Always-on check of an invariant (a bug if it fails): prints `file:line: internal check failed`
/// and aborts. Not for user input: that gets an exception.
#define TELEASSIST_CHECK(condition, what)                                                    \
  do {                                                                                       \
    if (!(condition)) ::teleassist::core::FailCheck(__FILE__, __LINE__, #condition, (what)); \
  } while (false)
