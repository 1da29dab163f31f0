#pragma once
/// @file
/// One evaluation of a candidate pregrasp: genes -> base pose -> DOFs -> forward kinematics
/// -> virtual contacts -> the quality Q of the paper's eq. 1 -> collision with the object
/// and the table. The problem data (hand, object geometry, search space) are shared
/// read-only; an EvalWorkspace per thread holds everything that changes. No allocation in
/// evaluate().
#include <memory>
#include <vector>

#include "graspga/planner/hand/hand_model.hpp"
#include "graspga/planner/hand/kinematics.hpp"
#include "graspga/planner/problem/object_geometry.hpp"
#include "graspga/planner/problem/potential_quality.hpp"
#include "graspga/planner/problem/search_space.hpp"

namespace graspga {

/// The least clearance that absorbs the distance grid's error (about 1 mm): the evaluator's
/// default and the paper preset's. The planner's default (ProblemParams::clearance_m, 3 mm)
/// adds a margin for the model's error. The grid tests link surface samples, so a pose can
/// still slip through between samples: on random poses FCL rejects about 1 in 200 that the
/// grid passes at 1 mm and 1 in 2400 at 3 mm (tests/planner/test_evaluator.cpp). FCL checks
/// every pregrasp that is reported.
constexpr double kGridClearanceM = 0.001;

struct QualityParams {
  /// The paper's eq. 1 weighs the alignment term 1 - cos by 50 mm.
  double alignment_weight_mm = 50.0;
  /// Links must keep this clearance from the object and the table: a link sample (or, for
  /// the table, a shape's lowest point) closer than this counts as a collision.
  double collision_clearance_m = kGridClearanceM;
  /// Coulomb coefficient of the potential wrench space (Evaluation::potential_epsilon).
  double potential_friction = kDefaultFriction;
  /// Where Q's nearest points come from: the object's mesh surface (its closest-point field;
  /// the simulator's energy) when the object has one, else its points (cloud-to-hand
  /// distances, the design's original Q).
  bool to_surface = true;
  /// With to_surface: exact closest points by brute force over the mesh
  /// (closest_point_on_mesh; graspga score: one grasp, not a search).
  bool exact = false;
};

/// What an evaluation computes beyond Q and collision; each costs nothing when off.
struct EvalExtras {
  bool imbalance = false;  ///< Evaluation::imbalance
  bool potential = false;  ///< Evaluation::potential_epsilon (skipped when the hand collides)
};

/// Per-thread state of the evaluator.
struct EvalWorkspace {
  HandState hand;
  Eigen::VectorXd amplitudes, dofs;
  std::vector<double> delta_mm;             ///< per-contact terms of the last evaluation
  std::vector<Eigen::Vector3d> nearest_O;   ///< per-contact nearest object point (O, metres)
  std::vector<PotentialContact> potential;  ///< the near, facing contacts of the last evaluation
  int potential_count = 0;
};

struct Evaluation {
  double q_mm = 0;  ///< mean over contacts of delta_i (mm), the paper's Q
  /// How one-sided the near, facing contacts are, in [0, 2]: |sum w f| / sum w (forces along
  /// the contacts' normals) plus the same for their torques about the object's centre divided
  /// by its radius; w_i = max(0, cos_i) exp(-d_i / 10 mm). 0 when they balance (necessary for
  /// frictionless force closure), large when all push the same way. 2 when no contact is near.
  double imbalance = 2;
  /// The approximate signed L1 epsilon (PotentialWrenchSpace) of the virtual contacts as
  /// potential contacts at their nearest object points, pushing along the contact-to-object
  /// direction, weighted w_i = max(0, cos_i) exp(-d_i / 10 mm) (those under 0.05 left out):
  /// > 0 when closing the hand where it is would likely enclose the object's wrenches. -1 when
  /// not computed or no contact is near.
  double potential_epsilon = -1;
  bool collides = false;  ///< grid test: a link inside the object or below the table
  bool table_collision = false;
  double penetration_mm = 0;  ///< deepest incursion of a link sample into the clearance (mm)
  int colliding_links = 0;
};

/// Keeps references to `hand`, `object` and `space`: they must outlive the evaluator (a
/// GraspProblem owns all four together).
class Evaluator {
 public:
  Evaluator(const HandModel& hand, const ObjectGeometry& object, const SearchSpace& space, QualityParams params = {});
  EvalWorkspace make_workspace() const;
  /// @param genes dimension() values in the search space's units.
  /// @param extras what to compute beyond Q and collision (the other fields keep their defaults).
  Evaluation evaluate(const double* genes, EvalWorkspace& ws, EvalExtras extras = {}) const;
  /// Q only, at a given base pose and DOFs (for tests and analysis).
  double quality(const Eigen::Isometry3d& X_OB, const Eigen::VectorXd& dofs, EvalWorkspace& ws) const;
  /// Collision of the hand in its current workspace state (after evaluate/quality).
  Evaluation collision(EvalWorkspace& ws) const {
    return collision(ws, params_.collision_clearance_m, params_.collision_clearance_m);
  }
  /// The same with other clearances from the object and the table (metres).
  Evaluation collision(EvalWorkspace& ws, double object_clearance_m, double table_clearance_m) const;

  const HandModel& hand() const { return hand_; }
  const ObjectGeometry& object() const { return object_; }
  const SearchSpace& space() const { return space_; }
  const QualityParams& params() const { return params_; }
  /// True when Q measures to the mesh's surface (to_surface and a mesh), false: to the points.
  bool quality_to_surface() const { return params_.to_surface && !object_.surface.empty(); }

 private:
  double contact_quality(EvalWorkspace& ws, double* imbalance, bool potential) const;
  const HandModel& hand_;
  const ObjectGeometry& object_;
  const SearchSpace& space_;
  QualityParams params_;
  PotentialWrenchSpace potential_;
};

}  // namespace graspga
