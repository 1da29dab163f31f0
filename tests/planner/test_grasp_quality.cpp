#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <random>
#include <tuple>

#include "graspga/core/random.hpp"
#include "graspga/planner/grasp/execution.hpp"
#include "graspga/planner/hand/kinematics.hpp"
#include "graspga/planner/plan/planner.hpp"
#include "graspga/planner/grasp/pregrasp.hpp"
#include "graspga/planner/search/grasp_objective.hpp"
#include "graspga/planner/problem/potential_quality.hpp"
#include "graspga/evaluation/scenegen.hpp"

namespace graspga {
namespace {

/// The parallel gripper and a 40 x 40 x 100 mm box standing on the table at `offset_m`, with
/// an evaluator on them (the paper's space). Build it in place: `ev` refers to the members.
struct GripperAndBox {
  explicit GripperAndBox(const Eigen::Vector3f& offset_m = Eigen::Vector3f::Zero())
      : hand(load_hand(std::string(GRASPGA_SOURCE_DIR) + "/data/hands/parallel.yaml")),
        box(shifted(scenegen::make_box(0.04f, 0.04f, 0.1f), offset_m)),
        obj(make_object_geometry(sample_surface(box, 3000, 1), box)),
        space(SearchSpace::paper(hand)),
        ev(hand, obj, space) {}
  static TriangleMesh shifted(TriangleMesh m, const Eigen::Vector3f& t) {
    m.transform(Eigen::Isometry3f(Eigen::Translation3f(t)));
    return m;
  }
  /// The same as a planning problem (the paper's space, the grid's clearance).
  GraspProblem problem() const {
    ProblemParams p;
    p.space = SpaceKind::kPaper;
    p.clearance_m = kGridClearanceM;
    return GraspProblem(hand, obj, p);
  }
  HandModel hand;
  TriangleMesh box;
  ObjectGeometry obj;
  SearchSpace space;
  Evaluator ev;
};

/// Contacts on the unit sphere at the given outward directions.
std::vector<GraspContact> on_sphere(const std::vector<Eigen::Vector3d>& dirs) {
  std::vector<GraspContact> out;
  for (const auto& d : dirs) {
    GraspContact c;
    c.n_O = d.normalized();
    c.p_O = c.n_O;
    out.push_back(c);
  }
  return out;
}

/// An independent estimate of epsilon: the smallest support value max_i w_i . u over many
/// random unit directions u in wrench space (the inradius of a hull about the origin is the
/// minimum of its support function).
double support_estimate(const std::vector<GraspContact>& contacts, double mu, int samples) {
  std::vector<Eigen::Matrix<double, 6, 1>> w;
  for (const auto& c : contacts) {
    const Eigen::Vector3d n = -c.n_O, t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    for (int k = 0; k < 8; ++k) {
      const double a = 2 * M_PI * k / 8;
      const Eigen::Vector3d f = n + mu * (std::cos(a) * t1 + std::sin(a) * t2);
      Eigen::Matrix<double, 6, 1> x;
      x << f, c.p_O.cross(f);
      w.push_back(x);
    }
  }
  std::mt19937 rng(1);
  std::normal_distribution<double> N;
  auto support = [&](const Eigen::Matrix<double, 6, 1>& u) {
    double h = -1e9;
    for (const auto& x : w) h = std::max(h, x.dot(u));
    return h;
  };
  double best = 1e9;
  Eigen::Matrix<double, 6, 1> arg;
  for (int s = 0; s < samples; ++s) {
    Eigen::Matrix<double, 6, 1> u;
    for (int i = 0; i < 6; ++i) u[i] = N(rng);
    u.normalize();
    const double h = support(u);
    if (h < best) {
      best = h;
      arg = u;
    }
  }
  // Refine the best direction by a shrinking random search.
  for (double step = 0.2; step > 1e-4; step *= 0.7)
    for (int k = 0; k < 300; ++k) {
      Eigen::Matrix<double, 6, 1> u = arg;
      for (int i = 0; i < 6; ++i) u[i] += step * N(rng);
      u.normalize();
      const double h = support(u);
      if (h < best) {
        best = h;
        arg = u;
      }
    }
  return best;
}

/// n contacts on the unit sphere in random directions (standard normal components, drawn x,
/// y, z in that order) shifted by `lean` (towards one side: fewer grasps in closure).
template <class Normal>
std::vector<GraspContact> random_sphere_grasp(int n, const Eigen::Vector3d& lean, Normal&& normal) {
  std::vector<Eigen::Vector3d> dirs;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d d;
    for (int k = 0; k < 3; ++k) d[k] = normal();
    dirs.push_back(d + lean);
  }
  return on_sphere(dirs);
}

TEST(WrenchQuality, FrictionlessTwoPointGraspHasNoClosure) {
  const auto c = on_sphere({{1, 0, 0}, {-1, 0, 0}});
  WrenchQualityParams p;
  p.friction = 0;
  EXPECT_FALSE(wrench_quality(c, Eigen::Vector3d::Zero(), 1.0, p).force_closure);
  p.friction = 0.5;  // with friction two points still cannot resist a torque about their axis
  EXPECT_FALSE(wrench_quality(c, Eigen::Vector3d::Zero(), 1.0, p).force_closure);
}

TEST(WrenchQuality, ContactsAllOnOneSideHaveNoClosure) {
  const auto c = on_sphere({{1, 0, 0.2}, {1, 0.3, 0}, {1, -0.3, 0}, {1, 0, -0.2}});
  EXPECT_FALSE(wrench_quality(c, Eigen::Vector3d::Zero(), 1.0).force_closure);
}

TEST(WrenchQuality, SymmetricSphereGraspsHaveClosureWithTheRightEpsilon) {
  const double mu = 0.5;
  const double s = std::sqrt(3.0) / 2;
  const std::vector<std::vector<GraspContact>> grasps{
      on_sphere({{1, 0, 0}, {-0.5, s, 0}, {-0.5, -s, 0}}),             // three on the equator
      on_sphere({{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}})};  // a tetrahedron
  for (const auto& g : grasps) {
    WrenchQualityParams p;
    p.friction = mu;
    const WrenchQuality q = wrench_quality(g, Eigen::Vector3d::Zero(), 1.0, p);
    ASSERT_TRUE(q.force_closure) << g.size() << " contacts";
    const double est = support_estimate(g, mu, 20000);
    EXPECT_LE(q.epsilon, est + 1e-9);                             // the true minimum is below any sampled one
    EXPECT_GT(q.epsilon, 0.95 * est) << g.size() << " contacts";  // the search converges from above
    EXPECT_GT(q.volume, 0);
    // By hand: in the direction of the pure force -n_1 (pushing the object into contact 1)
    // the best a grasp can do is bounded by the largest force component along it, 1 + 0 = 1
    // for the opposing normal parts: epsilon <= 1.
    EXPECT_LT(q.epsilon, 1.0);
  }
  // More friction, a larger wrench space.
  WrenchQualityParams lo, hi;
  lo.friction = 0.3;
  hi.friction = 1.0;
  EXPECT_LT(wrench_quality(grasps[1], Eigen::Vector3d::Zero(), 1.0, lo).epsilon,
            wrench_quality(grasps[1], Eigen::Vector3d::Zero(), 1.0, hi).epsilon);
}

TEST(WrenchQuality, VolumeIsOptionalAndTheRestTheSame) {
  const auto g = on_sphere({{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}});
  const WrenchQuality with = wrench_quality(g, Eigen::Vector3d::Zero(), 1.0, {}, true);
  const WrenchQuality without = wrench_quality(g, Eigen::Vector3d::Zero(), 1.0, {}, false);
  ASSERT_TRUE(with.force_closure);
  EXPECT_TRUE(with.has_volume);
  EXPECT_GT(with.volume, 0);
  EXPECT_FALSE(without.has_volume);
  EXPECT_EQ(without.volume, 0);
  EXPECT_EQ(without.force_closure, with.force_closure);
  EXPECT_EQ(without.epsilon, with.epsilon);
  EXPECT_EQ(without.margin, with.margin);
  EXPECT_EQ(without.weakest_direction, with.weakest_direction);
}

TEST(WrenchQuality, RepeatedAndCoplanarContactsGiveTheSameHull) {
  // Degenerate wrench sets as closed hands make them: a contact found twice (two hand
  // points on one object point), and four contacts on each of two opposite box faces (all
  // of a face's cone edges on common planes). Hull without pre-merging, or its fallback:
  // the epsilon of the set without repeats, and the support function's minimum.
  const double s = std::sqrt(3.0) / 2;
  auto three = on_sphere({{1, 0, 0}, {-0.5, s, 0}, {-0.5, -s, 0}});
  auto repeated = three;
  repeated.push_back(three[0]);
  repeated.push_back(three[2]);
  const WrenchQuality a = wrench_quality(three, Eigen::Vector3d::Zero(), 1.0);
  const WrenchQuality b = wrench_quality(repeated, Eigen::Vector3d::Zero(), 1.0);
  ASSERT_TRUE(a.force_closure);
  ASSERT_TRUE(b.force_closure);
  EXPECT_NEAR(b.epsilon, a.epsilon, 1e-12);
  EXPECT_NEAR(b.volume, a.volume, 1e-9 * a.volume);
  std::vector<GraspContact> box;
  for (double side : {1.0, -1.0})
    for (double y : {-0.02, 0.02})
      for (double z : {-0.02, 0.02}) {
        GraspContact c;
        c.p_O = Eigen::Vector3d(0.03 * side, y, z);
        c.n_O = Eigen::Vector3d(side, 0, 0);
        box.push_back(c);
      }
  WrenchQualityParams p;
  p.friction = 0.5;
  const WrenchQuality q = wrench_quality(box, Eigen::Vector3d::Zero(), 0.05, p);
  ASSERT_TRUE(q.force_closure);
  EXPECT_GT(q.epsilon, 0);
  EXPECT_LE(q.epsilon, epsilon_upper_bound(box, Eigen::Vector3d::Zero(), 0.05, p) + 1e-12);
}

TEST(WrenchQuality, MarginIsEpsilonInClosureAndSaysHowFarOutsideOtherwise) {
  const double s = std::sqrt(3.0) / 2;
  const auto three = on_sphere({{1, 0, 0}, {-0.5, s, 0}, {-0.5, -s, 0}});
  const WrenchQuality in = wrench_quality(three, Eigen::Vector3d::Zero(), 1.0);
  ASSERT_TRUE(in.force_closure);
  EXPECT_DOUBLE_EQ(in.margin, in.epsilon);
  // One-sided: a full 6D hull with the origin outside, farther outside the more one-sided.
  const auto near_closure = on_sphere({{1, 0, 0.3}, {0.5, 1, 0}, {0.5, -1, 0}, {1, 0, -0.3}});
  const auto one_side = on_sphere({{1, 0, 0.2}, {1, 0.3, 0}, {1, -0.3, 0}, {1, 0, -0.2}});
  WrenchQualityParams p;
  p.friction = 0.3;
  const WrenchQuality a = wrench_quality(near_closure, Eigen::Vector3d::Zero(), 1.0, p);
  const WrenchQuality b = wrench_quality(one_side, Eigen::Vector3d::Zero(), 1.0, p);
  ASSERT_FALSE(a.force_closure);
  ASSERT_FALSE(b.force_closure);
  EXPECT_LT(a.margin, 0);
  EXPECT_GT(a.margin, -1);
  EXPECT_LT(b.margin, a.margin);
  // Two antipodal contacts: no torque about their axis, no 6D hull at all.
  EXPECT_EQ(wrench_quality(on_sphere({{1, 0, 0}, {-1, 0, 0}}), Eigen::Vector3d::Zero(), 1.0).margin, -1);
}

TEST(AutoGrasp, ParallelGripperClosesOnABoxAndHolds) {
  const GripperAndBox scene;  // the box 4 cm wide, 10 cm tall
  const HandModel& hand = scene.hand;
  const Evaluator& ev = scene.ev;
  // Fingertips at mid-height, approaching from above, fingers along y across the box.
  const Eigen::Isometry3d X_OA = Eigen::Translation3d(0, 0, 0.06) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
  Eigen::VectorXd open(1);
  open << 0.04;
  const ClosedGrasp g = close_hand(ev, X_OA * hand.X_BA.inverse(), open);
  // Each finger stops at the box face: 20 mm from the centre, minus the pad offset.
  EXPECT_NEAR(g.dofs[0], 0.02 - 0.0005, 0.002);
  EXPECT_EQ(g.contact_links.size(), 2u);
  ASSERT_GE(g.contacts.size(), 2u);
  WrenchQualityParams p;
  p.friction = 1.0;
  const WrenchQuality q = wrench_quality(g.contacts, Eigen::Vector3d(0, 0, 0.05), 0.07, p);
  EXPECT_TRUE(q.force_closure) << q.wrenches << " wrenches";
}

TEST(AutoGrasp, BarrettBreakAwayWrapsTheDistalLinksOnceTheProximalLinksAreBlocked) {
  const HandModel hand = load_hand(std::string(GRASPGA_SOURCE_DIR) + "/data/hands/barrett.yaml");
  HandModel rigid = hand;
  for (auto& d : rigid.dofs) d.compliant = false;
  // A 100 mm cylinder lying across the closing plane, 1 mm above the palm: the fingers,
  // rising from flat, meet its sides with their proximal links first.
  TriangleMesh cyl = make_revolution({Eigen::Vector2f(0, -0.05f), Eigen::Vector2f(0.05f, -0.05f),
                                      Eigen::Vector2f(0.05f, 0.05f), Eigen::Vector2f(0, 0.05f)},
                                     48);
  cyl.transform(Eigen::Isometry3f(Eigen::Translation3f(0, 0, 0.211f) *
                                  Eigen::AngleAxisf(float(M_PI / 2), Eigen::Vector3f::UnitY())));
  const ObjectGeometry obj = make_object_geometry(sample_surface(cyl, 4000, 1), cyl);
  const Eigen::Isometry3d X_OB(Eigen::Translation3d(0, 0, 0.16));
  const Eigen::VectorXd open = Eigen::VectorXd::Zero(4);
  const ClosedGrasp g = close_hand(Evaluator(hand, obj, SearchSpace::paper(hand)), X_OB, open);
  const ClosedGrasp r = close_hand(Evaluator(rigid, obj, SearchSpace::paper(rigid)), X_OB, open);
  for (const char* f : {"f1", "f2", "f3"}) {
    const int prox = hand.joint_index(std::string(f) + "_proximal_joint"),
              dist = hand.joint_index(std::string(f) + "_distal_joint");
    // The proximal joint stops where the rigid finger stops; the distal closes on, beyond
    // its coupling (1/3 of the proximal + 40 deg), until its link touches as well.
    EXPECT_NEAR(g.state.joints[prox], r.state.joints[prox], 0.011) << f;
    EXPECT_GT(g.state.joints[dist], r.state.joints[dist] + 0.05) << f;
    const auto has = [](const ClosedGrasp& c, const std::string& link) {
      return std::find(c.contact_links.begin(), c.contact_links.end(), link) != c.contact_links.end();
    };
    EXPECT_TRUE(has(g, std::string(f) + "_distal")) << f;
    EXPECT_FALSE(has(r, std::string(f) + "_distal")) << f;
  }
  // The hand drawn from its closed joints is the hand that was closed.
  HandState st = make_state(hand);
  forward_kinematics_joints(hand, X_OB, g.state.joints, st);
  for (std::size_t l = 0; l < hand.links.size(); ++l) EXPECT_TRUE(st.X_OL[l].isApprox(g.state.X_OL[l]));
}

/// The touch rule of the guarded approach and the closing, link by link and sample by
/// sample (what the planner's conservative advancement must agree with).
bool touches_by_every_sample(const Evaluator& ev, const HandState& st) {
  const double table = std::min(ev.params().collision_clearance_m, 0.001);
  const auto& sdf = ev.object().sdf;
  for (std::size_t l = 0; l < ev.hand().links.size(); ++l) {
    const Link& link = ev.hand().links[l];
    for (const auto& s : link.shapes)
      if (shape_lowest_z(s, st.X_OL[l] * s.X_LS) < table) return true;
    const Eigen::Isometry3f X = st.X_OL[l].cast<float>();
    if (sdf.distance(X * link.bound_center_L) > link.bound_radius + sdf.spec().cell_m) continue;
    for (const auto& p : link.samples_L)
      if (sdf.distance(X * p) < static_cast<float>(table)) return true;
  }
  return false;
}

TEST(AutoGrasp, ApproachAndClosingNeverEndInATouchOnAThinRim) {
  // The Barrett executed from random clear starts around the saucer (a 2 mm rim): where the
  // approach stops and where the fingers close, no link may touch by the full sample test,
  // or the skipped tests of the conservative advancement missed a touch.
  const HandModel hand = load_hand(std::string(GRASPGA_SOURCE_DIR) + "/data/hands/barrett.yaml");
  const TriangleMesh saucer = scenegen::make_sample_object("saucer");
  const ObjectGeometry obj = make_object_geometry(sample_surface(saucer, 4000, 1), saucer);
  QualityParams qp;
  qp.collision_clearance_m = 0.003;
  const Evaluator ev(hand, obj, SearchSpace::paper(hand), qp);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  int executed = 0, closed_on_it = 0;
  for (int i = 0; i < 600; ++i) {
    // Aimed at a point of the rim from 12 cm away, from above or the side.
    const double phi = M_PI * u(rng);
    const Eigen::Vector3d rim(0.07 * std::cos(phi), 0.07 * std::sin(phi), 0.018);
    const Eigen::Vector3d inwards(-std::cos(phi), -std::sin(phi), 0);
    const Eigen::Vector3d dir =
        (inwards * (1 + u(rng)) + Eigen::Vector3d(0.5 * u(rng), 0.5 * u(rng), -1 - u(rng))).normalized();
    const Eigen::Isometry3d X_OA(Eigen::Translation3d(rim - 0.12 * dir) *
                                 Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), dir) *
                                 Eigen::AngleAxisd(M_PI * u(rng), Eigen::Vector3d::UnitZ()));
    Eigen::VectorXd dofs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(hand.dofs.size()));
    for (std::size_t d = 0; d < hand.dofs.size(); ++d)
      dofs[static_cast<Eigen::Index>(d)] =
          hand.dofs[d].lower + 0.3 * (u(rng) + 1) / 2 * (hand.dofs[d].upper - hand.dofs[d].lower);
    const Standoff s = make_standoff(ev, X_OA * hand.X_BA.inverse(), dofs, 0.02, 0.003);
    if (!s.clear) continue;
    const ClosedGrasp g = execute_grasp(ev, s.X_OB, s.dofs, s.approach_O, 0.15);
    ++executed;
    closed_on_it += !g.contacts.empty();
    HandState approached = make_state(hand);
    forward_kinematics(hand, g.X_OB, s.dofs, approached);
    EXPECT_FALSE(touches_by_every_sample(ev, approached)) << "start " << i << ": the approach ended in a touch";
    EXPECT_FALSE(touches_by_every_sample(ev, g.state)) << "start " << i << ": the closing ended in a touch";
  }
  RecordProperty("executed", executed);
  RecordProperty("with_contacts", closed_on_it);
  EXPECT_GT(executed, 200);
  EXPECT_GT(closed_on_it, 30);
}

