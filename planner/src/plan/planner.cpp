#include "graspga/planner/plan/planner.hpp"

#include <algorithm>
#include <chrono>
#include <functional>
#include <limits>
#include <stdexcept>
#include <tuple>

#include "graspga/core/parallel.hpp"
#include "graspga/core/random.hpp"
#include "graspga/planner/problem/collision_checker.hpp"

namespace graspga {

namespace {

/// The seed of run k of a restarted search: run 0 keeps the user's seed, the others a
/// splitmix64 mix of (seed, k).
std::uint64_t run_seed(std::uint64_t seed, int k) {
  if (k == 0) return seed;
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(k);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// The torque scale of the wrench spaces: the object's radius (at least 1 mm).
double torque_radius(const Evaluator& ev) { return std::max(ev.object().radius_m, 1e-3); }

/// A pregrasp executed as a robot would: from its start (backed off by the standoff), a
/// guarded approach, then closing; or, with no standoff, closed where it is. Not scored yet.
PlannedGrasp execute_pregrasp(const Evaluator& ev, const ExecutionParams& ex, Pregrasp&& p) {
  PlannedGrasp g;
  if (ex.standoff_m > 0) {
    g.start = make_standoff(ev, p.X_OB, p.dofs, ex.standoff_m, ex.start_clearance_m);
    g.approach_max_m = g.start.distance_m + ex.approach_extra_m;
    g.closed = execute_grasp(ev, g.start.X_OB, g.start.dofs, g.start.approach_O, g.approach_max_m);
  } else {
    g.start.X_OB = p.X_OB;
    g.start.dofs = p.dofs;
    g.start.clear = true;
    g.closed = close_hand(ev, p.X_OB, p.dofs);
  }
  g.pregrasp = std::move(p);
  return g;
}

/// PlannedGrasp::closure_bound of a closed grasp; the search stops once it is at most stop_at.
double closure_bound(const Evaluator& ev, const WrenchQualityParams& wrench, const ClosedGrasp& closed,
                     double stop_at = -std::numeric_limits<double>::infinity(),
                     const Eigen::Matrix<double, 6, 1>* hint = nullptr) {
  return epsilon_upper_bound(closed.contacts, ev.object().centre_O, torque_radius(ev), wrench, stop_at, hint);
}

/// The executed grasp's wrench space, from its hull (qhull, 2-20 ms); its volume only when
/// asked (the ranking needs epsilon alone; the grasps reported get their volume at the end).
void build_wrench_hull(const Evaluator& ev, const WrenchQualityParams& wrench, PlannedGrasp& g, bool volume) {
  g.quality = wrench_quality(g.closed.contacts, ev.object().centre_O, torque_radius(ev), wrench, volume);
  g.wrench_hull = true;
}

/// The executed grasp's score, given its closure bound: FCL on the closed hand, and its
/// wrench space. The hull is built only for a closed hand that is collision-free, whose
/// bound leaves force closure possible and whose wrenches are not proven to leave the origin
/// outside (origin_outside_wrench_space: half of the hulls of an escalating plan are of such
/// grasps): the others do not hold whatever their epsilon, which is all that the ranking and
/// the refinement need (the grasps reported get their hull at the end).
void score_grasp(const Evaluator& ev, const CollisionChecker& fcl, const WrenchQualityParams& wrench, double bound,
                 PlannedGrasp& g) {
  g.closed_collision_free = !fcl.check(g.closed.state).any();
  g.closure_bound = bound;
  if (g.closed_collision_free && g.closure_bound > 0 &&
      !origin_outside_wrench_space(g.closed.contacts, ev.object().centre_O, torque_radius(ev), wrench)) {
    build_wrench_hull(ev, wrench, g, false);
  } else {
    g.quality = WrenchQuality{};
    g.quality.wrenches = static_cast<int>(g.closed.contacts.size()) * wrench.cone_edges;
    g.wrench_hull = false;
  }
}

/// The epsilon ranking: grasps that hold on the model first; among them those whose start
/// is clear of the model (a wrong model is less likely to be hit on the way), then by
/// epsilon (ties: by Q, in plan_grasps).
std::tuple<bool, bool, double> ranking_key(const PlannedGrasp& g) {
  return {g.holds(), g.start.clear, g.closed_collision_free ? g.quality.epsilon : -1.0};
}

/// How close an executed grasp is to holding, for the refinement's hill climb: the ranking
/// key, except that grasps that do not hold are told apart by their closure bound (negative
/// when a direction was found with every wrench behind it) where the ranking has 0, and -10
/// for a closed hand that collides. For grasps that hold the two agree.
std::tuple<bool, bool, double> closeness(const PlannedGrasp& g) {
  if (!g.closed_collision_free) return {false, g.start.clear, -10.0};
  return {g.holds(), g.start.clear, g.holds() ? g.quality.epsilon : g.closure_bound};
}

/// What the stages after the search share: the problem, its objective (for the genes'
/// repair) and the params.
struct Stages {
  const Evaluator& ev;
  const CollisionChecker& fcl;
  const GraspObjective& objective;
  const PlannerParams& params;
  int threads;
};

/// The refinement (and the escalation): each of the first `count` grasps climbs `steps`
/// steps with its own random stream (stream_base + its rank), so the result does not depend
/// on the thread count.
/// With `round` > 0 the climbs go in rounds of that many steps (each climb's random stream goes
/// on from round to round, so the rounds alone change nothing): after each, `stop_after(grasps)`,
/// when given, ends them all if true, and with `halve` only the better half climbs on
/// (successive halving). Returns the steps the longest climb took.
int refine_executed(const Stages& st, std::vector<PlannedGrasp>& grasps, std::size_t count, int steps, int stream_base,
                    int round = 0, bool halve = false,
                    const std::function<bool(const std::vector<PlannedGrasp>&)>& stop_after = {}) {
  const Evaluator& ev = st.ev;
  const WrenchQualityParams wrench = st.params.wrench();
  const GeneBounds& b = st.objective.bounds();
  const std::size_t n = std::min(grasps.size(), count);
  struct Climber {
    Rng rng;
    PolarNormal normal;  // portable (core/random.hpp)
  };
  std::vector<Climber> climbers;
  for (std::size_t i = 0; i < n; ++i)
    climbers.push_back({Rng(run_seed(st.params.search.seed, stream_base + static_cast<int>(i))), PolarNormal{}});
  auto climb = [&](std::size_t i, EvalWorkspace& ws, int steps_now) {
    Rng& rng = climbers[i].rng;
    PolarNormal& normal = climbers[i].normal;
    PlannedGrasp& best = grasps[i];
    auto best_key = closeness(best);
    for (int step = 0; step < steps_now; ++step) {
      std::vector<double> genes = best.pregrasp.genes;
      for (std::size_t k = 0; k < genes.size(); ++k)
        genes[k] += st.params.refinement.sigma * (b.upper[k] - b.lower[k]) * normal(rng);
      st.objective.repair(genes.data());
      Pregrasp p;
      if (make_pregrasp(ev, st.fcl, ws, genes, st.params.selection.max_q_mm, p) != PregraspCheck::kOk) continue;
      PlannedGrasp g = execute_pregrasp(ev, st.params.execution, std::move(p));
      // While the best holds, only a grasp that holds can win: with a clearer start (epsilon
      // above 0), or with as clear a one and a larger epsilon. The closure bound is an upper
      // bound of epsilon, so a grasp whose bound cannot pass that is not scored (its search
      // stops there), and the search starts from the best's weakest direction: a step is a
      // small change of the best, so it is usually about as weak there. Both only skip hulls
      // of steps that cannot win; the result is the same. While the best does not hold, the
      // bound's value itself ranks the steps, so it is computed in full and without a hint.
      double must_beat = -std::numeric_limits<double>::infinity();
      const Eigen::Matrix<double, 6, 1>* hint = nullptr;
      if (std::get<0>(best_key)) {
        if (std::get<1>(best_key) && !g.start.clear) continue;
        must_beat = g.start.clear == std::get<1>(best_key) ? std::get<2>(best_key) : 0.0;
        hint = &best.quality.weakest_direction;
      }
      const double bound = closure_bound(ev, wrench, g.closed, must_beat, hint);
      if (bound <= must_beat) continue;
      score_grasp(ev, st.fcl, wrench, bound, g);
      const auto key = closeness(g);
      if (key > best_key) {
        g.refined_steps = best.refined_steps + 1;
        best = std::move(g);
        best_key = key;
      }
    }
  };
  std::vector<EvalWorkspace> ws;
  for (std::size_t w = 0; w < worker_count(n, st.threads); ++w) ws.push_back(ev.make_workspace());
  const int per_round = round > 0 ? round : steps;
  std::vector<std::size_t> active(n);
  for (std::size_t i = 0; i < n; ++i) active[i] = i;
  int done = 0;
  while (done < steps) {
    const int now = std::min(per_round, steps - done);
    parallel_for(active.size(), st.threads, [&](std::size_t k, std::size_t w) { climb(active[k], ws[w], now); });
    done += now;
    if (stop_after && done < steps && stop_after(grasps)) break;
    if (halve && active.size() > 1) {  // the better half goes on (ties: lower Q, then rank)
      std::stable_sort(active.begin(), active.end(), [&](std::size_t a, std::size_t b) {
        const auto ka = closeness(grasps[a]), kb = closeness(grasps[b]);
        return ka != kb ? ka > kb : grasps[a].pregrasp.q_mm < grasps[b].pregrasp.q_mm;
      });
      active.resize((active.size() + 1) / 2);
      std::sort(active.begin(), active.end());
    }
  }
  return done;
}

/// The search: `restarts` runs of the optimiser sharing the budget; the candidates of all
/// runs, round robin (so that every run's best are examined).
std::vector<Candidate> search(GraspObjective& objective, const SearchParams& sp, bool rank_by_epsilon,
                              std::size_t candidates, const ProgressCallback& report, OptimizerResult& out) {
  GaParams ga = sp.ga;
  SaParams sa;
  // Every optimiser keeps as many candidates as the ranking will execute.
  if (rank_by_epsilon) {
    ga.best_list_size = std::max(ga.best_list_size, candidates);
    sa.best_list_size = std::max(sa.best_list_size, candidates);
  }
  const Termination stop = sp.termination();
  // The budget is shared by the runs, its remainder by the first ones; never more runs than
  // evaluations or generations to share (a run with none would have no budget at all).
  std::int64_t runs = std::max(1, sp.restarts);
  if (stop.max_evaluations > 0) runs = std::min(runs, stop.max_evaluations);
  if (stop.max_generations > 0) runs = std::min(runs, stop.max_generations);
  const auto share = [runs](std::int64_t total, std::int64_t k) { return total / runs + (k < total % runs ? 1 : 0); };
  std::vector<std::vector<Candidate>> per_run;  // each run's best, then its best list
  for (std::int64_t k = 0; k < runs; ++k) {
    Termination part = stop;
    part.max_evaluations = share(stop.max_evaluations, k);
    part.max_generations = share(stop.max_generations, k);
    part.max_seconds = stop.max_seconds / static_cast<double>(runs);
    const std::int64_t offset = out.evaluations, gen_offset = out.generations;
    ProgressCallback progress;
    if (report)
      progress = [&, offset, gen_offset](const HistoryRow& row) {
        HistoryRow r = row;
        r.evaluations += offset;
        r.generation += gen_offset;
        report(r);
      };
    OptimizerResult r =
        make_optimizer(sp.optimizer, ga, sa)->run(objective, part, run_seed(sp.seed, static_cast<int>(k)), progress);
    for (auto& h : r.history) {
      h.evaluations += offset;
      h.generation += gen_offset;
      out.history.push_back(h);
    }
    if (k == 0 || r.best.fitness < out.best.fitness) out.best = r.best;
    per_run.push_back(r.best_list);
    per_run.back().insert(per_run.back().begin(), r.best);
    out.evaluations += r.evaluations;
    out.generations += r.generations;
    out.seconds += r.seconds;
    out.status = r.status;
    out.planner = r.planner;
  }
  std::vector<Candidate> pooled;
  for (std::size_t i = 0;; ++i) {
    bool any = false;
    for (const auto& list : per_run)
      if (i < list.size()) {
        pooled.push_back(list[i]);
        any = true;
      }
    if (!any) break;
  }
  out.best_list = pooled;
  return pooled;
}

}  // namespace

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kNoPregrasp:
      return "no_pregrasp";
    case PlanStatus::kRankedByQ:
      return "ranked_by_q";
    case PlanStatus::kNoneHold:
      return "none_hold";
    case PlanStatus::kWeak:
      return "weak";
    case PlanStatus::kHolds:
      return "holds";
  }
  return "?";
}

