#pragma once
/// @file
/// A planned grasp judged on the ground truth of a generated scene: the pregrasp's start
/// collision-checked (FCL) against the true mesh and the true table, the grasp executed on
/// the true mesh as it was planned, and the closed grasp's wrench space there. The planner
/// knows nothing of this; only benchmarks use it.
#include <Eigen/Geometry>
#include <string>

#include "graspga/core/mesh.hpp"
#include "graspga/planner/plan/planner.hpp"

namespace graspga {

/// A planned grasp judged on the ground truth (for benchmarks on generated scenes): the
/// pregrasp collision-checked (FCL) against the true mesh and the true table, the hand closed
/// on the true mesh, and the closed grasp's wrench space there.
struct GroundTruthVerdict {
  bool pregrasp_collision_free = false;
  std::string pregrasp_collision;  ///< "object", "table", "object+table" or empty
  bool force_closure = false;
  double epsilon = 0;
  std::size_t contacts = 0;
  Eigen::VectorXd closed_joints;  ///< the hand closed on the truth (joint values; empty if not closed)
  Eigen::Isometry3d closed_X_OB = Eigen::Isometry3d::Identity();  ///< its base pose (after the approach), in O
  bool success() const { return pregrasp_collision_free && force_closure; }
};

/// X_TO: a frame T in which the plane n . p + d = 0 given in O (n up) is z = 0, with T's z
/// along n (the checkers' and the closing's convention for the table).
Eigen::Isometry3d table_frame(const Eigen::Vector4d& plane_O);

/// The grasp is executed on the truth as planned: from `grasp.start` (collision-checked), a
/// guarded approach of up to `grasp.approach_max_m`, then closing.
///
/// The truth is executed with `clearance_m` (default: the grid's 1 mm, kGridClearanceM),
/// not the plan's clearance (3 mm by default), on purpose: the plan's extra margin is for
/// the model's error, and the true mesh has none; what remains is the distance grid's own
/// error. A robot closing on the real object stops at contact, as the 1 mm touch does.
/// @param true_mesh_O the true object mesh in the model's object frame O;
/// @param true_table_O the true table plane in O (n . p + d = 0, n up).
GroundTruthVerdict judge_on_ground_truth(const HandModel& hand, const SearchSpace& space, const PlannedGrasp& grasp,
                                         const TriangleMesh& true_mesh_O, const Eigen::Vector4d& true_table_O,
                                         const WrenchQualityParams& wrench, double clearance_m = kGridClearanceM);

}  // namespace graspga
