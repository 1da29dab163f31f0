#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "graspga/core/error.hpp"
#include "graspga/perception/io.hpp"
#include "graspga/perception/segmentation.hpp"
#include "test_support.hpp"

namespace graspga {
namespace {

/// For each ground-truth object, the IoU of the best-matching predicted object.
std::vector<double> object_ious(const Scene& s, const std::vector<std::uint16_t>& truth, std::size_t n_truth) {
  std::vector<double> out;
  for (std::size_t k = 0; k < n_truth; ++k) {
    double best = 0;
    for (const auto& o : s.objects)
      best = std::max(best, test::iou(s.labels, o.id + 2, truth, static_cast<int>(k + 2)));
    out.push_back(best);
  }
  return out;
}

struct SceneCase {
  std::vector<std::string> objects;
  double azimuth_deg, elevation_deg, distance_m;
};

class GeneratedSceneSegmentation : public ::testing::TestWithParam<SceneCase> {};

TEST_P(GeneratedSceneSegmentation, EveryObjectFoundWithIouAbove0_9) {
  const SceneCase& c = GetParam();
  scenegen::ViewParams view;
  view.azimuth_deg = c.azimuth_deg;
  view.elevation_deg = c.elevation_deg;
  view.distance_m = c.distance_m;
  view.object_yaw_deg = 20;
  const auto g = test::generate(c.objects, view, 11);
  const Scene s = segment_scene(g.cloud, SegmentationParams{});
  ASSERT_EQ(s.objects.size(), c.objects.size());
  const auto ious = object_ious(s, g.render.labels, c.objects.size());
  for (std::size_t k = 0; k < ious.size(); ++k) EXPECT_GE(ious[k], 0.9) << c.objects[k];
  EXPECT_GT(test::iou(s.labels, 1, g.render.labels, 1), 0.9) << "table";
  // The plane is the table's: compare with the generator's ground truth.
  const Eigen::Vector3f n_true = g.spec.X_WC.inverse().linear() * Eigen::Vector3f::UnitZ();
  EXPECT_GT(s.plane.normal_C.dot(n_true), std::cos(2.0 * M_PI / 180));
  // Sizes: the generated objects' heights (glass 120 mm, saucer 20, box 40, bottle 240).
  for (const auto& o : s.objects) EXPECT_GT(o.height_m, 0.015f);
  // Normals face the sensor.
  for (const auto& o : s.objects)
    for (std::size_t i = 0; i < o.points_C.size(); ++i) ASSERT_LE(o.normals_C[i].dot(o.points_C[i]), 1e-6f);
}

INSTANTIATE_TEST_SUITE_P(PaperObjects, GeneratedSceneSegmentation,
                         ::testing::Values(SceneCase{{"glass"}, 0, 45, 0.8}, SceneCase{{"saucer"}, 15, 50, 0.75},
                                           SceneCase{{"toothpaste"}, -20, 40, 0.85}, SceneCase{{"bottle"}, 10, 35, 0.9},
                                           SceneCase{{"glass"}, 25, 60, 0.7},
                                           SceneCase{{"bottle", "toothpaste", "saucer", "glass"}, 0, 45, 0.9}),
                         [](const ::testing::TestParamInfo<SceneCase>& info) {
                           std::string name;
                           for (const auto& o : info.param.objects) name += o + "_";
                           return name + "el" + std::to_string(static_cast<int>(info.param.elevation_deg));
                         });

TEST(Segmentation, TargetSelection) {
  const auto g = test::generate({"bottle", "glass"}, {}, 5);
  const Scene s = segment_scene(g.cloud, SegmentationParams{});
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(choose_target(s, g.cloud, TargetSelector::parse("largest")), 0);
  EXPECT_EQ(choose_target(s, g.cloud, TargetSelector::parse("1")), 1);
  EXPECT_THROW(choose_target(s, g.cloud, TargetSelector::parse("7")), Error);
  EXPECT_THROW(TargetSelector::parse("biggest"), Error);
  const int nearest = choose_target(s, g.cloud, TargetSelector::parse("nearest"));
  EXPECT_LE(s.objects[nearest].centroid_C.norm(), s.objects[1 - nearest].centroid_C.norm());
  // A pixel of object 1 picks object 1.
  TargetSelector px;
  px.mode = TargetSelector::Mode::kPixel;
  for (std::size_t i = 0; i < s.labels.size(); ++i)
    if (s.labels[i] == 3) {
      px.pixel_u = static_cast<int>(i % g.cloud.width);
      px.pixel_v = static_cast<int>(i / g.cloud.width);
      break;
    }
  EXPECT_EQ(choose_target(s, g.cloud, px), 1);
}

TEST(Segmentation, FailuresHaveDistinctCodes) {
  Cloud nan;
  nan.points.assign(100, Eigen::Vector3f::Constant(std::nanf("")));
  nan.width = 100;
  try {
    segment_scene(nan, {});
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kEmptyCloud);
  }
  // A wall facing the camera: a plane, but not a table (the normal constraint rejects it).
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> U(-0.5f, 0.5f);
  Cloud wall;
  for (int i = 0; i < 20000; ++i) wall.points.emplace_back(U(rng), U(rng), 1.0f);
  wall.width = static_cast<int>(wall.size());
  try {
    segment_scene(wall, {});
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNoPlane) << e.what();
  }
  // An empty table: a plane with nothing on it.
  const auto g = test::generate({}, {}, 2);
  try {
    const Scene s = segment_scene(g.cloud, {});
    std::string found;
    for (const auto& o : s.objects)
      found += " [" + std::to_string(o.points_C.size()) + " points, " + std::to_string(o.height_m) + " m tall at " +
               std::to_string(o.centroid_C.z()) + " m, " + o.status() + "]";
    ADD_FAILURE() << s.plane_report << found;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNoObject) << e.what();
  }
}

// Real recording (stereo, PCL tutorials): one mug on a table.
TEST(Segmentation, RealMugOnTable) {
  const std::string path = test::pcl_data() + "/table_scene_mug_stereo_textured.pcd";
  GRASPGA_REQUIRE_FILE(path);
  const Cloud c = load_cloud(path);
  const Scene s = segment_scene(c, {});
  ASSERT_GE(s.objects.size(), 1u);
  const auto& mug = s.objects[0];
  RecordProperty("mug_height_m", std::to_string(mug.height_m));
  EXPECT_GE(mug.height_m, 0.08f);
  EXPECT_LE(mug.height_m, 0.12f);
  const Eigen::Vector3f size = mug.bbox_max_C - mug.bbox_min_C;
  EXPECT_LT(size.maxCoeff(), 0.2f);
  // One mug: any other cluster is small clutter.
  for (std::size_t k = 1; k < s.objects.size(); ++k) EXPECT_LT(s.objects[k].points_C.size(), mug.points_C.size() / 2);
}

// Real recording (Kinect): a laptop and a cardboard box on a carpet, chairs behind.
TEST(Segmentation, RealGrabberFrameFindsObjectsOnTheFloor) {
  const std::string path = test::shared_data() + "/grabber_frame/frame_20121214T142255.814212.pcd";
  GRASPGA_REQUIRE_FILE(path);
  const Cloud c = load_cloud(path);
  SegmentationParams p;
  p.cluster.max_extent_m = 0.8;  // the laptop's open screen
  const Scene s = segment_scene(c, p);
  EXPECT_GE(s.objects.size(), 1u);
  EXPECT_GT(s.plane.inlier_count, 1000u);
}

}  // namespace
}  // namespace graspga
