// graspga: vision-driven grasp planning from the command line.
#include <CLI/CLI.hpp>
#include <iostream>

#include "graspga/core/error.hpp"
#include "exit_codes.hpp"
#include "evaluate_command.hpp"
#include "hands_command.hpp"
#include "plan_command.hpp"
#include "score_command.hpp"
#include "segment_command.hpp"

int main(int argc, char** argv) {
  using namespace graspga;
  CLI::App app{
      "graspga: a grasp planner driven by vision. A depth image or a PCD/PLY cloud goes in; the table is\n"
      "removed, the object segmented and meshed; a genetic algorithm plans the pregrasp.\n"
      "Units: metres and the camera optical frame at every interface.\n"
      "Exit codes: 0 ok, 1 internal error, 2 bad usage, 3 bad input file, 4 empty cloud after filtering,\n"
      "5 no table plane, 6 no object on the table, 7 cannot write output, 8 no collision-free pregrasp."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "graspga 0.1.0");
  app::SegmentOptions seg;
  app::add_segment_command(app, seg);
  app::HandsOptions hands;
  app::add_hands_command(app, hands);
  app::PlanOptions plan;
  app::add_plan_command(app, plan);
  app::EvaluateOptions evaluate;
  app::add_evaluate_command(app, evaluate);
  app::ScoreOptions score;
  app::add_score_command(app, score);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return app::kExitUsage;
  }
  try {
    if (app.got_subcommand("segment")) return app::run_segment(seg);
    if (app.got_subcommand("hands")) return app::run_hands(hands);
    if (app.got_subcommand("plan")) return app::run_plan(plan);
    if (app.got_subcommand("evaluate")) return app::run_evaluate(evaluate);
    if (app.got_subcommand("score")) return app::run_score(score);
  } catch (const Error& e) {
    std::cerr << "graspga: error: " << e.what() << "\n";
    return app::exit_code(e.kind());
  } catch (const std::exception& e) {
    std::cerr << "graspga: internal error: " << e.what() << "\n";
    return app::kExitInternal;
  }
  return 0;
}
