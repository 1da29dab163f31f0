#include "graspga/pipeline/pipeline.hpp"

#include <chrono>
#include <stdexcept>

#include "plan_run.hpp"

namespace graspga {
using Clock = std::chrono::steady_clock;

namespace {

double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

}  // namespace

Perceived perceive_source(const PerceptionParams& po, Source source) {
  if (source.inputs.size() == 1) {
    if (!source.X_WC.empty()) throw Error(ErrorKind::kUsage, "one input given with camera poses: poses are for views");
    return perceive_loaded(std::move(source.inputs[0]), po.seg, po.selector());
  }
  if (source.inputs.size() > 1) {
    std::vector<std::string> names;
    for (std::size_t k = 0; k < source.inputs.size(); ++k) names.push_back("view " + std::to_string(k));
    return perceive_loaded_views(std::move(source.inputs), source.X_WC, names, po.fusion, po.seg, po.selector());
  }
  if (!po.multi_view()) return perceive(po.input, po.seg, po.selector());
  if (!source.X_WC.empty()) return perceive_views(po.view_specs(), source.X_WC, po.fusion, po.seg, po.selector());
  return perceive_views(po.view_specs(), po.poses, po.fusion, po.seg, po.selector());
}

nlohmann::json PlanProducts::timings(double write_ms, double total_ms) const {
  return {{"load", perceived.load_ms},
          {"segmentation", perceived.segment_ms},
          {"reconstruction", reconstruction_ms},
          {"problem_setup", problem_setup_ms},
          {"search", result.search_ms},
          {"verify_close_score", result.finish_ms},
          {"write", write_ms},
          {"total", total_ms}};
}

std::unique_ptr<PlanProducts> plan_perceived(const PerceptionParams& po, const PlannerParams& params, HandModel hand,
                                             Perceived perceived, const ProgressCallback& progress) {
  if (perceived.target < 0) throw std::invalid_argument("plan_perceived: no target object");
  auto p = std::make_unique<PlanProducts>();
  p->perception = po;
  p->params = params;
  p->perceived = std::move(perceived);
  const auto t2 = Clock::now();
  p->model = std::make_unique<ObjectModel>(build_target_model(p->perceived, p->perceived.target, po.recon));
  const auto t3 = Clock::now();
  p->problem = std::make_unique<GraspProblem>(std::move(hand), *p->model, params.problem, params.search.threads);
  const auto t4 = Clock::now();
  p->reconstruction_ms = ms(t2, t3);
  p->problem_setup_ms = ms(t3, t4);
  p->result = plan(*p->problem, params, progress);
  const detail::PlanRun run{p->perception, p->params, p->perceived, *p->model, *p->problem, p->result};
  p->grasps = detail::grasps_json(run);
  return p;
}

Error no_pregrasp_error(const PlanResult& result) {
  std::string msg = "no collision-free pregrasp found (" + std::to_string(result.search.evaluations) + " evaluations)";
  for (const auto& r : result.diagnosis) msg += "; " + r;
  return Error(ErrorKind::kNoPregrasp, msg);
}
std::vector<std::string> input_files(const InputSpec& in, std::vector<std::string> extra) {
  extra.insert(extra.end(), {in.path, in.intrinsics_path, in.rgb_path});
  return extra;
}

std::vector<std::string> input_files(const PerceptionParams& po, std::vector<std::string> extra) {
  for (const auto& s : po.view_specs()) extra = input_files(s, extra);
  extra.insert(extra.end(), po.poses.begin(), po.poses.end());
  return extra;
}

}  // namespace graspga
