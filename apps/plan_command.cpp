#include "plan_command.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "graspga/perception/errors.hpp"
#include "graspga/perception/plot.hpp"
#include "graspga/planner/collision_checker.hpp"
#include "graspga/planner/grasp_objective.hpp"
#include "graspga/planner/grasp_quality.hpp"
#include "graspga/planner/pipeline.hpp"
#include "graspga/planner/pregrasp.hpp"
#include "yaml_config.hpp"

namespace graspga::app {
namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

void add_plan_command(CLI::App& app, PlanOptions& o) {
  auto* cmd = app.add_subcommand("plan", "segment the scene, model the target object, and plan pregrasps and grasps; "
                                         "write grasps.json, scene.ply, overlay.png and the convergence history");
  o.command = cmd;
  add_perception_options(*cmd, o.perception);
  cmd->add_option("--hand", o.hand, "hand: barrett, human, parallel, a name on GRASPGA_HAND_PATH, or a sidecar .yaml")
      ->capture_default_str();
  cmd->add_option("--objective", o.objective, "what the search minimises: q (the paper's Q), opposition (Q + a penalty "
                                             "on one-sided contacts) or closure (Q - a reward for near contacts whose "
                                             "potential wrench space holds the object); docs/holding.md")
      ->capture_default_str();
  cmd->add_option("--closure-weight", o.closure_weight_mm, "objective closure: mm of Q that one unit of potential epsilon "
                                                          "is worth")->capture_default_str();
  cmd->add_option("--planner", o.planner, "optimiser: ga (the paper's), random, sa (simulated annealing)")->capture_default_str();
  cmd->add_option("--evaluations", o.evaluations,
                  "evaluation budget (default " + std::to_string(kDefaultEvaluations) + " when --generations is not given)");
  cmd->add_option("--generations", o.generations, "generation budget (one generation = n + 2 evaluations)");
  cmd->add_option("--time-limit", o.max_seconds, "stop the search after this many seconds (makes results machine-dependent)");
  cmd->add_option("--seed", o.seed, "random seed: the same seed gives the same result for any --threads")->capture_default_str();
  cmd->add_option("--threads", o.threads, "evaluation threads (0 = all cores)")->capture_default_str();
  cmd->add_option("--top", o.top, "number of distinct pregrasps to report")->capture_default_str()->check(CLI::Range(1, 100));
  cmd->add_option("--out", o.out, "output folder (created)")->capture_default_str();
  cmd->add_option("--space", o.space, "search space: paper (Table I ranges, mm) or auto (scaled to the object)")
      ->capture_default_str();
  cmd->add_option("--population", o.population, "GA population n (the population holds n + 2)")->capture_default_str();
  cmd->add_option("--pc", o.p_crossover, "GA crossover probability")->capture_default_str();
  cmd->add_option("--pm", o.p_mutation, "GA mutation probability per gene")->capture_default_str();
  cmd->add_option("--clearance", o.clearance_mm, "distance the hand keeps from the object model and the table while "
                                                 "searching and closing, mm (absorbs the distance grid's error)")
      ->capture_default_str();
  cmd->add_option("--max-q", o.max_q_mm, "report no pregrasp whose Q exceeds this, mm (the hand is not at the object)")
      ->capture_default_str();
  cmd->add_option("--friction", o.friction, "friction coefficient for the closed grasp's wrench space")->capture_default_str();
  cmd->add_option("--rank-by", o.rank_by, "order of the reported grasps: q (the paper's pregrasp quality) or epsilon "
                                          "(of the executed grasp, closed on the model)")
      ->capture_default_str();
  cmd->add_option("--candidates", o.candidates, "with --rank-by epsilon: distinct candidates executed and scored")
      ->capture_default_str()->check(CLI::Range(1, 1000));
  cmd->add_option("--standoff", o.standoff_mm, "each pregrasp starts this far back along its approach direction and its "
                                               "grasp is executed from there (guarded approach, then closing), mm; 0: "
                                               "closed where the search left it (the paper)")
      ->capture_default_str()->check(CLI::Range(0.0, 200.0));
  cmd->add_option("--restarts", o.restarts, "independent GA runs sharing the budget, their candidates pooled")
      ->capture_default_str()->check(CLI::Range(1, 64));
  o.refinement.add_to(cmd);
  cmd->add_option("--hidden-margin", o.hidden_margin_mm, "extra distance the search keeps from the model's inferred "
                                                         "(unseen) side, mm")
      ->capture_default_str()->check(CLI::Range(0.0, 50.0));
  cmd->add_flag("-q,--quiet", o.quiet, "no progress bar, no summary");
  cmd->add_flag("--paper", o.paper, "the paper's planner as a whole: --objective q --rank-by q --space paper --clearance 1 "
                                    "--standoff 0 --restarts 1 --refine 0 (options given explicitly, or in --config, still win)");
  cmd->add_flag("--print-config", o.print_config, "print the options in force with their units and exit");
  cmd->add_option("--config", o.config, "YAML file with any of these options by long name (flags override it), "
                                       "e.g. 'hand: human'");
}

namespace {

json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json pose_json(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  json m = json::array();
  for (int i = 0; i < 4; ++i) m.push_back(json::array({X(i, 0), X(i, 1), X(i, 2), X(i, 3)}));
  return {{"position_m", vec3(X.translation())}, {"quaternion_xyzw", json::array({q.x(), q.y(), q.z(), q.w()})}, {"matrix", m}};
}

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
    const double frac = budget_ > 0 ? std::min(1.0, static_cast<double>(row.evaluations) / static_cast<double>(budget_)) : 0;
    const int bar = static_cast<int>(30 * frac);
    std::fprintf(stderr, "\r[%s%s] gen %lld  best %s%.2f mm  %.0fk eval/s  %.1f s left   ",
                 std::string(static_cast<std::size_t>(bar), '#').c_str(), std::string(static_cast<std::size_t>(30 - bar), '.').c_str(),
                 static_cast<long long>(row.generation), row.best_so_far >= 1000 ? "(colliding) " : "",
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

/// Largest distance between two virtual contacts with the hand open (closing DOFs at their
/// opening limit): how wide an object the hand can take.
double open_aperture_m(const HandModel& hand) {
  Eigen::VectorXd dofs = hand.eg_origin;
  for (int i = 0; i < hand.dof_count(); ++i) {
    const Dof& d = hand.dofs[static_cast<std::size_t>(i)];
    if (d.close > 0) dofs[i] = d.lower;
    if (d.close < 0) dofs[i] = d.upper;
  }
  HandState s = make_state(hand);
  forward_kinematics(hand, Eigen::Isometry3d::Identity(), dofs, s);
  double a = 0;
  for (const auto& p : s.contact_p_O)
    for (const auto& q : s.contact_p_O) a = std::max(a, (p - q).norm());
  return a;
}

}  // namespace

int run_plan(PlanOptions& o) {
  if (!o.config.empty()) apply_config_file(*o.command, o.config);
  if (o.paper) {
    const std::pair<const char*, const char*> preset[] = {{"--objective", "q"},  {"--rank-by", "q"},  {"--space", "paper"},
                                                         {"--clearance", "1"}, {"--standoff", "0"}, {"--restarts", "1"},
                                                         {"--refine", "0"}, {"--escalate-below", "0"}};
    for (const auto& [name, value] : preset) {
      CLI::Option* opt = o.command->get_option(name);
      if (opt->count() > 0) continue;
      opt->add_result(value);
      opt->run_callback();
    }
  }
  if (o.print_config) {
    std::cout << describe_options(*o.command);
    return 0;
  }
  if (o.rank_by != "q" && o.rank_by != "epsilon") throw Error(ExitCode::kUsage, "--rank-by expects q or epsilon, got '" + o.rank_by + "'");
  if (o.space != "paper" && o.space != "auto") throw Error(ExitCode::kUsage, "--space expects paper or auto, got '" + o.space + "'");
  if (o.population < 2 || o.population % 2) throw Error(ExitCode::kUsage, "--population must be even and >= 2");
  PerceptionOptions po = o.perception;
  po.finalize();
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  Termination stop;
  stop.max_evaluations = o.evaluations;
  stop.max_generations = o.generations;
  stop.max_seconds = o.max_seconds;
  if (!stop.max_evaluations && !stop.max_generations) stop.max_evaluations = kDefaultEvaluations;

  auto ms = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  const auto t0 = Clock::now();
  const Perceived perceived = perceive(po);
  const LoadedInput& input = perceived.input;
  const Scene& scene = perceived.scene;
  const int target = perceived.target;
  const auto t2 = Clock::now();
  const ObjectModel model = build_object_model(scene.objects[static_cast<std::size_t>(target)], scene.plane, po.recon);
  const auto t3 = Clock::now();
  const HandModel hand = load_hand(find_hand(o.hand));
  ObjectGeometryParams geometry_params;
  geometry_params.hidden_margin_m = static_cast<float>(0.001 * o.hidden_margin_mm);
  const ObjectGeometry object = make_object_geometry(model, geometry_params);
  const SearchSpace space = o.space == "auto" ? SearchSpace::scaled_to_object(hand, object.extent_O_m) : SearchSpace::paper(hand);
  QualityParams quality;
  quality.collision_clearance_m = 0.001 * o.clearance_mm;
  const Evaluator evaluator(hand, object, space, quality);
  const auto t4 = Clock::now();

  PlanRequest req;
  req.planner = o.planner;
  req.ga.population = o.population;
  req.ga.p_crossover = o.p_crossover;
  req.ga.p_mutation = o.p_mutation;
  req.stop = stop;
  req.seed = o.seed;
  req.threads = threads;
  req.objective.kind = parse_objective(o.objective);
  req.top = static_cast<std::size_t>(o.top);
  req.max_q_mm = o.max_q_mm;
  req.rank_by_epsilon = o.rank_by == "epsilon";
  req.epsilon_candidates = static_cast<std::size_t>(o.candidates);
  req.objective.closure_weight_mm = o.closure_weight_mm;
  req.standoff_m = 0.001 * o.standoff_mm;
  req.restarts = o.restarts;
  o.refinement.apply_to(req);
  req.wrench.friction = o.friction;
  const std::int64_t budget = stop.max_evaluations ? stop.max_evaluations : stop.max_generations * (o.population + 2);
  ProgressBar bar(!o.quiet, budget);
  req.progress = [&](const HistoryRow& row) { bar.update(row); };
  const PlanOutcome plan = plan_grasps(evaluator, req);
  bar.finish();
  const OptimizerResult& result = plan.search;
  const PregraspSelection& sel = plan.selection;
  const auto t6 = Clock::now();

  // ---- outputs ----
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec || !fs::is_directory(o.out)) throw Error(ExitCode::kOutput, o.out + ": cannot create the output folder");
  auto out_path = [&](const std::string& name) {
    const std::string p = (fs::path(o.out) / name).string();
    check_not_an_input(p, po.input);
    return p;
  };
  const Eigen::Isometry3d X_CO = model.X_CO.cast<double>();
  json j;
  j["schema"] = "graspga.grasps/1";
  j["units"] = "metres and radians; Q and per-contact terms in millimetres (the paper's convention)";
  j["frames"] = {{"camera", "camera optical frame C (x right, y down, z forward)"},
                 {"object", "object frame O: origin at the base centre on the table, z up along the table normal"},
                 {"hand", "the pose given is that of the hand's URDF base link"}};
  j["input"] = {{"path", po.input.path}, {"intrinsics", po.input.intrinsics_path}, {"points", input.cloud.size()}};
  j["hand"] = {{"name", hand.name}, {"sidecar", hand.sidecar_path}, {"urdf", hand.urdf_path}, {"dofs", hand.dof_count()},
               {"eigengrasps", hand.eigengrasp_count()}, {"contacts", hand.contacts.size()}};
  j["planner"] = {{"name", result.planner}, {"objective", to_string(req.objective.kind)}, {"rank_by", o.rank_by}, {"seed", o.seed}, {"threads", threads}, {"population", o.population},
                  {"p_crossover", o.p_crossover}, {"p_mutation", o.p_mutation}, {"space", o.space},
                  {"restarts", o.restarts}, {"refine", o.refinement.refine}, {"refine_steps", o.refinement.refine_steps},
                  {"escalate_below", o.refinement.escalate_below}, {"escalate", o.refinement.escalate}, {"escalate_steps", o.refinement.escalate_steps},
                  {"standoff_m", 0.001 * o.standoff_mm}, {"hidden_margin_m", 0.001 * o.hidden_margin_mm},
                  {"clearance_m", 0.001 * o.clearance_mm},
                  {"budget", {{"evaluations", stop.max_evaluations}, {"generations", stop.max_generations}, {"seconds", stop.max_seconds}}},
                  {"status", to_string(result.status)}, {"evaluations", result.evaluations}, {"generations", result.generations},
                  {"escalated", plan.escalated}};
  j["object"] = {{"id", target}, {"X_CO", pose_json(X_CO)}, {"extent_O_m", vec3(object.extent_O_m)}, {"radius_m", object.radius_m},
                 {"points", model.points_C.size()}, {"observed_points", model.observed_count()},
                 {"mesh_triangles", model.mesh_C.triangles.size()}};
  j["table_plane_C"] = {scene.plane.normal_C.x(), scene.plane.normal_C.y(), scene.plane.normal_C.z(), scene.plane.d};
  j["pregrasps"] = json::array();
  for (std::size_t rank = 0; rank < plan.grasps.size(); ++rank) {
    const Pregrasp& p = plan.grasps[rank].pregrasp;
    const PlannedGrasp& c = plan.grasps[rank];
    json dofs = json::object(), joints = json::object(), cdofs = json::object(), cjoints = json::object(), sdofs = json::object();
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
                          {"distance_mm", p.contact_distance_mm[i]}, {"delta_mm", p.contact_delta_mm[i]}});
    json amps = json::array();
    for (int e = 0; e < p.amplitudes.size(); ++e) amps.push_back(p.amplitudes[e]);
    j["pregrasps"].push_back(
        {{"rank", rank},
         {"q_mm", p.q_mm},
         {"collision_free", true},
         {"pose_camera", pose_json(X_CO * p.X_OB)},
         {"pose_object", pose_json(p.X_OB)},
         {"genes", p.genes},
         {"eigengrasp_amplitudes", amps},
         {"dof_values", dofs},
         {"joint_values", joints},
         {"contacts", contacts},
         {"execution",
          {{"start_pose_camera", pose_json(X_CO * c.start.X_OB)},
           {"start_pose_object", pose_json(c.start.X_OB)},
           {"start_dof_values", sdofs},
           {"approach_direction_camera", vec3(X_CO.linear() * c.start.approach_O)},
           {"approach_direction_object", vec3(c.start.approach_O)},
           {"standoff_m", c.start.distance_m},
           {"start_clear_of_model", c.start.clear},
           {"approach_max_m", c.approach_max_m},
           {"refined_steps", c.refined_steps},
           {"approach_travelled_m", c.closed.approach_m}}},
         {"closed_grasp",
          {{"pose_camera", pose_json(X_CO * c.closed.X_OB)},
           {"pose_object", pose_json(c.closed.X_OB)},
           {"dof_values", cdofs},
           {"joint_values", cjoints},
           {"contact_links", c.closed.contact_links},
           {"contacts", c.closed.contacts.size()},
           {"collision_free", c.closed_collision_free},
           {"force_closure", c.quality.force_closure},
           {"epsilon", c.quality.epsilon},
           {"volume", c.quality.volume},
           {"friction", o.friction}}}});
  }
  j["verification"] = {{"candidates_examined", sel.candidates}, {"rejected_by_fcl", sel.rejected_by_fcl},
                       {"rejected_by_max_q", sel.rejected_by_q}, {"max_q_mm", o.max_q_mm}};
  std::vector<std::string> reasons;
  if (plan.grasps.empty()) {
    const double aperture = open_aperture_m(hand);
    const double width = std::min(object.extent_O_m.x(), object.extent_O_m.y());
    if (width > aperture)
      reasons.push_back("the object is " + std::to_string(static_cast<int>(1000 * width)) + " mm across, the open " + hand.name +
                        " spans only " + std::to_string(static_cast<int>(1000 * aperture)) + " mm: try a larger hand");
    if (result.best.collides && result.best.table_collision)
      reasons.push_back("even the best candidate reaches into the table: check the table plane in segments output (--up), "
                        "or try --space auto");
    if (result.evaluations < 20000)
      reasons.push_back("the budget (" + std::to_string(result.evaluations) + " evaluations) is small: try --evaluations 200000");
    if (sel.rejected_by_q > 0)
      reasons.push_back("the collision-free candidates have Q above --max-q " + std::to_string(static_cast<int>(o.max_q_mm)) +
                        " mm (best: " + std::to_string(static_cast<int>(result.best.q_mm)) + " mm): the hand never got to the object");
    if (reasons.empty()) reasons.push_back("every candidate found collides with the object or the table: try another --seed or a larger budget");
    j["diagnosis"] = reasons;
  }
  // Grasps were found, but none holds on the model, or the best holds only weakly: say so,
  // and what may help.
  std::vector<std::string> warnings;
  if (!plan.grasps.empty() && req.rank_by_epsilon) {
    const bool none_hold =
        std::none_of(plan.grasps.begin(), plan.grasps.end(), [](const PlannedGrasp& g) { return g.holds(); });
    const double eps = plan.grasps.front().quality.epsilon;
    const bool weak = !none_hold && req.escalate_below > 0 && eps < req.escalate_below;
    std::vector<std::string> names;  // the other hands on the search path
    for (const auto& path : list_hands()) {
      const std::string name = fs::path(path).stem().string();
      if (name != hand.name && std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
    std::string others;
    for (const auto& name : names) others += (others.empty() ? "" : " or ") + name;
    std::string hint;
    if (object.extent_O_m.z() < 0.03)
      hint = "; the object is " + std::to_string(static_cast<int>(1000 * object.extent_O_m.z())) + " mm tall, and flat "
             "objects are often beyond a hand (the bundled Barrett's open fingertips point inwards): try --hand " + others;
    else
      hint = "; try a larger budget (--evaluations), another --seed, or --hand " + others;
    if (none_hold) {
      warnings.push_back("none of the " + std::to_string(plan.grasps.size()) + " grasps holds on the model (force closure "
                         "with the closed hand collision-free): they are the nearest found" + hint);
    } else if (weak) {
      std::ostringstream e;
      e << std::setprecision(2) << eps << " < " << req.escalate_below;
      warnings.push_back("the best grasp holds on the model only weakly (epsilon " + e.str() + ", --escalate-below): a "
                         "few millimetres of error in the model can undo it on the real object" + hint);
    }
  }
  if (!warnings.empty()) j["warnings"] = warnings;
  std::ofstream(out_path("convergence.csv")) << [&] {
    std::ostringstream s;
    s << "generation,evaluations,generation_best,best_so_far,online,offline,generation_mean\n";
    for (const auto& h : result.history)
      s << h.generation << ',' << h.evaluations << ',' << h.generation_best << ',' << h.best_so_far << ',' << h.online << ','
        << h.offline << ',' << h.generation_mean << '\n';
    return s.str();
  }();
  {
    PlotSeries best{"best so far", {}, {}, {200, 40, 40}}, on{"on-line", {}, {}, {40, 90, 200}}, off{"off-line", {}, {}, {40, 160, 60}};
    for (const auto& h : result.history) {
      for (auto* s : {&best, &on, &off}) s->x.push_back(static_cast<double>(h.evaluations));
      best.y.push_back(h.best_so_far);
      on.y.push_back(h.online);
      off.y.push_back(h.offline);
    }
    save_line_plot(out_path("convergence.png"), result.planner + ", " + hand.name + ": fitness (Q in mm; +1000 while colliding)",
                   "evaluations", "fitness", {best, on, off}, 120.0);
  }
  // scene.ply: the cloud (grey, or its colours), the object mesh (blue), the hand at the best
  // pregrasp (orange) and at its closed grasp (green), all in the camera frame.
  {
    TriangleMesh all;
    for (std::size_t i = 0; i < input.cloud.size(); ++i) {
      if (!is_finite(input.cloud.points[i])) continue;
      all.vertices.push_back(input.cloud.points[i]);
      all.vertex_colors.push_back(input.cloud.has_colors() ? input.cloud.colors[i] : Rgb8{160, 160, 160});
    }
    auto add = [&](TriangleMesh m, const Rgb8& colour) {
      m.vertex_colors.assign(m.vertices.size(), colour);
      all.append(m);
    };
    add(model.mesh_C, {90, 140, 230});
    if (!plan.grasps.empty()) {
      const PlannedGrasp& g = plan.grasps[0];
      HandState st = make_state(hand);
      forward_kinematics(hand, X_CO * g.start.X_OB, g.start.dofs, st);  // where the execution starts
      add(hand_mesh(hand, st), {240, 150, 40});
      forward_kinematics_joints(hand, X_CO * g.closed.X_OB, g.closed.state.joints, st);  // the executed grasp
      add(hand_mesh(hand, st), {60, 200, 90});
    }
    save_ply(out_path("scene.ply"), all);
  }
  // overlay.png: the hand at the best pregrasp drawn over the image through the intrinsics.
  if (input.cloud.organized() && input.intrinsics && !plan.grasps.empty()) {
    RgbImage img = draw_label_overlay(input, scene.labels, target);
    HandState st = make_state(hand);
    forward_kinematics(hand, X_CO * plan.grasps[0].pregrasp.X_OB, plan.grasps[0].pregrasp.dofs, st);
    std::vector<Eigen::Vector3f> pts;
    for (std::size_t l = 0; l < hand.links.size(); ++l)
      for (const auto& s : hand.links[l].samples_L) pts.push_back((st.X_OL[l] * s.cast<double>()).cast<float>());
    draw_points(img, *input.intrinsics, pts, {250, 160, 40}, 2);
    save_rgb_png(out_path("overlay.png"), img);
  }
  const auto t7 = Clock::now();
  j["timings_ms"] = {{"load", perceived.load_ms}, {"segmentation", perceived.segment_ms}, {"reconstruction", ms(t2, t3)}, {"problem_setup", ms(t3, t4)},
                     {"search", plan.search_ms}, {"verify_close_score", plan.finish_ms}, {"write", ms(t6, t7)}, {"total", ms(t0, t7)}};
  {
    const std::string p = out_path("grasps.json");
    std::ofstream f(p);
    f << j.dump(2) << '\n';
    if (!f) throw Error(ExitCode::kOutput, p + ": cannot write");
  }
  if (plan.grasps.empty()) {
    std::string msg = "no collision-free pregrasp found (" + std::to_string(result.evaluations) + " evaluations)";
    for (const auto& r : reasons) msg += "; " + r;
    throw Error(ExitCode::kNoPregrasp, msg);
  }
  if (!o.quiet) {
    const Pregrasp& best = plan.grasps[0].pregrasp;
    const PlannedGrasp& c = plan.grasps[0];
    std::cout << "object " << target << ": " << model.points_C.size() << " points (" << model.observed_count()
              << " observed), " << static_cast<int>(std::lround(1000 * object.extent_O_m.z())) << " mm tall\n"
              << result.planner << " with " << hand.name << ": " << result.evaluations << " evaluations in " << std::fixed
              << std::setprecision(2) << result.seconds << " s (" << threads << " threads, seed " << o.seed << "), "
              << to_string(result.status) << "\n"
              << "best pregrasp: Q = " << best.q_mm << " mm (mean over " << hand.contacts.size()
              << " contacts)\n"
              << "executed on the model: start " << std::setprecision(0) << 1000 * c.start.distance_m
              << " mm back, approach " << 1000 * c.closed.approach_m << " mm, closed: " << c.closed.contacts.size()
              << " contacts, " << std::setprecision(3)
              << (c.quality.force_closure ? "force closure, epsilon " + std::to_string(c.quality.epsilon) : std::string("no force closure"))
              << "\n";
    if (req.rank_by_epsilon && req.refine_candidates > 0 && req.refine_steps > 0) {
      int improved = 0, holding = 0;
      for (const auto& g : plan.grasps) {
        improved += g.refined_steps > 0;
        holding += g.holds();
      }
      std::cout << "refinement (" << req.refine_steps << " steps for each of the best " << req.refine_candidates
                << "): " << improved << " of the " << plan.grasps.size() << " reported improved on the model; " << holding
                << " hold on the model\n";
    }
    if (plan.escalated)
      std::cout << "escalation: the best grasp was weak on the model (no force closure, or epsilon below "
                << req.escalate_below << "), so the best " << req.escalate_candidates << " climbed "
                << req.escalate_steps << " steps more\n";
    for (const auto& w : warnings) std::cout << "warning: " << w << "\n";
    std::cout << plan.grasps.size() << " pregrasp(s) written to " << (fs::path(o.out) / "grasps.json").string() << " in "
              << static_cast<int>(ms(t0, t7)) << " ms\n";
  }
  return 0;
}

}  // namespace graspga::app
