#include "graspga/planner/grasp/execution.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace graspga {

namespace {

constexpr double kTouchM = 0.001;         // closing stops this close to the object or the table
constexpr double kCloseStepRad = 0.01;    // a revolute DOF closes in steps of this
constexpr double kCloseStepM = 0.0005;    // a prismatic DOF closes in steps of this
constexpr double kApproachStepM = 0.001;  // the guarded approach moves in steps of this
/// A standoff that is not clear opens the closing DOFs by these angles in turn (prismatic
/// DOFs by the angle / kOpenRadPerM metres: 0.15 rad opens a gripper by 7.5 mm).
constexpr double kStandoffOpenRad[] = {0.0, 0.15, 0.3, 0.5};
constexpr double kOpenRadPerM = 20.0;

/// Links moved by each joint: its child and everything below it.
std::vector<std::vector<int>> links_below_joint(const HandModel& hand) {
  std::vector<std::vector<int>> out(hand.joints.size());
  for (std::size_t k = 0; k < hand.joints.size(); ++k) {
    std::vector<bool> moved(hand.links.size(), false);
    moved[static_cast<std::size_t>(hand.joints[k].child_link)] = true;
    for (const auto& j : hand.joints)  // topological order: parents first
      if (moved[static_cast<std::size_t>(j.parent_link)]) moved[static_cast<std::size_t>(j.child_link)] = true;
    for (std::size_t l = 0; l < moved.size(); ++l)
      if (moved[l]) out[k].push_back(static_cast<int>(l));
  }
  return out;
}

/// The touch test of the guarded approach and the closing, with conservative advancement:
/// it gives the answer of measuring every sample every time, and skips the measurements
/// whose answer is already known.
/// A point that moves by at most s changes its grid distance by at most slope * s
/// (SignedDistanceGrid::slope_bound). Per link, `travel` adds up a bound of how far its points
/// have moved along the accepted states; a distance measured when the travel was a is still
/// at least the value less slope * (travel - a) now. So a sample measured well beyond the
/// touch distance, or a link whose bounding sphere was measured far, is not measured again
/// until that slack is used up.
class TouchTest {
 public:
  explicit TouchTest(const Evaluator& ev)
      : ev_(ev),
        slope_(ev.object().sdf.slope_bound()),
        clear_(static_cast<float>(std::min(ev.params().collision_clearance_m, kTouchM))),
        first_(ev.hand().links.size() + 1, 0),
        travel_(ev.hand().links.size(), 0.0),
        far_(ev.hand().links.size(), kUnknown) {
    const auto& links = ev.hand().links;
    for (std::size_t l = 0; l < links.size(); ++l) first_[l + 1] = first_[l] + links[l].samples_L.size();
    samples_.assign(first_.back(), kUnknown);
  }

  /// Whether link l touches the object or the table (within 1 mm, or the evaluator's
  /// clearance if smaller, so that the closed hand stays collision-free for FCL too: the
  /// samples are 8 mm apart), in state st, which is `moved` (a bound) from the link's last
  /// accepted state. Nothing is remembered of a state that is not accepted (see reject).
  bool touches(const HandState& st, int l, double moved) {
    const auto li = static_cast<std::size_t>(l);
    const Link& link = ev_.hand().links[li];
    if (ev_.object().has_table)
      for (const auto& s : link.shapes) {  // the table: exact lowest point
        const double z = shape_lowest_z(s, st.X_OL[li] * s.X_LS);
        if (z < std::min(ev_.params().collision_clearance_m, kTouchM)) return true;
      }
    const double now = travel_[li] + moved;
    const auto& sdf = ev_.object().sdf;
    const float far = link.bound_radius + sdf.spec().cell_m;
    if (still_beyond(far_[li], now, far)) return false;
    const Eigen::Isometry3f X = st.X_OL[li].cast<float>();
    const float centre = sdf.distance(X * link.bound_center_L);
    far_[li] = {centre, now};
    if (centre > far) return false;  // the samples lie inside the sphere
    for (std::size_t i = 0; i < link.samples_L.size(); ++i) {
      Measured& m = samples_[first_[li] + i];
      if (still_beyond(m, now, clear_)) continue;
      m = {sdf.distance(X * link.samples_L[i]), now};
      if (m.distance < clear_) return true;
    }
    return false;
  }
  /// The state tried was accepted: the link has moved.
  void accept(int l, double moved) { travel_[static_cast<std::size_t>(l)] += moved; }
  /// The state tried was not accepted: forget what was measured in it.
  void reject(int l) {
    const auto li = static_cast<std::size_t>(l);
    far_[li] = kUnknown;
    std::fill(samples_.begin() + static_cast<std::ptrdiff_t>(first_[li]),
              samples_.begin() + static_cast<std::ptrdiff_t>(first_[li + 1]), kUnknown);
  }

