// The planner as the library runs it: perception -> object model -> GraspProblem -> plan(),
// in process (the CLI's own tests, tests/apps, only check what the program adds).
#include <gtest/gtest.h>

#include <algorithm>

#include "graspga/evaluation/benchmark.hpp"
#include "graspga/perception/perceive.hpp"
#include "graspga/planner/plan/planner.hpp"
#include "test_support.hpp"

namespace graspga {
namespace {

std::string sample_path(const std::string& name) {
  return std::string(GRASPGA_SOURCE_DIR) + "/data/samples/" + name + "/depth.png";
}

/// A perceived object, its model, and the hand, as `graspga plan` builds them.
struct Perceived3 {
  Perceived perceived;
  ObjectModel model;
};

Perceived3 perceive_file(const std::string& path, const TargetSelector& target = {},
                         const SegmentationParams& seg = {}) {
  InputSpec spec;
  spec.path = path;
  Perceived3 p{perceive(with_companion_files(spec), seg, target), {}};
  p.model = build_object_model(p.perceived.scene.objects.at(static_cast<std::size_t>(p.perceived.target)),
                               p.perceived.scene.plane, {});
  return p;
}

HandModel hand(const std::string& name) { return load_hand(find_hand(name)); }

bool holds(const PlannedGrasp& g) { return g.holds(); }

TEST(Plan, DefaultsRankExecutedGraspsThatHoldFirst) {
  const Perceived3 glass = perceive_file(sample_path("glass"));
  const GraspProblem problem(hand("barrett"), glass.model, ProblemParams{});
  PlannerParams params;
  params.search.threads = 2;
  const PlanResult r = plan(problem, params);
  ASSERT_FALSE(r.grasps.empty());
  EXPECT_EQ(r.status, PlanStatus::kHolds);
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_TRUE(holds(r.grasps[0]));
  for (std::size_t k = 1; k < r.grasps.size(); ++k) EXPECT_GE(holds(r.grasps[k - 1]), holds(r.grasps[k]));
  // The execution: a start backed off along the approach direction, and the closed grasp's
  // base further along that direction by the distance travelled.
  const PlannedGrasp& g = r.grasps[0];
  EXPECT_LE(g.start.distance_m, params.execution.standoff_m + 1e-12);
  EXPECT_LE(g.closed.approach_m, g.approach_max_m + 1e-9);
  const double along = (g.closed.X_OB.translation() - g.start.X_OB.translation()).dot(g.start.approach_O);
  EXPECT_NEAR(along, g.closed.approach_m, 1e-6);
  // Determinism: the same seed gives the same grasps for any thread count.
  params.search.threads = 1;
  const PlanResult one = plan(problem, params);
  ASSERT_EQ(one.grasps.size(), r.grasps.size());
  for (std::size_t k = 0; k < r.grasps.size(); ++k) {
    EXPECT_EQ(one.grasps[k].pregrasp.genes, r.grasps[k].pregrasp.genes) << k;
    EXPECT_EQ(one.grasps[k].quality.epsilon, r.grasps[k].quality.epsilon) << k;
  }
}

TEST(Plan, SmallBudgetsAreSpentExactlyAndSharedByTheRestarts) {
  // Budgets below the restarts or below one GA population: no run without a budget (an
  // internal error once), no remainder dropped, no first population beyond the budget.
  const Perceived3 glass = perceive_file(sample_path("glass"));
  const GraspProblem problem(hand("barrett"), glass.model, ProblemParams{});
  for (const std::int64_t evaluations : {3, 50, 1001}) {
    PlannerParams params;
    params.search.threads = 2;
    params.search.evaluations = evaluations;
    params.refinement.candidates = 0;
    params.escalation.below = 0;
    const PlanResult r = plan(problem, params);
    EXPECT_EQ(r.search.evaluations, evaluations);
  }
  PlannerParams params;
  params.search.threads = 2;
  params.search.generations = 3;
  params.refinement.candidates = 0;
  params.escalation.below = 0;
  EXPECT_EQ(plan(problem, params).search.generations, 3);
  // Annealing keeps as many candidates as the ranking executes (its own list held 20).
  params = PlannerParams{};
  params.search.threads = 2;
  params.search.optimizer = OptimizerKind::kSa;
  params.search.evaluations = 20000;
  params.search.restarts = 1;
  params.refinement.candidates = 0;
  params.escalation.below = 0;
  EXPECT_GT(plan(problem, params).search.best_list.size(), 21u);
}

TEST(Plan, ThePaperPresetRanksByQAndClosesWhereTheSearchLeftTheHand) {
  const Perceived3 glass = perceive_file(sample_path("glass"));
  const PlannerParams params = PlannerParams::paper();
  const GraspProblem problem(hand("barrett"), glass.model, params.problem);
  const PlanResult r = plan(problem, params);
  ASSERT_FALSE(r.grasps.empty());
  EXPECT_EQ(r.status, PlanStatus::kRankedByQ);
  EXPECT_FALSE(r.escalated);
  for (std::size_t k = 1; k < r.grasps.size(); ++k) EXPECT_LE(r.grasps[k - 1].pregrasp.q_mm, r.grasps[k].pregrasp.q_mm);
  for (const auto& g : r.grasps) {
    EXPECT_EQ(g.closed.approach_m, 0.0);
    EXPECT_EQ(g.refined_steps, 0);
    EXPECT_EQ(g.start.X_OB.matrix(), g.pregrasp.X_OB.matrix());
  }
}

TEST(Plan, SaysWhenNoGraspHoldsOrTheBestIsWeak) {
  // The bundled mixed sample: object 0 is the saucer (22 mm tall), which the Barrett barely
  // holds at a friction of 0.4; object 3 is the glass, which it does.
  TargetSelector saucer;
  saucer.mode = TargetSelector::Mode::kIndex;
  saucer.index = 0;
  const Perceived3 mixed = perceive_file(sample_path("mixed"), saucer);
  ProblemParams slippery;
  slippery.friction = 0.4;
  const GraspProblem problem(hand("barrett"), mixed.model, slippery);
  PlannerParams params;
  params.problem = slippery;
  params.escalation.below = 0;  // without the escalation none of the saucer's grasps holds
  PlanResult r = plan(problem, params);
  ASSERT_EQ(r.grasps.size(), 5u);
  EXPECT_EQ(r.status, PlanStatus::kNoneHold);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("none of the 5 grasps holds on the model"), std::string::npos) << r.warnings[0];
  EXPECT_NE(r.warnings[0].find("--hand human or parallel"), std::string::npos) << r.warnings[0];
  EXPECT_TRUE(std::none_of(r.grasps.begin(), r.grasps.end(), holds));
  // With it (the default) the best grasp holds on the model, but weakly: that is said too.
  params = PlannerParams{};
  params.problem = slippery;
  r = plan(problem, params);
  EXPECT_TRUE(r.escalated);
  EXPECT_EQ(r.status, PlanStatus::kWeak);
  ASSERT_FALSE(r.grasps.empty());
  EXPECT_TRUE(holds(r.grasps[0]));
  EXPECT_LT(r.grasps[0].quality.epsilon, params.escalation.below);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("holds on the model only weakly"), std::string::npos);
}

