#include <gtest/gtest.h>

#include "graspga/core/error.hpp"
#include "graspga/perception/segmentation.hpp"
#include "graspga/reconstruction/object_model.hpp"
#include "test_support.hpp"

namespace graspga {
namespace {

struct Fit {
  DistanceStats accuracy;      // model mesh -> ground truth
  DistanceStats completeness;  // ground truth (not its base) -> model mesh
  ObjectModel model;
};

Fit fit(const test::GeneratedScene& g, CompletionMethod completion, ReconstructionParams p = {}) {
  const Scene s = segment_scene(g.cloud, {});
  p.completion = completion;
  Fit f;
  f.model = build_object_model(s.objects.at(0), s.plane, p);
  const Eigen::Isometry3f X_CO_true = g.spec.X_WC.inverse() * g.spec.objects[0].X_WO;
  TriangleMesh gt = g.spec.objects[0].mesh_O;
  gt.transform(X_CO_true);
  f.accuracy = summarize(distances_to_mesh(sample_surface(f.model.mesh_C, 1500, 1), gt));
  std::vector<Eigen::Vector3f> samples;
  for (const auto& q : sample_surface(g.spec.objects[0].mesh_O, 3000, 2))
    if (q.z() > 0.002f) samples.push_back(X_CO_true * q);
  f.completeness = summarize(distances_to_mesh(samples, f.model.mesh_C));
  return f;
}

/// The view the model tests share (seed 21): a little to the side, the object turned 25 deg.
test::GeneratedScene generated(const std::string& object) {
  scenegen::ViewParams view;
  view.azimuth_deg = 10;
  view.object_yaw_deg = 25;
  return test::generate({object}, view, 21);
}

/// The occlusion search alone (round objects would take their arcs' centre).
ReconstructionParams search_only() {
  ReconstructionParams p;
  p.mirror_round_fit = false;
  return p;
}

ReconstructionParams height_field() {
  ReconstructionParams p;
  p.mesh = MeshMethod::kHeightField;
  return p;
}

void expect_closed(const ObjectModel& m) {
  EXPECT_EQ(m.mesh_C.open_edge_count(), 0u);
  EXPECT_GT(m.mesh_C.signed_volume(), 0);
}

/// The horizontal distance from the model frame's z axis to the true base centre.
float axis_error_m(const Fit& f, const test::GeneratedScene& g) {
  const Eigen::Vector3f base_O =
      f.model.X_CO.inverse() * (g.spec.X_WC.inverse() * g.spec.objects[0].X_WO.translation());
  return base_O.head<2>().norm();
}

class ModelOfPaperObject : public ::testing::TestWithParam<std::string> {};

TEST_P(ModelOfPaperObject, MeshIsClosedNearTheTruthAndCompletionHelps) {
  const auto g = generated(GetParam());
  const Fit none = fit(g, CompletionMethod::kNone);
  const Fit mirror = fit(g, CompletionMethod::kMirror);
  RecordProperty("completeness_p90_mm_none", std::to_string(1000 * none.completeness.p90));
  RecordProperty("completeness_p90_mm_mirror", std::to_string(1000 * mirror.completeness.p90));
  expect_closed(mirror.model);
  // Bounds measured on the generated scenes (docs/reconstruction.md), with margin.
  EXPECT_LT(mirror.accuracy.median, 0.006);
  EXPECT_LT(mirror.accuracy.p90, 0.02);
  EXPECT_LT(mirror.completeness.median, 0.006);
  EXPECT_LT(mirror.completeness.p90, 0.02);
  // Inferred points are marked as such.
  EXPECT_LT(mirror.model.observed_count(), mirror.model.points_C.size());
  EXPECT_EQ(none.model.observed_count(), none.model.points_C.size());
  if (GetParam() != "saucer") {  // a flat saucer is seen almost whole from above
    EXPECT_LT(mirror.completeness.p90, none.completeness.p90);
  }
}

INSTANTIATE_TEST_SUITE_P(Objects, ModelOfPaperObject, ::testing::Values("glass", "saucer", "toothpaste", "bottle"));

TEST(MirrorCompletion, TheStrictRefinementMovesTheAxisBackAndCompletesTheBottleBetter) {
  const auto g = generated("bottle");
  const ReconstructionParams search = search_only();
  ReconstructionParams loose = search;
  loose.mirror_refine_m = 0;  // the first position within the 3% budget, as before
  const Fit before = fit(g, CompletionMethod::kMirror, loose);
  const Fit after = fit(g, CompletionMethod::kMirror, search);
  RecordProperty("shift_mm_loose", std::to_string(1000 * before.model.mirror_shift_m));
  RecordProperty("shift_mm_refined", std::to_string(1000 * after.model.mirror_shift_m));
  EXPECT_GT(after.model.mirror_shift_m, before.model.mirror_shift_m);
  EXPECT_LE(after.model.mirror_shift_m, before.model.mirror_shift_m + ReconstructionParams{}.mirror_refine_m + 1e-9);
  EXPECT_LT(after.completeness.p90, before.completeness.p90);
}

TEST(MirrorCompletion, RoundObjectsTakeTheirAxisFromTheCentreOfTheirVisibleArcs) {
  for (const char* name : {"bottle", "glass"}) {
    const auto g = generated(name);
    const Fit searched = fit(g, CompletionMethod::kMirror, search_only());
    const Fit round = fit(g, CompletionMethod::kMirror);
    const float error_round = axis_error_m(round, g), error_search = axis_error_m(searched, g);
    RecordProperty(std::string(name) + "_axis_error_mm_round", std::to_string(1000 * error_round));
    RecordProperty(std::string(name) + "_axis_error_mm_search", std::to_string(1000 * error_search));
    RecordProperty(std::string(name) + "_completeness_p90_mm_round", std::to_string(1000 * round.completeness.p90));
    RecordProperty(std::string(name) + "_completeness_p90_mm_search", std::to_string(1000 * searched.completeness.p90));
    EXPECT_LT(error_round, 0.002f) << name;
    // Measured: bottle 0.3 mm against 4.7 with the search alone, glass 1.4 against 1.6.
    if (std::string(name) == "bottle") {
      EXPECT_GT(error_search, 0.003f);
    }
    EXPECT_LE(round.completeness.p90, searched.completeness.p90 + 0.0005) << name;
  }
  // Not round: a box keeps the search (its faces fit no circle).
  const auto box = generated("toothpaste");
  EXPECT_EQ(fit(box, CompletionMethod::kMirror).model.mirror_shift_m,
            fit(box, CompletionMethod::kMirror, search_only()).model.mirror_shift_m);
}

TEST(HeightFieldMesh, IsClosedAndFollowsTheSaucersDishWhereTheHullCannot) {
  const auto g = generated("saucer");
  const Fit hull = fit(g, CompletionMethod::kMirror);
  const Fit field = fit(g, CompletionMethod::kMirror, height_field());
  RecordProperty("accuracy_p90_mm_hull", std::to_string(1000 * hull.accuracy.p90));
  RecordProperty("accuracy_p90_mm_heightfield", std::to_string(1000 * field.accuracy.p90));
  expect_closed(field.model);
  // The dish is 12 mm deep: the hull's flat top is that far from it, the height field is not
  // (measured: p90 12.6 against 2.7 mm, docs/reconstruction.md).
  EXPECT_GT(hull.accuracy.p90, 0.008);
  EXPECT_LT(field.accuracy.p90, 0.005);
  EXPECT_LT(field.completeness.p90, 0.005);
  // The centre of the model's top is in the dish (8 mm above the table), not at the rim (20).
  const Eigen::Isometry3f X_OC = field.model.X_CO.inverse();
  float centre_top = 0;
  for (const auto& v : field.model.mesh_C.vertices) {
    const Eigen::Vector3f q = X_OC * v;
    if (q.head<2>().norm() < 0.01f) centre_top = std::max(centre_top, q.z());
  }
  EXPECT_LT(centre_top, 0.013f);
  EXPECT_GT(centre_top, 0.004f);
}

TEST(HeightFieldMesh, BoxStaysClosedAndNearTheTruth) {
  const auto g = test::generate({"toothpaste"}, {}, 21);
  const Fit field = fit(g, CompletionMethod::kMirror, height_field());
  expect_closed(field.model);
  EXPECT_LT(field.accuracy.p90, 0.006);
  EXPECT_LT(field.completeness.p90, 0.006);
  EXPECT_EQ(parse_mesh_method("heightfield"), MeshMethod::kHeightField);
  EXPECT_STREQ(to_string(MeshMethod::kHeightField), "heightfield");
}

TEST(ObjectModel, FrameSitsOnTheTableAtTheObject) {
  const auto g = test::generate({"glass"}, {}, 4);
  const Scene s = segment_scene(g.cloud, {});
  const ObjectModel m = build_object_model(s.objects[0], s.plane, {});
  // z along the table normal, origin on the table plane and near the true base centre.
  EXPECT_GT(m.X_CO.linear().col(2).dot(s.plane.normal_C), 0.9999f);
  EXPECT_NEAR(s.plane.signed_distance(m.X_CO.translation()), 0.f, 1e-4f);
  const Eigen::Vector3f base_true = g.spec.X_WC.inverse() * g.spec.objects[0].X_WO.translation();
  EXPECT_LT((m.X_CO.translation() - base_true).norm(), 0.012f);
  EXPECT_TRUE(m.X_CO.linear().isUnitary(1e-4f));
  EXPECT_GT(m.X_CO.linear().determinant(), 0.f);
  // The tumbler is 72 mm across at the rim and 120 mm tall.
  EXPECT_NEAR(m.extent_O.z(), 0.12f, 0.01f);
  EXPECT_NEAR(m.extent_O.x(), 0.072f, 0.015f);
  // Points expressed in O are above the table.
  for (const auto& p : m.points_O()) EXPECT_GT(p.z(), -0.005f);
}

TEST(ObjectModel, TooFewPointsIsAnError) {
  ObjectSegment seg;
  seg.points_C = {{0, 0, 1}, {0.01f, 0, 1}};
  Plane pl;
  pl.normal_C = {0, -1, 0};
  pl.d = 0.1f;
  EXPECT_THROW(build_object_model(seg, pl, {}), Error);
  EXPECT_THROW(parse_mesh_method("marching"), Error);
}

}  // namespace
}  // namespace graspga
