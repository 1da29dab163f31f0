#include "plan_command.hpp"

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "graspga/core/atomic_file.hpp"
#include "graspga/core/error.hpp"
#include "graspga/core/parallel.hpp"
#include "graspga/perception/io.hpp"
#include "graspga/perception/plot.hpp"
#include "graspga/perception/scene_view.hpp"
#include "graspga/planner/hand/hand_mesh.hpp"
#include "graspga/planner/plan/planner.hpp"
#include "param_binding.hpp"
#include "view_page.hpp"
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
  add_perception_options(*cmd, o.perception);
  cmd->add_option("--hand", o.hand, "hand: barrett, human, parallel, a name on GRASPGA_HAND_PATH, or a sidecar .yaml")
      ->capture_default_str();
  CliBinder binder(*cmd);
  visit(binder, o.params);
  cmd->add_option("--frame", o.perception.frame,
                  "several views: the frame of the poses in grasps.json and of scene.ply: camera (the first view's "
                  "camera frame; the *_world poses beside them) or world (the views' world W, the poses' frame)")
      ->check(CLI::IsMember({"camera", "world"}))
      ->capture_default_str();
  cmd->add_option("--out", o.out, "output folder (created)")->capture_default_str();
  cmd->add_flag("-q,--quiet", o.quiet, "no progress bar, no summary");
  cmd->add_flag("--paper", o.paper,
                "the paper's planner as a whole: --objective q --rank-by q --space paper --clearance 1 "
                "--standoff 0 --restarts 1 --refine 0 --escalate-below 0 (options given explicitly, "
                "or in --config, still win)");
  cmd->add_flag("--print-config", o.print_config, "print the options in force with their units and exit");
  cmd->add_option("--config", o.config,
                  "YAML file with any of these options by long name (flags override it), "
                  "e.g. 'hand: human'");
}

