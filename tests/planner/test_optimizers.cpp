#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <map>

#include "graspga/perception/segmentation.hpp"
#include "graspga/planner/search/ga_operators.hpp"
#include "graspga/planner/search/grasp_objective.hpp"
#include "graspga/planner/search/optimizer.hpp"
#include "test_support.hpp"

namespace graspga {
namespace {

/// A standard test function over [-5.12, 5.12]^d.
class TestFunction final : public Objective {
 public:
  TestFunction(int d, bool rastrigin) : rastrigin_(rastrigin) {
    b_.lower.assign(static_cast<std::size_t>(d), -5.12);
    b_.upper.assign(static_cast<std::size_t>(d), 5.12);
    b_.names.assign(static_cast<std::size_t>(d), "x");
  }
  const GeneBounds& bounds() const override { return b_; }
  void evaluate(const double* g, std::size_t count, Candidate* out) override {
    const std::size_t D = b_.size();
    for (std::size_t k = 0; k < count; ++k) {
      double f = rastrigin_ ? 10.0 * static_cast<double>(D) : 0.0;
      for (std::size_t i = 0; i < D; ++i) {
        const double x = g[k * D + i];
        f += x * x - (rastrigin_ ? 10.0 * std::cos(2 * M_PI * x) : 0.0);
      }
      out[k].fitness = out[k].q_mm = f;
      out[k].collides = false;
    }
  }