void diagnose(const GraspProblem& problem, const PlannerParams& params, PlanResult& result);  // diagnosis.cpp

PlanResult plan(const GraspProblem& problem, const PlannerParams& params, const ProgressCallback& progress) {
  using Clock = std::chrono::steady_clock;
  params.validate();
  if (!(params.problem == problem.params()))
    throw std::invalid_argument("plan: params.problem is not what the GraspProblem was built with");
  const Evaluator& ev = problem.evaluator();
  const CollisionChecker& fcl = problem.collision_checker();
  const bool by_epsilon = params.ranking.by == RankBy::kEpsilon;
  const WrenchQualityParams wrench = params.wrench();
  const SelectionParams& sel = params.selection;
  PlanResult out;
  out.threads = params.search.thread_count();
  const auto t0 = Clock::now();
  GraspObjective objective(ev, out.threads, params.search.objective);
  SearchParams sp = params.search;
  sp.threads = out.threads;
  const std::vector<Candidate> candidates = search(objective, sp, by_epsilon, sel.candidates, progress, out.search);
  const auto t1 = Clock::now();
  const std::size_t examine = by_epsilon ? std::max<std::size_t>(sel.top, sel.candidates) : sel.top;
  out.selection = select_pregrasps(ev, fcl, candidates, examine, sel.max_q_mm, std::max(1, sp.restarts) == 1);
  // Each selected pregrasp executed and scored on its own (in parallel: the grasps do not
  // depend on each other, so the result is the same for any thread count).
  out.grasps.resize(out.selection.pregrasps.size());
  parallel_for(out.grasps.size(), out.threads, [&](std::size_t i, std::size_t) {
    PlannedGrasp& g = out.grasps[i];
    g = execute_pregrasp(ev, params.execution, std::move(out.selection.pregrasps[i]));
    score_grasp(ev, fcl, wrench, closure_bound(ev, wrench, g.closed), g);
  });
  out.selection.pregrasps.clear();  // moved into grasps
  if (by_epsilon) {
    const Stages st{ev, fcl, objective, params, out.threads};
    auto by_key = [](const PlannedGrasp& a, const PlannedGrasp& b) {
      const auto ka = ranking_key(a), kb = ranking_key(b);
      return ka != kb ? ka > kb : a.pregrasp.q_mm < b.pregrasp.q_mm;
    };
    std::stable_sort(out.grasps.begin(), out.grasps.end(), by_key);
    const RefinementParams& rf = params.refinement;
    if (rf.candidates > 0 && rf.steps > 0) {
      refine_executed(st, out.grasps, rf.candidates, rf.steps, 1000);
      std::stable_sort(out.grasps.begin(), out.grasps.end(), by_key);
    }
    const EscalationParams& es = params.escalation;
    if (es.below > 0 && es.candidates > 0 && es.steps > 0 && !out.grasps.empty() &&
        (!out.grasps.front().holds() || out.grasps.front().quality.epsilon < es.below)) {
      out.escalated = true;
      // With check_every: until the best holds with an epsilon of `below` (what triggered the
      // escalation is gone).
      auto aim_reached = [&](const std::vector<PlannedGrasp>& gs) {
        if (es.check_every <= 0) return false;
        const auto best = std::max_element(gs.begin(), gs.end(),
                                           [&](const PlannedGrasp& a, const PlannedGrasp& b) { return by_key(b, a); });
        return best != gs.end() && best->holds() && best->quality.epsilon >= es.below;
      };
      out.escalation_steps =
          refine_executed(st, out.grasps, es.candidates, es.steps, 2000,
                          es.halve_every > 0 ? es.halve_every : es.check_every, es.halve_every > 0, aim_reached);
      std::stable_sort(out.grasps.begin(), out.grasps.end(), by_key);
    }
  }
  if (out.grasps.size() > sel.top) out.grasps.resize(sel.top);
  // The reported grasps' wrench spaces in full (volume, margin), in parallel.
  parallel_for(out.grasps.size(), out.threads, [&](std::size_t i, std::size_t) {
    PlannedGrasp& g = out.grasps[i];
    if (!g.wrench_hull || !g.quality.has_volume) build_wrench_hull(ev, wrench, g, true);
  });
  out.search_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  diagnose(problem, params, out);
  out.finish_ms = std::chrono::duration<double, std::milli>(Clock::now() - t1).count();
  return out;
}

}  // namespace graspga