namespace {

json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json pose_json(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  json m = json::array();
  for (int i = 0; i < 4; ++i) m.push_back(json::array({X(i, 0), X(i, 1), X(i, 2), X(i, 3)}));
  return {{"position_m", vec3(X.translation())},
          {"quaternion_xyzw", json::array({q.x(), q.y(), q.z(), q.w()})},
          {"matrix", m}};
}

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

/// Everything a plan's outputs are made of.
struct PlanRun {
  const PerceptionOptions& perception;
  const PlannerParams& params;
  const Perceived& perceived;
  const ObjectModel& model;
  const GraspProblem& problem;
  const PlanResult& result;
};

/// One reported grasp. Poses in O, and in the output frame: the camera frame C (F with
/// several views; then, with X_WF, also in W as *_world) or, when `world`, in W only.
json grasp_json(const HandModel& hand, const ObjectModel& model, const PlannedGrasp& c, std::size_t rank,
                double friction, const Eigen::Isometry3d* X_WF, bool world) {
  const Eigen::Isometry3d X_out_O = world ? *X_WF * model.X_CO.cast<double>() : model.X_CO.cast<double>();
  const std::string in = world ? "_world" : "_camera";
  std::vector<Eigen::Vector3d> contact_points;
  for (const auto& gc : c.closed.contacts) contact_points.push_back(gc.p_O);
  const ObservedSupport seen = observed_support(model, contact_points);
  const Pregrasp& p = c.pregrasp;
  json dofs = json::object(), joints = json::object(), cdofs = json::object(), cjoints = json::object(),
       sdofs = json::object();
  for (int d = 0; d < hand.dof_count(); ++d) {
    dofs[hand.dofs[static_cast<std::size_t>(d)].name] = p.dofs[d];
    sdofs[hand.dofs[static_cast<std::size_t>(d)].name] = c.start.dofs[d];
    cdofs[hand.dofs[static_cast<std::size_t>(d)].name] = c.closed.dofs[d];
  }
  for (std::size_t k = 0; k < hand.joints.size(); ++k) {
    if (hand.joints[k].type == JointType::kFixed) continue;
    joints[hand.joints[k].name] = p.joints[static_cast<Eigen::Index>(k)];
    cjoints[hand.joints[k].name] = c.closed.state.joints[static_cast<Eigen::Index>(k)];
  }
  json contacts = json::array();
  for (std::size_t i = 0; i < hand.contacts.size(); ++i)
    contacts.push_back({{"link", hand.links[static_cast<std::size_t>(hand.contacts[i].link)].name},
                        {"distance_mm", p.contact_distance_mm[i]},
                        {"delta_mm", p.contact_delta_mm[i]}});
  json amps = json::array();
  for (int e = 0; e < p.amplitudes.size(); ++e) amps.push_back(p.amplitudes[e]);
  json g = {{"rank", rank},
            {"q_mm", p.q_mm},
            {"collision_free", true},  // select_pregrasps reports only what FCL passed
            {"pose" + in, pose_json(X_out_O * p.X_OB)},
            {"pose_object", pose_json(p.X_OB)},
            {"genes", p.genes},
            {"eigengrasp_amplitudes", amps},
            {"dof_values", dofs},
            {"joint_values", joints},
            {"contacts", contacts},
            {"execution",
             {{"start_pose" + in, pose_json(X_out_O * c.start.X_OB)},
              {"start_pose_object", pose_json(c.start.X_OB)},
              {"start_dof_values", sdofs},
              {"approach_direction" + in, vec3(X_out_O.linear() * c.start.approach_O)},
              {"approach_direction_object", vec3(c.start.approach_O)},
              {"standoff_m", c.start.distance_m},
              {"start_clear_of_model", c.start.clear},
              {"approach_max_m", c.approach_max_m},
              {"refined_steps", c.refined_steps},
              {"approach_travelled_m", c.closed.approach_m}}},
            {"closed_grasp",
             {{"pose" + in, pose_json(X_out_O * c.closed.X_OB)},
              {"pose_object", pose_json(c.closed.X_OB)},
              {"dof_values", cdofs},
              {"joint_values", cjoints},
              {"contact_links", c.closed.contact_links},
              {"contacts", c.closed.contacts.size()},
              {"collision_free", c.closed_collision_free},
              {"force_closure", c.quality.force_closure},
              {"epsilon", c.quality.epsilon},
              {"volume", c.quality.volume},
              {"friction", friction},
              {"contacts_on_observed", seen.on_observed},
              {"contacts_on_inferred", seen.on_inferred},
              {"farthest_contact_from_observed_m", contact_points.empty() ? json(nullptr) : json(seen.farthest_m)}}}};
  if (X_WF && !world) {  // several views with their poses: the same poses in their world too
    g["pose_world"] = pose_json(*X_WF * X_out_O * p.X_OB);
    g["execution"]["start_pose_world"] = pose_json(*X_WF * X_out_O * c.start.X_OB);
    g["execution"]["approach_direction_world"] = vec3(X_WF->linear() * X_out_O.linear() * c.start.approach_O);
    g["closed_grasp"]["pose_world"] = pose_json(*X_WF * X_out_O * c.closed.X_OB);
  }
  return g;
}

/// grasps.json (docs/formats.md), less its timings.
json grasps_json(const PlanRun& run) {
  const HandModel& hand = run.problem.hand();
  const PlanResult& r = run.result;
  const LoadedInput& input = run.perceived.input;
  const Eigen::Isometry3d X_CO = run.model.X_CO.cast<double>();
  const InputSpec& spec = run.perception.input;
  const bool world = run.perception.world_frame() && !run.perceived.views.empty();
  const Eigen::Isometry3d& X_WF = run.perceived.X_WF;
  json j;
  j["schema"] = "graspga.grasps/1";
  j["units"] = "metres and radians; Q and per-contact terms in millimetres (the paper's convention)";
  j["frames"] = {
      {"output", world ? "world: every pose and direction in the views' world W (the poses' frame; *_world keys)"
                       : "camera: poses and directions in C (*_camera keys)"},
      {"camera", !run.perceived.views.empty()
                     ? "the first view's camera optical frame C (x right, y down, z forward); *_world: the same in "
                       "the views' world W (X_WF in input.multi_view)"
                 : run.model.has_table ? "camera optical frame C (x right, y down, z forward)"
                                       : "the input's own frame C (the mesh's or the cloud's)"},
      {"object", run.model.has_table
                     ? "object frame O: origin at the base centre on the table, z up along the table normal"
                     : "object frame O: C's axes, origin at the bottom centre of the object's box (no table)"},
      {"hand", "the pose given is that of the hand's URDF base link"}};
  j["input"] = {{"path", spec.path}, {"intrinsics", spec.intrinsics_path}, {"points", input.cloud.size()}};
  if (!run.perceived.views.empty()) j["input"]["multi_view"] = views_json(run.perceived);
  j["hand"] = {
      {"name", hand.name},        {"sidecar", hand.sidecar_path},           {"urdf", hand.urdf_path},
      {"dofs", hand.dof_count()}, {"eigengrasps", hand.eigengrasp_count()}, {"contacts", hand.contacts.size()}};
  j["status"] = to_string(r.status);
  j["params"] = to_json(run.params);
  j["planner"] = {{"name", r.search.planner},
                  {"threads", r.threads},
                  {"status", to_string(r.search.status)},
                  {"evaluations", r.search.evaluations},
                  {"generations", r.search.generations},
                  {"escalated", r.escalated},
                  {"escalation_steps", r.escalation_steps}};
  const ObjectGeometry& object = run.problem.object();
  j["object"] = {{"id", run.perceived.target},
                 {world ? "X_WO" : "X_CO", pose_json(world ? X_WF * X_CO : X_CO)},
                 {"extent_O_m", vec3(object.extent_O_m)},
                 {"radius_m", object.radius_m},
                 {"points", run.model.points_C.size()},
                 {"observed_points", run.model.observed_count()},
                 {"carved_points", run.model.carved_count},
                 {"free_space", run.model.free_space},
                 {"mesh_triangles", run.model.mesh_C.triangles.size()}};
  const Plane& plane = run.perceived.scene.plane;
  if (world) {  // n_W . x + d_W = 0 with n_W = R_WF n_C, d_W = d - n_W . p_WF
    const Eigen::Vector3d n_W = X_WF.linear() * plane.normal_C.cast<double>();
    j["table_plane_W"] = run.perceived.scene.has_table
                             ? json::array({n_W.x(), n_W.y(), n_W.z(), plane.d - n_W.dot(X_WF.translation())})
                             : json(nullptr);
  } else {
    j["table_plane_C"] = run.perceived.scene.has_table
                             ? json::array({plane.normal_C.x(), plane.normal_C.y(), plane.normal_C.z(), plane.d})
                             : json(nullptr);
  }
  const ObjectSegment& target = run.perceived.scene.objects[static_cast<std::size_t>(run.perceived.target)];
  j["segmentation"] = {{"plane", run.perceived.scene.plane_report},
                       {"has_table", run.perceived.scene.has_table},
                       {"up_given", run.perception.seg.plane.up_hint_C.has_value()},
                       {"objects", run.perceived.scene.objects.size()},
                       {"target_status", target.status()},
                       {"target_cut_by", target.cut_by}};
  j["pregrasps"] = json::array();
  for (std::size_t rank = 0; rank < r.grasps.size(); ++rank)
    j["pregrasps"].push_back(grasp_json(hand, run.model, r.grasps[rank], rank, run.params.problem.friction,
                                        run.perceived.views.empty() ? nullptr : &run.perceived.X_WF, world));
  j["verification"] = {{"candidates_examined", r.selection.candidates},
                       {"rejected_by_fcl", r.selection.rejected_by_fcl},
                       {"rejected_by_max_q", r.selection.rejected_by_q},
                       {"max_q_mm", run.params.selection.max_q_mm}};
  if (!r.diagnosis.empty()) j["diagnosis"] = r.diagnosis;
  std::vector<std::string> warnings = run.perceived.warnings;
  warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
  if (!r.grasps.empty()) {
    const auto& best = j["pregrasps"][0]["closed_grasp"];
    const int inferred = best["contacts_on_inferred"];
    if (inferred > 0)
      warnings.push_back("grasp 0 touches inferred surface: " + std::to_string(inferred) + " of its " +
                         std::to_string(inferred + best["contacts_on_observed"].get<int>()) +
                         " contacts lie more than 1 cm from every observed point (the completion guessed that side)");
  }
  if (!warnings.empty()) j["warnings"] = warnings;
  return j;
}

std::string convergence_csv(const OptimizerResult& result) {
  std::ostringstream s;
  s << "generation,evaluations,generation_best,best_so_far,online,offline,generation_mean\n";
  for (const auto& h : result.history)
    s << h.generation << ',' << h.evaluations << ',' << h.generation_best << ',' << h.best_so_far << ',' << h.online
      << ',' << h.offline << ',' << h.generation_mean << '\n';
  return s.str();
}

void save_convergence_plot(const std::string& path, const OptimizerResult& result, const std::string& hand) {
  // The restarts follow one another in the history, each with its own best so far (the CSV
  // keeps them); the plot's line is the best over all runs so far, which only goes down.
  PlotSeries best{"best so far (all runs)", {}, {}, {200, 40, 40}}, on{"on-line", {}, {}, {40, 90, 200}},
      off{"off-line", {}, {}, {40, 160, 60}};
  double overall = std::numeric_limits<double>::infinity();
  for (const auto& h : result.history) {
    for (auto* s : {&best, &on, &off}) s->x.push_back(static_cast<double>(h.evaluations));
    overall = std::min(overall, h.best_so_far);
    best.y.push_back(overall);
    on.y.push_back(h.online);
    off.y.push_back(h.offline);
  }
  save_line_plot(path,
                 result.planner + ", " + hand + ": fitness (mm: Q less the objective's reward; +1000 while colliding)",
                 "evaluations", "fitness", {best, on, off}, 120.0);
}

/// scene.ply: the cloud (grey, or its colours), the object mesh (blue), the hand at the best
/// grasp's start (orange) and closed (green), all in the camera frame (in W with --frame world).
void save_scene_ply(const std::string& path, const PlanRun& run) {
  const Cloud& cloud = run.perceived.input.cloud;
  const HandModel& hand = run.problem.hand();
  const Eigen::Isometry3d X_CO = run.model.X_CO.cast<double>();
  const bool world = run.perception.world_frame() && !run.perceived.views.empty();
  TriangleMesh all;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!is_finite(cloud.points[i])) continue;
    all.vertices.push_back(cloud.points[i]);
    all.vertex_colors.push_back(cloud.has_colors() ? cloud.colors[i] : Rgb8{160, 160, 160});
  }
  auto add = [&](TriangleMesh m, const Rgb8& colour) {
    m.vertex_colors.assign(m.vertices.size(), colour);
    all.append(m);
  };
  add(run.model.mesh_C, {90, 140, 230});
  if (!run.result.grasps.empty()) {
    const PlannedGrasp& g = run.result.grasps[0];
    HandState st = make_state(hand);
    forward_kinematics(hand, X_CO * g.start.X_OB, g.start.dofs, st);
    add(hand_mesh(hand, st), {240, 150, 40});
    forward_kinematics_joints(hand, X_CO * g.closed.X_OB, g.closed.state.joints, st);
    add(hand_mesh(hand, st), {60, 200, 90});
  }
  if (world) {  // --frame world: the same scene in W
    const Eigen::Isometry3f X_WF = run.perceived.X_WF.cast<float>();
    for (auto& v : all.vertices) v = X_WF * v;
  }
  save_ply(path, all);
}