 private:
  struct Measured {
    float distance;
    double travel;  ///< the link's travel when measured
  };
  static constexpr Measured kUnknown{-std::numeric_limits<float>::infinity(), 0.0};
  bool still_beyond(const Measured& m, double now, float threshold) const {
    constexpr float kRounding = 2e-6f;  // float positions against double kinematics
    return m.distance - slope_ * static_cast<float>(now - m.travel) > threshold + kRounding;
  }
  const Evaluator& ev_;
  float slope_, clear_;
  std::vector<std::size_t> first_;  ///< per link, its first sample in samples_
  std::vector<double> travel_;
  std::vector<Measured> far_, samples_;
};

}  // namespace

ClosedGrasp close_hand(const Evaluator& ev, const Eigen::Isometry3d& X_OB, const Eigen::VectorXd& start) {
  const HandModel& hand = ev.hand();
  ClosedGrasp g;
  g.X_OB = X_OB;
  g.state = make_state(hand);
  g.dofs = start;
  for (std::size_t d = 0; d < hand.dofs.size(); ++d)
    g.dofs[static_cast<Eigen::Index>(d)] =
        std::min(std::max(start[static_cast<Eigen::Index>(d)], hand.dofs[d].lower), hand.dofs[d].upper);
  const auto below = links_below_joint(hand);
  // Per DOF: whether it still closes, and which of its couplings still move (a compliant DOF
  // stops only the joints whose links touch).
  std::vector<bool> active(hand.dofs.size());
  std::vector<std::vector<bool>> moving(hand.dofs.size());
  for (std::size_t d = 0; d < hand.dofs.size(); ++d) {
    active[d] = hand.dofs[d].close != 0;
    moving[d].assign(hand.dofs[d].couplings.size(), true);
  }
  Eigen::VectorXd joints(static_cast<Eigen::Index>(hand.joints.size()));
  dofs_to_joints(hand, g.dofs, joints);
  forward_kinematics_joints(hand, X_OB, joints, g.state);
  std::vector<int> touching;
  Eigen::VectorXd before = joints;
  TouchTest touch(ev);
  std::vector<double> moved(hand.links.size(), 0.0);  // per link, how far the step tried can move it
  // A DOF's step moves only its joints' subtree: the rest of the hand keeps its poses.
  std::vector<KinematicSubtree> subtree(hand.dofs.size());
  for (std::size_t d = 0; d < hand.dofs.size(); ++d) {
    std::vector<int> js;
    for (const auto& k : hand.dofs[d].couplings) js.push_back(k.joint);
    subtree[d] = kinematic_subtree(hand, js);
  }
  std::vector<int> moved_links;
  for (int step = 0; step < 2000; ++step) {
    bool any = false;
    for (std::size_t d = 0; d < hand.dofs.size(); ++d) {
      if (!active[d]) continue;
      const Dof& dof = hand.dofs[d];
      const bool prismatic =
          hand.joints[static_cast<std::size_t>(dof.couplings[0].joint)].type == JointType::kPrismatic;
      const double delta = dof.close * (prismatic ? kCloseStepM : kCloseStepRad);
      const double old = g.dofs[static_cast<Eigen::Index>(d)];
      const double next = std::min(std::max(old + delta, dof.lower), dof.upper);
      if (next == old) {  // at its limit
        active[d] = false;
        continue;
      }
      before = joints;
      // How far the links below the joints moved can go: a joint turned by dq moves a point
      // at most dq times its distance to the joint's origin (a slide by dq moves it dq);
      // joint by joint, parents first, in the state before the step (still in g.state).
      for (int l : moved_links) moved[static_cast<std::size_t>(l)] = 0;
      moved_links.clear();
      for (std::size_t c = 0; c < dof.couplings.size(); ++c) {
        if (!moving[d][c]) continue;
        const DofCoupling& k = dof.couplings[c];
        const Joint& j = hand.joints[static_cast<std::size_t>(k.joint)];
        joints[k.joint] = std::min(std::max(k.ratio * next + k.offset, j.lower), j.upper);
        const double dq = std::abs(joints[k.joint] - before[k.joint]);
        const Eigen::Vector3d origin = (g.state.X_OL[static_cast<std::size_t>(j.parent_link)] * j.X_PJ).translation();
        for (int l : below[static_cast<std::size_t>(k.joint)]) {
          const auto li = static_cast<std::size_t>(l);
          const Link& link = hand.links[li];
          const double lever =
              j.type == JointType::kPrismatic
                  ? 1.0
                  : (g.state.X_OL[li] * link.bound_center_L.cast<double>() - origin).norm() + link.bound_radius;
          if (std::find(moved_links.begin(), moved_links.end(), l) == moved_links.end()) moved_links.push_back(l);
          moved[li] += dq * lever;
        }
      }
      forward_kinematics_subtree(hand, subtree[d], joints, g.state);
      touching.clear();
      for (std::size_t c = 0; c < dof.couplings.size(); ++c) {
        if (!moving[d][c]) continue;
        for (int l : below[static_cast<std::size_t>(dof.couplings[c].joint)])
          if (std::find(touching.begin(), touching.end(), l) == touching.end() &&
              touch.touches(g.state, l, moved[static_cast<std::size_t>(l)]))
            touching.push_back(l);
      }
      if (!touching.empty()) {  // stop just before the touch
        for (int l : moved_links) touch.reject(l);
        joints = before;
        forward_kinematics_subtree(hand, subtree[d], joints, g.state);
        bool still = false;
        for (std::size_t c = 0; c < dof.couplings.size(); ++c) {
          if (!moving[d][c]) continue;
          const auto& moved = below[static_cast<std::size_t>(dof.couplings[c].joint)];
          const bool blocked = !dof.compliant || std::any_of(touching.begin(), touching.end(), [&](int l) {
            return std::find(moved.begin(), moved.end(), l) != moved.end();
          });
          if (blocked) moving[d][c] = false;
          still = still || moving[d][c];
        }
        if (still)
          any = true;  // its other joints close on next step
        else
          active[d] = false;
        continue;
      }
      for (int l : moved_links) touch.accept(l, moved[static_cast<std::size_t>(l)]);
      g.dofs[static_cast<Eigen::Index>(d)] = next;
      any = true;
    }
    g.steps = step;
    if (!any) break;
  }
  g.state.dofs = g.dofs;
  // Contacts: links within 3 mm of the object, one per touching patch.
  const auto& sdf = ev.object().sdf;
  const float reach = 0.003f;
  for (std::size_t l = 0; l < hand.links.size(); ++l) {
    const Link& link = hand.links[l];
    const Eigen::Isometry3f X = g.state.X_OL[l].cast<float>();
    bool touching = false;
    for (const auto& patch : link.patches) {
      float best = reach;
      Eigen::Vector3f at = Eigen::Vector3f::Zero();
      for (int i = patch.begin; i < patch.end; ++i) {
        const Eigen::Vector3f p = X * link.samples_L[static_cast<std::size_t>(i)];
        const float d = sdf.distance(p);
        if (d < best) {
          best = d;
          at = p;
        }
      }
      if (best >= reach) continue;
      const Eigen::Vector3f n = sdf.normal(at);
      GraspContact c;
      c.p_O = (at - best * n).cast<double>();
      c.n_O = n.cast<double>();
      c.link = static_cast<int>(l);
      g.contacts.push_back(c);
      touching = true;
    }
    if (touching) g.contact_links.push_back(link.name);
  }
  return g;
}

