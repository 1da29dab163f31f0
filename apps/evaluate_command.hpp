#pragma once
// `graspga evaluate`: plan on generated scenes from the partial view, judge on the ground truth.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "graspga/planner/pipeline.hpp"
#include "graspga/scenegen/scenegen.hpp"

#include "refinement_options.hpp"

namespace graspga::app {

struct EvaluateOptions {
  std::vector<std::string> hands{"barrett"};
  std::vector<std::string> configs{"paper", "q:epsilon", "closure:epsilon"};
  std::vector<std::string> objects = scenegen::benchmark_object_names();
  std::string ycb_dir;
  int poses = 2, views = 2;
  std::int64_t evaluations = 100000;
  std::uint64_t seed = 1;
  int threads = 0;
  double friction = 1.0;
  // The others default to those of `graspga plan` (PlanRequest{} and graspga::defaults).
  double clearance_mm = 1000.0 * defaults::kClearanceM;
  std::string space = defaults::kSpace;
  std::string mesh = to_string(ReconstructionParams{}.mesh);
  int candidates = static_cast<int>(PlanRequest{}.epsilon_candidates);
  double closure_weight_mm = PlanRequest{}.objective.closure_weight_mm;
  double standoff_mm = 1000.0 * PlanRequest{}.standoff_m;
  int restarts = PlanRequest{}.restarts;
  double hidden_margin_mm = 0;
  double robust_shift_mm = 0;
  double refine_sigma = PlanRequest{}.refine_sigma;
  RefinementOptions refinement;
  double closure_opposition_mm = 0;
  std::string out = "out/evaluate";
  bool quiet = false;
  bool pictures = false;
  bool oracle = false;
  bool all_candidates = false;
};

void add_evaluate_command(CLI::App& app, EvaluateOptions& o);
int run_evaluate(const EvaluateOptions& o);

}  // namespace graspga::app
