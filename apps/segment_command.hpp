#pragma once
// `graspga segment`: options and the run function (apps/ parses, calls the pipeline, prints).
#include <CLI/CLI.hpp>
#include <string>

#include "graspga/pipeline/params.hpp"

namespace graspga::app {

/// The input (INPUT: one file, or several views) and every perception field (visit()).
void add_perception_options(CLI::App& cmd, PerceptionParams& o);

struct SegmentOptions {
  PerceptionParams perception;
  std::string out;
  bool quiet = false;
  bool print_config = false;
  std::string config;
  CLI::App* command = nullptr;
};

void add_segment_command(CLI::App& app, SegmentOptions& o);
int run_segment(SegmentOptions& o);

/// The plane report on stdout (unless quiet), the warnings on stderr.
void print_perception(const Perceived& perceived, bool quiet);

}  // namespace graspga::app