/// overlay.png: the hand at the best pregrasp drawn over the image through the intrinsics, as
/// shaded link silhouettes (z-buffered among themselves; each link a shade of orange).
void save_overlay(const std::string& path, const PlanRun& run) {
  const LoadedInput& input = run.perceived.input;
  const HandModel& hand = run.problem.hand();
  const Pregrasp& best = run.result.grasps[0].pregrasp;
  RgbImage img = draw_label_overlay(input, run.perceived.scene.labels, run.perceived.target);
  HandState st = make_state(hand);
  forward_kinematics(hand, run.model.X_CO.cast<double>() * best.X_OB, best.dofs, st);
  std::vector<ViewMesh> links;
  for (const auto& m : hand_page_meshes(hand, st, "", {250, 160, 40})) links.push_back({m.mesh_C, m.color});
  draw_meshes(img, links, Eigen::Isometry3f::Identity(), *input.intrinsics);
  save_rgb_png(path, img);
}

/// `warnings`: those of the plan (the perception's were printed when they arose).
/// view.png, where no overlay can be drawn (an unorganized cloud, no intrinsics, a mesh):
/// the scene, the object model and the best grasp's hand (start orange, closed green) from
/// the sensor's side, or from above when the input's origin is not a sensor.
void save_view(const std::string& path, const PlanRun& run) {
  const HandModel& hand = run.problem.hand();
  const Eigen::Isometry3d X_CO = run.model.X_CO.cast<double>();
  std::vector<ViewMesh> meshes{{run.model.mesh_C, {90, 140, 230}}};
  if (!run.result.grasps.empty()) {
    const PlannedGrasp& g = run.result.grasps[0];
    HandState st = make_state(hand);
    forward_kinematics(hand, X_CO * g.start.X_OB, g.start.dofs, st);
    meshes.push_back({hand_mesh(hand, st), {240, 150, 40}});
    forward_kinematics_joints(hand, X_CO * g.closed.X_OB, g.closed.state.joints, st);
    meshes.push_back({hand_mesh(hand, st), {60, 200, 90}});
  }
  save_rgb_png(path, render_view(run.perceived, run.model, meshes));
}

