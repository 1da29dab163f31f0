#pragma once
/// @file
/// One evaluation of a candidate pregrasp: genes -> base pose -> DOFs -> forward kinematics
/// -> virtual contacts -> the quality Q of the paper's eq. 1 -> collision with the object
/// and the table. The problem data (hand, object geometry, search space) are shared
/// read-only; an EvalWorkspace per thread holds everything that changes. No allocation in
/// evaluate().
#include <memory>
#include <vector>

#include "graspga/planner/hand_model.hpp"
#include "graspga/planner/kinematics.hpp"
#include "graspga/planner/object_fields.hpp"
#include "graspga/planner/potential_quality.hpp"
#include "graspga/planner/search_space.hpp"
#include "graspga/reconstruction/object_model.hpp"

namespace graspga {

struct ObjectGeometryParams {
  float closest_point_cell_m = 0.003f;
  float closest_point_margin_m = 0.12f;
  float sdf_cell_m = 0.003f;
  float sdf_margin_m = 0.03f;
  /// The collision grid grows by this much where the nearest model point was inferred by the
  /// completion rather than seen (the hidden side, wrong by up to about a centimetre): the
  /// search keeps the hand that much further from it, and the guarded approach of an executed
  /// grasp closes the gap on the real object. 0: the model as it is.
  float hidden_margin_m = 0.0f;
};

/// The object in its frame O (table plane z = 0), with the grids built from it. Inferred
/// (completed) points and the whole mesh count: they are obstacles too.
struct ObjectGeometry {
  std::vector<Eigen::Vector3f> points_O;
  TriangleMesh mesh_O;
  ClosestPointGrid closest;
  SignedDistanceGrid sdf;
  Eigen::Vector3d extent_O_m{0, 0, 0};
  double radius_m = 0;
  Eigen::Vector3d centre_O{0, 0, 0};  ///< centroid of the points
};

ObjectGeometry make_object_geometry(const ObjectModel& model, const ObjectGeometryParams& params = {});
/// For synthetic tests: points and mesh already in O.
ObjectGeometry make_object_geometry(const std::vector<Eigen::Vector3f>& points_O, const TriangleMesh& mesh_O,
                                    const ObjectGeometryParams& params = {});

struct QualityParams {
  /// The paper's eq. 1 weighs the alignment term 1 - cos by 50 mm.
  double alignment_weight_mm = 50.0;
  /// Links must keep this clearance from the object and the table: a link sample (or, for
  /// the table, a shape's lowest point) closer than this counts as a collision. It absorbs
  /// the distance grid's error (about 1 mm), so that what the grid passes, FCL passes too.
  double collision_clearance_m = 0.001;
  /// Coulomb coefficient of the potential wrench space (Evaluation::potential_epsilon).
  double potential_friction = 1.0;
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
  std::vector<double> delta_mm;         ///< per-contact terms of the last evaluation
  std::vector<int> nearest_point;       ///< per-contact nearest object point index
  std::vector<PotentialContact> potential;  ///< the near, facing contacts of the last evaluation
  int potential_count = 0;
};

struct Evaluation {
  double q_mm = 0;                 ///< mean over contacts of delta_i (mm), the paper's Q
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
  bool collides = false;           ///< grid test: a link inside the object or below the table
  bool table_collision = false;
  double penetration_mm = 0;       ///< deepest incursion of a link sample into the clearance (mm)
  int colliding_links = 0;
};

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

 private:
  double contact_quality(EvalWorkspace& ws, double* imbalance, bool potential) const;
  const HandModel& hand_;
  const ObjectGeometry& object_;
  const SearchSpace& space_;
  QualityParams params_;
  PotentialWrenchSpace potential_;
};

}  // namespace graspga
