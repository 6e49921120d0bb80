#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/diagnostics.h"

namespace faceanim::core {

/// The process exit codes, documented in the README and in `faceanim --help`.
enum class ExitCode : int {
  kOk = 0,
  kInvalidInput = 1,  ///< invalid input file, data file or command-line usage
  kIoError = 2,       ///< a file that cannot be read or written
  kInternal = 3,      ///< a bug in faceanim or a library it uses
  kInterrupted = 130  ///< stopped by SIGINT/SIGTERM; only complete frames are left
};

/// Base of every error faceanim throws on purpose. main() catches it, prints it and
/// exits with exitCode().
class Error : public std::runtime_error {
 public:
  Error(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ExitCode exitCode() const { return code_; }

 private:
  ExitCode code_;
};

/// Bad user input: the message is already in "file:line:column: error: ..." form, or
/// the error carries a list of diagnostics to print.
class InputError : public Error {
 public:
  explicit InputError(const std::string& message) : Error(ExitCode::kInvalidInput, message) {}
  InputError(const SourceLoc& loc, const std::string& message)
      : Error(ExitCode::kInvalidInput, loc.str() + ": error: " + message) {}
  explicit InputError(Diagnostics diagnostics)
      : Error(ExitCode::kInvalidInput, summary(diagnostics)), diagnostics_(std::move(diagnostics)) {}

  /// Non-empty when the error came from a whole file's worth of checks.
  const Diagnostics& diagnostics() const { return diagnostics_; }

 private:
  static std::string summary(const Diagnostics& d);
  Diagnostics diagnostics_;
};

/// A file that cannot be opened, read, written or renamed. The message names the path
/// and the system's or library's reason.
class IoError : public Error {
 public:
  explicit IoError(const std::string& message) : Error(ExitCode::kIoError, message) {}
  /// `message` ("cannot read PATH: REASON") with the path and the reason kept apart.
  IoError(const std::string& message, std::filesystem::path path, std::string reason)
      : Error(ExitCode::kIoError, message), path_(std::move(path)), reason_(std::move(reason)) {}

  const std::filesystem::path& path() const { return path_; }  ///< empty when not known
  const std::string& reason() const { return reason_; }        ///< "no such file", ...

 private:
  std::filesystem::path path_;
  std::string reason_;
};

/// Something that should never happen: a bug, or a library failing unexpectedly
/// (for example Embree's error callback).
class InternalError : public Error {
 public:
  explicit InternalError(const std::string& message) : Error(ExitCode::kInternal, message) {}
};

}  // namespace faceanim::core
