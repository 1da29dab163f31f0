#pragma once
// The exit codes of the graspga programs: one table (documented in docs/cli.md; scripts
// rely on them). The library throws error kinds; only the CLI knows these numbers.
#include "graspga/core/error.hpp"

namespace graspga::app {

constexpr int kExitInternal = 1;  // a bug: an exception that is not a graspga::Error
constexpr int kExitUsage = 2;     // a command-line parse error (CLI11)

inline int exit_code(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kUsage:
      return 2;
    case ErrorKind::kBadInput:
      return 3;
    case ErrorKind::kEmptyCloud:
      return 4;
    case ErrorKind::kNoPlane:
      return 5;
    case ErrorKind::kNoObject:
      return 6;
    case ErrorKind::kOutput:
      return 7;
    case ErrorKind::kNoPregrasp:
      return 8;
  }
  return kExitInternal;
}

}  // namespace graspga::app
