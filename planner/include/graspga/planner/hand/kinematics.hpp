#pragma once
/// @file
/// Forward kinematics and the eigengrasp map, Pinocchio-style: free functions on
/// (const HandModel&, HandState&, ...). A HandState is allocated once per thread by
/// make_state(); the functions below never allocate.
#include <Eigen/Geometry>
#include <vector>

#include "graspga/planner/hand/hand_model.hpp"

namespace graspga {

/// Per-thread workspace. Frames: O is whatever frame the base pose is given in (the object
/// frame in the planner).
struct HandState {
  Eigen::VectorXd dofs;                      ///< DOF values (rad or m), clamped to the DOF limits
  Eigen::VectorXd joints;                    ///< joint values, clamped to the URDF limits
  std::vector<Eigen::Isometry3d> X_OL;       ///< pose of each link
  std::vector<Eigen::Vector3d> contact_p_O;  ///< virtual contact positions
  std::vector<Eigen::Vector3d> contact_n_O;  ///< virtual contact outward normals
};

HandState make_state(const HandModel& hand);

/// DOFs from eigengrasp amplitudes: origin + E^T a, each clamped to its DOF limits.
/// `amplitudes` has eigengrasp_count() entries; `dofs` is resized once if needed.
void eigengrasps_to_dofs(const HandModel& hand, const Eigen::Ref<const Eigen::VectorXd>& amplitudes,
                         Eigen::VectorXd& dofs);

/// The amplitudes whose DOFs are nearest to `dofs` in the least-squares sense (before
/// clamping). Allocates: not for the hot path.
Eigen::VectorXd dofs_to_eigengrasps(const HandModel& hand, const Eigen::VectorXd& dofs);

/// Joint values from DOF values (ratio * dof + offset, clamped to the joint limits).
void dofs_to_joints(const HandModel& hand, const Eigen::VectorXd& dofs, Eigen::VectorXd& joints);

/// The lowest z of a collision shape posed at X_OS (exact for boxes, cylinders and spheres):
/// the table test (z <= 0 in O) needs no samples.
double shape_lowest_z(const CollisionShape& shape, const Eigen::Isometry3d& X_OS);

/// Link poses and virtual contacts for base pose X_OB and `dofs` (clamped first).
/// @pre state from make_state(hand); dofs.size() == hand.dof_count().
void forward_kinematics(const HandModel& hand, const Eigen::Isometry3d& X_OB, const Eigen::VectorXd& dofs,
                        HandState& state);

/// Link poses and virtual contacts from joint values (one per joint, within the URDF
/// limits), for hand states that DOFs cannot express: a compliant DOF whose joints stopped
/// apart (Dof::compliant). state.dofs is left as it is.
void forward_kinematics_joints(const HandModel& hand, const Eigen::Isometry3d& X_OB, const Eigen::VectorXd& joints,
                               HandState& state);

/// What a change of some joints moves: those joints and every joint below them (parents
/// first), and the virtual contacts on the links they carry.
struct KinematicSubtree {
  std::vector<int> joints;
  std::vector<int> contacts;
};
KinematicSubtree kinematic_subtree(const HandModel& hand, const std::vector<int>& changed_joints);

/// forward_kinematics_joints for a state in which only joints of `subtree` differ from
/// `state.joints`: recomputes just their links and contacts (the rest of the hand, and the
/// base pose, stay as they are). The same poses as the full pass, to the bit.
void forward_kinematics_subtree(const HandModel& hand, const KinematicSubtree& subtree, const Eigen::VectorXd& joints,
                                HandState& state);

/// Largest distance between two virtual contacts with the hand open (closing DOFs at their
/// opening limit): how wide an object the hand can take, metres.
double open_aperture_m(const HandModel& hand);

}  // namespace graspga
