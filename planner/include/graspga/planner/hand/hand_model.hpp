#pragma once
/// @file
/// The immutable model of a hand, loaded from a URDF (links, joints, limits, collision
/// primitives) and a graspga sidecar YAML (DOFs and their couplings, eigengrasps, approach
/// direction, virtual contacts). Shared read-only by all threads; per-thread data lives in
/// HandState (kinematics.hpp). Units: metres and radians. Frames: B is the hand's base link,
/// L a link frame.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "graspga/core/mesh.hpp"

namespace graspga {

enum class ShapeType { kBox, kCylinder, kSphere, kMesh };

/// A collision shape in its link's frame. Box: `size` = full side lengths; cylinder:
/// (radius, length, 0) along its local z; sphere: (radius, 0, 0); mesh: `mesh` in the shape's
/// frame S, metres (the URDF's scale applied), `size` its box's side lengths.
struct CollisionShape {
  ShapeType type = ShapeType::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
  std::shared_ptr<const TriangleMesh> mesh;  ///< kMesh only; shared by copies of the hand
};

/// A group of neighbouring collision samples with a bounding sphere: the collision test
/// skips the whole patch when the sphere is clear of the object.
struct SamplePatch {
  Eigen::Vector3f center_L = Eigen::Vector3f::Zero();
  float radius = 0;
  int begin = 0, end = 0;  ///< range in Link::samples_L
};

struct Link {
  std::string name;
  int parent_joint = -1;  ///< -1 for the base link
  std::vector<CollisionShape> shapes;
  /// Points on the shapes' surfaces (and their centres), in L, for the grid collision test,
  /// ordered by patch.
  std::vector<Eigen::Vector3f> samples_L;
  std::vector<SamplePatch> patches;
  Eigen::Vector3f bound_center_L = Eigen::Vector3f::Zero();  ///< a sphere holding every shape
  float bound_radius = 0;
};

enum class JointType { kRevolute, kPrismatic, kFixed };

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1, child_link = -1;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< joint frame in the parent link
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();         ///< unit, in the joint frame
  double lower = 0, upper = 0;                             ///< rad or m
};

/// joint value = ratio * dof + offset.
struct DofCoupling {
  int joint = -1;
  double ratio = 1, offset = 0;
};

struct Dof {
  std::string name;
  double lower = 0, upper = 0;
  /// Auto-grasp: +1 closes towards the upper limit, -1 towards the lower, 0 stays.
  int close = 0;
  /// Auto-grasp with several coupled joints: when a link touches, only the joints that move
  /// it stop and the DOF's other joints go on closing (the Barrett's break-away clutch: a
  /// blocked proximal link lets its distal joint close on; a parallel gripper's fingers each
  /// stop at their own contact). false: the whole DOF stops at the first touch.
  bool compliant = false;
  std::vector<DofCoupling> couplings;
};

/// A point where the hand wants to touch the object, with the outward normal, in link L.
struct VirtualContact {
  int link = -1;
  Eigen::Vector3d p_L = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_L = Eigen::Vector3d::UnitZ();
};

class HandModel {
 public:
  std::string name;
  std::string notes;
  std::string urdf_path, sidecar_path;
  std::vector<Link> links;    ///< links[0] is the base; parents come before children
  std::vector<Joint> joints;  ///< in the same topological order
  std::vector<Dof> dofs;
  Eigen::VectorXd eg_origin;           ///< DOF values at zero amplitudes
  Eigen::MatrixXd eg_vectors;          ///< one eigengrasp per row (rows = eigengrasps, cols = DOFs)
  Eigen::VectorXd eg_lower, eg_upper;  ///< amplitude limits
  std::vector<std::string> eg_names;
  /// The approach frame A in the base frame: origin at `approach.position`, z along the
  /// approach direction, y from `approach.up`.
  Eigen::Isometry3d X_BA = Eigen::Isometry3d::Identity();
  std::vector<VirtualContact> contacts;

  int dof_count() const { return static_cast<int>(dofs.size()); }
  int eigengrasp_count() const { return static_cast<int>(eg_vectors.rows()); }
  int link_index(const std::string& name) const;  ///< -1 when absent
  int joint_index(const std::string& name) const;
};

/// Loads a hand from its sidecar YAML (which names the URDF, relative to the sidecar).
/// @throws Error(kBadInput) naming the file and the problem: a missing link, a joint name
/// the URDF lacks, an unknown contact link, sizes that disagree, unsupported geometry.
HandModel load_hand(const std::string& sidecar_path);

/// Where hands are looked for: `GRASPGA_HAND_PATH` (colon-separated folders), then the
/// bundled `data/hands` (found next to the executable's build tree or the source tree).
std::vector<std::string> hand_search_path();

/// Resolves a hand given by name ("barrett") or by path to a sidecar YAML.
/// @throws Error(kUsage) listing the hands found when the name is unknown.
std::string find_hand(const std::string& name_or_path);

/// Every sidecar (*.yaml with `format: graspga.hand/1`) on the search path.
std::vector<std::string> list_hands();

}  // namespace graspga
