#include "plan_command.hpp"

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "graspga/core/error.hpp"
#include "graspga/core/output_folder.hpp"
#include "graspga/pipeline/outputs.hpp"
#include "graspga/pipeline/pipeline.hpp"
#include "graspga/pipeline/result_json.hpp"
#include "param_binding.hpp"
#include "yaml_config.hpp"

namespace graspga::app {
namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

void add_plan_command(CLI::App& app, PlanOptions& o) {
  auto* cmd = app.add_subcommand("plan",
                                 "segment the scene, model the target object, and plan pregrasps and grasps; "
                                 "write grasps.json, view.html (3-D, open it in a browser), scene.ply, overlay.png and "
                                 "the convergence history");
  o.command = cmd;
  add_perception_options(*cmd, o.pipeline.perception);
  CliBinder binder(*cmd);
  visit_plan(binder, o.pipeline);
  visit_frame(binder, o.pipeline.perception);
  cmd->add_option("--out", o.out, "output folder (created)")->capture_default_str();
  cmd->add_flag("-q,--quiet", o.quiet, "no progress bar, no summary");
  cmd->add_flag("--paper", o.pipeline.paper,
                "the paper's planner as a whole: --objective q --rank-by q --space paper --clearance 1 "
                "--standoff 0 --restarts 1 --refine 0 --escalate-below 0 (options given explicitly, "
                "or in --config, still win)");
  cmd->add_flag("--print-config", o.print_config, "print the options in force with their units and exit");
  cmd->add_option("--config", o.pipeline.config,
                  "YAML file with any of these options by long name (flags override it), "
                  "e.g. 'hand: human'");
}

namespace {

double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

/// Progress on a terminal: one line rewritten in place, at most 10 times a second.
class ProgressBar {
 public:
  ProgressBar(bool enabled, std::int64_t budget) : enabled_(enabled && ::isatty(STDERR_FILENO)), budget_(budget) {}
  void update(const HistoryRow& row) {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double s = std::chrono::duration<double>(now - start_).count();
    const double rate = s > 0 ? static_cast<double>(row.evaluations) / s : 0;
    const double frac =
        budget_ > 0 ? std::min(1.0, static_cast<double>(row.evaluations) / static_cast<double>(budget_)) : 0;
    const int bar = static_cast<int>(30 * frac);
    std::fprintf(stderr, "\r[%s%s] gen %lld  best %s%.2f mm  %.0fk eval/s  %.1f s left   ",
                 std::string(static_cast<std::size_t>(bar), '#').c_str(),
                 std::string(static_cast<std::size_t>(30 - bar), '.').c_str(), static_cast<long long>(row.generation),
                 row.best_so_far >= 1000 ? "(colliding) " : "",
                 row.best_so_far >= 1000 ? row.best_so_far - 1000 : row.best_so_far, rate / 1000,
                 rate > 0 && budget_ > 0 ? static_cast<double>(budget_ - row.evaluations) / rate : 0.0);
    shown_ = true;
  }
  void finish() {
    if (shown_) std::fprintf(stderr, "\r%100s\r", "");
  }

