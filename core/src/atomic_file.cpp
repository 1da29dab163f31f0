#include "graspga/core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "graspga/core/error.hpp"

namespace graspga {

namespace fs = std::filesystem;

namespace {
std::atomic<unsigned> counter{0};
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  const fs::path p(path_);
  const std::string name = "." + p.stem().string() + ".partial-" + std::to_string(::getpid()) + "-" +
                           std::to_string(counter++) + p.extension().string();
  temp_ = (p.parent_path() / name).string();
}

AtomicFile::~AtomicFile() {
  if (!committed_) std::remove(temp_.c_str());
}

void AtomicFile::commit() {
  // The data reaches the disk before the name does: after a crash the target is either the
  // old file or the whole new one.
  const int fd = ::open(temp_.c_str(), O_RDONLY);
  if (fd < 0) throw Error(ErrorKind::kOutput, path_ + ": cannot write (the temporary file is missing)");
  const bool synced = ::fsync(fd) == 0;
  ::close(fd);
  if (!synced) throw Error(ErrorKind::kOutput, path_ + ": cannot write (flushing to disk failed: is it full?)");
  if (std::rename(temp_.c_str(), path_.c_str()) != 0)
    throw Error(ErrorKind::kOutput, path_ + ": cannot write (renaming the finished file into place failed)");
  committed_ = true;
}

void write_file_atomically(const std::string& path, const std::string& bytes) {
  AtomicFile f(path);
  {
    std::ofstream out(f.temp_path(), std::ios::binary);
    out << bytes;
    out.flush();
    if (!out) throw Error(ErrorKind::kOutput, path + ": cannot write (is the folder writable, the disk full?)");
  }
  f.commit();
}

}  // namespace graspga