TEST(AutoGrasp, CompliantGripperFingersEachStopAtTheirOwnContact) {
  const GripperAndBox scene(Eigen::Vector3f(0, 0.01f, 0));  // the box 10 mm off the gripper's centre
  const HandModel& hand = scene.hand;
  const ObjectGeometry& obj = scene.obj;
  ASSERT_TRUE(hand.dofs[0].compliant);
  HandModel rigid = hand;
  rigid.dofs[0].compliant = false;
  const Eigen::Isometry3d X_OA = Eigen::Translation3d(0, 0, 0.06) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
  Eigen::VectorXd open(1);
  open << 0.04;
  const ClosedGrasp g = close_hand(scene.ev, X_OA * hand.X_BA.inverse(), open);
  const ClosedGrasp r = close_hand(Evaluator(rigid, obj, SearchSpace::paper(rigid)), X_OA * hand.X_BA.inverse(), open);
  EXPECT_EQ(r.contact_links.size(), 1u);  // the nearer finger touches and the gripper stops
  EXPECT_EQ(g.contact_links.size(), 2u);  // each finger goes on to its own face
  const double left = g.state.joints[hand.joint_index("left_finger_joint")];
  const double right = g.state.joints[hand.joint_index("right_finger_joint")];
  EXPECT_NEAR(std::abs(left - right), 0.02, 0.002);  // the fingers 10 mm either side of their mean
  EXPECT_TRUE(wrench_quality(g.contacts, Eigen::Vector3d(0, 0.01, 0.05), 0.07).force_closure);
  EXPECT_FALSE(wrench_quality(r.contacts, Eigen::Vector3d(0, 0.01, 0.05), 0.07).force_closure);
}

