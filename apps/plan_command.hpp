#pragma once
// `graspga plan`: sensor data in, pregrasps and closed grasps out.
#include <CLI/CLI.hpp>
#include <string>

#include "graspga/planner/plan/params.hpp"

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

}  // namespace graspga::app