Eigen::Vector3d approach_direction_O(const HandModel& hand, const Eigen::Isometry3d& X_OB) {
  return (X_OB.linear() * hand.X_BA.linear()).col(2);
}

namespace {

Eigen::VectorXd opened(const HandModel& hand, const Eigen::VectorXd& dofs, double rad) {
  Eigen::VectorXd out = dofs;
  for (std::size_t d = 0; d < hand.dofs.size(); ++d) {
    const Dof& dof = hand.dofs[d];
    if (dof.close == 0) continue;
    const bool prismatic = hand.joints[static_cast<std::size_t>(dof.couplings[0].joint)].type == JointType::kPrismatic;
    const double delta = -dof.close * (prismatic ? rad / kOpenRadPerM : rad);
    out[static_cast<Eigen::Index>(d)] =
        std::min(std::max(dofs[static_cast<Eigen::Index>(d)] + delta, dof.lower), dof.upper);
  }
  return out;
}

}  // namespace

Standoff make_standoff(const Evaluator& ev, const Eigen::Isometry3d& X_OB, const Eigen::VectorXd& dofs,
                       double distance_m, double clearance_m) {
  const HandModel& hand = ev.hand();
  EvalWorkspace ws = ev.make_workspace();
  // Back along the approach direction, but never down towards the table (the table is known
  // far better than the object's hidden side, so it keeps the search's clearance).
  Eigen::Vector3d back = -approach_direction_O(hand, X_OB);
  if (back.z() < 0 && ev.object().has_table) back.z() = 0;
  if (back.norm() < 1e-6) back = Eigen::Vector3d::UnitZ();
  back.normalize();
  const double table_clearance = ev.params().collision_clearance_m;
  for (double s : {distance_m, 0.5 * distance_m, 0.0}) {
    for (double open : kStandoffOpenRad) {
      Standoff out;
      out.X_OB = X_OB;
      out.X_OB.translation() += s * back;
      out.approach_O = -back;
      out.dofs = opened(hand, dofs, open);
      forward_kinematics(hand, out.X_OB, out.dofs, ws.hand);
      const Evaluation ce = ev.collision(ws, clearance_m, table_clearance);
      if (!ce.collides) {
        out.distance_m = s;
        out.clear = true;
        return out;
      }
    }
  }
  Standoff out;
  out.X_OB = X_OB;
  out.dofs = dofs;
  out.approach_O = -back;
  return out;
}

ClosedGrasp execute_grasp(const Evaluator& ev, const Eigen::Isometry3d& X_OB, const Eigen::VectorXd& dofs,
                          const Eigen::Vector3d& direction_O, double max_approach_m) {
  const HandModel& hand = ev.hand();
  HandState st = make_state(hand);
  const Eigen::Vector3d a = direction_O.normalized();
  Eigen::Isometry3d X = X_OB;
  double travelled = 0;
  const double step = kApproachStepM;
  TouchTest test(ev);  // every point of the hand moves `step` per step
  while (travelled + step <= max_approach_m + 1e-12) {
    Eigen::Isometry3d next = X;
    next.translation() += step * a;
    forward_kinematics(hand, next, dofs, st);
    bool touch = false;
    for (std::size_t l = 0; l < hand.links.size() && !touch; ++l) touch = test.touches(st, static_cast<int>(l), step);
    if (touch) break;
    for (std::size_t l = 0; l < hand.links.size(); ++l) test.accept(static_cast<int>(l), step);
    X = next;
    travelled += step;
  }
  ClosedGrasp g = close_hand(ev, X, dofs);
  g.approach_m = travelled;
  return g;
}

}  // namespace graspga
