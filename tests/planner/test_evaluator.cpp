#include <gtest/gtest.h>

#include <random>

#include "graspga/planner/problem/collision_checker.hpp"
#include "graspga/planner/problem/evaluator.hpp"
#include "graspga/planner/plan/params.hpp"
#include "graspga/evaluation/scenegen.hpp"
#include "test_support.hpp"

namespace graspga {
namespace {

std::string bundled(const std::string& name) {
  return std::string(GRASPGA_SOURCE_DIR) + "/data/hands/" + name + ".yaml";
}

/// A one-link "hand" with a single virtual contact at its origin, normal n.
HandModel probe(const Eigen::Vector3d& n) {
  HandModel h;
  h.name = "probe";
  Link l;
  l.name = "tip";
  h.links.push_back(l);
  Dof d;
  d.name = "none";
  h.dofs.push_back(d);
  h.eg_origin = Eigen::VectorXd::Zero(1);
  h.eg_vectors = Eigen::MatrixXd::Ones(1, 1);
  h.eg_lower = Eigen::VectorXd::Constant(1, -1);
  h.eg_upper = Eigen::VectorXd::Constant(1, 1);
  VirtualContact c;
  c.link = 0;
  c.n_L = n;
  h.contacts.push_back(c);
  return h;
}

/// A 20 x 20 cm square of points at z = 0.1 m, 2 mm apart, and a box mesh below it.
ObjectGeometry plane_object() {
  std::vector<Eigen::Vector3f> pts;
  for (int i = -50; i <= 50; ++i)
    for (int j = -50; j <= 50; ++j) pts.emplace_back(0.002f * i, 0.002f * j, 0.1f);
  TriangleMesh box = scenegen::make_box(0.2f, 0.2f, 0.1f);
  return make_object_geometry(pts, box);
}

TEST(Quality, AnalyticCasesOfTheDistanceTerm) {
  const ObjectGeometry obj = plane_object();
  {
    const HandModel h = probe(Eigen::Vector3d(0, 0, -1));  // facing the plane from above
    const SearchSpace space = SearchSpace::paper(h);
    const Evaluator ev(h, obj, space);
    EvalWorkspace ws = ev.make_workspace();
    const Eigen::VectorXd dofs = Eigen::VectorXd::Zero(1);
    EXPECT_NEAR(ev.quality(Eigen::Isometry3d(Eigen::Translation3d(0.01, 0.02, 0.1)), dofs, ws), 0.0, 1e-3);
    // 10 mm above, facing it: delta = 10 mm.
    EXPECT_NEAR(ev.quality(Eigen::Isometry3d(Eigen::Translation3d(0.01, 0.02, 0.11)), dofs, ws), 10.0, 1e-3);
  }
  {
    const HandModel h = probe(Eigen::Vector3d(0, 0, 1));  // 10 mm above, facing away: 10 + 50 (1 - (-1)) = 110
    const SearchSpace space = SearchSpace::paper(h);
    const Evaluator ev(h, obj, space);
    EvalWorkspace ws = ev.make_workspace();
    EXPECT_NEAR(ev.quality(Eigen::Isometry3d(Eigen::Translation3d(0.01, 0.02, 0.11)), Eigen::VectorXd::Zero(1), ws),
                110.0, 1e-3);
  }
  {
    const HandModel h = probe(Eigen::Vector3d(1, 0, 0));  // sideways: 1 - cos 90 = 1 -> 10 + 50
    const SearchSpace space = SearchSpace::paper(h);
    const Evaluator ev(h, obj, space);
    EvalWorkspace ws = ev.make_workspace();
    EXPECT_NEAR(ev.quality(Eigen::Isometry3d(Eigen::Translation3d(0.01, 0.02, 0.11)), Eigen::VectorXd::Zero(1), ws),
                60.0, 1e-3);
    EXPECT_NEAR(ws.delta_mm[0], 60.0, 1e-3);
  }
}

TEST(Quality, ClosestPointGridErrorIsBounded) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> U(-0.05f, 0.05f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 3000; ++i) {
    Eigen::Vector3f p(U(rng), U(rng), U(rng));
    pts.push_back(p.normalized() * 0.04f);  // a sphere of 4 cm
  }
  const float h = 0.003f;
  const ClosestPointGrid grid(pts, 0.1f, h);
  std::uniform_real_distribution<float> Q(-0.12f, 0.12f);
  double worst = 0, sum = 0;
  const int n = 3000;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3f q(Q(rng), Q(rng), Q(rng));
    float best = 1e9f;
    for (const auto& p : pts) best = std::min(best, (p - q).norm());
    const float got = (pts[static_cast<std::size_t>(grid.nearest(q))] - q).norm();
    ASSERT_GE(got + 1e-6f, best);
    worst = std::max(worst, double(got - best));
    sum += got - best;
  }
  RecordProperty("worst_error_mm", std::to_string(1000 * worst));
  RecordProperty("mean_error_mm", std::to_string(1000 * sum / n));
  EXPECT_LE(worst, 2 * std::sqrt(3.0) * h);
  EXPECT_LT(sum / n, 0.0005);
}

