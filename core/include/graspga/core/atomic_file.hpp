#pragma once
/// @file
/// Outputs written so that a kill or a full disk never leaves a truncated file: the writer
/// writes to a temporary file beside the target (same folder, same extension, so that
/// writers that choose the format by the name still work), and commit() renames it over the
/// target once the write succeeded. Until then the previous file, if any, is untouched; a
/// destroyed AtomicFile that was not committed removes its temporary.
#include <string>

namespace graspga {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();
  /// Where to write: `<folder>/.<stem>.partial-<pid>-<n><extension>`.
  const std::string& temp_path() const { return temp_; }
  const std::string& path() const { return path_; }
  /// Flushes the temporary to disk and renames it over the target.
  /// @throws Error(kOutput) naming the target when the temporary is missing or cannot be
  /// flushed or renamed.
  void commit();

 private:
  std::string path_, temp_;
  bool committed_ = false;
};

/// Writes `bytes` to `path` through an AtomicFile. @throws Error(kOutput).
void write_file_atomically(const std::string& path, const std::string& bytes);

}  // namespace graspga