TEST(Plan, NoPregraspComesWithItsReasons) {
  const Perceived3 glass = perceive_file(sample_path("glass"));
  const GraspProblem problem(hand("barrett"), glass.model, ProblemParams{});
  PlannerParams params;
  params.search.evaluations = 300;
  params.selection.max_q_mm = 20;
  const PlanResult r = plan(problem, params);
  EXPECT_TRUE(r.grasps.empty());
  EXPECT_EQ(r.status, PlanStatus::kNoPregrasp);
  ASSERT_FALSE(r.diagnosis.empty());
  const bool budget = std::any_of(r.diagnosis.begin(), r.diagnosis.end(), [](const std::string& s) {
    return s.find("the budget (") != std::string::npos && s.find("is small") != std::string::npos;
  });
  EXPECT_TRUE(budget);
  // Params out of their range are refused, naming the option.
  params.search.ga.population = 7;
  try {
    plan(problem, params);
    ADD_FAILURE() << "an odd population was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
    EXPECT_NE(std::string(e.what()).find("--population"), std::string::npos) << e.what();
  }
}

TEST(Plan, OneFrictionForTheSearchAndTheWrenchSpace) {
  // --friction used to reach only the closed grasp's wrench space; the search's potential
  // wrench space kept 1.0.
  const Perceived3 glass = perceive_file(sample_path("glass"));
  PlannerParams params;
  params.problem.friction = 0.4;
  params.search.evaluations = 8000;
  params.search.threads = 2;
  const GraspProblem problem(hand("barrett"), glass.model, params.problem);
  EXPECT_EQ(problem.evaluator().params().potential_friction, 0.4);
  EXPECT_EQ(params.wrench().friction, 0.4);
  const PlanResult r = plan(problem, params);
  ASSERT_FALSE(r.grasps.empty());
  // The reported epsilon is that of a 0.4 friction cone.
  const PlannedGrasp& g = r.grasps[0];
  const double radius = std::max(problem.object().radius_m, 1e-3);
  const WrenchQuality q = wrench_quality(g.closed.contacts, problem.object().centre_O, radius, {0.4, 8});
  EXPECT_EQ(q.force_closure, g.quality.force_closure);
  EXPECT_DOUBLE_EQ(q.epsilon, g.quality.epsilon);
  // plan() refuses params whose problem part is not the problem's.
  params.problem.friction = 1.0;
  EXPECT_THROW(plan(problem, params), std::invalid_argument);
}

