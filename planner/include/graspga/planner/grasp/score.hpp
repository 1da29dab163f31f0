#pragma once
/// @file
/// Scoring one given grasp (from a data set, another planner, a teleoperated hand or the
/// simulator): its pregrasp quality Q with every virtual contact's terms, whether the hand
/// collides (FCL, exact) and with what, and the grasp it closes into with its wrench space.
/// Object frame O, metres and radians; Q in millimetres.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "graspga/planner/grasp/execution.hpp"
#include "graspga/planner/grasp/wrench_quality.hpp"
#include "graspga/planner/problem/collision_checker.hpp"
#include "graspga/planner/problem/grasp_problem.hpp"

namespace graspga {

struct ContactScore {
  std::string link;
  Eigen::Vector3d p_O = Eigen::Vector3d::Zero();        ///< the virtual contact
  Eigen::Vector3d nearest_O = Eigen::Vector3d::Zero();  ///< the object's point nearest to it
  double distance_mm = 0;
  double angle_deg = 0;  ///< between the contact's normal and the direction to that point
  double delta_mm = 0;   ///< distance + 50 (1 - cos angle): its term of Q
};

struct GraspScore {
  double q_mm = 0;            ///< mean of the contacts' delta_mm (the paper's Q)
  bool q_to_surface = false;  ///< nearest points on the mesh surface (exact) or among the points
  std::vector<ContactScore> contacts;
  CollisionReport collision;       ///< FCL at the given pose: object, table (when there is one), self
  double grid_penetration_mm = 0;  ///< the planner's grid test at its clearance (steers the search)
  ClosedGrasp closed;              ///< auto-grasp from the given DOFs, where the hand is
  CollisionReport closed_collision;
  WrenchQuality quality;  ///< of the closed grasp
};

/// Scores the hand at base pose `X_OB` with DOF values `dofs` (clamped to their limits) on
/// `problem`'s object. Q's nearest points are exact closest points on the mesh (brute force)
/// when the problem measures Q to the surface, else the nearest of the object's points.
/// @throws Error(kUsage) when `dofs` has the wrong size.
GraspScore score_grasp(const GraspProblem& problem, const Eigen::Isometry3d& X_OB, const Eigen::VectorXd& dofs,
                       const WrenchQualityParams& wrench = {});

}  // namespace graspga