TEST(Quality, SurfaceClosestPointIsExactNearTheSurfaceAndBoundedBeyond) {
  // A wavy solid of revolution (curved, with edges at its caps) and queries all round it.
  std::vector<Eigen::Vector2f> profile{{0, 0}};
  for (int k = 0; k <= 20; ++k)
    profile.emplace_back(0.03f + 0.008f * std::sin(0.9f * k), 0.006f * static_cast<float>(k));
  profile.emplace_back(0, 0.12f);
  const TriangleMesh mesh = make_revolution(profile, 64);
  const float h = 0.003f, band = 0.015f;
  const SurfaceClosestPoint field(mesh, 0.1f, h, band);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> U(-0.09f, 0.09f), Z(-0.06f, 0.18f);
  double worst_far = 0;
  int near = 0;
  for (int k = 0; k < 4000; ++k) {
    // Drawn in a fixed order (function arguments have none: gcc and clang differ), the
    // order gcc used, so the sample is the one the threshold below was set on.
    const float z = Z(rng), y = U(rng), x = U(rng);
    const Eigen::Vector3f q(x, y, z);
    const float exact = (closest_point_on_mesh(q, mesh) - q).norm();
    const Eigen::Vector3f got_p = field.nearest(q);
    const float got = (got_p - q).norm();
    ASSERT_GE(got + 1e-6f, exact);
    ASSERT_LT((closest_point_on_mesh(got_p, mesh) - got_p).norm(), 1e-6f) << "not on the surface";
    if (exact < band - 2 * h) {  // the band holds every cell whose centre is within it
      ++near;
      ASSERT_NEAR(got, exact, 1e-6f) << q.transpose();
    } else {
      worst_far = std::max(worst_far, double(got - exact));
    }
  }
  RecordProperty("worst_error_beyond_band_mm", std::to_string(1000 * worst_far));
  EXPECT_GT(near, 300);
  EXPECT_LE(worst_far, std::sqrt(3.0) * h + 0.5 * h);
}

TEST(Collision, SignedDistanceGridOfABox) {
  const TriangleMesh box = scenegen::make_box(0.1f, 0.1f, 0.1f);  // z in [0, 0.1]
  const SignedDistanceGrid sdf(box, 0.03f, 0.003f);
  EXPECT_NEAR(sdf.distance({0, 0, 0.05f}), -0.05f, 0.003f);
  EXPECT_NEAR(sdf.distance({0, 0, 0.12f}), 0.02f, 0.003f);
  EXPECT_NEAR(sdf.distance({0.07f, 0, 0.05f}), 0.02f, 0.003f);
  EXPECT_GT(sdf.distance({0.5f, 0.5f, 0.5f}), 0.3f);
}

TEST(Collision, SignedDistanceGridSlopeBoundHolds) {
  // What the closing's conservative advancement relies on: a point that moves by s changes
  // its grid distance by at most slope_bound() * s, anywhere: inside the grid, across the
  // surface and outside the grid. Checked on a box and on the saucer's thin rim.
  for (const auto& mesh : {scenegen::make_box(0.1f, 0.1f, 0.1f), scenegen::make_sample_object("saucer")}) {
    const SignedDistanceGrid sdf(mesh, 0.03f, 0.003f);
    const float slope = sdf.slope_bound();
    EXPECT_GE(slope, 1.0f);
    EXPECT_LT(slope, 8.0f);  // a bound that is useful, not just safe
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-0.15f, 0.2f), step(-0.01f, 0.01f);
    double worst = 0;
    for (int i = 0; i < 20000; ++i) {
      const Eigen::Vector3f p(u(rng), u(rng), u(rng) * 0.5f + 0.05f);
      const Eigen::Vector3f q = p + Eigen::Vector3f(step(rng), step(rng), step(rng));
      const float moved = (p - q).norm();
      if (moved < 1e-5f) continue;
      worst = std::max(worst, double(std::abs(sdf.distance(p) - sdf.distance(q)) / moved));
    }
    RecordProperty("worst_slope_seen", std::to_string(worst));
    EXPECT_LE(worst, slope);
  }
}