/// Potential contacts on the unit sphere at the given outward directions, pushing inwards.
std::vector<PotentialContact> potential_on_sphere(const std::vector<Eigen::Vector3d>& dirs, double w = 1) {
  std::vector<PotentialContact> out;
  for (const auto& d : dirs) {
    PotentialContact c;
    c.r = d.normalized();
    c.f = -c.r;
    c.w = w;
    out.push_back(c);
  }
  return out;
}

TEST(WrenchQuality, UpperBoundIsNeverBelowTheHullsEpsilonAndProvesNoClosure) {
  // Random grasps of 2 to 8 contacts on a sphere (torque scale 1), with qhull as the truth.
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0, 1);
  int closures = 0, proven = 0, open = 0, tight = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const auto c = random_sphere_grasp(2 + trial % 7, {0, 0, trial % 3 == 0 ? 2.5 : 0.0}, [&] { return N(rng); });
    WrenchQualityParams p;
    p.friction = trial % 2 ? 1.0 : 0.4;
    const WrenchQuality q = wrench_quality(c, Eigen::Vector3d::Zero(), 1.0, p);
    const double ub = epsilon_upper_bound(c, Eigen::Vector3d::Zero(), 1.0, p);
    if (q.force_closure) {
      ++closures;
      EXPECT_GE(ub, q.epsilon - 1e-9) << "trial " << trial;
      tight += ub < 1.5 * q.epsilon;
    } else {
      ++open;
      proven += ub <= 0;
    }
    // With a threshold the search may stop early, but only below it.
    const double stopped = epsilon_upper_bound(c, Eigen::Vector3d::Zero(), 1.0, p, 0.5 * ub);
    if (q.force_closure) {
      EXPECT_GE(stopped, q.epsilon - 1e-9);
    }
    EXPECT_GE(stopped, ub - 1e-12);
  }
  ASSERT_GT(closures, 40);
  ASSERT_GT(open, 40);
  EXPECT_GT(proven, 0.8 * open) << "grasps without closure that the bound proves open";
  EXPECT_GT(tight, 0.6 * closures) << "bounds within 1.5 x the hull's epsilon";
  EXPECT_EQ(epsilon_upper_bound({}, Eigen::Vector3d::Zero(), 1.0), -1.0);
  // Two antipodal contacts: no torque about their axis, so the bound is (at most) 0.
  EXPECT_LE(epsilon_upper_bound(on_sphere({{1, 0, 0}, {-1, 0, 0}}), Eigen::Vector3d::Zero(), 1.0), 1e-9);
}