/// view.html: the scene, the table, the object model (observed and inferred surface), and
/// each reported grasp: the hand at its start, the pregrasp, closed, and its contacts.
void save_plan_page(const std::string& path, const PlanRun& run, const json& j) {
  const HandModel& hand = run.problem.hand();
  const Eigen::Isometry3d X_CO = run.model.X_CO.cast<double>();
  ScenePage page = scene_page(run.perceived, run.model, false);
  page.title = "graspga plan: " + fs::path(run.perception.input.path).filename().string() + ", " + hand.name;
  const PlanResult& r = run.result;
  page.facts.insert(page.facts.begin(),
                    {{"status", to_string(r.status)},
                     {"hand", hand.name},
                     {"search", r.search.planner + ", " + std::to_string(r.search.evaluations) + " evaluations, seed " +
                                    std::to_string(run.params.search.seed)},
                     {"object", std::to_string(run.model.points_C.size()) + " model points (" +
                                    std::to_string(run.model.observed_count()) + " observed), " +
                                    fixed(1000 * run.problem.object().extent_O_m.z(), 0) + " mm tall"}});
  if (j.contains("warnings"))
    for (const auto& w : j["warnings"]) page.notes.push_back(w.get<std::string>());
  page.meshes.push_back(model_page_mesh(run.model, "object model", {90, 140, 230}, {200, 170, 235}));
  page.items_heading = "grasps";
  for (std::size_t k = 0; k < r.grasps.size(); ++k) {
    const PlannedGrasp& g = r.grasps[k];
    const json& gj = j["pregrasps"][k];
    const json& cj = gj["closed_grasp"];
    PageItem it;
    it.label = "grasp " + std::to_string(k) + ": Q " + fixed(g.pregrasp.q_mm, 1) + " mm, " +
               (g.quality.force_closure ? "force closure, eps " + fixed(g.quality.epsilon, 3) : "no force closure");
    it.facts = {{"Q (pregrasp)", fixed(g.pregrasp.q_mm, 2) + " mm"},
                {"force closure (model)", g.quality.force_closure ? "yes" : "no"},
                {"epsilon", fixed(g.quality.epsilon, 4)},
                {"volume", fixed(g.quality.volume, 6)},
                {"contacts", std::to_string(g.closed.contacts.size()) + " on " +
                                 std::to_string(g.closed.contact_links.size()) + " links"},
                {"on observed / inferred", std::to_string(cj["contacts_on_observed"].get<int>()) + " / " +
                                               std::to_string(cj["contacts_on_inferred"].get<int>())},
                {"closed grasp collision-free", g.closed_collision_free ? "yes" : "no"},
                {"start", fixed(1000 * g.start.distance_m, 0) + " mm back" +
                              (g.start.clear ? ", clear of the model" : ", NOT clear of the model")},
                {"approach travelled", fixed(1000 * g.closed.approach_m, 0) + " mm"},
                {"refined steps", std::to_string(g.refined_steps)}};
    HandState st = make_state(hand);
    forward_kinematics(hand, X_CO * g.start.X_OB, g.start.dofs, st);
    for (auto& m : hand_page_meshes(hand, st, "hand at start", {240, 150, 40}, 0.35f)) it.meshes.push_back(m);
    forward_kinematics(hand, X_CO * g.pregrasp.X_OB, g.pregrasp.dofs, st);
    for (auto& m : hand_page_meshes(hand, st, "hand at pregrasp", {235, 205, 60})) it.meshes.push_back(m);
    forward_kinematics_joints(hand, X_CO * g.closed.X_OB, g.closed.state.joints, st);
    for (auto& m : hand_page_meshes(hand, st, "hand closed", {60, 190, 90})) it.meshes.push_back(m);
    PageLines contacts{"contacts (normals, 2 cm)", {}, {220, 30, 30}};
    for (const auto& c : g.closed.contacts) {
      const Eigen::Vector3d p = X_CO * c.p_O;
      contacts.segments_C.push_back(p.cast<float>());
      contacts.segments_C.push_back((p + 0.02 * (X_CO.linear() * c.n_O)).cast<float>());
    }
    it.lines.push_back(std::move(contacts));
    page.items.push_back(std::move(it));
  }
  page.hidden_layers = {"hand at pregrasp"};
  write_file_atomically(path, render_scene_page(page));
}

