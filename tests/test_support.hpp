#pragma once
// Shared helpers for the test suites: data locations, generated scenes, label scoring.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "graspga/perception/camera.hpp"
#include "graspga/evaluation/scenegen.hpp"

namespace graspga::test {

/// ../shared/data next to the repository (read-only, never copied into it).
inline std::string shared_data() { return std::string(GRASPGA_SOURCE_DIR) + "/../shared/data"; }
/// Clouds from Debian's python3-pcl package, unpacked by scripts/fetch-pcl-data.sh.
inline std::string pcl_data() { return std::string(GRASPGA_BINARY_DIR) + "/external/pcldata"; }
inline std::string bin(const std::string& name) { return std::string(GRASPGA_BINARY_DIR) + "/bin/" + name; }

#define GRASPGA_REQUIRE_FILE(path)                                                         \
  do {                                                                                     \
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "test data not found: " << (path); \
  } while (0)

/// What a run of the graspga program printed (stdout and stderr) and its exit code.
struct ProgramRun {
  int code = -1;
  std::string out;
};

inline ProgramRun run_graspga(const std::string& args) {
  ProgramRun r;
  FILE* p = ::popen((bin("graspga") + " " + args + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// A fresh temporary folder for one test.
inline std::string temp_dir(const std::string& tag) {
  auto d = std::filesystem::temp_directory_path() / ("graspga_test_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

struct GeneratedScene {
  scenegen::SceneSpec spec;
  scenegen::Rendering render;
  Cloud cloud;
};

inline GeneratedScene generate(const std::vector<std::string>& objects, const scenegen::ViewParams& view = {},
                               std::uint64_t seed = 3) {
  GeneratedScene g;
  g.spec = scenegen::make_tabletop_scene(objects, view, seed);
  g.render = scenegen::render(g.spec);
  g.cloud = depth_to_cloud(g.render.depth, g.spec.K, &g.render.rgb);
  return g;
}

/// Intersection over union of label a in `pred` and label b in `truth`.
inline double iou(const std::vector<std::uint16_t>& pred, int a, const std::vector<std::uint16_t>& truth, int b) {
  std::size_t inter = 0, uni = 0;
  for (std::size_t i = 0; i < pred.size(); ++i) {
    const bool p = pred[i] == a, t = truth[i] == b;
    inter += p && t;
    uni += p || t;
  }
  return uni ? static_cast<double>(inter) / static_cast<double>(uni) : 0.0;
}

}  // namespace graspga::test