TEST(WrenchQuality, OriginOutsideIsOnlyEverSaidOfGraspsWithoutClosure) {
  // Random grasps of 2 to 10 contacts on a sphere, many on one side (no closure, some of
  // them hard for the bound), with qhull as the truth: a proof is never wrong, and most
  // grasps without closure get one.
  Rng rng(11);
  PolarNormal N;
  int open = 0, proven = 0, proven_where_bound_not = 0, bound_not = 0, closures = 0;
  for (int trial = 0; trial < 240; ++trial) {
    // Leaning 0 (all round) to 2.4 (nearly one hemisphere).
    const auto c = random_sphere_grasp(2 + trial % 9, {(trial % 4) * 0.8, 0, 0}, [&] { return N(rng); });
    WrenchQualityParams p;
    p.friction = trial % 2 ? 1.0 : 0.5;
    const WrenchQuality q = wrench_quality(c, Eigen::Vector3d::Zero(), 1.0, p);
    const bool outside = origin_outside_wrench_space(c, Eigen::Vector3d::Zero(), 1.0, p);
    if (q.force_closure) {
      ++closures;
      EXPECT_FALSE(outside) << "trial " << trial << ": a grasp in closure (epsilon " << q.epsilon << ") said open";
      continue;
    }
    ++open;
    proven += outside;
    if (epsilon_upper_bound(c, Eigen::Vector3d::Zero(), 1.0, p) > 0) {
      ++bound_not;
      proven_where_bound_not += outside;
    }
  }
  ASSERT_GT(closures, 50);
  ASSERT_GT(open, 100);
  EXPECT_GT(proven, 0.8 * open) << "grasps without closure proven open";
  std::printf("open %d, proven %d; the bound left %d open, of them proven %d\n", open, proven, bound_not,
              proven_where_bound_not);
  // The origin on the boundary or inside is never "outside".
  WrenchQualityParams frictionless;
  frictionless.friction = 0;
  EXPECT_FALSE(
      origin_outside_wrench_space(on_sphere({{1, 0, 0}, {-1, 0, 0}}), Eigen::Vector3d::Zero(), 1.0, frictionless));
  EXPECT_FALSE(origin_outside_wrench_space(on_sphere({{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}),
                                           Eigen::Vector3d::Zero(), 1.0));
  EXPECT_TRUE(origin_outside_wrench_space(on_sphere({{1, 0, 0.2}, {1, 0.3, 0}, {1, -0.3, 0}, {1, 0, -0.2}}),
                                          Eigen::Vector3d::Zero(), 1.0));
  EXPECT_FALSE(origin_outside_wrench_space({}, Eigen::Vector3d::Zero(), 1.0));
}

TEST(WrenchQuality, WeakestDirectionGivesEpsilonAndAsAHintOnlyLowersTheBound) {
  // The hull's nearest facet normal: a unit direction whose support value is epsilon. Used
  // as the bound's first start for a slightly different grasp (a refinement step), the bound
  // stays above that grasp's epsilon, is never above the bound without the hint, and is
  // tight more often.
  std::mt19937 rng(11);
  std::normal_distribution<double> N(0, 1);
  const double inf = std::numeric_limits<double>::infinity();
  int closures = 0, tight_plain = 0, tight_hinted = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Eigen::Vector3d> dirs;
    const int n = 3 + trial % 6;
    for (int i = 0; i < n; ++i) dirs.emplace_back(N(rng), N(rng), N(rng));
    WrenchQualityParams p;
    p.friction = trial % 2 ? 1.0 : 0.5;
    const auto c = on_sphere(dirs);
    const WrenchQuality q = wrench_quality(c, Eigen::Vector3d::Zero(), 1.0, p);
    if (!q.force_closure) {
      EXPECT_EQ(q.weakest_direction.norm(), 0.0) << "trial " << trial;
      continue;
    }
    ++closures;
    EXPECT_NEAR(q.weakest_direction.norm(), 1.0, 1e-9);
    // With stop_at = +inf the bound returns the hint's support value at once.
    const double at_weakest = epsilon_upper_bound(c, Eigen::Vector3d::Zero(), 1.0, p, inf, &q.weakest_direction);
    EXPECT_NEAR(at_weakest, q.epsilon, 1e-6 + 1e-3 * q.epsilon) << "trial " << trial;
    // A step: every contact moved by a few degrees.
    std::vector<Eigen::Vector3d> moved;
    for (const auto& d : dirs) moved.push_back(d.normalized() + 0.03 * Eigen::Vector3d(N(rng), N(rng), N(rng)));
    const auto c2 = on_sphere(moved);
    const WrenchQuality q2 = wrench_quality(c2, Eigen::Vector3d::Zero(), 1.0, p);
    const double plain = epsilon_upper_bound(c2, Eigen::Vector3d::Zero(), 1.0, p);
    const double hinted = epsilon_upper_bound(c2, Eigen::Vector3d::Zero(), 1.0, p, -inf, &q.weakest_direction);
    EXPECT_LE(hinted, plain) << "trial " << trial;
    if (q2.force_closure) {
      EXPECT_GE(hinted, q2.epsilon - 1e-9) << "trial " << trial;
      tight_plain += plain < 1.2 * q2.epsilon;
      tight_hinted += hinted < 1.2 * q2.epsilon;
    }
  }
  ASSERT_GT(closures, 40);
  EXPECT_GT(tight_hinted, tight_plain + closures / 10) << "bounds within 1.2 x epsilon, with and without the hint";
  // A zero hint (a grasp without closure) is ignored.
  const auto c = on_sphere({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}});
  const Eigen::Matrix<double, 6, 1> zero = Eigen::Matrix<double, 6, 1>::Zero();
  EXPECT_EQ(epsilon_upper_bound(c, Eigen::Vector3d::Zero(), 1.0, {}, -inf, &zero),
            epsilon_upper_bound(c, Eigen::Vector3d::Zero(), 1.0, {}));
}