void print_summary(const PlanRun& run, const std::vector<std::string>& warnings, const std::string& grasps_path,
                   double total_ms) {
  const PlanResult& r = run.result;
  const PlannerParams& p = run.params;
  const Pregrasp& best = r.grasps[0].pregrasp;
  const PlannedGrasp& c = r.grasps[0];
  std::cout << "object " << run.perceived.target << ": " << run.model.points_C.size() << " points ("
            << run.model.observed_count() << " observed), "
            << static_cast<int>(std::lround(1000 * run.problem.object().extent_O_m.z())) << " mm tall\n"
            << r.search.planner << " with " << run.problem.hand().name << ": " << r.search.evaluations
            << " evaluations in " << std::fixed << std::setprecision(2) << r.search.seconds << " s (" << r.threads
            << " threads, seed " << p.search.seed << "), " << to_string(r.search.status) << "\n"
            << "best pregrasp: Q = " << best.q_mm << " mm (mean over " << run.problem.hand().contacts.size()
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
  if (!o.config.empty()) apply_config_file(*o.command, o.config);
  if (o.paper) apply_preset(*o.command, PlannerParams::paper());
  o.params.validate();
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

std::unique_ptr<PlanProducts> plan_perceived(const PerceptionOptions& po, const PlannerParams& params, HandModel hand,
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
  const PlanRun run{p->perception, p->params, p->perceived, *p->model, *p->problem, p->result};
  p->grasps = grasps_json(run);
  return p;
}

Error no_pregrasp_error(const PlanResult& result) {
  std::string msg = "no collision-free pregrasp found (" + std::to_string(result.search.evaluations) + " evaluations)";
  for (const auto& r : result.diagnosis) msg += "; " + r;
  return Error(ErrorKind::kNoPregrasp, msg);
}

const std::vector<std::string>& plan_outputs() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = {"grasps.json", "convergence.csv", "convergence.png", "scene.ply", "view.html"};
    n.insert(n.end(), segmentation_outputs().begin(), segmentation_outputs().end());
    return n;
  }();
  return names;
}

