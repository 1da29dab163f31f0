#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "graspga/core/error.hpp"
#include "graspga/core/random.hpp"
#include "graspga/perception/io.hpp"
#include "graspga/perception/perceive.hpp"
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

/// A table 0.8 m below the sensor, its depth noise `sigma_m`, with a 10 x 10 cm box `h_m`
/// tall on it (top and sides sampled every 5 mm).
Cloud noisy_table_with_box(float sigma_m, float h_m, std::uint64_t seed) {
  Rng rng(seed);
  PolarNormal normal;
  Cloud c;
  auto add = [&](float x, float y, float z) {
    c.points.emplace_back(x, y, z + sigma_m * static_cast<float>(normal(rng)));
  };
  for (float x = -0.4f; x <= 0.4f; x += 0.005f)
    for (float y = -0.4f; y <= 0.4f; y += 0.005f)
      if (std::abs(x - 0.1f) > 0.05f || std::abs(y) > 0.05f) add(x, y, 0.8f);
  for (float x = 0.05f; x <= 0.15f; x += 0.005f)
    for (float y = -0.05f; y <= 0.05f; y += 0.005f) add(x, y, 0.8f - h_m);
  for (float t = 0; t <= 0.1f; t += 0.005f)
    for (float z = 0.005f; z < h_m; z += 0.005f) {
      add(0.05f + t, -0.05f, 0.8f - z);
      add(0.05f + t, 0.05f, 0.8f - z);
      add(0.05f, -0.05f + t, 0.8f - z);
      add(0.15f, -0.05f + t, 0.8f - z);
    }
  c.width = static_cast<int>(c.size());
  c.height = 1;
  return c;
}

TEST(Segmentation, ABumpWithinTheSurfacesOwnScatterIsAFragment) {
  SegmentationParams p;
  p.plane.up_hint_C = Eigen::Vector3f(0, 0, -1);
  auto box = [&](const Scene& s) -> const ObjectSegment* {
    for (const auto& o : s.objects)
      if ((o.centroid_C - Eigen::Vector3f(0.1f, 0, 0.79f)).norm() < 0.04f) return &o;
    return nullptr;
  };
  // 20 mm over a table with 2 mm of noise: an object; counted against 30 times that
  // scatter instead of 6, a bump of the surface (a fragment, never the default target).
  const Cloud cloud = noisy_table_with_box(0.002f, 0.02f, 3);
  const Scene s = segment_scene(cloud, p);
  ASSERT_NE(box(s), nullptr);
  EXPECT_FALSE(box(s)->fragment) << box(s)->height_m;
  p.cluster.bump_sigmas = 30;
  const Scene strict = segment_scene(cloud, p);
  ASSERT_NE(box(strict), nullptr);
  EXPECT_TRUE(box(strict)->fragment) << box(strict)->height_m;
  // Off: the fixed fragment height alone.
  p.cluster.bump_sigmas = 0;
  EXPECT_FALSE(box(segment_scene(cloud, p))->fragment);
  // The same box on a quiet table (0.2 mm) stays an object even at 30 times its scatter.
  p.cluster.bump_sigmas = 30;
  const Scene quiet = segment_scene(noisy_table_with_box(0.0002f, 0.02f, 4), p);
  ASSERT_NE(box(quiet), nullptr);
  EXPECT_FALSE(box(quiet)->fragment);
}

// A shelf board (z = 0, 0.8 x 0.8 m, points 5 mm apart) with a 60 mm box on it and a 150 mm
// box under it, as an unorganized cloud: from both sides, the board carries a box seen whole,
// the larger below. A camera in front, 0.3 m above the board, sees its top: given where the
// sensor is, the side it cannot see is no candidate.
TEST(Segmentation, APlaneIsASupportOnlyOnTheSideASensorSees) {
  Cloud c;
  for (float x = -0.4f; x <= 0.4f; x += 0.005f)
    for (float y = -0.4f; y <= 0.4f; y += 0.005f) c.points.emplace_back(x, y, 0.f);
  auto box = [&](float cx, float side, float z0, float z1) {  // four walls and the far end
    for (float t = -side / 2; t <= side / 2; t += 0.005f)
      for (float z = z0; z <= z1; z += 0.005f) {
        c.points.emplace_back(cx + t, -side / 2, z);
        c.points.emplace_back(cx + t, side / 2, z);
        c.points.emplace_back(cx - side / 2, t, z);
        c.points.emplace_back(cx + side / 2, t, z);
      }
    const float end = std::abs(z0) > std::abs(z1) ? z0 : z1;
    for (float u = -side / 2; u <= side / 2; u += 0.005f)
      for (float v = -side / 2; v <= side / 2; v += 0.005f) c.points.emplace_back(cx + u, v, end);
  };
  box(-0.15f, 0.06f, 0.01f, 0.06f);   // on the board
  box(0.15f, 0.12f, -0.15f, -0.01f);  // under it
  c.width = static_cast<int>(c.size());
  c.height = 1;
  SegmentationParams p;
  const Scene both = segment_scene(c, p);
  ASSERT_FALSE(both.objects.empty());
  EXPECT_LT(both.plane.normal_C.z(), -0.99f);  // without the sensor: the side with the larger box
  p.plane.sensors_C = {Eigen::Vector3f(0, -1.0f, 0.3f)};
  const Scene seen = segment_scene(c, p);
  EXPECT_GT(seen.plane.normal_C.z(), 0.99f);
  ASSERT_EQ(seen.objects.size(), 1u);
  EXPECT_NEAR(seen.objects[0].centroid_C.x(), -0.15f, 0.01f);
  for (const auto& cand : seen.candidates) EXPECT_GT(cand.plane.signed_distance(p.plane.sensors_C[0]), 0.05f);
}

