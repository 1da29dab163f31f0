#pragma once
/// @file
/// The planner on a prepared problem, shared by `graspga plan`, `graspga evaluate`, the
/// benchmarks and the experiments: search -> FCL-verified distinct pregrasps -> each
/// executed (standoff, guarded approach, closing) and scored (wrench space) -> ranked ->
/// the best refined on the model -> a status that says what was found and, where nothing
/// was or the best is weak, why and what may help.
#include <string>
#include <vector>

#include "graspga/planner/grasp/execution.hpp"
#include "graspga/planner/grasp/pregrasp.hpp"
#include "graspga/planner/plan/params.hpp"
#include "graspga/planner/problem/grasp_problem.hpp"

namespace graspga {

struct PlannedGrasp {
  Pregrasp pregrasp;          ///< where the search left the hand (its Q is the search's)
  Standoff start;             ///< where the robot goes first; the grasp is executed from here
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
  int refined_steps = 0;               ///< accepted steps of the refinement and the escalation
  bool holds() const { return closed_collision_free && quality.force_closure; }
};

enum class PlanStatus {
  kNoPregrasp,  ///< no collision-free pregrasp (PlanResult::diagnosis says why)
  kRankedByQ,   ///< grasps found and ranked by Q; whether they hold was not the criterion
  kNoneHold,    ///< grasps found, none holds on the model (the nearest found)
  kWeak,        ///< the best holds on the model with an epsilon below EscalationParams::below
  kHolds,       ///< the best holds on the model
};
const char* to_string(PlanStatus s);

struct PlanResult {
  PlanStatus status = PlanStatus::kNoPregrasp;
  OptimizerResult search;
  PregraspSelection selection;       ///< counts of the verification
  std::vector<PlannedGrasp> grasps;  ///< ranked, at most SelectionParams::top
  bool escalated = false;            ///< EscalationParams::below triggered the escalation
  int escalation_steps = 0;          ///< steps each escalated climb took (fewer than asked: its aim reached)
  int threads = 1;                   ///< the threads used
  /// kNoPregrasp: the likely reasons, each with what may help.
  std::vector<std::string> diagnosis;
  /// kNoneHold, kWeak: one line each, with what may help.
  std::vector<std::string> warnings;
  double search_ms = 0, finish_ms = 0;
};

/// Plans grasps of the problem's object. The same params (seed included) give the same
/// result for any thread count. `params.problem` must be what `problem` was built with.
/// @throws Error(kUsage) for params out of range; std::invalid_argument when params.problem
/// is not the problem's.
PlanResult plan(const GraspProblem& problem, const PlannerParams& params, const ProgressCallback& progress = {});

}  // namespace graspga