 private:
  bool enabled_;
  std::int64_t budget_;
  bool shown_ = false;
  Clock::time_point start_ = Clock::now(), last_{};
};

void print_summary(const PlanProducts& run, const std::vector<std::string>& warnings, const std::string& grasps_path,
                   double total_ms) {
  const PlanResult& r = run.result;
  const PlannerParams& p = run.params;
  const Pregrasp& best = r.grasps[0].pregrasp;
  const PlannedGrasp& c = r.grasps[0];
  std::cout << "object " << run.perceived.target << ": " << run.model->points_C.size() << " points ("
            << run.model->observed_count() << " observed), "
            << static_cast<int>(std::lround(1000 * run.problem->object().extent_O_m.z())) << " mm tall\n"
            << r.search.planner << " with " << run.problem->hand().name << ": " << r.search.evaluations
            << " evaluations in " << std::fixed << std::setprecision(2) << r.search.seconds << " s (" << r.threads
            << " threads, seed " << p.search.seed << "), " << to_string(r.search.status) << "\n"
            << "best pregrasp: Q = " << best.q_mm << " mm (mean over " << run.problem->hand().contacts.size()
            << " contacts)\n"
            << "executed on the model: start " << std::setprecision(0) << 1000 * c.start.distance_m
            << " mm back, approach " << 1000 * c.closed.approach_m << " mm, closed: " << c.closed.contacts.size()
            << " contacts, " << std::setprecision(3)
            << (c.quality.force_closure ? "force closure, epsilon " + std::to_string(c.quality.epsilon)
                                        : std::string("no force closure"))
            << "\n";
  if (p.ranking.by == RankBy::kEpsilon && p.refinement.candidates > 0 && p.refinement.steps > 0) {
    int improved = 0, holding = 0;
    for (const auto& g : r.grasps) {
      improved += g.refined_steps > 0;
      holding += g.holds();
    }
    std::cout << "refinement (" << p.refinement.steps << " steps for each of the best " << p.refinement.candidates
              << "): " << improved << " of the " << r.grasps.size() << " reported improved on the model; " << holding
              << " hold on the model\n";
  }
  if (r.escalated)
    std::cout << "escalation: the best grasp was weak on the model (no force closure, or epsilon below "
              << p.escalation.below << "), so the best " << p.escalation.candidates << " climbed " << r.escalation_steps
              << " steps more"
              << (r.escalation_steps < p.escalation.steps ? " (then the best held with that epsilon: stopped)" : "")
              << "\n";
  for (const auto& w : warnings) std::cout << "warning: " << w << "\n";
  std::cout << r.grasps.size() << " pregrasp(s) written to " << grasps_path << " in " << static_cast<int>(total_ms)
            << " ms\n";
}
}  // namespace

void resolve_plan_options(PlanOptions& o) {
  if (!o.pipeline.config.empty()) apply_config_file(*o.command, o.pipeline.config);
  o.given = given_options(*o.command);
  if (o.pipeline.paper) {
    const std::set<std::string> preset = apply_preset(o.pipeline.planner, PlannerParams::paper(), o.given);
    o.given.insert(preset.begin(), preset.end());
  }
  o.pipeline.planner.validate();
}

int run_plan(PlanOptions& o) {
  resolve_plan_options(o);
  if (o.print_config) {
    std::cout << describe_params(o.pipeline, o.given) << describe_options(*o.command, param_names(o.pipeline));
    return 0;
  }
  const PerceptionParams po = plan_perception(o.pipeline);
  const PlannerParams& params = o.pipeline.planner;
  const std::string hand_path = find_hand(o.pipeline.hand);
  HandModel hand = load_hand(hand_path);  // a bad hand fails before any work
  // The output folder too: writable, and nothing there that graspga did not write.
  OutputFolder out(o.out, plan_outputs(), input_files(po, {o.pipeline.config, hand_path, hand.urdf_path}));
  const auto t0 = Clock::now();
  Perceived perceived = perceive_source(po);
  print_perception(perceived, o.quiet);
  if (perceived.target < 0) {  // nothing to plan on: the segmentation is what the user needs to see
    std::vector<ObjectModel> models;
    for (const auto& obj : perceived.scene.objects) models.push_back(build_target_model(perceived, obj.id, po.recon));
    json sj = segments_json(po, perceived, models);
    write_segmentation(out, perceived, models, sj);
    throw Error(ErrorKind::kUsage, perceived.target_error + " (the segmentation was written to " + o.out + ")");
  }
  const Termination budget = params.search.termination();
  ProgressBar bar(!o.quiet, budget.max_evaluations ? budget.max_evaluations
                                                   : budget.max_generations * (params.search.ga.population + 2));
  const std::unique_ptr<PlanProducts> products = plan_perceived(po, params, std::move(hand), std::move(perceived),
                                                                [&](const HistoryRow& row) { bar.update(row); });
  bar.finish();

  const json j = write_plan_outputs(out, *products, t0);
  const PlanResult& result = products->result;
  const auto t7 = Clock::now();
  if (result.status == PlanStatus::kNoPregrasp) throw no_pregrasp_error(result);
  if (!o.quiet) {
    const std::size_t perception_warnings = products->perceived.warnings.size();
    std::vector<std::string> plan_warnings;
    if (j.contains("warnings"))
      for (std::size_t k = perception_warnings; k < j["warnings"].size(); ++k)
        plan_warnings.push_back(j["warnings"][k].get<std::string>());
    print_summary(*products, plan_warnings, (fs::path(o.out) / "grasps.json").string(), ms(t0, t7));
  }
  return 0;
}

}  // namespace graspga::app
