// Several views of one scene: pose files, fusion with registration, free space of every view.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "graspga/core/error.hpp"
#include "graspga/evaluation/scenegen.hpp"
#include "graspga/perception/multiview.hpp"
#include "graspga/perception/perceive.hpp"
#include "graspga/perception/segmentation.hpp"
#include "test_support.hpp"

namespace graspga {
namespace {

namespace fs = std::filesystem;

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

Eigen::Isometry3d pose(double x, double y, double z, const Eigen::Quaterniond& q) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

TEST(ViewPoses, TumTrajectoryByOrderAndByTimestamp) {
  const std::string d = test::temp_dir("mv_tum");
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  std::ostringstream t;
  t.precision(12);
  t << "# timestamp tx ty tz qx qy qz qw\n"
    << "10.000000 0 0 0 0 0 0 1\n"
    << "10.500000 0.1 -0.2 0.3 " << q.x() << " " << q.y() << " " << q.z() << " " << q.w() << "\n";
  write(d + "/traj.txt", t.str());
  // By order: exactly one pose per view.
  auto X = load_view_poses({d + "/a.png", d + "/b.png"}, {d + "/traj.txt"});
  ASSERT_EQ(X.size(), 2u);
  EXPECT_TRUE(X[0].isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_TRUE(X[1].isApprox(pose(0.1, -0.2, 0.3, q), 1e-9));
  // By timestamp (TUM's file names), nearest within 20 ms, in the inputs' order.
  X = load_view_poses({d + "/10.500010.png", d + "/9.995.png"}, {d + "/traj.txt"});
  EXPECT_TRUE(X[0].isApprox(pose(0.1, -0.2, 0.3, q), 1e-9));
  EXPECT_TRUE(X[1].isApprox(Eigen::Isometry3d::Identity()));
  try {
    load_view_poses({d + "/10.2.png", d + "/10.5.png"}, {d + "/traj.txt"});
    FAIL() << "no pose near 10.2";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("no pose within 20 ms"), std::string::npos) << e.what();
  }
  fs::remove_all(d);
}

TEST(ViewPoses, MatrixAndYamlFilesGiveTheSamePose) {
  const std::string d = test::temp_dir("mv_files");
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(-1.1, Eigen::Vector3d(0.2, 1, -0.4).normalized()));
  const Eigen::Isometry3d X = pose(0.5, 0.25, -0.75, q);
  std::ostringstream m, y1, y2;
  m.precision(15);
  y1.precision(15);
  y2.precision(15);
  y1 << "X_WC:\n";
  for (int i = 0; i < 4; ++i) {
    m << X(i, 0) << " " << X(i, 1) << " " << X(i, 2) << " " << X(i, 3) << "\n";
    y1 << "  - [" << X(i, 0) << ", " << X(i, 1) << ", " << X(i, 2) << ", " << X(i, 3) << "]\n";
  }
  y2 << "position: {x: 0.5, y: 0.25, z: -0.75}\norientation: {x: " << q.x() << ", y: " << q.y() << ", z: " << q.z()
     << ", w: " << q.w() << "}\n";
  write(d + "/m.txt", m.str());
  write(d + "/p1.yaml", y1.str());
  write(d + "/p2.yaml", y2.str());
  const auto P = load_view_poses({"a.png", "b.png", "c.png"}, {d + "/m.txt", d + "/p1.yaml", d + "/p2.yaml"});
  for (const auto& x : P) EXPECT_TRUE(x.isApprox(X, 1e-9));
  fs::remove_all(d);
}

TEST(FreeSpace, SeveralViewsCarveWhatAnyOfThemSawThrough) {
  // View 0 looks along +z at a wall 1 m away; view 1 (in F) looks back along -z from z = 2 m
  // at a wall 1.5 m from it (z = 0.5). A point at z = 1.2 is behind view 0's wall (not seen
  // through by it) and in front of view 1's (seen through).
  CameraIntrinsics K = scenegen::centred_intrinsics(64, 48, 50);
  auto wall = [&](float z) {
    Cloud c;
    c.width = 64;
    c.height = 48;
    for (int v = 0; v < 48; ++v)
      for (int u = 0; u < 64; ++u) c.points.emplace_back((u - 31.5f) / 50 * z, (v - 23.5f) / 50 * z, z);
    return c;
  };
  const FreeSpace a = FreeSpace::from_input(wall(1.0f), K), b = FreeSpace::from_input(wall(1.5f), K);
  Eigen::Isometry3f X_FC1 = Eigen::Isometry3f::Identity();
  X_FC1.linear() = Eigen::AngleAxisf(static_cast<float>(M_PI), Eigen::Vector3f::UnitY()).toRotationMatrix();
  X_FC1.translation() = Eigen::Vector3f(0, 0, 2);
  const FreeSpace both = FreeSpace::combine({a, b}, {Eigen::Isometry3f::Identity(), X_FC1.inverse()});
  const Eigen::Vector3f p(0.01f, 0.01f, 1.2f), q(0.01f, 0.01f, 0.3f), r(0.9f, 0.01f, 1.1f);
  EXPECT_FALSE(a.seen_through(p, 0.01f));
  EXPECT_TRUE(both.seen_through(p, 0.01f));   // view 1 saw through it
  EXPECT_TRUE(both.seen_through(q, 0.01f));   // view 0 did
  EXPECT_FALSE(both.seen_through(r, 0.01f));  // outside both views
  EXPECT_NE(both.why().find("2 views"), std::string::npos);
}

/// The error of view 1's pose at the object (how far the object's points land from where
/// they belong), metres.
double error_at_object(const Eigen::Isometry3d& X_FC_used, const Eigen::Isometry3d& X_FC_true,
                       const Eigen::Vector3d& object_F) {
  const Eigen::Vector3d p_C = X_FC_true.inverse() * object_F;
  return (X_FC_used * p_C - X_FC_true * p_C).norm();
}

TEST(Fusion, OppositeViewsWithACalibrationErrorAreRegisteredAtTheObject) {
  for (const char* object : {"glass", "toothpaste"}) {
    SCOPED_TRACE(object);
    scenegen::ViewParams vp;
    vp.object_yaw_deg = 30;
    const auto spec = scenegen::make_tabletop_scene({std::string(object)}, vp, 5);
    scenegen::MultiViewParams mv;  // 2 views, 2 mm and 0.5 deg per axis of hand-eye error
    const auto poses = scenegen::multi_view_poses(spec, mv, 5);
    std::vector<LoadedInput> views;
    for (int k = 0; k < 2; ++k) {
      scenegen::SceneSpec v = spec;
      v.X_WC = poses.X_WC_true[static_cast<std::size_t>(k)];
      v.seed = scenegen::scene_seed(5, k);
      views.push_back(make_depth_input(scenegen::render(v).depth, v.K));
    }
    const Eigen::Isometry3d X_FC_true = poses.X_WC_true[0].cast<double>().inverse() * poses.X_WC_true[1].cast<double>();
    const Eigen::Vector3d object_F = poses.X_WC_true[0].cast<double>().inverse() * Eigen::Vector3d(0, 0, 0.05);
    const double given = error_at_object(poses.X_WC_given[0].inverse() * poses.X_WC_given[1], X_FC_true, object_F);
    const FusedInput f = fuse_views(views, poses.X_WC_given, {"v0", "v1"}, FusionParams{});
    ASSERT_EQ(f.views.size(), 2u);
    const double used = error_at_object(f.views[1].X_FC, X_FC_true, object_F);
    EXPECT_GT(given, 0.005);  // the case is not trivial
    EXPECT_LT(used, 0.004) << "given " << given;
    EXPECT_TRUE(f.views[1].refined);
    EXPECT_LT(f.views[1].conflicts_after, f.views[1].conflicts_before);
    EXPECT_LT(f.views[1].residual_mm, f.views[1].residual_before_mm);
    EXPECT_EQ(f.input.cloud.size(), views[0].cloud.count_finite() + views[1].cloud.count_finite());
    // Without refinement the given pose is used as it is.
    FusionParams as_given;
    as_given.refine = false;
    const FusedInput g = fuse_views(views, poses.X_WC_given, {"v0", "v1"}, as_given);
    EXPECT_NEAR(error_at_object(g.views[1].X_FC, X_FC_true, object_F), given, 1e-6);
  }
}

// Found in `graspga evaluate --objects mustard --views-per-scene 2 --seed 2` (pose 0, view
// 1): fused, the two views' far floor (1.8 m away, 0.75 m below the table) is the largest
// plane, and its noise ridges (14-20 mm high, 4 mm of scatter) were taken for objects seen
// whole on it; the table was never tried. They are bumps of that surface now.
TEST(Fusion, AFarFloorsNoiseIsNotTakenForObjects) {
  const std::string ycb = test::shared_data() + "/ycb";
  if (!fs::exists(ycb + "/mustard_bottle")) GTEST_SKIP() << "no YCB meshes in " << ycb;
  const TriangleMesh mesh = scenegen::benchmark_object_mesh("mustard", ycb);
  scenegen::ViewParams vp = scenegen::sample_view(2, 2);
  vp.object_yaw_deg = 10.0;
  const std::uint64_t seed = scenegen::scene_seed(2, 1);
  const auto spec = scenegen::make_tabletop_scene({{"mustard", mesh}}, vp, seed);
  scenegen::MultiViewParams mv;
  mv.elevation_deg = vp.elevation_deg;
  const auto poses = scenegen::multi_view_poses(spec, mv, seed);
  std::vector<LoadedInput> views;
  for (int k = 0; k < 2; ++k) {
    scenegen::SceneSpec v = spec;
    v.X_WC = poses.X_WC_true[static_cast<std::size_t>(k)];
    v.seed = scenegen::scene_seed(seed, k);
    views.push_back(make_depth_input(scenegen::render(v).depth, v.K));
  }
  const FusedInput f = fuse_views(std::move(views), poses.X_WC_given, {"v0", "v1"}, FusionParams{});
  const Scene s = segment_scene(f.input.cloud, {});
  const ObjectSegment& target = s.objects.at(static_cast<std::size_t>(choose_target(s, f.input.cloud, {})));
  const Eigen::Vector3f centre_F =
      poses.X_WC_true[0].inverse() * (spec.objects[0].X_WO * Eigen::Vector3f(0, 0, 0.095f));
  EXPECT_LT((target.centroid_C - centre_F).norm(), 0.03f) << "target at " << target.centroid_C.transpose();
  EXPECT_GT(target.height_m, 0.15f);
  // The table's plane, not the floor's: the camera is about 0.7 m from it.
  EXPECT_LT(s.plane.d, 0.9f) << s.plane_report;
}

// A glass at the left border of one view (the camera moved right by half the image's width at
// the glass) is cut by that view's border; fused with a view that sees it whole it is
// complete, fused with a second view cut the same way it stays cut.
TEST(Fusion, AnObjectIsCutByTheBorderOnlyWhereNoViewSeesOn) {
  scenegen::ViewParams vp;
  vp.distance_m = 0.6;
  const auto spec = scenegen::make_tabletop_scene({"glass"}, vp, 4);
  auto view = [&](float shift_px, std::uint64_t seed) {
    scenegen::SceneSpec v = spec;
    const Eigen::Vector3f right_W = v.X_WC.linear() * Eigen::Vector3f::UnitX();
    v.X_WC.translation() += right_W * (0.6f * shift_px / 525.f);
    v.seed = seed;
    return std::make_pair(make_depth_input(scenegen::render(v).depth, v.K), v.X_WC.cast<double>());
  };
  const auto cut = view(319.5f, 1), cut_too = view(325.f, 2), whole = view(0, 3);
  auto glass_status = [](const Perceived& p) {
    EXPECT_EQ(p.scene.objects.size(), 1u) << p.scene.plane_report;
    return p.scene.objects.empty() ? std::string("none") : std::string(p.scene.objects[0].status());
  };
  EXPECT_EQ(glass_status(perceive_loaded(cut.first, {}, {})), "cut");
  FusionParams fp;
  fp.refine = false;  // the poses are exact
  const Perceived seen =
      perceive_loaded_views({cut.first, whole.first}, {cut.second, whole.second}, {"cut", "whole"}, fp, {}, {});
  EXPECT_EQ(glass_status(seen), "complete");
  const Perceived twice =
      perceive_loaded_views({cut.first, cut_too.first}, {cut.second, cut_too.second}, {"cut", "cut too"}, fp, {}, {});
  EXPECT_EQ(glass_status(twice), "cut");
}

TEST(Fusion, ViewsThatDoNotOverlapAreRefused) {
  scenegen::ViewParams vp;
  const auto spec = scenegen::make_tabletop_scene({"glass"}, vp, 2);
  const auto r = scenegen::render(spec);
  std::vector<LoadedInput> views{make_depth_input(r.depth, spec.K), make_depth_input(r.depth, spec.K)};
  std::vector<Eigen::Isometry3d> X{Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
  X[1].translation() = Eigen::Vector3d(2.5, 0, 0);
  try {
    fuse_views(views, X, {"a.png", "b.png"}, FusionParams{});
    FAIL() << "fused views 2.5 m apart";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("b.png: this view does not overlap"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace graspga
