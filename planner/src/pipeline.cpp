#include "graspga/planner/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <random>
#include <thread>
#include <tuple>

#include "graspga/planner/collision_checker.hpp"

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
PlannedGrasp execute_pregrasp(const Evaluator& ev, const PlanRequest& req, Pregrasp&& p) {
  PlannedGrasp g;
  if (req.standoff_m > 0) {
    g.start = make_standoff(ev, p.X_OB, p.dofs, req.standoff_m, req.standoff_clearance_m);
    g.approach_max_m = g.start.distance_m + req.approach_extra_m;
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
double closure_bound(const Evaluator& ev, const PlanRequest& req, const ClosedGrasp& closed,
                     double stop_at = -std::numeric_limits<double>::infinity(),
                     const Eigen::Matrix<double, 6, 1>* hint = nullptr) {
  return epsilon_upper_bound(closed.contacts, ev.object().centre_O, torque_radius(ev), req.wrench, stop_at, hint);
}

/// The executed grasp's wrench space, from its hull (qhull, 5-45 ms).
void build_wrench_hull(const Evaluator& ev, const PlanRequest& req, PlannedGrasp& g) {
  g.quality = wrench_quality(g.closed.contacts, ev.object().centre_O, torque_radius(ev), req.wrench);
  g.wrench_hull = true;
}

/// The executed grasp's score, given its closure bound: FCL on the closed hand, and its
/// wrench space. The hull is built only for a closed hand that is collision-free and whose
/// bound leaves force closure possible: the others do not hold whatever their epsilon, which
/// is all that the ranking and the refinement need (the grasps reported get their hull at
/// the end).
void score_grasp(const Evaluator& ev, const CollisionChecker& fcl, const PlanRequest& req, double bound,
                 PlannedGrasp& g) {
  g.closed_collision_free = !fcl.check(g.closed.state).any();
  g.closure_bound = bound;
  if (g.closed_collision_free && g.closure_bound > 0) {
    build_wrench_hull(ev, req, g);
  } else {
    g.quality = WrenchQuality{};
    g.quality.wrenches = static_cast<int>(g.closed.contacts.size()) * req.wrench.cone_edges;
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

/// PlanRequest::refine_candidates (and the escalation): each of the first `count` grasps
/// climbs `steps` steps with its own random stream (stream_base + its rank), so the result
/// does not depend on the thread count.
void refine_executed(const Evaluator& ev, const GraspObjective& objective, const CollisionChecker& fcl,
                     std::vector<PlannedGrasp>& grasps, const PlanRequest& req, std::size_t count, int steps,
                     int stream_base) {
  const GeneBounds& b = objective.bounds();
  const std::size_t n = std::min(grasps.size(), count);
  auto climb = [&](std::size_t i, EvalWorkspace& ws) {
    std::mt19937_64 rng(run_seed(req.seed, stream_base + static_cast<int>(i)));
    std::normal_distribution<double> normal(0.0, 1.0);
    PlannedGrasp& best = grasps[i];
    auto best_key = closeness(best);
    for (int step = 0; step < steps; ++step) {
      std::vector<double> genes = best.pregrasp.genes;
      for (std::size_t k = 0; k < genes.size(); ++k) genes[k] += req.refine_sigma * (b.upper[k] - b.lower[k]) * normal(rng);
      objective.repair(genes.data());
      Pregrasp p;
      if (make_pregrasp(ev, fcl, ws, genes, req.max_q_mm, p) != PregraspCheck::kOk) continue;
      PlannedGrasp g = execute_pregrasp(ev, req, std::move(p));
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
      const double bound = closure_bound(ev, req, g.closed, must_beat, hint);
      if (bound <= must_beat) continue;
      score_grasp(ev, fcl, req, bound, g);
      const auto key = closeness(g);
      if (key > best_key) {
        g.refined_steps = best.refined_steps + 1;
        best = std::move(g);
        best_key = key;
      }
    }
  };
  const std::size_t threads = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(1, req.threads)));
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t)
    pool.emplace_back([&, t] {
      EvalWorkspace ws = ev.make_workspace();
      for (std::size_t i = t; i < n; i += threads) climb(i, ws);
    });
  EvalWorkspace ws = ev.make_workspace();
  for (std::size_t i = 0; i < n; i += threads) climb(i, ws);
  for (auto& th : pool) th.join();
}

}  // namespace

