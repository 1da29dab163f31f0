#include "graspga/core/output_folder.hpp"

#include <fcntl.h>
#include <fnmatch.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "graspga/core/atomic_file.hpp"
#include "graspga/core/error.hpp"

namespace graspga {

namespace fs = std::filesystem;

namespace {

bool matches(const std::vector<std::string>& patterns, const std::string& name) {
  for (const auto& p : patterns)
    if (::fnmatch(p.c_str(), name.c_str(), FNM_PATHNAME) == 0) return true;
  return false;
}

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
  throw Error(ErrorKind::kOutput, path + ": " + why);
}

}  // namespace

OutputFolder::OutputFolder(std::string dir, std::vector<std::string> patterns, std::vector<std::string> inputs)
    : dir_(std::move(dir)), patterns_(std::move(patterns)), inputs_(std::move(inputs)) {
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec))
    refuse(dir_, "the output folder is an existing file, not a folder (choose another --out)");
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_)) refuse(dir_, "cannot create the output folder (" + ec.message() + ")");
  // Writable, proven before the work: a probe file created and removed.
  const std::string probe = (fs::path(dir_) / (".graspga-probe-" + std::to_string(::getpid()))).string();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0) refuse(dir_, std::string("the output folder is not writable (") + std::strerror(errno) + ")");
  const bool wrote = ::write(fd, "x", 1) == 1;
  ::close(fd);
  ::unlink(probe.c_str());
  if (!wrote) refuse(dir_, std::string("cannot write in the output folder (") + std::strerror(errno) + ")");

  // A killed run leaves its temporaries (AtomicFile's `.<stem>.partial-<pid>-<n><ext>`): those
  // of processes that no longer run are removed.
  for (const auto& e : fs::directory_iterator(dir_, ec)) {
    const std::string n = e.path().filename().string();
    const std::size_t at = n.find(".partial-");
    if (n.empty() || n[0] != '.' || at == std::string::npos) continue;
    const long pid = std::strtol(n.c_str() + at + 9, nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove(e.path(), ec);
  }

  std::ifstream list(fs::path(dir_) / kListName);
  for (std::string line; std::getline(list, line);)
    if (!line.empty() && line[0] != '#') written_.insert(line);

  // Every existing file this command may write must be one graspga wrote here: all such
  // files named at once, sorted.
  std::set<std::string> foreign;
  for (auto it = fs::recursive_directory_iterator(dir_, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (it.depth() > 1) it.disable_recursion_pending();
    if (!it->is_regular_file(ec) && !it->is_symlink(ec)) continue;
    const std::string name = fs::relative(it->path(), dir_, ec).generic_string();
    if (!matches(patterns_, name)) continue;
    try {
      check(name);
    } catch (const Error&) {
      foreign.insert(name);
    }
  }
  if (foreign.size() == 1) check(*foreign.begin());  // its own, precise message
  if (foreign.size() > 1) {
    std::string names;
    for (const auto& n : foreign) names += (names.empty() ? "" : ", ") + n;
    refuse(dir_, std::to_string(foreign.size()) + " files there were not written by graspga (" + names +
                     "): refusing to overwrite them (choose another --out folder, or remove them)");
  }
}

void OutputFolder::check(const std::string& name) const {
  const fs::path path = fs::path(dir_) / name;
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(path, ec))) return;
  for (const auto& in : inputs_)
    if (!in.empty() && fs::exists(in, ec) && fs::equivalent(path, in, ec))
      refuse(path.string(), "is an input of this command: refusing to overwrite it (choose another --out folder)");
  if (fs::is_symlink(fs::symlink_status(path, ec)))
    refuse(path.string(), "is a symbolic link: refusing to write through it (choose another --out folder)");
  if (!written_.count(name))
    refuse(path.string(), "exists and was not written by graspga (not in " + std::string(kListName) +
                              "): refusing to overwrite it (choose another --out folder, or remove the file)");
}

std::string OutputFolder::file(const std::string& name) {
  check(name);
  if (!written_.count(name)) {
    written_.insert(name);
    save_list();
  }
  return (fs::path(dir_) / name).string();
}

void OutputFolder::adopt(const std::string& pattern) {
  std::error_code ec;
  bool added = false;
  for (auto it = fs::recursive_directory_iterator(dir_, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (it.depth() > 1) it.disable_recursion_pending();
    const std::string name = fs::relative(it->path(), dir_, ec).generic_string();
    if (it->is_regular_file(ec) && ::fnmatch(pattern.c_str(), name.c_str(), FNM_PATHNAME) == 0)
      added = written_.insert(name).second || added;
  }
  if (added) save_list();
}

void OutputFolder::save_list() const {
  std::ostringstream out;
  out << "# files graspga wrote in this folder; it overwrites only these\n";
  for (const auto& n : written_) out << n << "\n";
  write_file_atomically((fs::path(dir_) / kListName).string(), out.str());
}

}  // namespace graspga
