#pragma once
/// @file
/// The one exception type the library throws for conditions the user can fix, with the
/// kind of error it is. The library knows nothing of exit codes: the CLI maps each kind to
/// its documented exit code in one table (apps/exit_codes.hpp, docs/cli.md), the Python
/// module to an exception class.
#include <stdexcept>
#include <string>

namespace graspga {

enum class ErrorKind {
  kUsage,       ///< a bad option or parameter value (unknown name, out of range)
  kBadInput,    ///< a file is missing, unreadable, empty, malformed or inconsistent
  kEmptyCloud,  ///< no valid point left after loading and filtering
  kNoPlane,     ///< no support plane (table) found with the normal constraint
  kNoObject,    ///< a plane was found but no object cluster above it
  kOutput,      ///< an output could not be written (or would overwrite an input)
  kNoPregrasp,  ///< the planner found no collision-free pregrasp
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }

 private:
  ErrorKind kind_;
};

}  // namespace graspga