nlohmann::json write_plan_outputs(OutputFolder& out, const PlanProducts& products, Clock::time_point t0) {
  const auto t6 = Clock::now();
  auto out_path = [&](const std::string& name) { return out.file(name); };
  const PlanResult& result = products.result;
  const GraspProblem& problem = *products.problem;
  const PlanRun run{products.perception, products.params, products.perceived, *products.model, problem, result};
  json j = products.grasps;
  // The names first, in this order (OutputFolder records each as it is named; not from two
  // threads), then the files: scene.ply and the picture on a second thread beside the page
  // and the convergence plot (each writes only its own file; 90 ms -> 65 ms on a 640 x 480
  // frame).
  const std::string csv_path = out_path("convergence.csv"), plot_path = out_path("convergence.png"),
                    ply_path = out_path("scene.ply");
  const LoadedInput& input = products.perceived.input;
  const bool overlay = input.cloud.organized() && input.intrinsics && !result.grasps.empty();
  const std::string picture_path = out_path(overlay ? "overlay.png" : "view.png"), page_path = out_path("view.html");
  const bool two = resolve_threads(products.params.search.threads) > 1;  // --threads 1: one thread
  auto second = std::async(two ? std::launch::async : std::launch::deferred, [&] {
    save_scene_ply(ply_path, run);
    if (overlay)
      save_overlay(picture_path, run);
    else
      save_view(picture_path, run);
  });
  try {
    write_file_atomically(csv_path, convergence_csv(result.search));
    save_convergence_plot(plot_path, result.search, problem.hand().name);
    save_plan_page(page_path, run, j);
  } catch (...) {
    second.wait();  // its references are to this frame
    throw;
  }
  second.get();  // rethrows its error, if any
  const auto t7 = Clock::now();
  j["timings_ms"] = products.timings(ms(t6, t7), ms(t0, t7));
  write_file_atomically(out_path("grasps.json"), j.dump(2) + '\n');
  return j;
}

