#include "graspga/pipeline/outputs.hpp"

#include <chrono>
#include <filesystem>
#include <future>
#include <limits>
#include <sstream>

#include "graspga/core/atomic_file.hpp"
#include "graspga/core/parallel.hpp"
#include "graspga/perception/io.hpp"
#include "graspga/perception/plot.hpp"
#include "graspga/planner/hand/hand_mesh.hpp"
#include "plan_run.hpp"
#include "view_page.hpp"

namespace graspga {
namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;
using detail::PlanRun;

namespace {

double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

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

}  // namespace

const std::vector<std::string>& segmentation_outputs() {
  static const std::vector<std::string> names = {"segments.json", "labels.png",   "labels.pcd",
                                                 "overlay.png",   "view.png",     "view.html",
                                                 "object_*.pcd",  "object_*.ply", "object_*.obj"};
  return names;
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

void write_segmentation(OutputFolder& out, const Perceived& perceived, const std::vector<ObjectModel>& models,
                        json& j) {
  auto out_path = [&](const std::string& name) { return out.file(name); };
  const LoadedInput& input = perceived.input;
  const Scene& scene = perceived.scene;
  for (std::size_t k = 0; k < models.size(); ++k) {
    const auto& m = models[k];
    const std::string stem = "object_" + std::to_string(k);
    Cloud seen, all;
    for (std::size_t i = 0; i < m.points_C.size(); ++i) {
      all.points.push_back(m.points_C[i]);
      all.normals.push_back(m.normals_C[i]);
      if (m.observed[i]) {
        seen.points.push_back(m.points_C[i]);
        seen.normals.push_back(m.normals_C[i]);
      }
    }
    seen.width = static_cast<int>(seen.size());
    all.width = static_cast<int>(all.size());
    save_cloud_pcd(out_path(stem + ".pcd"), seen);
    save_cloud_pcd(out_path(stem + "_completed.pcd"), all);
    save_object_ply(out_path(stem + ".ply"), m);
    save_obj(out_path(stem + ".obj"), m.mesh_C);
  }
  if (input.cloud.organized()) {
    save_label_png(out_path("labels.png"), input.cloud.width, input.cloud.height, scene.labels);
    save_rgb_png(out_path("overlay.png"), draw_label_overlay(input, scene.labels, perceived.target));
    j["files"] = {{"labels", "labels.png"}, {"overlay", "overlay.png"}};
  } else {
    save_labeled_pcd(out_path("labels.pcd"), input.cloud, scene.labels);
    j["files"] = {{"labels", "labels.pcd"}, {"overlay", nullptr}};
    j["notes"].push_back("no overlay.png: an unorganized cloud has no image grid to draw on; view.png shows it");
  }
  if ((!input.cloud.organized() || !input.intrinsics) && !models.empty()) {
    const int shown = perceived.target >= 0 ? perceived.target : 0;
    std::vector<ViewMesh> meshes;
    for (std::size_t k = 0; k < models.size(); ++k)
      meshes.push_back({models[k].mesh_C, static_cast<int>(k) == shown ? Rgb8{90, 140, 230} : Rgb8{170, 170, 190}});
    save_rgb_png(out_path("view.png"), render_view(perceived, models[static_cast<std::size_t>(shown)], meshes));
    j["files"]["view"] = "view.png";
  }
  if (!models.empty()) {
    const std::string input_path = j["input"]["path"].get<std::string>();
    write_file_atomically(out_path("view.html"), render_scene_page(segmentation_page(input_path, perceived, models)));
    j["files"]["page"] = "view.html";
  }
  write_file_atomically(out_path("segments.json"), j.dump(2) + '\n');
}

RgbImage render_view(const Perceived& perceived, const ObjectModel& model, const std::vector<ViewMesh>& meshes) {
  const PageView v = virtual_view(perceived, model);
  const Cloud empty;
  const bool mesh_input = perceived.input.kind == InputKind::kMesh;
  return render_scene_view(mesh_input ? empty : perceived.input.cloud, perceived.scene.labels, perceived.target, meshes,
                           v.X_CV, v.K);
}

}  // namespace graspga
