// Outputs under a full disk and a kill at a write: the folder holds, for every output,
// either the previous run's complete file or the new complete one, never a truncated file,
// and no temporary is left for the next run. Both are injected with the file-size limit
// (RLIMIT_FSIZE, `ulimit -f`): a write beyond it fails with EFBIG when SIGXFSZ is ignored
// (a full disk, as the program sees it), and kills the process at that write when it is not.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "graspga/perception/io.hpp"
#include "test_support.hpp"

namespace graspga {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

std::map<std::string, std::string> snapshot(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) files[e.path().filename().string()] = read(e.path());
  return files;
}

/// A file of the new run is whole: it parses as what its name says.
bool complete(const fs::path& p) {
  const std::string ext = p.extension().string();
  try {
    if (ext == ".json") return !nlohmann::json::parse(read(p)).empty();
    if (ext == ".png") return load_rgb_image(p.string()).width > 0;
    if (ext == ".ply") return !load_cloud(p.string()).empty();
    if (ext == ".csv") return !read(p).empty() && read(p).back() == '\n';
    if (ext == ".html") {  // the page ends with its closing tag
      const std::string page = read(p);
      return page.size() > 8 && page.find("</html>", page.size() - 9) != std::string::npos;
    }
  } catch (const std::exception&) {
    return false;
  }
  return p.filename() == ".graspga-outputs";
}

const std::string kPlan = " plan " + std::string(GRASPGA_SOURCE_DIR) +
                          "/data/samples/glass/depth.png --evaluations 3000 --threads 1 -q --out ";

TEST(Outputs, AFullDiskOrAKillAtAWriteLeavesOldOrNewWholeFiles) {
  const std::string dir = test::temp_dir("outputs_injected");
  ASSERT_EQ(test::run_graspga(kPlan + dir + " --seed 1").code, 0);
  const auto before = snapshot(dir);
  ASSERT_GE(before.size(), 5u);
  std::size_t largest = 0;
  for (const auto& [name, bytes] : before) largest = std::max(largest, bytes.size());

  // Limits from 1 KiB up to just below the largest output: each run stops at a different write.
  int refused = 0, killed = 0;
  for (const std::size_t kib : {1ul, 4ul, 16ul, 64ul, largest / 1024}) {
    for (const bool ignore_signal : {true, false}) {
      const std::string cmd = std::string("bash -c \"") + (ignore_signal ? "trap '' XFSZ; " : "") + "ulimit -f " +
                              std::to_string(kib) + "; exec " + test::bin("graspga") + kPlan + dir + " --seed 2\" 2>&1";
      FILE* p = ::popen(cmd.c_str(), "r");
      ASSERT_NE(p, nullptr);
      std::string out;
      char buf[4096];
      for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
      const int status = ::pclose(p);
      const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      if (ignore_signal) {
        // The program sees the failed write: exit 7, naming the file.
        EXPECT_EQ(code, 7) << kib << " KiB: " << out;
        EXPECT_NE(out.find("cannot write"), std::string::npos) << out;
        ++refused;
      } else {
        EXPECT_NE(code, 0) << kib << " KiB: killed at a write";
        ++killed;
      }
      for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (name.find(".partial-") != std::string::npos) continue;  // removed by the next run (checked below)
        const auto old = before.find(name);
        EXPECT_TRUE((old != before.end() && old->second == read(e.path())) || complete(e.path()))
            << name << " is truncated after a run limited to " << kib << " KiB";
      }
      for (const auto& [name, bytes] : before) EXPECT_TRUE(fs::exists(fs::path(dir) / name)) << name << " was lost";
    }
  }
  EXPECT_EQ(refused, 5);
  EXPECT_EQ(killed, 5);
  // A run without a limit completes, and no temporary of the killed runs is left.
  ASSERT_EQ(test::run_graspga(kPlan + dir + " --seed 2").code, 0);
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".partial-"), std::string::npos) << e.path();
  fs::remove_all(dir);
}

TEST(Outputs, AReadOnlyFolderIsReportedBeforeAnyWork) {
  // As root, permissions do not stop a write: a folder on a read-only mount does.
  const auto run = test::run_graspga(kPlan + "/proc/sys/graspga-out");
  EXPECT_EQ(run.code, 7) << run.out;
  EXPECT_NE(run.out.find("/proc/sys/graspga-out"), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("pregrasp"), std::string::npos) << "reported before the search:\n" << run.out;
}

}  // namespace
}  // namespace graspga