struct BarrettScene {
  HandModel hand = load_hand(bundled("barrett"));
  TriangleMesh box = scenegen::make_box(0.06f, 0.06f, 0.06f);  // a 6 cm cube on the table
  ObjectGeometry obj = make_object_geometry(sample_surface(box, 3000, 1), box);
  SearchSpace space = SearchSpace::paper(hand);
  Evaluator ev{hand, obj, space};
  CollisionChecker fcl{hand, box};
  EvalWorkspace ws = ev.make_workspace();

  /// Pose the hand with its approach frame at p, approaching along -z (from above), open.
  Evaluation at(const Eigen::Vector3d& p, const Eigen::VectorXd& dofs) {
    const Eigen::Isometry3d X_OA = Eigen::Translation3d(p) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
    ev.quality(X_OA * hand.X_BA.inverse(), dofs, ws);
    return ev.collision(ws);
  }
};

TEST(Collision, HandInsideABoxCollides) {
  BarrettScene s;
  const Eigen::VectorXd open = Eigen::VectorXd::Zero(4);
  const Evaluation e = s.at({0, 0, 0.04}, open);  // palm face 2 cm inside the cube's top
  EXPECT_TRUE(e.collides);
  EXPECT_GT(e.penetration_mm, 10.0);
  EXPECT_TRUE(s.fcl.check(s.ws.hand).object);
}

TEST(Collision, HandAboveTheTableIsFree) {
  BarrettScene s;
  const Eigen::VectorXd open = Eigen::VectorXd::Zero(4);
  // Open, the fingers lie nearly flat (5 deg from the palm plane, the distal links 40 deg
  // further): the tips reach 70 sin 5 + 55 sin 45 = 45 mm below the palm face, their inner
  // faces about 10 mm more. 16 cm up leaves a wide clearance.
  const Evaluation e = s.at({0.3, 0.3, 0.16}, open);
  EXPECT_FALSE(e.collides);
  EXPECT_FALSE(s.fcl.check(s.ws.hand).any());
  // At 4.5 cm, the fingertips go about 1 cm into the table.
  const Evaluation low = s.at({0.3, 0.3, 0.045}, open);
  EXPECT_TRUE(low.collides);
  EXPECT_TRUE(low.table_collision);
  EXPECT_GT(low.penetration_mm, 3.0);
  EXPECT_LT(low.penetration_mm, 20.0);
  const CollisionReport r = s.fcl.check(s.ws.hand);
  EXPECT_TRUE(r.table);
  EXPECT_FALSE(r.object);
}

TEST(Collision, FingerInsideTheObjectCollides) {
  BarrettScene s;
  const Eigen::VectorXd open = Eigen::VectorXd::Zero(4);
  s.at({0, 0, 0.3}, open);
  // A 2 cm cube around the middle of the thumb's proximal link, far from everything else.
  const int link = s.hand.link_index("f3_proximal");
  const Eigen::Vector3d mid = s.ws.hand.X_OL[static_cast<std::size_t>(link)] * Eigen::Vector3d(0, 0, 0.04);
  TriangleMesh cube = scenegen::make_box(0.02f, 0.02f, 0.02f);
  cube.transform(Eigen::Isometry3f(Eigen::Translation3f(mid.cast<float>() - Eigen::Vector3f(0, 0, 0.01f))));
  const ObjectGeometry obj = make_object_geometry(sample_surface(cube, 500, 2), cube);
  const Evaluator ev(s.hand, obj, s.space);
  EvalWorkspace ws = ev.make_workspace();
  ev.quality(s.ws.hand.X_OL[0], open, ws);
  const Evaluation e = ev.collision(ws);
  EXPECT_TRUE(e.collides);
  EXPECT_EQ(e.colliding_links, 1);
  const CollisionChecker fcl(s.hand, cube);
  const CollisionReport r = fcl.check(ws.hand);
  ASSERT_TRUE(r.object);
  ASSERT_EQ(r.links.size(), 1u);
  EXPECT_EQ(r.links[0], "f3_proximal");
}