TEST(PotentialWrenchSpace, OpposingContactsOnASphereAreInClosure) {
  const double s = std::sqrt(3.0) / 2;
  const std::vector<std::vector<Eigen::Vector3d>> grasps{{{1, 0, 0}, {-0.5, s, 0}, {-0.5, -s, 0}},
                                                         {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}};
  for (const auto& dirs : grasps) {
    for (double mu : {0.5, 1.0}) {
      const PotentialWrenchSpace pws(mu);
      const auto pc = potential_on_sphere(dirs);
      const double eps = pws.epsilon(pc.data(), static_cast<int>(pc.size()));
      EXPECT_GT(eps, 0) << dirs.size() << " contacts, mu " << mu;
      // An upper bound of the exact epsilon of the circular cones, which contain the 8-edge
      // cones of wrench_quality: never below qhull's value, and close to it.
      WrenchQualityParams p;
      p.friction = mu;
      const WrenchQuality q = wrench_quality(on_sphere(dirs), Eigen::Vector3d::Zero(), 1.0, p);
      ASSERT_TRUE(q.force_closure);
      EXPECT_GE(eps, q.epsilon - 1e-9);
      EXPECT_LT(eps, 3.0 * q.epsilon) << dirs.size() << " contacts, mu " << mu;
      // Weights scale the wrenches, and so epsilon.
      const auto half = potential_on_sphere(dirs, 0.5);
      EXPECT_NEAR(pws.epsilon(half.data(), static_cast<int>(half.size())), 0.5 * eps, 1e-12);
    }
  }
}

