#pragma once
// `graspga evaluate`: plan on generated scenes from the partial view, judge on the ground truth
// (the benchmark itself is graspga/evaluation/benchmark.hpp).
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "graspga/evaluation/benchmark.hpp"

namespace graspga::app {

struct EvaluateOptions {
  BenchmarkParams benchmark;
  PlannerParams params = [] {  // the defaults of `graspga plan`; one grasp judged per plan
    PlannerParams p;
    p.selection.top = 1;
    return p;
  }();
  std::vector<std::string> configs{"paper", "q:epsilon", "closure:epsilon"};
  std::string mesh = to_string(ReconstructionParams{}.mesh);
  std::string out = "out/evaluate";
  bool quiet = false;
  bool pictures = false;
  double pose_noise_mm = 2.0, pose_noise_deg = 0.5;  ///< multi-view: the given poses' error (sigma per axis)
  double arm_noise_mm = 0.5, arm_noise_deg = 0.1;    ///< multi-view: each view's own pose error (sigma per axis)
};

void add_evaluate_command(CLI::App& app, EvaluateOptions& o);
int run_evaluate(EvaluateOptions& o);

}  // namespace graspga::app