TEST(Plan, RealMugRecording) {
  const std::string path = test::pcl_data() + "/table_scene_mug_stereo_textured.pcd";
  GRASPGA_REQUIRE_FILE(path);
  const Perceived3 mug = perceive_file(path);
  const GraspProblem problem(hand("barrett"), mug.model, ProblemParams{});
  PlannerParams params;
  params.search.threads = 2;
  const PlanResult r = plan(problem, params);
  ASSERT_FALSE(r.grasps.empty());
  // The top grasp is at the mug (Q well under the 100 mm limit) and holds on its model.
  const PlannedGrasp& top = r.grasps[0];
  EXPECT_LT(top.pregrasp.q_mm, 90.0);
  EXPECT_TRUE(holds(top));
  EXPECT_GT(top.quality.epsilon, 0.01);
}

TEST(Plan, RealKinectFrameFromTheSharedData) {
  const std::string path = test::shared_data() + "/grabber_frame/frame_20121214T142255.814212.pcd";
  GRASPGA_REQUIRE_FILE(path);
  // The box (object 1) is the graspable one; the laptop is too big for the hand.
  SegmentationParams seg;
  seg.cluster.max_extent_m = 0.8f;
  TargetSelector box;
  box.mode = TargetSelector::Mode::kIndex;
  box.index = 1;
  const Perceived3 frame = perceive_file(path, box, seg);
  const GraspProblem problem(hand("barrett"), frame.model, ProblemParams{});
  PlannerParams params;
  params.search.threads = 2;
  const PlanResult r = plan(problem, params);
  ASSERT_FALSE(r.grasps.empty());
  EXPECT_NE(r.status, PlanStatus::kNoPregrasp);
}

/// Scenes where the top grasp holds on the ground truth, per configuration.
std::map<std::string, int> holds_per_config(const BenchmarkParams& bp, const std::vector<BenchmarkConfig>& configs) {
  std::map<std::string, int> holds;
  run_benchmark(bp, configs, [&](const BenchmarkRow& r) { holds[r.config] += r.holds(); });
  return holds;
}

TEST(Benchmark, TheDefaultPlannerHoldsFarMoreOftenThanThePapers) {
  // 8 scenes (4 objects, 2 views) planned with the default budget: the paper's planner and
  // the default one (closure objective, executed grasps ranked by epsilon), judged on the
  // truth. Measured: the default 8 of 8, the paper's planner 0.
  BenchmarkParams bp;
  bp.objects = {"glass", "bottle", "mustard", "gelatin"};
  bp.ycb_dir = test::shared_data() + "/ycb";
  GRASPGA_REQUIRE_FILE(bp.ycb_dir + "/mustard_bottle");
  bp.poses = 1;
  PlannerParams common;
  common.selection.top = 1;
  common.search.threads = 2;
  const auto holds = holds_per_config(
      bp, {parse_benchmark_config("paper", common), parse_benchmark_config("closure:epsilon", common)});
  RecordProperty("paper_holds", holds.at("paper"));
  RecordProperty("default_holds", holds.at("closure:epsilon"));
  EXPECT_GE(holds.at("closure:epsilon"), 6) << "of 8";
  EXPECT_GE(holds.at("closure:epsilon"), holds.at("paper") + 4);
}

