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

/// One row a code: the kind (none for 0 and 1), the code, what it means.
struct ExitCodeRow {
  const ErrorKind* kind;
  int code;
  const char* meaning;
};

inline const ExitCodeRow* exit_code_table(std::size_t* rows) {
  static const ErrorKind kinds[] = {ErrorKind::kUsage,    ErrorKind::kBadInput, ErrorKind::kEmptyCloud,
                                    ErrorKind::kNoPlane,  ErrorKind::kNoObject, ErrorKind::kOutput,
                                    ErrorKind::kNoPregrasp};
  static const ExitCodeRow table[] = {{nullptr, 0, "ok"},
                                      {nullptr, kExitInternal, "internal error"},
                                      {&kinds[0], kExitUsage, "bad usage"},
                                      {&kinds[1], 3, "bad input file"},
                                      {&kinds[2], 4, "empty cloud after filtering"},
                                      {&kinds[3], 5, "no table plane"},
                                      {&kinds[4], 6, "no object on the table"},
                                      {&kinds[5], 7, "cannot write output"},
                                      {&kinds[6], 8, "no collision-free pregrasp"}};
  *rows = sizeof(table) / sizeof(table[0]);
  return table;
}

/// The exit code of an error kind.
inline int exit_code(ErrorKind kind) {
  std::size_t n = 0;
  const ExitCodeRow* t = exit_code_table(&n);
  for (std::size_t i = 0; i < n; ++i)
    if (t[i].kind && *t[i].kind == kind) return t[i].code;
  return kExitInternal;
}

/// "Exit codes: 0 ok, 1 internal error, 2 bad usage, ...": for --help.
inline std::string exit_codes_help() {
  std::size_t n = 0;
  const ExitCodeRow* t = exit_code_table(&n);
  std::string s = "Exit codes:";
  for (std::size_t i = 0; i < n; ++i) s += std::string(i ? ", " : " ") + std::to_string(t[i].code) + " " + t[i].meaning;
  return s + ".";
}

}  // namespace graspga
