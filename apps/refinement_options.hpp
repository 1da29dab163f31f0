#pragma once
// The refinement and escalation options (PlanRequest::refine_candidates, escalate_below),
// shared by `graspga plan` and `graspga evaluate`.
#include <CLI/CLI.hpp>

#include "graspga/planner/pipeline.hpp"

namespace graspga::app {

struct RefinementOptions {
  int refine = static_cast<int>(PlanRequest{}.refine_candidates);
  int refine_steps = PlanRequest{}.refine_steps;
  double escalate_below = PlanRequest{}.escalate_below;
  int escalate = static_cast<int>(PlanRequest{}.escalate_candidates);
  int escalate_steps = PlanRequest{}.escalate_steps;

  void add_to(CLI::App* cmd) {
    cmd->add_option("--refine", refine, "with epsilon ranking: refine the best N executed grasps by a hill climb "
                                        "on the model (perturbed, executed again, kept when closer to holding); 0: off")
        ->capture_default_str()->check(CLI::Range(0, 1000));
    cmd->add_option("--refine-steps", refine_steps, "steps of each refinement hill climb")
        ->capture_default_str()->check(CLI::Range(0, 10000));
    cmd->add_option("--escalate-below", escalate_below,
                    "with epsilon ranking: when the best grasp does not hold on the model, or holds with an epsilon "
                    "below this, refine more grasps for longer (--escalate, --escalate-steps); 0: off")
        ->capture_default_str()->check(CLI::Range(0.0, 10.0));
    cmd->add_option("--escalate", escalate, "escalation: the best N grasps climb further")
        ->capture_default_str()->check(CLI::Range(0, 1000));
    cmd->add_option("--escalate-steps", escalate_steps, "escalation: steps of each climb")
        ->capture_default_str()->check(CLI::Range(0, 10000));
  }
  void apply_to(PlanRequest& req) const {
    req.refine_candidates = static_cast<std::size_t>(refine);
    req.refine_steps = refine_steps;
    req.escalate_below = escalate_below;
    req.escalate_candidates = static_cast<std::size_t>(escalate);
    req.escalate_steps = escalate_steps;
  }
};

}  // namespace graspga::app