// A cropped table corner (0.5 x 0.4 m, 0.5 m below the sensor, up given) with a 60 mm box on it
// and its apron (0.44 x 0.1 m, set 3 cm in, seen from a low view past the edge): the cloud is
// object-sized and has more points below the table than above it, yet the table holds the
// box over its outline: it is the support, not a face.
TEST(Segmentation, ATablesApronDoesNotMakeItAFace) {
  Cloud c;
  for (float x = -0.25f; x <= 0.25f; x += 0.005f)
    for (float y = -0.2f; y <= 0.2f; y += 0.005f) c.points.emplace_back(x, y, -0.5f);
  for (float x = -0.22f; x <= 0.22f; x += 0.005f)
    for (float z = -0.62f; z <= -0.52f; z += 0.005f) c.points.emplace_back(x, -0.17f, z);
  for (float t = -0.03f; t <= 0.03f; t += 0.005f)
    for (float z = -0.495f; z <= -0.44f; z += 0.005f) {
      c.points.emplace_back(t, -0.03f, z);
      c.points.emplace_back(t, 0.03f, z);
      c.points.emplace_back(-0.03f, t, z);
      c.points.emplace_back(0.03f, t, z);
    }
  for (float u = -0.03f; u <= 0.03f; u += 0.005f)
    for (float v = -0.03f; v <= 0.03f; v += 0.005f) c.points.emplace_back(u, v, -0.44f);
  c.width = static_cast<int>(c.size());
  c.height = 1;
  SegmentationParams p;
  p.plane.up_hint_C = Eigen::Vector3f(0, 0, 1);
  const Scene s = segment_scene(c, p);
  EXPECT_NEAR(s.plane.d, 0.5f, 0.01f) << s.plane_report;
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_NEAR(s.objects[0].height_m, 0.06f, 0.01f);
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

namespace graspga {
namespace {

// Real cluttered tables (Object Segmentation Database): where much of the table was left in
// no object around the target, perception says so; where every object was found, it does not.
TEST(Segmentation, PointsLeftInNoObjectAroundTheTargetAreReported) {
  const std::string complex_table = test::shared_data() + "/mosd/test55.pcd";
  const std::string boxes = test::shared_data() + "/mosd/learn1.pcd";
  GRASPGA_REQUIRE_FILE(complex_table);
  GRASPGA_REQUIRE_FILE(boxes);
  auto doubts = [](const Perceived& p) {
    int n = 0;
    for (const auto& w : p.warnings) n += w.find("stand on the table in no object") != std::string::npos;
    return n;
  };
  InputSpec spec;
  spec.path = complex_table;
  const Perceived cluttered = perceive(spec, {}, {});
  ASSERT_GE(cluttered.target, 0);
  const std::size_t own = cluttered.scene.objects[static_cast<std::size_t>(cluttered.target)].input_point_count;
  EXPECT_GE(static_cast<double>(cluttered.unaccounted_near_target), Perceived::kUnaccountedShare * own);
  EXPECT_EQ(doubts(cluttered), 1);
  spec.path = boxes;
  const Perceived clear = perceive(spec, {}, {});
  EXPECT_LT(clear.unaccounted_near_target, Perceived::kUnaccountedMin);
  EXPECT_EQ(doubts(clear), 0);
  // Without a table, nothing stands on one.
  Scene alone = cluttered.scene;
  alone.has_table = false;
  EXPECT_EQ(unaccounted_points_near(alone, cluttered.input.cloud, cluttered.target, 0.1f, 0.016f, 0.5f), 0u);
}

}  // namespace
}  // namespace graspga
