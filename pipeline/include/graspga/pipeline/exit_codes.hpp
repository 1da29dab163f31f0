#pragma once
/// @file
/// The exit codes of the graspga programs, and of the Python exceptions' `exit_code`: one
/// table (docs/cli.md shows it; scripts rely on it). The rest of the library throws error
/// kinds and knows no numbers.
#include <string>

#include "graspga/core/error.hpp"

namespace graspga {

constexpr int kExitInternal = 1;  ///< a bug: an exception that is not a graspga::Error
constexpr int kExitUsage = 2;     ///< a bad option or value (also a command-line parse error)

/// One row a code: what it means and, for codes 2 to 8, the error kind it stands for.
struct ExitCode {
  int code;
  const char* meaning;
  bool has_kind;
  ErrorKind kind;
};
inline constexpr ExitCode kExitCodes[] = {{0, "ok", false, ErrorKind::kUsage},
                                          {kExitInternal, "internal error", false, ErrorKind::kUsage},
                                          {kExitUsage, "bad usage", true, ErrorKind::kUsage},
                                          {3, "bad input file", true, ErrorKind::kBadInput},
                                          {4, "empty cloud after filtering", true, ErrorKind::kEmptyCloud},
                                          {5, "no table plane", true, ErrorKind::kNoPlane},
                                          {6, "no object on the table", true, ErrorKind::kNoObject},
                                          {7, "cannot write output", true, ErrorKind::kOutput},
                                          {8, "no collision-free pregrasp", true, ErrorKind::kNoPregrasp}};

/// The exit code of an error kind.
inline int exit_code(ErrorKind kind) {
  for (const ExitCode& e : kExitCodes)
    if (e.has_kind && e.kind == kind) return e.code;
  return kExitInternal;
}

/// "Exit codes: 0 ok, 1 internal error, 2 bad usage, ...": for --help.
inline std::string exit_codes_help() {
  std::string s = "Exit codes:";
  for (const ExitCode& e : kExitCodes)
    s += std::string(e.code ? ", " : " ") + std::to_string(e.code) + " " + e.meaning;
  return s + ".";
}

}  // namespace graspga
