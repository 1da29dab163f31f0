#pragma once
// `graspga plan`: sensor data in, pregrasps and closed grasps out (the pipeline's run).
#include <CLI/CLI.hpp>
#include <set>
#include <string>

#include "graspga/pipeline/params.hpp"
#include "segment_command.hpp"

namespace graspga::app {

struct PlanOptions {
  PipelineParams pipeline;  // bound option by option (param_binding.hpp)
  std::string out = "out/plan";
  bool quiet = false;
  bool print_config = false;
  CLI::App* command = nullptr;
  /// The options given (command line, --config) or set by --paper (resolve_plan_options()).
  std::set<std::string> given;
};

void add_plan_command(CLI::App& app, PlanOptions& o);
int run_plan(PlanOptions& o);

/// The options in force: --config applied, then the --paper preset, then every check.
/// @throws Error(kUsage).
void resolve_plan_options(PlanOptions& o);

}  // namespace graspga::app
