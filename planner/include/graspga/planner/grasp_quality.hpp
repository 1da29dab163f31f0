#pragma once
/// @file
/// Closing a pregrasp into a grasp (auto-grasp) and the wrench-space quality of the grasp
/// (Ferrari & Canny 1992): the L1 grasp wrench space is the convex hull (qhull) of the
/// contact wrenches of unit normal forces on linearised friction cones; epsilon is the
/// radius of the largest origin-centred ball inside it (0 without force closure); volume is
/// its 6D volume. Object frame O, metres; torques divided by the object's radius.
#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "graspga/planner/evaluator.hpp"

namespace graspga {

struct GraspContact {
  Eigen::Vector3d p_O = Eigen::Vector3d::Zero();  ///< on the object surface
  Eigen::Vector3d n_O = Eigen::Vector3d::UnitZ(); ///< object surface normal, outward
  int link = -1;
};

struct WrenchQualityParams {
  double friction = 1.0;  ///< Coulomb coefficient (rubber on most materials: 1.0)
  int cone_edges = 8;
};

struct WrenchQuality {
  bool force_closure = false;
  double epsilon = 0;  ///< 0 when the origin is not strictly inside the hull
  double volume = 0;
  int wrenches = 0;
  /// Signed: epsilon in force closure; otherwise minus how far the origin lies beyond the
  /// hull's farthest facet plane (a lower bound of its distance to the hull), and -1 when
  /// the wrenches span no full 6D hull (too few, or flat: e.g. no torque about some axis).
  /// How close a grasp is to force closure, for a search.
  double margin = -1;
  /// In force closure: the outward unit normal of the hull's nearest facet, the wrench
  /// direction the grasp resists least (its support function there is epsilon). Zero
  /// otherwise. A good start for the bound of a slightly different grasp (the refinement's
  /// steps).
  Eigen::Matrix<double, 6, 1> weakest_direction = Eigen::Matrix<double, 6, 1>::Zero();
};

/// @param centre_O the object's centre of mass (torque origin); @param radius_m the largest
/// distance from it to the surface (torque scale).
WrenchQuality wrench_quality(const std::vector<GraspContact>& contacts, const Eigen::Vector3d& centre_O, double radius_m,
                             const WrenchQualityParams& params = {});

/// An upper bound of wrench_quality(...).epsilon that needs no hull: the smallest support
/// function value h(u) = max_i w_i . u found over unit 6D directions u by a local search
/// (the 72 wrench_directions() as starts, then projected gradient descent on a smoothed
/// maximum from the best three). Every unit u gives h(u) >= epsilon, so the bound is valid
/// however the search ends; a value <= 0 proves that the grasp is not in force closure. The
/// search stops as soon as it finds a value <= stop_at. 0.1-0.4 ms, against 5-60 ms for the
/// hull; meant to skip hulls that cannot matter.
///
/// @param hint a unit 6D direction tried first (a similar grasp's
/// WrenchQuality::weakest_direction), or null. It is evaluated, and descended from, only
/// while no value <= stop_at is found; the search that follows is the one without a hint,
/// so the result is never above the unhinted one.
double epsilon_upper_bound(const std::vector<GraspContact>& contacts, const Eigen::Vector3d& centre_O,
                           double radius_m, const WrenchQualityParams& params = {},
                           double stop_at = -std::numeric_limits<double>::infinity(),
                           const Eigen::Matrix<double, 6, 1>* hint = nullptr);

struct ClosedGrasp {
  Eigen::Isometry3d X_OB = Eigen::Isometry3d::Identity();  ///< hand base after the approach
  double approach_m = 0;  ///< distance travelled along the approach direction before closing
  Eigen::VectorXd dofs;  ///< after closing (where each DOF's drive stopped)
  std::vector<GraspContact> contacts;
  std::vector<std::string> contact_links;
  int steps = 0;
  /// The closed hand. Its joints (state.joints) are the pose to reproduce: with a compliant
  /// DOF (Dof::compliant) they need not follow from `dofs`.
  HandState state;
};

/// Auto-grasp: from the pregrasp DOFs, every DOF with a closing direction moves in steps of
/// 0.01 rad (0.5 mm for prismatic joints) until a link it moves touches the object (one of
/// its distance-grid samples comes within 1 mm, or the evaluator's clearance if smaller) or
/// the table, or the DOF reaches its limit; the others go on. A compliant DOF stops only the
/// joints that move a touching link and closes on with the rest (the Barrett's break-away:
/// a blocked proximal link, the distal joint closes on). Contacts: per touching link, the sample nearest the object in each patch
/// that touches, projected on the surface, with the surface normal from the distance grid.
ClosedGrasp close_hand(const Evaluator& evaluator, const Eigen::Isometry3d& X_OB, const Eigen::VectorXd& pregrasp_dofs);

/// The hand's approach direction (z of its approach frame A) in O for a base pose.
Eigen::Vector3d approach_direction_O(const HandModel& hand, const Eigen::Isometry3d& X_OB);

/// A pregrasp backed off from a planned pose, from which the grasp is executed (approach,
/// then close): what a robot is sent to first. Tolerates a model that is wrong by a few
/// millimetres: the hand starts clear of it and moves in until it touches.
struct Standoff {
  Eigen::Isometry3d X_OB = Eigen::Isometry3d::Identity();
  Eigen::VectorXd dofs;
  Eigen::Vector3d approach_O = Eigen::Vector3d::UnitZ();  ///< unit direction of the guarded approach, in O
  double distance_m = 0;  ///< how far it was backed off (against approach_O)
  bool clear = false;     ///< no link within the requested clearance of the object or the table
};
/// Backs the hand off by `distance_m` against its approach direction (its downward part
/// dropped: never towards the table) and, if a link is still within `clearance_m` of the
/// object (or the evaluator's clearance of the table; distance grid), opens the closing DOFs
/// by 0.15, 0.3 and 0.5 rad; then the same at half the distance and at none. The first clear
/// pose is returned; if none is, the planned pose itself (clear = false).
Standoff make_standoff(const Evaluator& evaluator, const Eigen::Isometry3d& X_OB, const Eigen::VectorXd& dofs,
                       double distance_m, double clearance_m);

/// Executes a grasp from a standoff: a guarded move along `direction_O` in 1 mm steps, up
/// to `max_approach_m`, that stops before the first step on which any link would touch the
/// object or the table (as close_hand's touch); then close_hand from there. With
/// `max_approach_m` 0 it is close_hand where the hand is.
ClosedGrasp execute_grasp(const Evaluator& evaluator, const Eigen::Isometry3d& X_OB, const Eigen::VectorXd& dofs,
                          const Eigen::Vector3d& direction_O, double max_approach_m);

}  // namespace graspga