TEST(PotentialWrenchSpace, OneSidedOrTooFewContactsAreNot) {
  const PotentialWrenchSpace pws(1.0);
  // All pushing down from the upper hemisphere: the direction +z separates them exactly.
  const auto top = potential_on_sphere({{0, 0, 1}, {0.3, 0, 1}, {-0.3, 0.2, 1}, {0, -0.3, 1}});
  EXPECT_LT(pws.epsilon(top.data(), static_cast<int>(top.size())), 0);
  // Two antipodal frictionless contacts cannot resist a sideways push.
  const PotentialWrenchSpace frictionless(0.0);
  const auto two = potential_on_sphere({{1, 0, 0}, {-1, 0, 0}});
  EXPECT_LE(frictionless.epsilon(two.data(), 2), 1e-12);
  // One contact, or none.
  EXPECT_LT(pws.epsilon(two.data(), 1), 0);
  EXPECT_EQ(pws.epsilon(nullptr, 0), -1.0);
  EXPECT_EQ(pws.directions(), 72);
}

TEST(PotentialWrenchSpace, EvaluatorComputesItOnlyWhenAsked) {
  const GripperAndBox scene;
  const HandModel& hand = scene.hand;
  const SearchSpace& space = scene.space;
  const Evaluator& ev = scene.ev;
  EvalWorkspace ws = ev.make_workspace();
  // The gripper straddling the box at mid-height, pads open 2 mm beyond its faces: the pads'
  // contacts face each other across the box and are near, so their potential grasp holds.
  const Eigen::Isometry3d X_OA = Eigen::Translation3d(0, 0, 0.06) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
  std::vector<double> genes = space.genes_for(X_OA, Eigen::VectorXd::Constant(hand.eigengrasp_count(), 0.0));
  const Evaluation plain = ev.evaluate(genes.data(), ws);
  EXPECT_EQ(plain.potential_epsilon, -1.0);
  EvalExtras extras;
  extras.potential = true;
  const Evaluation e = ev.evaluate(genes.data(), ws, extras);
  EXPECT_EQ(e.q_mm, plain.q_mm);  // the extra measure does not change Q
  if (!e.collides) {
    EXPECT_GT(ws.potential_count, 0);
  }
}

