#include <gtest/gtest.h>

#include <fstream>

#include "graspga/perception/camera.hpp"
#include "graspga/core/error.hpp"
#include "graspga/perception/io.hpp"
#include "test_support.hpp"

namespace graspga {
namespace {

TEST(Camera, ReadsRosCameraInfo) {
  const std::string dir = test::temp_dir("cam_ros");
  std::ofstream(dir + "/ros.yaml") << "image_width: 640\nimage_height: 480\ncamera_name: rgb\ncamera_matrix:\n"
                                      "  rows: 3\n  cols: 3\n  data: [570.3, 0, 314.5, 0, 571.1, 235.5, 0, 0, 1]\n";
  const CameraIntrinsics K = load_intrinsics(dir + "/ros.yaml");
  EXPECT_DOUBLE_EQ(K.fx, 570.3);
  EXPECT_DOUBLE_EQ(K.fy, 571.1);
  EXPECT_DOUBLE_EQ(K.cx, 314.5);
  EXPECT_DOUBLE_EQ(K.cy, 235.5);
  EXPECT_EQ(K.width, 640);
  // ROS 2 message dump style
  std::ofstream(dir + "/ros2.yaml") << "height: 480\nwidth: 640\nk: [500, 0, 320, 0, 501, 240, 0, 0, 1]\n";
  EXPECT_DOUBLE_EQ(load_intrinsics(dir + "/ros2.yaml").fy, 501);
}

TEST(Camera, ReadsOpenCvCalibration) {
  const std::string dir = test::temp_dir("cam_cv");
  std::ofstream(dir + "/cv.yml")
      << "%YAML:1.0\n---\nimage_width: 320\nimage_height: 240\ncamera_matrix: !!opencv-matrix\n"
         "   rows: 3\n   cols: 3\n   dt: d\n   data: [ 262.5, 0., 159.5, 0., 263.0, 119.5, 0., 0., 1. ]\n";
  const CameraIntrinsics K = load_intrinsics(dir + "/cv.yml");
  EXPECT_DOUBLE_EQ(K.fx, 262.5);
  EXPECT_DOUBLE_EQ(K.cy, 119.5);
  EXPECT_EQ(K.height, 240);
  // The XML FileStorage writes, read by the project's own parser (OpenCV's crashed on
  // "<?xml version=" alone: fuzzing).
  std::ofstream(dir + "/cv.xml") << "<?xml version=\"1.0\"?>\n<opencv_storage>\n<!-- a comment -->\n"
                                    "<imageSize>320 240</imageSize>\n<cameraMatrix type_id=\"opencv-matrix\">\n"
                                    "  <rows>3</rows><cols>3</cols><dt>d</dt>\n"
                                    "  <data>\n    262.5 0. 159.5 0. 263. 119.5 0. 0. 1.</data></cameraMatrix>\n"
                                    "</opencv_storage>\n";
  const CameraIntrinsics X = load_intrinsics(dir + "/cv.xml");
  EXPECT_DOUBLE_EQ(X.fy, 263.0);
  EXPECT_DOUBLE_EQ(X.cx, 159.5);
  EXPECT_EQ(X.width, 320);
  EXPECT_EQ(X.height, 240);
  for (const std::string bad : {"<?xml version=", "<?xml version=\"1.0\"?><opencv_storage><cameraMatrix>",
                                "<?xml version=\"1.0\"?><opencv_storage></other>",
                                "<?xml version=\"1.0\"?><a><camera_matrix><rows>3</rows></camera_matrix></a>"}) {
    std::ofstream(dir + "/bad.xml") << bad;
    EXPECT_THROW(load_intrinsics(dir + "/bad.xml"), Error) << bad;
  }
}

TEST(Camera, MalformedIntrinsicsNameTheProblem) {
  const std::string dir = test::temp_dir("cam_bad");
  std::ofstream(dir + "/bad.yaml") << "image_width: 640\nfoo: [1, 2\n";
  std::ofstream(dir + "/nok.yaml") << "image_width: 640\nimage_height: 480\n";
  std::ofstream(dir + "/short.yaml") << "K: [1, 2, 3]\n";
  // An OpenCV matrix whose data is shorter than rows x cols: OpenCV throws from inside.
  std::ofstream(dir + "/cvshort.yml") << "%YAML:1.0\n---\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n"
                                         "   dt: d\n   data: [ 525., 0., 319.5 ]\n";
  for (const char* f : {"/bad.yaml", "/nok.yaml", "/short.yaml", "/absent.yaml", "/cvshort.yml"}) {
    try {
      load_intrinsics(dir + f);
      ADD_FAILURE() << f << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kBadInput) << f;
      EXPECT_NE(std::string(e.what()).find(f + 1), std::string::npos) << e.what();
    }
  }
}

TEST(Camera, BackProjectionFollowsThePinholeModel) {
  DepthImage d;
  d.width = 4;
  d.height = 3;
  d.depth_m = {1, 1, 1, 1, 1, 2, 0, 1, 1, 1, 1, 1};
  CameraIntrinsics K;
  K.fx = 100;
  K.fy = 200;
  K.cx = 1.5;
  K.cy = 1.0;
  const Cloud c = depth_to_cloud(d, K);
  ASSERT_TRUE(c.organized());
  // pixel (1, 1), z = 2: x = (1 - 1.5) * 2 / 100, y = 0
  EXPECT_FLOAT_EQ(c.points[5].x(), -0.01f);
  EXPECT_FLOAT_EQ(c.points[5].y(), 0.f);
  EXPECT_FLOAT_EQ(c.points[5].z(), 2.f);
  EXPECT_FALSE(is_finite(c.points[6]));  // depth 0 is invalid
  const auto uv = project(K, c.points[5]);
  ASSERT_TRUE(uv);
  EXPECT_NEAR(uv->x(), 1.0, 1e-6);
  EXPECT_NEAR(uv->y(), 1.0, 1e-6);
}

TEST(Camera, DepthScaleAndFloatDepth) {
  const std::string dir = test::temp_dir("cam_scale");
  DepthImage d;
  d.width = 2;
  d.height = 1;
  d.depth_m = {1.0f, 0.5f};
  save_depth_png_mm(dir + "/mm.png", d);  // stores 1000, 500
  const DepthImage tum = load_depth_image(dir + "/mm.png", 5000.0);
  EXPECT_FLOAT_EQ(tum.depth_m[0], 0.2f);
  const DepthImage mm = load_depth_image(dir + "/mm.png");
  EXPECT_FLOAT_EQ(mm.depth_m[1], 0.5f);
}

// The depth TIFF and the grabber's own PCD are one frame: back-projecting the TIFF with
// intrinsics fitted to the PCD's grid must reproduce the PCD.
TEST(Camera, GrabberFrameDepthMatchesItsPcd) {
  const std::string base = test::shared_data() + "/grabber_frame/frame_20121214T142255.814212";
  GRASPGA_REQUIRE_FILE(base + ".pcd");
  const Cloud pcd = load_cloud(base + ".pcd");
  ASSERT_TRUE(pcd.organized());
  const auto K = estimate_intrinsics(pcd);
  ASSERT_TRUE(K);
  EXPECT_NEAR(K->fx, 525, 30);
  EXPECT_NEAR(K->cx, 320, 5);
  const DepthImage depth = load_depth_image(base + "_depth.tiff");
  ASSERT_EQ(depth.width, pcd.width);
  const Cloud mine = depth_to_cloud(depth, *K);
  std::size_t valid = 0, close = 0;
  for (std::size_t i = 0; i < pcd.size(); ++i) {
    if (!is_finite(pcd.points[i]) || !is_finite(mine.points[i])) continue;
    ++valid;
    close += (pcd.points[i] - mine.points[i]).norm() <= 0.001f;
  }
  ASSERT_GT(valid, 100000u);
  const double frac = static_cast<double>(close) / static_cast<double>(valid);
  RecordProperty("within_1mm_fraction", std::to_string(frac));
  EXPECT_GE(frac, 0.99) << close << " of " << valid << " valid pixels within 1 mm; fx=" << K->fx << " cx=" << K->cx;
  // And the valid pixels themselves agree (both invalid where the sensor saw nothing).
  std::size_t mismatched = 0;
  for (std::size_t i = 0; i < pcd.size(); ++i) mismatched += is_finite(pcd.points[i]) != is_finite(mine.points[i]);
  EXPECT_LT(static_cast<double>(mismatched), 0.01 * static_cast<double>(pcd.size()));
}

}  // namespace
}  // namespace graspga
