#pragma once
// The escalation options (PlanRequest::escalate_below), shared by `graspga plan` and
// `graspga evaluate`.
#include <CLI/CLI.hpp>

#include "graspga/planner/pipeline.hpp"

namespace graspga::app {

struct EscalationOptions {
  double below = PlanRequest{}.escalate_below;
  int candidates = static_cast<int>(PlanRequest{}.escalate_candidates);
  int steps = PlanRequest{}.escalate_steps;

  void add_to(CLI::App* cmd) {
    cmd->add_option("--escalate-below", below,
                    "with epsilon ranking: when the best grasp does not hold on the model, or holds with an epsilon "
                    "below this, refine more grasps for longer (--escalate, --escalate-steps); 0: off")
        ->capture_default_str()->check(CLI::Range(0.0, 10.0));
    cmd->add_option("--escalate", candidates, "escalation: the best N grasps climb further")
        ->capture_default_str()->check(CLI::Range(0, 1000));
    cmd->add_option("--escalate-steps", steps, "escalation: steps of each climb")
        ->capture_default_str()->check(CLI::Range(0, 10000));
  }
  void apply_to(PlanRequest& req) const {
    req.escalate_below = below;
    req.escalate_candidates = static_cast<std::size_t>(candidates);
    req.escalate_steps = steps;
  }
};

}  // namespace graspga::app