TEST(Benchmark, OnTheTruthTheGlassHoldsAndEveryCandidateIsJudged) {
  // Planned on the truth itself (oracle), a glass holds with the default planner; with
  // all_candidates every ranked candidate is judged on the truth, the first being the top.
  BenchmarkParams bp;
  bp.objects = {"glass"};
  bp.poses = bp.views = 1;
  bp.oracle = bp.all_candidates = true;
  PlannerParams common;
  common.selection.top = 1;
  common.search.threads = 2;
  std::vector<BenchmarkRow> rows;
  std::vector<CandidateRow> candidates;
  const BenchmarkSummary sum = run_benchmark(
      bp, {parse_benchmark_config("closure:epsilon", common)}, [&](const BenchmarkRow& r) { rows.push_back(r); },
      [&](const CandidateRow& c) { candidates.push_back(c); });
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_TRUE(rows[0].holds());
  ASSERT_GT(candidates.size(), 5u);
  EXPECT_EQ(candidates[0].rank, 0u);
  EXPECT_EQ(candidates[0].q_mm, rows[0].q_mm);
  EXPECT_EQ(candidates[0].gt_force_closure, rows[0].gt_force_closure);
  // Each candidate's contacts on inferred surface: those over 1 cm from every observed point
  // of the perceived model (a glass seen from one side: the far side is inferred).
  std::size_t inferred = 0;
  for (const CandidateRow& c : candidates) {
    EXPECT_LE(c.contacts_on_inferred, c.model_contacts);
    EXPECT_EQ(c.contacts_on_inferred > 0, c.farthest_from_observed_mm > 1000.0 * kObservedWithinM) << c.rank;
    inferred += c.contacts_on_inferred;
  }
  EXPECT_GT(inferred, 0u) << "no candidate touches the glass's unseen side";
  const auto& ct = sum.candidates.at({"barrett", "closure:epsilon"});
  EXPECT_EQ(ct.scenes_reachable, 1);
  EXPECT_GE(ct.model_holds, ct.model_and_truth_hold);
  const std::string md = sum.markdown();
  EXPECT_NE(md.find("| barrett | closure:epsilon | 1/1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("scenes where some candidate holds"), std::string::npos) << md;
}

TEST(Plan, DepthImageAndItsPcdGiveTheSameObjectAndComparableGrasps) {
  const std::string dir = test::temp_dir("plan_pcd");
  const auto g = test::generate({"bottle"}, {}, 4);
  scenegen::write_scene(dir + "/scene", g.spec, g.render, true);
  const Perceived3 a = perceive_file(dir + "/scene/depth.png"), b = perceive_file(dir + "/scene/cloud.pcd");
  EXPECT_LT((a.model.X_CO.translation() - b.model.X_CO.translation()).norm(), 0.003f);
  PlannerParams params;
  params.search.threads = 2;
  const GraspProblem pa(hand("barrett"), a.model, params.problem), pb(hand("barrett"), b.model, params.problem);
  const PlanResult ra = plan(pa, params), rb = plan(pb, params);
  // The ranking is by the executed grasp, so the two top grasps need not be the same family:
  // both must hold on the model, and the searches' best fitness must agree.
  ASSERT_FALSE(ra.grasps.empty());
  ASSERT_FALSE(rb.grasps.empty());
  EXPECT_TRUE(holds(ra.grasps[0]));
  EXPECT_TRUE(holds(rb.grasps[0]));
  EXPECT_LT(ra.search.best.fitness, 100.0);
  EXPECT_NEAR(ra.search.best.fitness, rb.search.best.fitness, 10.0);
}

TEST(Benchmark, ConfigurationsByName) {
  const PlannerParams common;
  const BenchmarkConfig paper = parse_benchmark_config("paper", common);
  EXPECT_EQ(paper.params.search.objective.kind, ObjectiveKind::kQ);
  EXPECT_EQ(paper.params.ranking.by, RankBy::kQ);
  EXPECT_EQ(paper.params.problem.space, SpaceKind::kPaper);
  const BenchmarkConfig opp = parse_benchmark_config("opposition:q", common);
  EXPECT_EQ(opp.params.search.objective.kind, ObjectiveKind::kOpposition);
  EXPECT_EQ(opp.params.ranking.by, RankBy::kQ);
  EXPECT_EQ(opp.params.problem.space, SpaceKind::kAuto);
  for (const char* bad : {"q:beauty", "sideways", "beauty:q"}) {
    try {
      parse_benchmark_config(bad, common);
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kUsage) << bad;
    }
  }
}

}  // namespace
}  // namespace graspga
