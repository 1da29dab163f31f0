#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "graspga/core/atomic_file.hpp"
#include "graspga/core/error.hpp"
#include "graspga/core/mesh.hpp"

namespace graspga {
namespace {

namespace fs = std::filesystem;

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

std::string fresh_dir(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() / ("graspga_atomic_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

int files_in(const std::string& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(AtomicFile, ReplacesWholeFilesAndLeavesNoTemporary) {
  const std::string dir = fresh_dir("replace"), path = dir + "/grasps.json";
  write_file_atomically(path, "first\n");
  write_file_atomically(path, "second\n");
  EXPECT_EQ(read(path), "second\n");
  EXPECT_EQ(files_in(dir), 1);
}

TEST(AtomicFile, AnUnfinishedWriteLeavesThePreviousFileWhole) {
  const std::string dir = fresh_dir("unfinished"), path = dir + "/scene.ply";
  write_file_atomically(path, "the previous, complete file");
  {
    AtomicFile f(path);
    std::ofstream(f.temp_path()) << "half of a new";
    EXPECT_EQ(fs::path(f.temp_path()).extension(), ".ply");  // writers that choose by name still work
  }                                                          // not committed: an error was thrown on the way, say
  EXPECT_EQ(read(path), "the previous, complete file");
  EXPECT_EQ(files_in(dir), 1) << "the temporary is removed";
}

TEST(AtomicFile, AKillDuringTheWriteLeavesThePreviousFileWhole) {
  const std::string dir = fresh_dir("kill"), path = dir + "/grasps.json";
  write_file_atomically(path, "old");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // the child is killed in the middle of writing a large file
    AtomicFile f(path);
    std::ofstream out(f.temp_path());
    for (int i = 0; i < 100000; ++i) out << "a long line of a large output file\n";
    out.flush();
    std::raise(SIGKILL);
    _exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(read(path), "old");
}

TEST(AtomicFile, AnUnwritableFolderIsAnOutputErrorThatNamesTheFile) {
  const std::string dir = fresh_dir("unwritable");
  std::ofstream(dir + "/not_a_folder") << "x";
  const std::string path = dir + "/not_a_folder/out.obj";
  try {
    save_obj(path, make_box(0.1f, 0.1f, 0.1f));
    ADD_FAILURE() << "wrote into a file as if it were a folder";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kOutput);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  try {
    write_file_atomically(path, "x");
    ADD_FAILURE() << "wrote into a file as if it were a folder";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kOutput);
  }
}

}  // namespace
}  // namespace graspga