PlanOutcome plan_grasps(const Evaluator& ev, const PlanRequest& req) {
  using Clock = std::chrono::steady_clock;
  PlanOutcome out;
  const auto t0 = Clock::now();
  GraspObjective objective(ev, req.threads, req.objective);
  GaParams ga = req.ga;
  if (req.rank_by_epsilon) ga.best_list_size = std::max(ga.best_list_size, req.epsilon_candidates);
  const int runs = std::max(1, req.restarts);
  Termination part = req.stop;
  part.max_evaluations = req.stop.max_evaluations / runs;
  part.max_generations = req.stop.max_generations / runs;
  part.max_seconds = req.stop.max_seconds / runs;
  std::vector<std::vector<Candidate>> per_run;  // each run's best, then its best list
  for (int k = 0; k < runs; ++k) {
    const std::int64_t offset = out.search.evaluations, gen_offset = out.search.generations;
    ProgressCallback progress;
    if (req.progress)
      progress = [&, offset, gen_offset](const HistoryRow& row) {
        HistoryRow r = row;
        r.evaluations += offset;
        r.generation += gen_offset;
        req.progress(r);
      };
    OptimizerResult r = make_optimizer(req.planner, ga)->run(objective, part, run_seed(req.seed, k), progress);
    for (auto& h : r.history) {
      h.evaluations += offset;
      h.generation += gen_offset;
      out.search.history.push_back(h);
    }
    if (k == 0 || r.best.fitness < out.search.best.fitness) out.search.best = r.best;
    per_run.push_back(r.best_list);
    per_run.back().insert(per_run.back().begin(), r.best);
    out.search.evaluations += r.evaluations;
    out.search.generations += r.generations;
    out.search.seconds += r.seconds;
    out.search.status = r.status;
    out.search.planner = r.planner;
  }
  // Round robin over the runs, so that every run's best candidates are examined.
  std::vector<Candidate> candidates;
  for (std::size_t i = 0;; ++i) {
    bool any = false;
    for (const auto& list : per_run)
      if (i < list.size()) {
        candidates.push_back(list[i]);
        any = true;
      }
    if (!any) break;
  }
  out.search.best_list = candidates;
  const auto t1 = Clock::now();
  const std::size_t examine = req.rank_by_epsilon ? std::max<std::size_t>(req.top, req.epsilon_candidates) : req.top;
  out.selection = select_pregrasps(ev, candidates, examine, req.max_q_mm, runs == 1);
  const CollisionChecker fcl(ev.hand(), ev.object().mesh_O);
  for (auto& p : out.selection.pregrasps) {
    PlannedGrasp& g = out.grasps.emplace_back(execute_pregrasp(ev, req, std::move(p)));
    score_grasp(ev, fcl, req, closure_bound(ev, req, g.closed), g);
  }
  out.selection.pregrasps.clear();  // moved into grasps
  if (req.rank_by_epsilon) {
    auto by_key = [](const PlannedGrasp& a, const PlannedGrasp& b) {
      const auto ka = ranking_key(a), kb = ranking_key(b);
      return ka != kb ? ka > kb : a.pregrasp.q_mm < b.pregrasp.q_mm;
    };
    std::stable_sort(out.grasps.begin(), out.grasps.end(), by_key);
    if (req.refine_candidates > 0 && req.refine_steps > 0) {
      refine_executed(ev, objective, fcl, out.grasps, req, req.refine_candidates, req.refine_steps, 1000);
      std::stable_sort(out.grasps.begin(), out.grasps.end(), by_key);
    }
    if (req.escalate_below > 0 && req.escalate_candidates > 0 && req.escalate_steps > 0 && !out.grasps.empty() &&
        (!out.grasps.front().holds() || out.grasps.front().quality.epsilon < req.escalate_below)) {
      out.escalated = true;
      refine_executed(ev, objective, fcl, out.grasps, req, req.escalate_candidates, req.escalate_steps, 2000);
      std::stable_sort(out.grasps.begin(), out.grasps.end(), by_key);
    }
    if (req.robust_shift_m > 0) {
      for (std::size_t i = 0; i < out.grasps.size() && i < req.robust_candidates; ++i) {
        PlannedGrasp& g = out.grasps[i];
        if (!g.holds()) break;
        const Eigen::Vector3d a = g.start.approach_O.normalized();
        const Eigen::Vector3d e1 = a.unitOrthogonal(), e2 = a.cross(e1);
        for (const Eigen::Vector3d& d : {e1, Eigen::Vector3d(-e1), e2, Eigen::Vector3d(-e2)}) {
          Eigen::Isometry3d X = g.start.X_OB;
          X.translation() += req.robust_shift_m * d;
          const ClosedGrasp c = execute_grasp(ev, X, g.start.dofs, a, g.approach_max_m);
          ++g.robust_trials;
          g.robust_holds += wrench_quality(c.contacts, ev.object().centre_O, torque_radius(ev), req.wrench).force_closure;
        }
      }
      std::stable_sort(out.grasps.begin(), out.grasps.end(), [&](const PlannedGrasp& a, const PlannedGrasp& b) {
        if (a.holds() != b.holds()) return a.holds();
        if (a.robust_holds != b.robust_holds) return a.robust_holds > b.robust_holds;
        return by_key(a, b);
      });
    }
  }
  if (out.grasps.size() > req.top) out.grasps.resize(req.top);
  for (auto& g : out.grasps)  // the reported grasps' wrench spaces in full (volume, margin)
    if (!g.wrench_hull) build_wrench_hull(ev, req, g);
  out.search_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  out.finish_ms = std::chrono::duration<double, std::milli>(Clock::now() - t1).count();
  return out;
}

