// The graspga program as a user runs it: exit codes, messages and files.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <nlohmann/json.hpp>

#include "graspga/core/mesh.hpp"
#include "graspga/perception/io.hpp"
#include "test_support.hpp"

namespace graspga {
namespace {

using CliRun = test::ProgramRun;
inline CliRun run(const std::string& args) { return test::run_graspga(args); }

/// One generated scene on disk, shared by the tests of this file.
const std::string& scene_dir() {
  static const std::string dir = [] {
    const std::string d = test::temp_dir("cli_scene");
    const auto g = test::generate({"glass", "toothpaste"}, {}, 8);
    scenegen::write_scene(d, g.spec, g.render, true);
    return d;
  }();
  return dir;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

/// An image of the expected size that is not blank.
void expect_picture(const std::string& path, int width, int height) {
  const RgbImage img = load_rgb_image(path);
  EXPECT_EQ(img.width, width) << path;
  EXPECT_EQ(img.height, height) << path;
  std::set<int> colours;
  for (const auto& p : img.pixels) colours.insert(p[0] << 16 | p[1] << 8 | p[2]);
  EXPECT_GT(colours.size(), 10u) << path << " is blank";
}

TEST(Cli, HelpDescribesEveryOption) {
  const CliRun top = run("--help");
  EXPECT_EQ(top.code, 0);
  EXPECT_NE(top.out.find("segment"), std::string::npos);
  EXPECT_NE(top.out.find("Exit codes"), std::string::npos);
  const CliRun seg = run("segment --help");
  EXPECT_EQ(seg.code, 0);
  for (const char* opt : {"--intrinsics", "--rgb", "--depth-scale", "--max-range", "--crop", "--voxel", "--plane-dist",
                          "--plane-angle", "--object", "--object-pixel", "--completion", "--mesh", "--out"})
    EXPECT_NE(seg.out.find(opt), std::string::npos) << opt;
  EXPECT_NE(seg.out.find("0.005"), std::string::npos) << "the voxel default is shown";
  EXPECT_EQ(run("segment").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
  EXPECT_EQ(run("segment x.png --out /tmp/x --voxel abc").code, 2);
}

TEST(Cli, SegmentsADepthImageAndWritesEveryOutput) {
  const std::string out = test::temp_dir("cli_out");
  const std::string& s = scene_dir();
  const CliRun r =
      run("segment " + s + "/depth.png --intrinsics " + s + "/camera_info.yaml --rgb " + s + "/rgb.png --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = read_json(out + "/segments.json");
  EXPECT_EQ(j["schema"], "graspga.segments/1");
  ASSERT_EQ(j["objects"].size(), 2u);
  EXPECT_EQ(j["plane"]["coefficients"].size(), 4u);
  int targets = 0;
  for (const auto& o : j["objects"]) {
    targets += o["target"].get<bool>();
    EXPECT_EQ(o["bbox_min_m"].size(), 3u);
    // The object's files hold what segments.json says they hold.
    const std::string dir = out + "/";
    EXPECT_EQ(load_cloud(dir + o["files"]["cloud"].get<std::string>()).size(),
              o["model"]["observed_points"].get<std::size_t>());
    EXPECT_EQ(load_cloud(dir + o["files"]["completed_cloud"].get<std::string>()).size(),
              o["model"]["observed_points"].get<std::size_t>() + o["model"]["inferred_points"].get<std::size_t>());
    EXPECT_EQ(load_obj(dir + o["files"]["mesh_obj"].get<std::string>()).triangles.size(),
              o["model"]["mesh_triangles"].get<std::size_t>());
    EXPECT_EQ(load_cloud(dir + o["files"]["mesh_ply"].get<std::string>()).size(),
              o["model"]["mesh_vertices"].get<std::size_t>());
  }
  EXPECT_EQ(targets, 1);
  // labels.png aligned with the input: 640 x 480, labels 0..3
  const DepthImage labels = load_depth_image(out + "/labels.png", 1.0);  // raw 16-bit values
  ASSERT_EQ(labels.width, 640);
  ASSERT_EQ(labels.height, 480);
  std::set<int> seen;
  for (float v : labels.depth_m) seen.insert(static_cast<int>(v));
  EXPECT_EQ(seen, (std::set<int>{0, 1, 2, 3}));
  // overlay: not blank
  const RgbImage overlay = load_rgb_image(out + "/overlay.png");
  std::set<int> colours;
  for (const auto& p : overlay.pixels) colours.insert(p[0] << 16 | p[1] << 8 | p[2]);
  EXPECT_GT(colours.size(), 50u);
  // The organized PCD of the same frame gives the same objects.
  const std::string out2 = test::temp_dir("cli_out_pcd");
  ASSERT_EQ(run("segment " + s + "/cloud.pcd --out " + out2 + " -q").code, 0);
  const auto j2 = read_json(out2 + "/segments.json");
  ASSERT_EQ(j2["objects"].size(), 2u);
  for (int k = 0; k < 2; ++k)
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(j2["objects"][k]["centroid_m"][a].get<double>(), j["objects"][k]["centroid_m"][a].get<double>(),
                  0.002);
}

TEST(Cli, UnorganizedCloudGetsLabelsPcd) {
  const std::string dir = test::temp_dir("cli_unorg");
  const auto g = test::generate({"bottle"}, {}, 3);
  Cloud c;
  for (const auto& p : g.cloud.points)
    if (is_finite(p)) c.points.push_back(p);
  c.width = static_cast<int>(c.size());
  save_cloud_pcd(dir + "/flat.pcd", c);
  const CliRun r = run("segment " + dir + "/flat.pcd --out " + dir + "/out -q");
  ASSERT_EQ(r.code, 0) << r.out;
  const Cloud labels = load_cloud(dir + "/out/labels.pcd");
  EXPECT_EQ(labels.size(), c.size());
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/overlay.png"));
}

TEST(Cli, BadInputsGiveDistinctCodesAndOneLine) {
  const std::string d = test::temp_dir("cli_bad");
  const std::string& s = scene_dir();
  std::ofstream(d + "/empty.pcd").close();
  CliRun r = run("segment " + d + "/empty.pcd --out " + d + "/o");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("empty.pcd"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;

  std::filesystem::copy_file(s + "/depth.png", d + "/lonely_depth.png");
  r = run("segment " + d + "/lonely_depth.png --out " + d + "/o");  // no intrinsics, none beside it
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find("intrinsics"), std::string::npos) << r.out;
  // With camera_info.yaml and rgb.png beside it (the samples' layout), none need be given.
  EXPECT_EQ(run("segment " + s + "/depth.png -q --out " + d + "/auto").code, 0);
  expect_picture(d + "/auto/overlay.png", 640, 480);
  EXPECT_EQ(run("segment " + s + "/rgb.png --intrinsics " + s + "/camera_info.yaml --out " + d + "/o").code, 3);
  std::ofstream(d + "/small.yaml") << "image_width: 320\nimage_height: 240\ncamera_matrix: {rows: 3, cols: 3, data: "
                                      "[262, 0, 160, 0, 262, 120, 0, 0, 1]}\n";
  r = run("segment " + s + "/depth.png --intrinsics " + d + "/small.yaml --out " + d + "/o");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find("320x240"), std::string::npos) << r.out;
  std::ofstream(d + "/negative.yaml") << "image_width: -640\nimage_height: 480\ncamera_matrix: {rows: 3, cols: 3, "
                                         "data: [525, 0, 320, 0, 525, 240, 0, 0, 1]}\n";
  r = run("segment " + s + "/depth.png --intrinsics " + d + "/negative.yaml --out " + d + "/o");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("image size -640"), std::string::npos) << r.out;
  // Nonsense numbers are usage errors naming the option (they gave "no support plane" or
  // "no finite point", or were accepted); a principal point of 0 is valid.
  for (const char* bad : {"--voxel nan", "--plane-dist nan", "--fx inf --fy 525 --cx 320 --cy 240", "--max-range -1"}) {
    r = run("segment " + s + "/depth.png " + bad + " --out " + d + "/o");
    EXPECT_EQ(r.code, 2) << bad << ": " << r.out;
    EXPECT_NE(r.out.find(std::string(bad).substr(0, std::string(bad).find(' '))), std::string::npos) << r.out;
  }
  r = run("segment " + s + "/depth.png --fx 525 --fy 525 --cx 0 --cy 0 -q --out " + d + "/pp0");
  EXPECT_NE(r.code, 2) << "a principal point of 0 was refused: " << r.out;

  std::ofstream(d + "/nan.pcd") << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT "
                                   "1\nPOINTS 2\nDATA ascii\nnan nan nan\nnan nan nan\n";
  EXPECT_EQ(run("segment " + d + "/nan.pcd --out " + d + "/o").code, 4);
  EXPECT_EQ(run("segment " + s + "/cloud.pcd --max-range 0.1 --out " + d + "/o").code, 4);
  EXPECT_EQ(run("segment " + s + "/cloud.pcd --up 1,0,0 --plane-angle 10 --out " + d + "/o").code, 5);
  EXPECT_EQ(run("segment " + s + "/cloud.pcd --min-extent 0.5 --out " + d + "/o").code, 6);
  EXPECT_EQ(run("segment " + s + "/cloud.pcd --object 9 --out " + d + "/o").code, 2);
}

TEST(Cli, NeverOverwritesAnInput) {
  const std::string d = test::temp_dir("cli_keep");
  const std::string& s = scene_dir();
  std::filesystem::copy_file(s + "/depth.png", d + "/labels.png");
  const auto before = std::filesystem::file_size(d + "/labels.png");
  const CliRun r = run("segment " + d + "/labels.png --intrinsics " + s + "/camera_info.yaml --out " + d);
  EXPECT_EQ(r.code, 7) << r.out;
  EXPECT_EQ(std::filesystem::file_size(d + "/labels.png"), before);
}

TEST(Cli, RealRecordingsFromTheSharedData) {
  const std::string path = test::shared_data() + "/grabber_frame/frame_20121214T142255.814212_depth.tiff";
  GRASPGA_REQUIRE_FILE(path);
  const std::string out = test::temp_dir("cli_grabber");
  const std::string rgb = test::shared_data() + "/grabber_frame/frame_20121214T142255.814212_rgb.tiff";
  const CliRun r = run("segment " + path + " --rgb " + rgb +
                       " --fx 525 --fy 525 --cx 319.5 --cy 239.5 --max-extent 0.8 --out " + out);
  EXPECT_EQ(r.code, 0) << r.out;
  expect_picture(out + "/overlay.png", 640, 480);
}

}  // namespace
}  // namespace graspga
