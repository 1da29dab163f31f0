#pragma once
/// @file
/// The planning pipeline on a prepared problem, shared by `graspga plan` and `graspga
/// evaluate`: search -> FCL-verified distinct pregrasps -> each closed (auto-grasp) and
/// scored (wrench space) -> ranked.
#include <string>
#include <vector>

#include "graspga/planner/grasp_objective.hpp"
#include "graspga/planner/grasp_quality.hpp"
#include "graspga/planner/pregrasp.hpp"

namespace graspga {

/// The planner's defaults (`graspga plan`, `graspga evaluate`), chosen by measuring with
/// `graspga evaluate` which set-up most often yields grasps that hold on the true object
/// (docs/holding.md). PlanRequest{} carries the same defaults; PlanRequest::paper() is the
/// paper's planner.
namespace defaults {
constexpr double kClearanceM = 0.003;  ///< QualityParams::collision_clearance_m in the planner
constexpr const char* kSpace = "auto"; ///< SearchSpace::scaled_to_object
}  // namespace defaults

struct PlanRequest {
  /// The paper's planner: its Q minimised by one GA run, pregrasps ranked by Q and closed
  /// where the search left them (use it with SearchSpace::paper and a 1 mm clearance).
  static PlanRequest paper() {
    PlanRequest r;
    r.objective.kind = ObjectiveKind::kQ;
    r.rank_by_epsilon = false;
    r.epsilon_candidates = 20;
    r.standoff_m = 0;
    r.restarts = 1;
    r.refine_candidates = 0;
    r.refine_steps = 0;
    r.escalate_below = 0;
    return r;
  }
  std::string planner = "ga";
  GaParams ga;
  Termination stop;
  std::uint64_t seed = 1;
  int threads = 1;
  ObjectiveParams objective{ObjectiveKind::kClosure};
  std::size_t top = 5;
  double max_q_mm = 100.0;
  /// Rank by the closed grasp's epsilon (then Q) instead of Q; up to `epsilon_candidates`
  /// distinct candidates (the search keeps as many in its best list) are closed and scored.
  bool rank_by_epsilon = true;
  std::size_t epsilon_candidates = 40;
  WrenchQualityParams wrench;
  /// Execution of each pregrasp: 0 closes the hand where the search left it (the paper's
  /// auto-grasp); > 0 backs it off by this much along its approach direction (make_standoff,
  /// keeping `standoff_clearance_m` from the model) and executes the grasp from there (a
  /// guarded approach of up to standoff + `approach_extra_m`, then closing).
  double standoff_m = 0.02;
  double standoff_clearance_m = 0.005;
  double approach_extra_m = 0.03;
  /// Independent runs of the optimiser that share the budget (each gets 1/restarts of the
  /// evaluations, generations and seconds; run k > 0 is seeded from seed and k); their best
  /// lists are pooled. More runs: more distinct grasp families among the candidates.
  int restarts = 4;
  /// With epsilon ranking: the best `robust_candidates` grasps that hold on the model are
  /// executed again from starts shifted by +-`robust_shift_m` across the approach direction
  /// (4 trials; a stand-in for a model that is off by that much), and those that hold in more
  /// trials rank first. 0: off.
  double robust_shift_m = 0;
  /// With epsilon ranking: the best `refine_candidates` executed grasps (after the first
  /// ranking) are refined by a hill climb of `refine_steps` steps each: the genes perturbed
  /// (normal, `refine_sigma` x each gene's range), the pregrasp FCL-checked and executed like
  /// the others, kept when it comes closer to holding on the model (holds, then a clear
  /// start, then epsilon, or for grasps that do not hold yet their closure bound,
  /// PlannedGrasp::closure_bound). 0: off.
  std::size_t refine_candidates = 8;
  int refine_steps = 20;
  double refine_sigma = 0.01;
  /// With epsilon ranking: when after the refinement the best grasp does not hold on the
  /// model, or holds with an epsilon below `escalate_below`, the planner tries harder: the
  /// best `escalate_candidates` grasps each climb `escalate_steps` more steps (those already
  /// refined go on from where they were). A weak grasp on the model rarely holds on the real
  /// object (docs/holding.md); this costs time only where it is needed. 0: off.
  double escalate_below = 0.05;
  std::size_t escalate_candidates = 40;
  int escalate_steps = 80;
  std::size_t robust_candidates = 10;
  ProgressCallback progress;
};

struct PlannedGrasp {
  Pregrasp pregrasp;  ///< where the search left the hand (its Q is the search's)
  Standoff start;     ///< where the robot goes first; the grasp is executed from here
  double approach_max_m = 0;  ///< the guarded approach's longest travel from `start`
  ClosedGrasp closed;
  WrenchQuality quality;
  /// epsilon_upper_bound of the closed grasp's contacts: at least quality.epsilon; at most 0
  /// proves the grasp is not in force closure (then it is minus a lower bound of the origin's
  /// distance to the wrench hull). The hull (qhull, milliseconds) is built only where it can
  /// matter and for the grasps reported; wrench_hull says whether `quality` came from it.
  /// -1 without contacts.
  double closure_bound = -1;
  bool wrench_hull = false;
  bool closed_collision_free = false;  ///< FCL, the closed hand against the object and the table
  int robust_trials = 0, robust_holds = 0;  ///< shifted executions tried / in force closure
  int refined_steps = 0;  ///< accepted steps of the refinement (PlanRequest::refine_steps) and the escalation
  bool holds() const { return closed_collision_free && quality.force_closure; }
};

struct PlanOutcome {
  OptimizerResult search;
  PregraspSelection selection;      ///< counts of the verification
  std::vector<PlannedGrasp> grasps; ///< ranked, at most `top`
  bool escalated = false;           ///< PlanRequest::escalate_below triggered the escalation
  double search_ms = 0, finish_ms = 0;
};

PlanOutcome plan_grasps(const Evaluator& evaluator, const PlanRequest& request);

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

/// @param true_mesh_O the true object mesh in the model's object frame O;
/// @param true_table_O the true table plane in O (n . p + d = 0, n up).
/// X_TO: a frame T in which the plane n . p + d = 0 given in O (n up) is z = 0, with T's z
/// along n (the checkers' and the closing's convention for the table).
Eigen::Isometry3d table_frame(const Eigen::Vector4d& plane_O);

/// The grasp is executed on the truth as planned: from `grasp.start` (collision-checked), a
/// guarded approach of up to `grasp.approach_max_m`, then closing.
GroundTruthVerdict judge_on_ground_truth(const HandModel& hand, const SearchSpace& space, const PlannedGrasp& grasp,
                                         const TriangleMesh& true_mesh_O, const Eigen::Vector4d& true_table_O,
                                         const WrenchQualityParams& wrench);

}  // namespace graspga
