#pragma once
// `graspga evaluate`: plan on generated scenes from the partial view, judge on the ground truth.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace graspga::app {

struct EvaluateOptions {
  std::vector<std::string> hands{"barrett"};
  std::vector<std::string> configs{"q:q", "opposition:epsilon"};
  std::vector<std::string> objects{"glass", "saucer", "toothpaste", "bottle", "mustard", "gelatin"};
  std::string ycb_dir;
  int poses = 2, views = 2;
  std::int64_t evaluations = 100000;
  std::uint64_t seed = 1;
  int threads = 0;
  double friction = 1.0;
  double clearance_mm = 1.0;
  std::string space = "paper";
  int candidates = 20;
  double closure_weight_mm = 200.0;
  double standoff_mm = 0;
  int restarts = 1;
  std::string out = "out/evaluate";
  bool quiet = false;
  bool pictures = false;
};

void add_evaluate_command(CLI::App& app, EvaluateOptions& o);
int run_evaluate(const EvaluateOptions& o);

}  // namespace graspga::app