int run_plan(PlanOptions& o) {
  resolve_plan_options(o);
  if (o.print_config) {
    std::cout << describe_options(*o.command);
    return 0;
  }
  PerceptionOptions po = o.perception;
  po.finalize();
  po.fusion.threads = o.params.search.threads;  // --threads bounds the fusion's workers too
  po.seg.threads = o.params.search.threads;     // and the labelling's
  const std::string hand_path = find_hand(o.hand);
  HandModel hand = load_hand(hand_path);  // a bad hand fails before any work
  // The output folder too: writable, and nothing there that graspga did not write.
  std::vector<std::string> names = plan_outputs();
  OutputFolder out(o.out, names, input_files(po, {o.config, hand_path, hand.urdf_path}));
  const auto t0 = Clock::now();
  Perceived perceived = perceive_options(po);
  print_perception(perceived, o.quiet);
  if (perceived.target < 0) {  // nothing to plan on: the segmentation is what the user needs to see
    std::vector<ObjectModel> models;
    for (const auto& obj : perceived.scene.objects) models.push_back(build_target_model(perceived, obj.id, po.recon));
    json sj = segments_json(po, perceived, models);
    write_segmentation(out, perceived, models, sj);
    throw Error(ErrorKind::kUsage, perceived.target_error + " (the segmentation was written to " + o.out + ")");
  }
  const Termination budget = o.params.search.termination();
  ProgressBar bar(!o.quiet, budget.max_evaluations ? budget.max_evaluations
                                                   : budget.max_generations * (o.params.search.ga.population + 2));
  const std::unique_ptr<PlanProducts> products = plan_perceived(po, o.params, std::move(hand), std::move(perceived),
                                                                [&](const HistoryRow& row) { bar.update(row); });
  bar.finish();

  const json j = write_plan_outputs(out, *products, t0);
  const PlanResult& result = products->result;
  const auto t7 = Clock::now();
  if (result.status == PlanStatus::kNoPregrasp) throw no_pregrasp_error(result);
  if (!o.quiet) {
    const PlanRun run{products->perception, products->params,   products->perceived,
                      *products->model,     *products->problem, result};
    const std::size_t perception_warnings = run.perceived.warnings.size();
    std::vector<std::string> plan_warnings;
    if (j.contains("warnings"))
      for (std::size_t k = perception_warnings; k < j["warnings"].size(); ++k)
        plan_warnings.push_back(j["warnings"][k].get<std::string>());
    print_summary(run, plan_warnings, (fs::path(o.out) / "grasps.json").string(), ms(t0, t7));
  }
  return 0;
}

}  // namespace graspga::app
