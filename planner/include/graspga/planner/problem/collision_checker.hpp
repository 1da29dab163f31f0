#pragma once
/// @file
/// Exact collision checks with FCL: hand link primitives against the object mesh (a BVH built
/// once) and the table half-space z <= 0 in O (each shape's lowest point, FCL's own test
/// for a half-space), and link against link for self-collision.
/// FCL types stay in the .cpp. The evaluator's grid test steers the search; this check is
/// the authority for anything reported as collision-free.
#include <memory>
#include <string>
#include <vector>

#include "graspga/planner/hand/hand_model.hpp"
#include "graspga/planner/hand/kinematics.hpp"
#include "graspga/core/mesh.hpp"

namespace graspga {

struct CollisionReport {
  bool object = false;             ///< some link intersects the object mesh
  bool table = false;              ///< some link reaches below the table plane
  bool self = false;               ///< two non-adjacent links intersect
  std::vector<std::string> links;  ///< links in collision (with the object or table)
  std::vector<std::pair<std::string, std::string>> self_pairs;
  bool any() const { return object || table || self; }
};

class CollisionChecker {
 public:
  /// `object_O` may be empty (no object: table and self only). The checker keeps a pointer
  /// to `hand` (it must outlive the checker) and its own copy of the object (a BVH).
  CollisionChecker(const HandModel& hand, const TriangleMesh& object_O, bool with_table = true);
  ~CollisionChecker();
  CollisionChecker(CollisionChecker&&) noexcept;
  CollisionChecker& operator=(CollisionChecker&&) noexcept;

  /// Checks the hand posed in `state` (link poses in O). Thread-safe: the shared BVH is
  /// read-only and per-call objects are local.
  CollisionReport check(const HandState& state, bool self_collision = false) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspga
