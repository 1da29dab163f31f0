#pragma once
/// @file
/// The planner's parameters, one struct per stage, each the single source of its defaults
/// (chosen with `graspga evaluate`, docs/planner.md). `visit(v, params)` walks a struct's
/// fields with their names, units and meaning, by the protocol of graspga/core/params.hpp.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "graspga/core/error.hpp"
#include "graspga/core/params.hpp"
#include "graspga/planner/grasp/wrench_quality.hpp"
#include "graspga/planner/problem/problem_params.hpp"
#include "graspga/planner/search/grasp_objective.hpp"
#include "graspga/planner/search/optimizer.hpp"

namespace graspga {

enum class RankBy {
  kQ,        ///< the paper's pregrasp quality
  kEpsilon,  ///< the executed grasp's epsilon on the model (then Q)
};

template <>
const std::vector<std::pair<std::string, OptimizerKind>>& enum_names<OptimizerKind>();
template <>
const std::vector<std::pair<std::string, ObjectiveKind>>& enum_names<ObjectiveKind>();
template <>
const std::vector<std::pair<std::string, RankBy>>& enum_names<RankBy>();

/// The search: which optimiser minimises what, with what budget.
struct SearchParams {
  /// The default evaluation budget (about 1 s end to end; docs/cli.md).
  static constexpr std::int64_t kDefaultEvaluations = 100000;
  OptimizerKind optimizer = OptimizerKind::kGa;
  ObjectiveParams objective{ObjectiveKind::kClosure};
  GaParams ga;
  /// Budget: 0 evaluations and 0 generations mean kDefaultEvaluations.
  std::int64_t evaluations = 0;
  std::int64_t generations = 0;  ///< one generation = population + 2 evaluations
  double seconds = 0;            ///< makes results machine-dependent
  /// Independent runs of the optimiser that share the budget (each gets 1/restarts of the
  /// evaluations, generations and seconds; run k > 0 is seeded from seed and k); their best
  /// lists are pooled. More runs: more distinct grasp families among the candidates.
  int restarts = 4;
  std::uint64_t seed = 1;
  int threads = 0;  ///< threads of every stage (fusion, grids, search, execution); 0: all cores

  /// The budget as the optimisers take it (the default where none is set).
  Termination termination() const;
  /// The number of threads: `threads`, or the machine's cores for 0.
  int thread_count() const;
};

/// From the search's candidates to FCL-verified pregrasps.
struct SelectionParams {
  std::size_t top = 5;      ///< distinct grasps reported
  double max_q_mm = 100.0;  ///< no pregrasp whose Q exceeds this (the hand is not at the object)
  /// With epsilon ranking: distinct candidates executed and scored (the search keeps as
  /// many in its best list).
  std::size_t candidates = 40;
};

/// Executing each pregrasp: 0 standoff closes the hand where the search left it (the paper's
/// auto-grasp); > 0 backs it off by this much along its approach direction (make_standoff,
/// keeping `start_clearance_m` from the model) and executes the grasp from there (a guarded
/// approach of up to standoff + `approach_extra_m`, then closing).
struct ExecutionParams {
  double standoff_m = 0.02;
  double start_clearance_m = 0.005;
  double approach_extra_m = 0.03;
};

/// How the reported grasps are ordered, and the wrench space that scores them (its friction
/// is the problem's, ProblemParams::friction).
struct RankingParams {
  RankBy by = RankBy::kEpsilon;
  int cone_edges = WrenchQualityParams{}.cone_edges;
};

/// With epsilon ranking: the best `candidates` executed grasps (after the first ranking)
/// are refined by a hill climb of `steps` steps each: the genes perturbed (normal, `sigma` x
/// each gene's range), the pregrasp FCL-checked and executed like the others, kept when it
/// comes closer to holding on the model (holds, then a clear start, then epsilon, or for
/// grasps that do not hold yet their closure bound, PlannedGrasp::closure_bound). 0: off.
struct RefinementParams {
  std::size_t candidates = 8;
  int steps = 20;
  double sigma = 0.01;
};

/// With epsilon ranking: when after the refinement the best grasp does not hold on the
/// model, or holds with an epsilon below `below`, the planner tries harder: the best
/// `candidates` grasps each climb `steps` more steps (those already refined go on from
/// where they were). A weak grasp on the model rarely holds on the real object; this costs
/// time only where it is needed. 0: off.
struct EscalationParams {
  double below = 0.05;
  std::size_t candidates = 40;
  int steps = 80;
  /// > 0: the climbs go in rounds of this many steps and stop after the round in which the
  /// best grasp came to hold with an epsilon of at least `below` (the escalation's aim
  /// reached); each climb's random stream goes on across rounds, so the result does not
  /// depend on it except through that stop. 0 (the default): all `steps`, whatever the
  /// best. Off by default: 10 halves the slowest plans but holds in fewer fused scenes
  /// (docs/holding-results.md, "Stopping the escalation early").
  int check_every = 0;
  /// > 0: successive halving. The climbs go in rounds of this many steps; after each round
  /// only the better half (by how close each is to holding, then epsilon) climbs on, so the
  /// best few still take all `steps` while the hopeless ones stop early. 0: every climb takes
  /// all `steps`.
  int halve_every = 0;
};

/// Everything `plan` takes, by stage. PlannerParams{} is the default planner;
/// PlannerParams::paper() the paper's.
struct PlannerParams {
  ProblemParams problem;
  SearchParams search;
  SelectionParams selection;
  ExecutionParams execution;
  RankingParams ranking;
  RefinementParams refinement;
  EscalationParams escalation;

