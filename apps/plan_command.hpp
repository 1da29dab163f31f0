#pragma once
// `graspga plan`: sensor data in, pregrasps and closed grasps out.
#include <CLI/CLI.hpp>
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "graspga/core/error.hpp"
#include "graspga/planner/plan/params.hpp"
#include "graspga/planner/plan/planner.hpp"
#include "graspga/planner/problem/grasp_problem.hpp"

#include "segment_command.hpp"

namespace graspga::app {

struct PlanOptions {
  PerceptionOptions perception;
  std::string hand = "barrett";
  PlannerParams params;  // bound option by option (param_binding.hpp)
  std::string out = "out/plan";
  bool paper = false;  // the paper's planner as a whole (PlannerParams::paper())
  bool quiet = false;
  bool print_config = false;
  std::string config;
  CLI::App* command = nullptr;
};

void add_plan_command(CLI::App& app, PlanOptions& o);
int run_plan(PlanOptions& o);

/// The options in force: --config applied, then the --paper preset, then every check.
/// @throws Error(kUsage).
void resolve_plan_options(PlanOptions& o);

/// A plan from a perceived input to its result, everything owned together (GraspProblem is
/// neither copied nor moved): what `plan` writes its files from, and what the Python module
/// returns.
struct PlanProducts {
  PerceptionOptions perception;  ///< as resolved (finalize() applied)
  PlannerParams params;
  Perceived perceived;
  std::unique_ptr<ObjectModel> model;
  std::unique_ptr<GraspProblem> problem;
  PlanResult result;
  /// grasps.json (docs/formats.md) less `timings_ms`.
  nlohmann::json grasps;
  double reconstruction_ms = 0, problem_setup_ms = 0;
  /// grasps.json's `timings_ms`, with `write_ms` (0 when nothing was written) and `total_ms`.
  nlohmann::json timings(double write_ms, double total_ms) const;
};

/// Models the perceived target, builds the problem and plans: the steps of `plan` after
/// perception. `perceived.target` must be an object's id (>= 0).
std::unique_ptr<PlanProducts> plan_perceived(const PerceptionOptions& po, const PlannerParams& params, HandModel hand,
                                             Perceived perceived, const ProgressCallback& progress = {});

/// The names `plan` writes (OutputFolder patterns).
const std::vector<std::string>& plan_outputs();

/// Writes a plan's files into `out` (grasps.json last, with its timings_ms; `t0` is the
/// plan's start, for the total) and returns grasps.json as written.
nlohmann::json write_plan_outputs(OutputFolder& out, const PlanProducts& products,
                                  std::chrono::steady_clock::time_point t0);

/// The Error(kNoPregrasp) that `plan` ends with when no pregrasp was found: the evaluations
/// and the diagnosis on one line.
Error no_pregrasp_error(const PlanResult& result);

}  // namespace graspga::app