 private:
  GeneBounds b_;
  bool rastrigin_;
};

TEST(GaOperators, TournamentWithoutReplacementGivesTheBestExactlyTsCopies) {
  ga::Rng rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> f(102);
    for (auto& x : f) x = ga::uniform01(rng);
    const auto best = std::min_element(f.begin(), f.end()) - f.begin();
    const auto worst = std::max_element(f.begin(), f.end()) - f.begin();
    const std::vector<int> pool = ga::tournament_without_replacement(f, 2, rng);
    ASSERT_EQ(pool.size(), f.size());
    EXPECT_EQ(std::count(pool.begin(), pool.end(), best), 2);
    EXPECT_EQ(std::count(pool.begin(), pool.end(), worst), 0);
  }
}

TEST(GaOperators, RecombinationSpansTheStatedInterval) {
  ga::Rng rng(2);
  const std::vector<double> p1(4, 0.0), p2(4, 1.0);
  std::vector<double> c1(4), c2(4);
  double lo = 1e9, hi = -1e9;
  for (int k = 0; k < 20000; ++k) {
    ga::intermediate_recombination(p1.data(), p2.data(), c1.data(), c2.data(), 4, -0.25, 1.25, rng);
    for (int i = 0; i < 4; ++i) {
      // child1 = a p1 + (1 - a) p2 = 1 - a; child2 = b p2 + (1 - b) p1 = b
      lo = std::min({lo, c1[i], c2[i]});
      hi = std::max({hi, c1[i], c2[i]});
    }
  }
  EXPECT_GE(lo, -0.25);
  EXPECT_LE(hi, 1.25);
  EXPECT_LT(lo, -0.24);  // the whole interval is used
  EXPECT_GT(hi, 1.24);
}

TEST(GaOperators, MutationHasTheStatedSigmaAndRate) {
  ga::Rng rng(3);
  const std::vector<double> sigma{2.0, 0.5};
  double s0 = 0, s1 = 0;
  int changed = 0;
  const int n = 40000;
  for (int k = 0; k < n; ++k) {
    double g[2] = {0, 0};
    ga::gaussian_mutation(g, sigma, 1.0, rng);
    s0 += g[0] * g[0];
    s1 += g[1] * g[1];
    double h[2] = {0, 0};
    ga::gaussian_mutation(h, sigma, 0.1, rng);
    changed += (h[0] != 0) + (h[1] != 0);
  }
  EXPECT_NEAR(std::sqrt(s0 / n), 2.0, 0.04);
  EXPECT_NEAR(std::sqrt(s1 / n), 0.5, 0.01);
  EXPECT_NEAR(changed / (2.0 * n), 0.1, 0.005);
}

TEST(Optimizers, FindTheMinimumOfStandardFunctions) {
  for (int d : {8, 12}) {
    TestFunction sphere(d, false), rastrigin(d, true);
    Termination stop;
    stop.max_evaluations = 150000;
    const OptimizerResult gs = make_ga()->run(sphere, stop, 7);
    EXPECT_LT(gs.best.fitness, 0.05) << "GA sphere d=" << d;
    const OptimizerResult ss = make_simulated_annealing()->run(sphere, stop, 7);
    EXPECT_LT(ss.best.fitness, 0.05) << "SA sphere d=" << d;
    const OptimizerResult gr = make_ga()->run(rastrigin, stop, 7);
    EXPECT_LT(gr.best.fitness, 3.0) << "GA rastrigin d=" << d;  // the global basin (next minima are at >= 1 each)
    EXPECT_EQ(gr.status, OptimizerStatus::kEvaluations);
    EXPECT_EQ(gr.evaluations, stop.max_evaluations);
  }
}

TEST(Optimizers, ElitismNeverLosesTheBest) {
  TestFunction f(10, true);
  Termination stop;
  stop.max_generations = 300;
  const OptimizerResult r = make_ga()->run(f, stop, 11);
  ASSERT_EQ(r.history.size(), 301u);
  for (std::size_t k = 1; k < r.history.size(); ++k) EXPECT_LE(r.history[k].best_so_far, r.history[k - 1].best_so_far);
  EXPECT_DOUBLE_EQ(r.best.fitness, r.history.back().best_so_far);
  EXPECT_EQ(r.status, OptimizerStatus::kGenerations);
  // On-line and off-line performance are the running means the paper defines.
  double on = 0, off = 0;
  for (const auto& h : r.history) {
    on += h.generation_best;
    off += h.best_so_far;
  }
  EXPECT_NEAR(r.history.back().online, on / r.history.size(), 1e-9);
  EXPECT_NEAR(r.history.back().offline, off / r.history.size(), 1e-9);
}

TEST(Optimizers, TerminationConditionsCombine) {
  TestFunction f(8, false);
  Termination stop;
  stop.max_evaluations = 1000000;
  stop.stall_generations = 30;
  stop.stall_tolerance = 1e-3;
  const OptimizerResult r = make_ga()->run(f, stop, 1);
  EXPECT_EQ(r.status, OptimizerStatus::kConverged);
  EXPECT_LT(r.evaluations, stop.max_evaluations);
  EXPECT_THROW(make_ga()->run(f, Termination{}, 1), std::invalid_argument);
}

/// The generated glass of the paper, Barrett hand, as the pipeline builds it.
struct GlassProblem {
  HandModel hand;
  ObjectGeometry object;
  SearchSpace space;
  std::unique_ptr<Evaluator> ev;
  GlassProblem() {
    hand = load_hand(std::string(GRASPGA_SOURCE_DIR) + "/data/hands/barrett.yaml");
    const auto g = test::generate({"glass"}, {}, 1);
    const Scene s = segment_scene(g.cloud, {});
    const ObjectModel m = build_object_model(s.objects.at(0), s.plane, {});
    object = make_object_geometry(m);
    space = SearchSpace::paper(hand);
    ev = std::make_unique<Evaluator>(hand, object, space);
  }
};

GlassProblem& glass() {
  static GlassProblem p;
  return p;
}

TEST(Optimizers, SameSeedSameResultWhateverTheThreadCount) {
  Termination stop;
  stop.max_evaluations = 5000;
  std::vector<OptimizerResult> runs;
  for (int threads : {1, 2, 2}) {
    GraspObjective obj(*glass().ev, threads);
    runs.push_back(make_ga()->run(obj, stop, 42));
  }
  for (std::size_t k = 1; k < runs.size(); ++k) {
    EXPECT_EQ(runs[k].best.genes, runs[0].best.genes);
    ASSERT_EQ(runs[k].history.size(), runs[0].history.size());
    for (std::size_t i = 0; i < runs[0].history.size(); ++i)
      EXPECT_EQ(runs[k].history[i].generation_mean, runs[0].history[i].generation_mean);
  }
  GraspObjective obj(*glass().ev, 1);
  EXPECT_NE(make_ga()->run(obj, stop, 43).best.genes, runs[0].best.genes);
}

TEST(Optimizers, GaBeatsTheRandomPlannerAtEqualBudgetOnTheGlass) {
  Termination stop;
  stop.max_evaluations = 20000;
  std::vector<double> ga_q, random_q;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    GraspObjective obj(*glass().ev, 2);
    ga_q.push_back(make_ga()->run(obj, stop, seed).best.fitness);
    random_q.push_back(make_random_planner()->run(obj, stop, seed).best.fitness);
  }
  std::sort(ga_q.begin(), ga_q.end());
  std::sort(random_q.begin(), random_q.end());
  RecordProperty("ga_median_q_mm", std::to_string(ga_q[2]));
  RecordProperty("random_median_q_mm", std::to_string(random_q[2]));
  EXPECT_LT(ga_q[2], random_q[2]);
  EXPECT_LT(ga_q[2], 1000.0) << "the GA's median best is collision-free";
}

TEST(Optimizers, RepairKeepsTheRotation) {
  GraspObjective obj(*glass().ev, 1);
  const SearchSpace& space = glass().space;
  ga::Rng rng(9);
  for (int k = 0; k < 200; ++k) {
    std::vector<double> g(space.dimension());
    for (std::size_t i = 0; i < g.size(); ++i) g[i] = ga::uniform(rng, -10, 10);
    g[0] = g[1] = g[2] = 0;
    const Eigen::Isometry3d before = space.base_pose(glass().hand, g.data());
    obj.repair(g.data());
    EXPECT_GE(g[3], 0);
    EXPECT_LE(g[3], M_PI);
    EXPECT_GE(g[4], -M_PI);
    EXPECT_LE(g[4], M_PI);
    EXPECT_GE(g[5], 0);
    EXPECT_LE(g[5], M_PI);
    const Eigen::Isometry3d after = space.base_pose(glass().hand, g.data());
    EXPECT_TRUE(after.linear().isApprox(before.linear(), 1e-9));
  }
}

