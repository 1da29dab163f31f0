#pragma once
// `graspga plan`: sensor data in, pregrasps and closed grasps out.
#include <CLI/CLI.hpp>
#include <string>

#include "graspga/planner/pipeline.hpp"

#include "refinement_options.hpp"
#include "segment_command.hpp"

namespace graspga::app {

struct PlanOptions {
  PerceptionOptions perception;
  std::string hand = "barrett";
  std::string planner = "ga";
  std::string objective = to_string(PlanRequest{}.objective.kind);
  std::int64_t evaluations = 0;   // 0: the default budget (generations unset too)
  std::int64_t generations = 0;
  double max_seconds = 0;
  std::uint64_t seed = 1;
  int threads = 0;                // 0: all cores
  int top = 5;
  std::string out = "out/plan";
  std::string space = defaults::kSpace;
  int population = 100;
  double p_crossover = 0.8, p_mutation = 0.1;
  double friction = 1.0;
  double max_q_mm = 100.0;
  double clearance_mm = 1000.0 * defaults::kClearanceM;
  std::string rank_by = PlanRequest{}.rank_by_epsilon ? "epsilon" : "q";
  double standoff_mm = 1000.0 * PlanRequest{}.standoff_m;
  int restarts = PlanRequest{}.restarts;
  RefinementOptions refinement;
  int candidates = static_cast<int>(PlanRequest{}.epsilon_candidates);
  double hidden_margin_mm = 0;
  double closure_weight_mm = PlanRequest{}.objective.closure_weight_mm;
  bool paper = false;  // the paper's planner as a whole
  bool quiet = false;
  bool print_config = false;
  std::string config;
  CLI::App* command = nullptr;
};

/// The default evaluation budget of `graspga plan` (docs/cli.md: about 1 s end to end).
constexpr std::int64_t kDefaultEvaluations = 100000;

void add_plan_command(CLI::App& app, PlanOptions& o);
int run_plan(PlanOptions& o);

}  // namespace graspga::app