TEST(Execution, StandoffIsClearAndTheApproachComesBackToTheObject) {
  const GripperAndBox scene;
  const HandModel& hand = scene.hand;
  const Evaluator& ev = scene.ev;
  // From above, fingers across the box, 10 mm higher than needed.
  const Eigen::Isometry3d X_OA = Eigen::Translation3d(0, 0, 0.07) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
  const Eigen::Isometry3d X_OB = X_OA * hand.X_BA.inverse();
  Eigen::VectorXd open(1);
  open << 0.04;
  const Standoff s = make_standoff(ev, X_OB, open, 0.02, 0.005);
  ASSERT_TRUE(s.clear);
  EXPECT_NEAR(s.distance_m, 0.02, 1e-12);
  EXPECT_NEAR(s.X_OB.translation().z() - X_OB.translation().z(), 0.02, 1e-9);  // backed off upwards
  EXPECT_NEAR(s.approach_O.z(), -1.0, 1e-9);
  // The guarded approach comes back down past the planned pose (the open pads straddle the
  // box) until the palm touches the box's top, 1 mm short; then the pads close on its faces.
  const ClosedGrasp g = execute_grasp(ev, s.X_OB, s.dofs, s.approach_O, 0.05);
  EXPECT_GT(g.approach_m, 0.02);
  EXPECT_LT(g.approach_m, 0.05);
  EXPECT_GE(g.contact_links.size(), 3u);  // the palm and both fingers
  WrenchQualityParams p;
  p.friction = 1.0;
  EXPECT_TRUE(wrench_quality(g.contacts, Eigen::Vector3d(0, 0, 0.05), 0.07, p).force_closure);
}

/// A small plan of the gripper and box scene, every grasp reported, neither refined nor
/// escalated.
PlannerParams small_unrefined_plan() {
  PlannerParams req;
  req.search.evaluations = 4000;
  req.search.restarts = 1;
  req.search.seed = 3;
  req.search.threads = 1;
  req.selection.candidates = 10;
  req.selection.top = 10;
  req.refinement.candidates = 0;
  req.escalation.below = 0;
  return req;
}

/// The ranking key of the planner (holds, clear start, epsilon).
std::tuple<bool, bool, double> holding_key(const PlannedGrasp& g) {
  return std::make_tuple(g.holds(), g.start.clear, g.closed_collision_free ? g.quality.epsilon : -1.0);
}

TEST(Refinement, NeverMakesTheTopGraspWorseAndDoesNotDependOnTheThreads) {
  const GripperAndBox scene;
  const GraspProblem problem = scene.problem();
  PlannerParams req = small_unrefined_plan();
  req.problem = problem.params();
  const PlanResult plain = plan(problem, req);
  req.refinement.candidates = 4;
  req.refinement.steps = 15;
  const PlanResult refined = plan(problem, req);
  req.search.threads = 2;
  const PlanResult refined2 = plan(problem, req);
  ASSERT_FALSE(plain.grasps.empty());
  ASSERT_EQ(refined.grasps.size(), plain.grasps.size());
  // The same search; the climbs only accept grasps that come closer to holding.
  EXPECT_GE(holding_key(refined.grasps[0]), holding_key(plain.grasps[0]));
  int accepted = 0;
  for (const auto& g : refined.grasps) accepted += g.refined_steps;
  EXPECT_GT(accepted, 0);
  for (std::size_t i = 0; i < refined.grasps.size(); ++i) {
    EXPECT_EQ(refined.grasps[i].pregrasp.genes, refined2.grasps[i].pregrasp.genes) << i;
    EXPECT_EQ(refined.grasps[i].quality.epsilon, refined2.grasps[i].quality.epsilon) << i;
  }
}

/// The small gripper plan refined (2 grasps x 5 steps), not escalated: what the escalation
/// tests start from.
struct RefinedGripperPlan {
  GripperAndBox scene;
  GraspProblem problem = scene.problem();
  PlannerParams req = [this] {
    PlannerParams r = small_unrefined_plan();
    r.problem = problem.params();
    r.refinement.candidates = 2;
    r.refinement.steps = 5;
    return r;
  }();
  PlanResult refined = plan(problem, req);
};