  /// The paper's planner as a whole: its Q minimised by one GA run in Table I's space with
  /// a 1 mm clearance, pregrasps closed where the search left them and ranked by Q; no
  /// refinement, no escalation.
  static PlannerParams paper();
  /// The wrench space that scores the executed grasps: the problem's friction, the
  /// ranking's cone.
  WrenchQualityParams wrench() const { return {problem.friction, ranking.cone_edges}; }
  /// @throws Error(kUsage) naming the parameter for a value out of its range.
  void validate() const;
};

// ---- the fields, with their names (the CLI's long option names) and meaning ----

template <class V>
void visit(V& v, SearchParams& p) {
  v.choice("planner", p.optimizer, "optimiser: ga (the paper's), random, sa (simulated annealing)");
  v.choice("objective", p.objective.kind,
           "what the search minimises: q (the paper's Q), opposition (Q + a penalty on "
           "one-sided contacts) or closure (Q - a reward for near contacts whose potential wrench space holds the "
           "object); docs/planner.md");
  v.value("closure-weight", p.objective.closure_weight_mm,
          "objective closure: mm of Q that one unit of potential "
          "epsilon is worth",
          0.0, 1e4);
  v.value("opposition-weight", p.objective.opposition_weight_mm, "objective opposition: mm of Q per unit of imbalance",
          0.0, 1e4);
  v.value("evaluations", p.evaluations,
          "evaluation budget (0 with no --generations: the default, " +
              std::to_string(SearchParams::kDefaultEvaluations) + "; at most 100 times the paper's 1M: the " +
              "convergence history grows with the budget)",
          std::int64_t{0}, std::int64_t{100'000'000});
  v.value("generations", p.generations, "generation budget (one generation = n + 2 evaluations; 0: not set)",
          std::int64_t{0}, std::int64_t{1'000'000});
  v.value("time-limit", p.seconds,
          "stop the search after this many seconds (0: none; makes results "
          "machine-dependent)",
          0.0, 1e7);
  v.value("restarts", p.restarts, "independent optimiser runs sharing the budget, their candidates pooled", 1, 64);
  v.value("seed", p.seed, "random seed: the same seed gives the same result for any --threads", std::uint64_t{0},
          ~std::uint64_t{0});
  v.value("threads", p.threads,
          "threads of every stage: the fusion, the grids, the search, the execution (0 = all cores)", 0, 1024);
  v.value("population", p.ga.population, "GA population n, even (the population holds n + 2)", 2, 1000000);
  v.value("pc", p.ga.p_crossover, "GA crossover probability", 0.0, 1.0);
  v.value("pm", p.ga.p_mutation, "GA mutation probability per gene", 0.0, 1.0);
}

template <class V>
void visit(V& v, SelectionParams& p) {
  v.value("top", p.top, "number of distinct grasps to report", std::size_t{1}, std::size_t{100});
  v.value("max-q", p.max_q_mm, "report no pregrasp whose Q exceeds this, mm (the hand is not at the object)", 0.0, 1e6);
  v.value("candidates", p.candidates, "with --rank-by epsilon: distinct candidates executed and scored", std::size_t{1},
          std::size_t{1000});
}

template <class V>
void visit(V& v, ExecutionParams& p) {
  v.length("standoff", p.standoff_m,
           "each pregrasp starts this far back along its approach direction and its grasp "
           "is executed from there (guarded approach, then closing), mm; 0: closed where the search left it (the "
           "paper)",
           0.0, 0.2);
  v.length("start-clearance", p.start_clearance_m, "the start of an execution keeps this far from the model, mm", 0.0,
           0.05);
  v.length("approach-extra", p.approach_extra_m, "the guarded approach may go this much further than the standoff, mm",
           0.0, 0.2);
}

template <class V>
void visit(V& v, RankingParams& p) {
  v.choice("rank-by", p.by,
           "order of the reported grasps: q (the paper's pregrasp quality) or epsilon (of the "
           "executed grasp, closed on the model)");
  v.value("cone-edges", p.cone_edges, "edges of each contact's linearised friction cone", 3, 64);
}

template <class V>
void visit(V& v, RefinementParams& p) {
  v.value("refine", p.candidates,
          "with epsilon ranking: refine the best N executed grasps by a hill climb on the "
          "model (perturbed, executed again, kept when closer to holding); 0: off",
          std::size_t{0}, std::size_t{1000});
  v.value("refine-steps", p.steps, "steps of each refinement hill climb", 0, 10000);
  v.value("refine-sigma", p.sigma, "refinement step: standard deviation as a fraction of each gene's range", 0.0, 1.0);
}

template <class V>
void visit(V& v, EscalationParams& p) {
  v.value("escalate-below", p.below,
          "with epsilon ranking: when the best grasp does not hold on the model, or holds "
          "with an epsilon below this, refine more grasps for longer (--escalate, --escalate-steps); 0: off",
          0.0, 10.0);
  v.value("escalate", p.candidates, "escalation: the best N grasps climb further", std::size_t{0}, std::size_t{1000});
  v.value("escalate-steps", p.steps, "escalation: steps of each climb", 0, 10000);
  v.value("escalate-check", p.check_every,
          "escalation: every N steps, stop once the best grasp holds with epsilon at least "
          "--escalate-below (faster on weak cases, less robust); 0: always all --escalate-steps",
          0, 10000);
  v.value("escalate-halve", p.halve_every,
          "escalation: every N steps, only the better half of the climbs goes on (the best few still take all "
          "--escalate-steps); 0: every climb takes them all",
          0, 10000);
}

template <class V>
void visit(V& v, PlannerParams& p) {
  v.group("problem", p.problem);
  v.group("search", p.search);
  v.group("selection", p.selection);
  v.group("execution", p.execution);
  v.group("ranking", p.ranking);
  v.group("refinement", p.refinement);
  v.group("escalation", p.escalation);
}

}  // namespace graspga
