#pragma once
/// @file
/// The planning problem, built in one place from a hand, an object and the problem's
/// parameters: it owns the hand, the object geometry (points, mesh and grids in O), the
/// search space, the evaluator and the one FCL checker (the object's BVH, built once). The
/// evaluator and the checker refer to the other members, so a GraspProblem is neither
/// copied nor moved; build it in place (or behind a pointer) and keep it while planning.
#include <memory>

#include "graspga/planner/hand/hand_model.hpp"
#include "graspga/planner/problem/problem_params.hpp"
#include "graspga/planner/problem/collision_checker.hpp"
#include "graspga/planner/problem/evaluator.hpp"
#include "graspga/planner/problem/object_geometry.hpp"
#include "graspga/planner/problem/search_space.hpp"

namespace graspga {

class GraspProblem {
 public:
  /// @param object the object in its frame O (table plane z = 0).
  GraspProblem(HandModel hand, ObjectGeometry object, const ProblemParams& params);
  /// The object model as perceived (ObjectModel, camera frame C with X_CO) made into O; its
  /// grids built on `setup_threads` workers (0: all cores; the problem does not depend on it).
  GraspProblem(HandModel hand, const ObjectModel& model, const ProblemParams& params, int setup_threads = 0);
  GraspProblem(const GraspProblem&) = delete;
  GraspProblem& operator=(const GraspProblem&) = delete;

  const HandModel& hand() const { return hand_; }
  const ObjectGeometry& object() const { return object_; }
  const SearchSpace& space() const { return space_; }
  const Evaluator& evaluator() const { return evaluator_; }
  /// FCL against the object mesh and the table z = 0 of O.
  const CollisionChecker& collision_checker() const { return fcl_; }
  const ProblemParams& params() const { return params_; }

 private:
  ProblemParams params_;
  HandModel hand_;
  ObjectGeometry object_;
  SearchSpace space_;
  Evaluator evaluator_;
  CollisionChecker fcl_;
};

/// The search space a problem uses for a hand and an object of this extent.
/// Without a table the hand may also come from below (z < 0 of O).
SearchSpace make_search_space(SpaceKind kind, const HandModel& hand, const Eigen::Vector3d& extent_O_m,
                              bool has_table = true);

}  // namespace graspga
