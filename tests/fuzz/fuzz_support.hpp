#pragma once
// Shared by the fuzz harnesses: each loader reads files, so an input is written to a file of
// the right extension in a per-process scratch folder (tmpfs when there is one) and loaded.
// A graspga::Error is the expected answer to a bad file; any other exception escaping a
// loader is a finding (a user error that would surface as "internal error", exit 1), so the
// harness aborts on it, as it does on a crash.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "graspga/core/error.hpp"

namespace graspga::fuzz {

inline const std::string& scratch_dir() {
  static const std::string dir = [] {
    const char* base = std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : "/tmp";
    std::string d = std::string(base) + "/graspga-fuzz-" + std::to_string(::getpid());
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::string write_input(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

/// Runs `load`; returns normally for success or a graspga::Error, aborts otherwise.
template <class F>
void expect_clean(const char* loader, F&& load) {
  try {
    load();
    if (std::getenv("GRASPGA_FUZZ_VERBOSE")) std::fprintf(stderr, "%s: loaded\n", loader);
  } catch (const graspga::Error& e) {
    if (std::getenv("GRASPGA_FUZZ_VERBOSE")) std::fprintf(stderr, "%s: refused: %s\n", loader, e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: a non-graspga exception escaped: %s\n", loader, e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "%s: an unknown exception escaped\n", loader);
    std::abort();
  }
}

}  // namespace graspga::fuzz