TEST(Optimizers, BestListKeepsDistinctCollisionFreeCandidates) {
  TestFunction f(2, false);
  BestList list(3, 0.1);
  auto cand = [](double x, double y, double fit, bool col = false) {
    Candidate c;
    c.genes = {x, y};
    c.fitness = fit;
    c.collides = col;
    return c;
  };
  EXPECT_TRUE(list.offer(cand(0, 0, 5), f));
  EXPECT_FALSE(list.offer(cand(0.01, 0, 6), f));     // too close, worse
  EXPECT_TRUE(list.offer(cand(0.01, 0, 4), f));      // too close, better: replaces
  EXPECT_FALSE(list.offer(cand(3, 3, 1, true), f));  // colliding
  EXPECT_TRUE(list.offer(cand(3, 3, 7), f));
  EXPECT_TRUE(list.offer(cand(-3, 3, 8), f));
  EXPECT_FALSE(list.offer(cand(-3, -3, 9), f));  // full and worse than the worst
  ASSERT_EQ(list.items().size(), 3u);
  EXPECT_DOUBLE_EQ(list.items()[0].fitness, 4);
}

}  // namespace
}  // namespace graspga

namespace graspga {
namespace {

/// One battery over every optimiser (as OMPL runs one over its planners): the same seed
/// gives the same run for any thread count, each termination condition stops the run and
/// is reported, and the evaluations are counted as spent.
class OptimizerBattery : public ::testing::TestWithParam<OptimizerKind> {};

TEST_P(OptimizerBattery, DeterministicForAnyThreadCount) {
  Termination stop;
  stop.max_evaluations = 3000;
  std::vector<OptimizerResult> runs;
  for (int threads : {1, 2}) {
    GraspObjective obj(*glass().ev, threads);
    runs.push_back(make_optimizer(GetParam())->run(obj, stop, 5));
  }
  EXPECT_EQ(runs[0].best.genes, runs[1].best.genes);
  EXPECT_EQ(runs[0].best.fitness, runs[1].best.fitness);
  ASSERT_EQ(runs[0].best_list.size(), runs[1].best_list.size());
  for (std::size_t i = 0; i < runs[0].best_list.size(); ++i)
    EXPECT_EQ(runs[0].best_list[i].genes, runs[1].best_list[i].genes);
  GraspObjective obj(*glass().ev, 1);
  EXPECT_NE(make_optimizer(GetParam())->run(obj, stop, 6).best.genes, runs[0].best.genes) << "the seed is used";
}

TEST_P(OptimizerBattery, EachTerminationStopsTheRunAndIsReported) {
  TestFunction f(8, true);
  Termination by_evals;
  by_evals.max_evaluations = 5000;
  const OptimizerResult e = make_optimizer(GetParam())->run(f, by_evals, 3);
  EXPECT_EQ(e.status, OptimizerStatus::kEvaluations);
  EXPECT_LE(e.evaluations, by_evals.max_evaluations);
  EXPECT_GT(e.evaluations, by_evals.max_evaluations - 200) << "the budget is spent";
  ASSERT_FALSE(e.history.empty());
  EXPECT_EQ(e.history.back().evaluations, e.evaluations) << "the history accounts for every evaluation";
  for (std::size_t k = 1; k < e.history.size(); ++k) {
    EXPECT_GT(e.history[k].evaluations, e.history[k - 1].evaluations);
    EXPECT_LE(e.history[k].best_so_far, e.history[k - 1].best_so_far);
  }
  EXPECT_EQ(e.best.fitness, e.history.back().best_so_far);
  Termination by_gens;
  by_gens.max_generations = 20;
  const OptimizerResult g = make_optimizer(GetParam())->run(f, by_gens, 3);
  EXPECT_EQ(g.status, OptimizerStatus::kGenerations);
  EXPECT_EQ(g.generations, 20);
  Termination by_time;
  by_time.max_seconds = 0.05;
  const auto t0 = std::chrono::steady_clock::now();
  const OptimizerResult t = make_optimizer(GetParam())->run(f, by_time, 3);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(t.status, OptimizerStatus::kTime);
  EXPECT_LT(s, 2.0);
  EXPECT_THROW(make_optimizer(GetParam())->run(f, Termination{}, 1), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(
    AllOptimizers, OptimizerBattery, ::testing::Values(OptimizerKind::kGa, OptimizerKind::kRandom, OptimizerKind::kSa),
    [](const ::testing::TestParamInfo<OptimizerKind>& i) {
      return std::string(i.param == OptimizerKind::kGa ? "ga" : i.param == OptimizerKind::kRandom ? "random" : "sa");
    });

}  // namespace
}  // namespace graspga