Eigen::Isometry3d table_frame(const Eigen::Vector4d& plane_O) {
  const Eigen::Vector3d n = plane_O.head<3>().normalized();
  Eigen::Isometry3d X_TO = Eigen::Isometry3d::Identity();
  X_TO.linear() = Eigen::Quaterniond::FromTwoVectors(n, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_TO.translation() = Eigen::Vector3d(0, 0, plane_O[3] / plane_O.head<3>().norm());
  return X_TO;
}

GroundTruthVerdict judge_on_ground_truth(const HandModel& hand, const SearchSpace& space, const PlannedGrasp& p,
                                         const TriangleMesh& mesh_O, const Eigen::Vector4d& table_O,
                                         const WrenchQualityParams& wrench) {
  const Eigen::Isometry3d X_TO = table_frame(table_O);
  TriangleMesh mesh_T = mesh_O;
  mesh_T.transform(X_TO.cast<float>());
  const ObjectGeometry truth = make_object_geometry(sample_surface(mesh_T, 6000, 5), mesh_T);
  const Evaluator ev(hand, truth, space);
  GroundTruthVerdict v;
  HandState st = make_state(hand);
  const Eigen::Isometry3d X_TB = X_TO * p.start.X_OB;
  forward_kinematics(hand, X_TB, p.start.dofs, st);
  const CollisionReport hit = CollisionChecker(hand, mesh_T).check(st);
  v.pregrasp_collision_free = !hit.any();
  v.pregrasp_collision = hit.object && hit.table ? "object+table" : hit.object ? "object" : hit.table ? "table" : "";
  const ClosedGrasp g = execute_grasp(ev, X_TB, p.start.dofs, X_TO.linear() * p.start.approach_O, p.approach_max_m);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& q : mesh_T.vertices) centre += q.cast<double>();
  centre /= static_cast<double>(std::max<std::size_t>(1, mesh_T.vertices.size()));
  double r = 1e-3;
  for (const auto& q : mesh_T.vertices) r = std::max(r, (q.cast<double>() - centre).norm());
  // No hull where the bound already proves that the grasp does not hold.
  const WrenchQuality q = epsilon_upper_bound(g.contacts, centre, r, wrench) > 0 ? wrench_quality(g.contacts, centre, r, wrench)
                                                                                 : WrenchQuality{};
  v.force_closure = q.force_closure;
  v.epsilon = q.epsilon;
  v.contacts = g.contacts.size();
  v.closed_joints = g.state.joints;
  v.closed_X_OB = X_TO.inverse() * g.X_OB;
  return v;
}

}  // namespace graspga
