#pragma once
/// @file
/// Executing a pregrasp as a robot would: closing the hand (auto-grasp), the standoff it
/// starts from, and the guarded approach before closing. Object frame O, metres.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "graspga/planner/grasp/wrench_quality.hpp"
#include "graspga/planner/problem/evaluator.hpp"

namespace graspga {

struct ClosedGrasp {
  Eigen::Isometry3d X_OB = Eigen::Isometry3d::Identity();  ///< hand base after the approach
  double approach_m = 0;  ///< distance travelled along the approach direction before closing
  Eigen::VectorXd dofs;   ///< after closing (where each DOF's drive stopped)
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
/// a blocked proximal link, the distal joint closes on). Contacts: per touching link, the sample nearest the object in
/// each patch that touches, projected on the surface, with the surface normal from the distance grid.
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
  double distance_m = 0;                                  ///< how far it was backed off (against approach_O)
  bool clear = false;  ///< no link within the requested clearance of the object or the table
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
