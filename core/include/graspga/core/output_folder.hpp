#pragma once
/// @file
/// The folder a command writes into (`--out`), checked before the work starts and guarded at
/// every write: graspga overwrites only files it wrote there itself in an earlier run.
///
/// The folder keeps a list of the files graspga wrote in it (`.graspga-outputs`, one name a
/// line, relative to the folder). A file the command would write that exists but is not on
/// the list (ground truth beside an input, a user's own file, an output of another program)
/// is refused with Error(kOutput) naming it, before any work when its name is known up front
/// (the command's name patterns) and at the latest before it would be written. An input of
/// the command (the cloud, image, intrinsics, colour image, --config, --hand) is never
/// written over, whatever the list says.
#include <set>
#include <string>
#include <vector>

namespace graspga {

class OutputFolder {
 public:
  /// Creates `dir` (and its parents), proves it writable (a probe file is created and
  /// removed), reads its list, and refuses the folder when a file there that matches one of
  /// `patterns` (shell globs on names relative to the folder: "object_*.obj",
  /// "pictures/*.png") was not written by graspga, or when an input matches one.
  /// @throws Error(kOutput) naming the folder or the file.
  OutputFolder(std::string dir, std::vector<std::string> patterns, std::vector<std::string> inputs);

  /// The path to write output `name` (relative to the folder), after the checks above; the
  /// name is added to the list first, so that a kill during the write leaves a file the next
  /// run may replace. @throws Error(kOutput).
  std::string file(const std::string& name);

  /// Adds every file now in the folder that matches `pattern` to the list: for outputs a
  /// library call wrote itself (the evaluation's pictures) after the constructor found none
  /// there that graspga had not written.
  void adopt(const std::string& pattern);

  const std::string& dir() const { return dir_; }
  /// The list's file name.
  static constexpr const char* kListName = ".graspga-outputs";

 private:
  void check(const std::string& name) const;
  void save_list() const;

  std::string dir_;
  std::vector<std::string> patterns_, inputs_;
  std::set<std::string> written_;
};

}  // namespace graspga