TEST(Refinement, EscalatesOnlyWhenTheBestGraspIsWeakAndNeverMakesItWorse) {
  RefinedGripperPlan base;
  const GraspProblem& problem = base.problem;
  PlannerParams& req = base.req;
  const PlanResult& refined = base.refined;
  ASSERT_FALSE(refined.grasps.empty());
  EXPECT_FALSE(refined.escalated);
  const double eps = refined.grasps[0].quality.epsilon;
  // Below the threshold: the escalation runs, the top grasp is at least as good, and the
  // result does not depend on the thread count.
  req.escalation.below = eps + 1.0;
  req.escalation.candidates = 6;
  req.escalation.steps = 10;
  const PlanResult escalated = plan(problem, req);
  req.search.threads = 2;
  const PlanResult escalated2 = plan(problem, req);
  EXPECT_TRUE(escalated.escalated);
  EXPECT_GE(holding_key(escalated.grasps[0]), holding_key(refined.grasps[0]));
  int accepted = 0, before = 0;
  for (const auto& g : escalated.grasps) accepted += g.refined_steps;
  for (const auto& g : refined.grasps) before += g.refined_steps;
  EXPECT_GT(accepted, before);
  ASSERT_EQ(escalated.grasps.size(), escalated2.grasps.size());
  for (std::size_t i = 0; i < escalated.grasps.size(); ++i)
    EXPECT_EQ(escalated.grasps[i].pregrasp.genes, escalated2.grasps[i].pregrasp.genes) << i;
  // A top grasp that holds at or above the threshold: nothing more is done.
  ASSERT_TRUE(refined.grasps[0].holds());
  req.search.threads = 1;
  req.escalation.below = eps;
  const PlanResult same = plan(problem, req);
  EXPECT_FALSE(same.escalated);
  EXPECT_EQ(same.grasps[0].pregrasp.genes, refined.grasps[0].pregrasp.genes);
}

TEST(Refinement, HalvingTheEscalationKeepsItsBestClimbsWholeAndIsThreadSafe) {
  RefinedGripperPlan base;
  const GraspProblem& problem = base.problem;
  PlannerParams& req = base.req;
  ASSERT_FALSE(base.refined.grasps.empty());
  req.escalation.below = base.refined.grasps[0].quality.epsilon + 1.0;  // out of reach: all steps
  req.escalation.candidates = 6;
  req.escalation.steps = 40;
  const PlanResult one_pass = plan(problem, req);
  req.escalation.halve_every = 10;  // 6 climbs, then 3, 2, 1
  const PlanResult halved = plan(problem, req);
  req.search.threads = 2;
  const PlanResult halved2 = plan(problem, req);
  ASSERT_TRUE(halved.escalated);
  EXPECT_EQ(halved.escalation_steps, 40);
  ASSERT_EQ(halved.grasps.size(), halved2.grasps.size());
  for (std::size_t i = 0; i < halved.grasps.size(); ++i)
    EXPECT_EQ(halved.grasps[i].pregrasp.genes, halved2.grasps[i].pregrasp.genes) << i;
  // The climb that went on to the end took the same 40 steps as in one pass (its own random
  // stream): its grasp is one of the one-pass grasps. The others stopped early, so the two
  // results are not the same.
  std::size_t whole = 0, same_rank = 0;
  for (std::size_t i = 0; i < halved.grasps.size(); ++i) {
    for (const auto& g : one_pass.grasps) whole += g.pregrasp.genes == halved.grasps[i].pregrasp.genes;
    same_rank += i < one_pass.grasps.size() && one_pass.grasps[i].pregrasp.genes == halved.grasps[i].pregrasp.genes;
  }
  EXPECT_GE(whole, 1u);
  EXPECT_LT(same_rank, halved.grasps.size());
  // Never worse than where the escalation started.
  EXPECT_GE(halved.grasps[0].holds(), base.refined.grasps[0].holds());
  if (base.refined.grasps[0].holds()) {
    EXPECT_GE(halved.grasps[0].quality.epsilon, base.refined.grasps[0].quality.epsilon);
  }
}

TEST(Refinement, EscalationStopsOnceItsAimIsReachedAndRoundsChangeNothingElse) {
  RefinedGripperPlan base;
  const GraspProblem& problem = base.problem;
  PlannerParams& req = base.req;
  const PlanResult& refined = base.refined;
  ASSERT_FALSE(refined.grasps.empty());
  ASSERT_TRUE(refined.grasps[0].holds());
  const double eps = refined.grasps[0].quality.epsilon;
  req.escalation.candidates = 6;
  req.escalation.steps = 40;
  // An aim out of reach: in rounds of 5 steps or in one pass, the same climbs.
  req.escalation.below = eps + 1.0;
  req.escalation.check_every = 5;
  const PlanResult rounds = plan(problem, req);
  req.escalation.check_every = 0;
  const PlanResult one_pass = plan(problem, req);
  EXPECT_EQ(rounds.escalation_steps, 40);
  EXPECT_EQ(one_pass.escalation_steps, 40);
  ASSERT_EQ(rounds.grasps.size(), one_pass.grasps.size());
  for (std::size_t i = 0; i < rounds.grasps.size(); ++i)
    EXPECT_EQ(rounds.grasps[i].pregrasp.genes, one_pass.grasps[i].pregrasp.genes) << i;
  // An aim just above the best: the climbs stop after the round that reached it, with a top
  // grasp that holds at least that well, and the same stop on two threads.
  req.escalation.below = eps * 1.001;
  req.escalation.check_every = 5;
  const PlanResult stopped = plan(problem, req);
  req.search.threads = 2;
  const PlanResult stopped2 = plan(problem, req);
  ASSERT_TRUE(stopped.escalated);
  EXPECT_LT(stopped.escalation_steps, 40);
  EXPECT_EQ(stopped.escalation_steps % 5, 0);
  EXPECT_TRUE(stopped.grasps[0].holds());
  EXPECT_GE(stopped.grasps[0].quality.epsilon, req.escalation.below);
  EXPECT_EQ(stopped2.escalation_steps, stopped.escalation_steps);
  ASSERT_EQ(stopped.grasps.size(), stopped2.grasps.size());
  for (std::size_t i = 0; i < stopped.grasps.size(); ++i)
    EXPECT_EQ(stopped.grasps[i].pregrasp.genes, stopped2.grasps[i].pregrasp.genes) << i;
}

}  // namespace
}  // namespace graspga