TEST(Evaluator, GenesPlaceTheApproachFrame) {
  const HandModel h = load_hand(bundled("barrett"));
  const SearchSpace space = SearchSpace::paper(h);
  EXPECT_EQ(space.dimension(), 8u);
  const Eigen::Isometry3d X_OA =
      Eigen::Translation3d(0.01, -0.02, 0.2) * Eigen::AngleAxisd(2.0, Eigen::Vector3d(1, 1, 0).normalized());
  const auto g = space.genes_for(X_OA, Eigen::Vector2d(0.5, -1));
  const Eigen::Isometry3d X_OB = space.base_pose(h, g.data());
  EXPECT_TRUE((X_OB * h.X_BA).isApprox(X_OA, 1e-9));
  EXPECT_NEAR(g[0], 10.0, 1e-9);  // millimetres
  EXPECT_GE(g[3], 0.0);
  EXPECT_LE(g[3], M_PI);
}

}  // namespace
}  // namespace graspga

namespace graspga {
namespace {

/// Random poses and openings of each bundled hand around a box and a cylinder on the table:
/// how many the distance grid passes (no link sample within the clearance) and FCL rejects.
struct GridVersusFcl {
  int passed = 0, rejected = 0;
};
GridVersusFcl grid_versus_fcl(double clearance_m, std::vector<std::string>* where) {
  std::mt19937_64 rng(2024);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const TriangleMesh box = scenegen::make_box(0.06f, 0.08f, 0.1f);
  const TriangleMesh cylinder = make_revolution({{0, 0}, {0.035f, 0}, {0.035f, 0.12f}, {0, 0.12f}}, 48);
  GridVersusFcl out;
  for (const std::string name : {"barrett", "human", "parallel"}) {
    const HandModel hand = load_hand(bundled(name));
    for (const TriangleMesh* mesh : {&box, &cylinder}) {
      const ObjectGeometry obj = make_object_geometry(sample_surface(*mesh, 3000, 1), *mesh);
      const SearchSpace space = SearchSpace::scaled_to_object(hand, obj.extent_O_m);
      QualityParams qp;
      qp.collision_clearance_m = clearance_m;
      const Evaluator ev(hand, obj, space, qp);
      const CollisionChecker fcl(hand, *mesh);
      EvalWorkspace ws = ev.make_workspace();
      const GeneBounds& b = space.bounds();
      std::vector<double> genes(b.size());
      int passed = 0;
      for (int i = 0; i < 1500; ++i) {
        for (std::size_t k = 0; k < b.size(); ++k) genes[k] = uniform(b.lower[k], b.upper[k]);
        if (ev.evaluate(genes.data(), ws).collides) continue;
        ++passed;
        const CollisionReport r = fcl.check(ws.hand);
        if (r.object || r.table) {
          ++out.rejected;
          if (where)
            where->push_back(name + " " + (r.object ? "object " : "table ") + (r.links.empty() ? "" : r.links[0]));
        }
      }
      EXPECT_GT(passed, 50) << name << ": too few collision-free samples to say anything";
      out.passed += passed;
    }
  }
  return out;
}

TEST(Collision, WhatTheGridPassesAtThePlannersClearanceFclPassesToo) {
  // The grid tests link surface samples, so a pose can slip through between samples. It is
  // rare, and rarer with the planner's clearance; that is why every reported pregrasp is
  // checked by FCL (select_pregrasps; PregraspSelection::rejected_by_fcl). Measured: 1 of 2381
  // grid-free poses rejected by FCL at 3 mm (the gripper's palm on the box), 12 of 2492 at 1 mm.
  std::vector<std::string> where;
  const GridVersusFcl planner = grid_versus_fcl(ProblemParams{}.clearance_m, &where);
  EXPECT_LE(planner.rejected, planner.passed / 1000)
      << planner.rejected << " of " << planner.passed << ", first: " << (where.empty() ? "" : where[0]);
  const GridVersusFcl bare = grid_versus_fcl(kGridClearanceM, nullptr);
  RecordProperty("free_at_3mm", planner.passed);
  RecordProperty("fcl_rejected_at_1mm", bare.rejected);
  RecordProperty("free_at_1mm", bare.passed);
  EXPECT_LT(bare.rejected, bare.passed / 100) << bare.rejected << " of " << bare.passed;
}

}  // namespace
}  // namespace graspga
