#pragma once
/// @file
/// From an optimiser's candidates to reportable pregrasps: each one re-evaluated (per-contact
/// terms, DOFs, joint values, the hand's pose) and checked exactly with FCL. Only candidates
/// FCL finds collision-free are reported.
#include <Eigen/Geometry>
#include <limits>
#include <string>
#include <vector>

#include "graspga/planner/problem/evaluator.hpp"
#include "graspga/planner/search/optimizer.hpp"

namespace graspga {

struct Pregrasp {
  std::vector<double> genes;                               ///< in the search space's units (mm, rad)
  Eigen::Isometry3d X_OB = Eigen::Isometry3d::Identity();  ///< hand base in the object frame, metres
  Eigen::VectorXd amplitudes, dofs, joints;
  double q_mm = 0;                          ///< the paper's Q (mean over contacts)
  std::vector<double> contact_delta_mm;     ///< per virtual contact
  std::vector<double> contact_distance_mm;  ///< distance part of each delta
};

struct PregraspSelection {
  std::vector<Pregrasp> pregrasps;  ///< collision-free (FCL), best Q first, at most top_k
  std::size_t candidates = 0;       ///< candidates examined
  std::size_t rejected_by_fcl = 0;  ///< candidates the grid passed and FCL did not
  std::size_t rejected_by_q = 0;    ///< collision-free but with Q above the limit
};

class CollisionChecker;

/// Why a candidate is not a pregrasp (PregraspCheck::kOk: it is).
enum class PregraspCheck { kOk, kCollides, kQTooHigh, kFcl };

/// Evaluates `genes` in `ws` and, when the grid and FCL (`fcl`, built on the evaluator's
/// object mesh) find it collision-free and its Q is at most `max_q_mm`, fills `out`.
PregraspCheck make_pregrasp(const Evaluator& evaluator, const CollisionChecker& fcl, EvalWorkspace& ws,
                            const std::vector<double>& genes, double max_q_mm, Pregrasp& out);

/// Re-evaluates and FCL-checks `candidates` (e.g. OptimizerResult::best_list, plus the best)
/// with `fcl`, built on the evaluator's object mesh.
/// Candidates with Q above `max_q_mm` are not pregrasps of this object (the hand is not at it).
/// They are examined best fitness first, or in the given order with `sort_by_fitness` false.
PregraspSelection select_pregrasps(const Evaluator& evaluator, const CollisionChecker& fcl,
                                   const std::vector<Candidate>& candidates, std::size_t top_k,
                                   double max_q_mm = std::numeric_limits<double>::infinity(),
                                   bool sort_by_fitness = true);

}  // namespace graspga
