#include "graspga/evaluation/benchmark.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "graspga/core/atomic_file.hpp"
#include "graspga/core/error.hpp"
#include "graspga/evaluation/ground_truth.hpp"
#include "graspga/perception/camera.hpp"
#include "graspga/perception/io.hpp"
#include "graspga/perception/multiview.hpp"
#include "graspga/perception/perceive.hpp"
#include "graspga/perception/scene_page.hpp"
#include "graspga/perception/scene_view.hpp"
#include "graspga/perception/segmentation.hpp"
#include "graspga/planner/hand/hand_mesh.hpp"
#include "graspga/planner/plan/planner.hpp"

namespace graspga {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Left: the pregrasp with the model (grey) and the truth (blue); right: the hand closed on
/// the truth. Both in the model's object frame O.
void save_scene_picture(const std::string& path, const HandModel& hand, const PlannedGrasp& p,
                        const GroundTruthVerdict& v, const TriangleMesh& model_O, const TriangleMesh& truth_O) {
  auto hand_object = [&](const Eigen::Isometry3d& X_OB, const Eigen::VectorXd& dofs, bool joints) {
    HandState st = make_state(hand);
    if (joints)
      forward_kinematics_joints(hand, X_OB, dofs, st);
    else
      forward_kinematics(hand, X_OB, dofs, st);
    scenegen::SceneObject h;
    h.name = "hand";
    h.color = {230, 150, 60};
    h.mesh_O = hand_mesh(hand, st);
    return h;
  };
  scenegen::SceneObject truth{"truth", truth_O, Eigen::Isometry3f::Identity(), {120, 170, 230}};
  scenegen::SceneObject model{"model", model_O, Eigen::Isometry3f::Identity(), {170, 170, 170}};
  float top = 0;
  for (const auto& q : truth_O.vertices) top = std::max(top, q.z());
  const Eigen::Vector3f target(0, 0, 0.5f * top);
  const CameraIntrinsics K = scenegen::centred_intrinsics(400, 300, 500);
  const RgbImage a =
      scenegen::render_still({model, truth, hand_object(p.start.X_OB, p.start.dofs, false)}, target, 0.7f, K, 0.5f);
  const RgbImage b =
      scenegen::render_still({truth, v.closed_joints.size() ? hand_object(v.closed_X_OB, v.closed_joints, true)
                                                            : hand_object(p.start.X_OB, p.start.dofs, false)},
                             target, 0.7f, K, 0.5f);
  save_rgb_png(path, side_by_side(a, b));
}

/// The same as a view.html page (frame O): the model (observed surface grey, inferred
/// orange) or, with --oracle, the truth planned on; the truth (blue); the true table; and two
/// entries: the grasp as planned on the model, and as executed on the truth.
void save_scene_page(const std::string& path, const std::string& title, const HandModel& hand, const PlannedGrasp& p,
                     const GroundTruthVerdict& v, const ObjectModel* model, const TriangleMesh& model_O,
                     const TriangleMesh& truth_O, const Eigen::Vector4d& table_O) {
  ScenePage page;
  page.title = title;
  PageMesh planned{"object model (planned on)", model_O, {175, 175, 175}, 0.55f, false};
  if (model)  // observed surface grey, inferred orange
    planned.mesh_C.vertex_colors = mesh_by_origin_C(*model, {175, 175, 175}, {240, 170, 90}).vertex_colors;
  page.meshes.push_back(std::move(planned));
  page.meshes.push_back({"ground truth", truth_O, {120, 170, 230}, 1.f, false});
  // The true table: a 40 cm square about the object's foot, on the plane n . p + d = 0.
  const Eigen::Isometry3f X_OT = table_frame(table_O).inverse().cast<float>();
  TriangleMesh table;
  for (const auto& [x, y] : {std::pair<float, float>{-0.2f, -0.2f}, {0.2f, -0.2f}, {0.2f, 0.2f}, {-0.2f, 0.2f}})
    table.vertices.push_back(X_OT * Eigen::Vector3f(x, y, 0));
  table.triangles = {{0, 1, 2}, {0, 2, 3}};
  page.meshes.push_back({"table (true)", table, {190, 195, 215}, 0.45f, false});
  float top = 0;
  for (const auto& q : truth_O.vertices) top = std::max(top, q.z());
  page.view.orbit_target_C = Eigen::Vector3f(0, 0, 0.5f * top);
  page.view.K = scenegen::centred_intrinsics(640, 480, 525);
  page.view.X_CV = view_camera(page.view.orbit_target_C, Eigen::Vector3f::UnitZ(), false, 0.7f);
  page.facts = {
      {"frame", "the model's object frame O (metres)"},
      {"verdict on the truth", v.success() ? "holds" : "fails"},
      {"start collision-free on the truth", v.pregrasp_collision_free ? "yes" : "no (" + v.pregrasp_collision + ")"},
      {"force closure on the truth", v.force_closure ? "yes" : "no"},
      {"epsilon on the truth", std::to_string(v.epsilon)},
      {"contacts on the truth", std::to_string(v.contacts)}};
  page.items_heading = "the grasp";
  HandState st = make_state(hand);
  PageItem on_model{"as planned on the model: " + std::string(p.holds() ? "holds" : "does not hold"),
                    {{"Q (pregrasp)", std::to_string(p.pregrasp.q_mm) + " mm"},
                     {"force closure on the model", p.quality.force_closure ? "yes" : "no"},
                     {"epsilon on the model", std::to_string(p.quality.epsilon)},
                     {"contacts on the model", std::to_string(p.closed.contacts.size())}},
                    {},
                    {}};
  forward_kinematics(hand, p.start.X_OB, p.start.dofs, st);
  for (auto& m : hand_page_meshes(hand, st, "hand at start", {240, 150, 40}, 0.35f)) on_model.meshes.push_back(m);
  forward_kinematics_joints(hand, p.closed.X_OB, p.closed.state.joints, st);
  for (auto& m : hand_page_meshes(hand, st, "hand closed", {60, 190, 90})) on_model.meshes.push_back(m);
  page.items.push_back(std::move(on_model));
  PageItem on_truth{std::string("executed on the truth: ") + (v.success() ? "holds" : "fails"), {}, {}, {}};
  forward_kinematics(hand, p.start.X_OB, p.start.dofs, st);
  for (auto& m : hand_page_meshes(hand, st, "hand at start", {240, 150, 40}, 0.35f)) on_truth.meshes.push_back(m);
  if (v.closed_joints.size()) {
    forward_kinematics_joints(hand, v.closed_X_OB, v.closed_joints, st);
    for (auto& m : hand_page_meshes(hand, st, "hand closed", v.success() ? Rgb8{60, 190, 90} : Rgb8{220, 70, 60}))
      on_truth.meshes.push_back(m);
  }
  page.items.push_back(std::move(on_truth));
  page.selected_item = 1;
  write_file_atomically(path, render_scene_page(page));
}

/// One generated scene, segmented and modelled, with its truth in the model's frame O.
struct JudgedScene {
  bool segmented = true;
  ObjectModel model;
  double segment_ms = 0;
  TriangleMesh truth;       ///< in O
  Eigen::Vector4d table_O;  ///< the true table in O
  double observed_p50_mm = 0, model_p90_mm = 0;
  double pose_error_mm = 0, pose_error_deg = 0;  ///< multi-view: the worst fused view's, after refinement
};

JudgedScene make_scene(const std::string& obj, const TriangleMesh& mesh, int pose, int view, const BenchmarkParams& bp,
                       const ReconstructionParams& recon) {
  JudgedScene s;
  scenegen::ViewParams vp = scenegen::sample_view(bp.seed + static_cast<std::uint64_t>(pose), view + 1);
  vp.object_yaw_deg = 360.0 * pose / bp.poses + 10.0;
  const std::uint64_t scene_seed = scenegen::scene_seed(bp.seed + static_cast<std::uint64_t>(pose), view);
  auto spec = scenegen::make_tabletop_scene({{obj, mesh}}, vp, scene_seed);
  if (bp.views_per_scene > 1) {  // several cameras around the table, fused
    scenegen::MultiViewParams mv = bp.multi_view;
    mv.views = bp.views_per_scene;
    mv.elevation_deg = vp.elevation_deg;
    const scenegen::MultiViewPoses poses = scenegen::multi_view_poses(spec, mv, scene_seed);
    std::vector<LoadedInput> views;
    std::vector<std::string> names;
    for (int k = 0; k < mv.views; ++k) {
      scenegen::SceneSpec v = spec;
      v.X_WC = poses.X_WC_true[static_cast<std::size_t>(k)];
      v.seed = scenegen::scene_seed(scene_seed, k);
      views.push_back(make_depth_input(scenegen::render(v).depth, v.K));
      names.push_back("view " + std::to_string(k));
    }
    spec.X_WC = poses.X_WC_true[0];  // the output frame: the first view's camera
    const auto t_seg = Clock::now();
    try {
      // As `graspga plan VIEW0 VIEW1 ...` perceives them (segmentation knowing the cameras).
      const Perceived fused = perceive_loaded_views(std::move(views), poses.X_WC_given, names, bp.fusion, {}, {});
      if (fused.target < 0) throw Error(ErrorKind::kNoObject, fused.target_error);
      s.model = build_object_model(fused.scene.objects.at(static_cast<std::size_t>(fused.target)), fused.scene.plane,
                                   recon, &fused.free_space);
      // How far the fused views put the object from where it is: the error of each view's
      // pose at the object's centre (its mid-height on its axis), and in angle.
      const Eigen::Vector3d centre_W = (spec.objects[0].X_WO * Eigen::Vector3f(0, 0, 0.05f)).cast<double>();
      const Eigen::Vector3d centre_F = poses.X_WC_true[0].cast<double>().inverse() * centre_W;
      for (std::size_t k = 1; k < fused.views.size(); ++k) {
        const Eigen::Isometry3d truth = poses.X_WC_true[0].cast<double>().inverse() * poses.X_WC_true[k].cast<double>();
        const Eigen::Vector3d p_C = truth.inverse() * centre_F;
        const Eigen::Isometry3d err = truth.inverse() * fused.views[k].X_FC;
        s.pose_error_mm = std::max(s.pose_error_mm, 1000.0 * (fused.views[k].X_FC * p_C - centre_F).norm());
        s.pose_error_deg = std::max(s.pose_error_deg, Eigen::AngleAxisd(err.linear()).angle() * 180.0 / M_PI);
      }
    } catch (const Error&) {
      s.segmented = false;
    }
    s.segment_ms = ms_since(t_seg);
  } else {
    const auto render = scenegen::render(spec);
    const Cloud cloud = depth_to_cloud(render.depth, spec.K);
    const auto t_seg = Clock::now();
    try {
      const Scene scene = segment_scene(cloud, {});
      const FreeSpace free_space = FreeSpace::from_input(cloud, spec.K);
      s.model = build_object_model(scene.objects.at(choose_target(scene, cloud, {})), scene.plane, recon, &free_space);
    } catch (const Error&) {
      s.segmented = false;
    }
    s.segment_ms = ms_since(t_seg);
  }
  const Eigen::Isometry3f X_OC = s.segmented ? s.model.X_CO.inverse() : Eigen::Isometry3f::Identity();
  s.truth = spec.objects[0].mesh_O;
  s.truth.transform(X_OC * spec.X_WC.inverse() * spec.objects[0].X_WO);
  const Eigen::Vector3f up_C = spec.X_WC.inverse().linear() * Eigen::Vector3f::UnitZ();
  const Eigen::Vector3f on_table_C = spec.X_WC.inverse() * Eigen::Vector3f::Zero();
  const Eigen::Vector3f up_O = X_OC.linear() * up_C, p_O = X_OC * on_table_C;
  s.table_O = Eigen::Vector4d(up_O.x(), up_O.y(), up_O.z(), -up_O.dot(p_O));
  // How wrong the model is: its observed points' distance to the truth (sensor noise and
  // frame errors) and all its points' (the completion's error too).
  if (s.segmented) {
    const std::vector<Eigen::Vector3f> pts = s.model.points_O();
    std::vector<Eigen::Vector3f> seen;
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (s.model.observed[i]) seen.push_back(pts[i]);
    s.observed_p50_mm = 1000.0 * summarize(distances_to_mesh(seen, s.truth)).median;
    s.model_p90_mm = 1000.0 * summarize(distances_to_mesh(pts, s.truth)).p90;
  }
  return s;
}

}  // namespace

BenchmarkConfig parse_benchmark_config(const std::string& spec, const PlannerParams& common) {
  if (spec == "paper") {  // the paper's planner as a whole, whatever the other options say
    BenchmarkConfig k{spec, PlannerParams::paper()};
    k.params.search.evaluations = common.search.evaluations;
    k.params.search.generations = common.search.generations;
    k.params.search.seconds = common.search.seconds;
    k.params.search.seed = common.search.seed;
    k.params.search.threads = common.search.threads;
    k.params.selection.top = common.selection.top;
    k.params.problem.friction = common.problem.friction;
    k.params.ranking.cone_edges = common.ranking.cone_edges;
    return k;
  }
  const auto colon = spec.find(':');
  if (colon == std::string::npos)
    throw Error(ErrorKind::kUsage, "--configs expects paper or OBJECTIVE:RANKING, got '" + spec + "'");
  BenchmarkConfig k{spec, common};
  k.params.search.objective.kind = parse_enum<ObjectiveKind>(spec.substr(0, colon), "--configs: the objective");
  k.params.ranking.by = parse_enum<RankBy>(spec.substr(colon + 1), "--configs: the ranking");
  return k;
}

std::string BenchmarkRow::verdict() const {
  return planned ? (holds() ? "holds" : (gt_pregrasp_collision_free ? "no closure" : "collides")) : "no pregrasp";
}

std::string csv_header(const BenchmarkRow*) {
  return "hand,config,object,pose,view,planned,q_mm,potential_epsilon,model_force_closure,model_epsilon,model_contacts,"
         "gt_pregrasp_collision_free,gt_force_closure,gt_epsilon,gt_contacts,observed_to_truth_p50_mm,model_to_truth_"
         "p90_mm,"
         "standoff_mm,standoff_clear,gt_collision,plan_ms,fused_views,pose_error_mm,pose_error_deg\n";
}

std::string csv_line(const BenchmarkRow& r) {
  std::ostringstream s;
  s << r.hand << ',' << r.config << ',' << r.object << ',' << r.pose << ',' << r.view << ',' << r.planned << ','
    << r.q_mm << ',' << r.potential_epsilon << ',' << r.model_force_closure << ',' << r.model_epsilon << ','
    << r.model_contacts << ',' << r.gt_pregrasp_collision_free << ',' << r.gt_force_closure << ',' << r.gt_epsilon
    << ',' << r.gt_contacts << ',' << r.observed_to_truth_p50_mm << ',' << r.model_to_truth_p90_mm << ','
    << r.standoff_mm << ',' << r.standoff_clear << ',' << r.gt_collision << ',' << r.plan_ms << ',' << r.fused_views
    << ',' << r.pose_error_mm << ',' << r.pose_error_deg << '\n';
  return s.str();
}

std::string csv_header(const CandidateRow*) {
  return "hand,config,object,pose,view,rank,q_mm,model_holds,start_clear,standoff_mm,approach_z,model_epsilon,"
         "model_contacts,model_contact_links,gt_pregrasp_collision_free,gt_force_closure,gt_epsilon,gt_contacts,"
         "contacts_on_inferred,farthest_from_observed_mm\n";
}

std::string csv_line(const CandidateRow& c) {
  std::ostringstream s;
  s << c.hand << ',' << c.config << ',' << c.object << ',' << c.pose << ',' << c.view << ',' << c.rank << ',' << c.q_mm
    << ',' << c.model_holds << ',' << c.start_clear << ',' << c.standoff_mm << ',' << c.approach_z << ','
    << c.model_epsilon << ',' << c.model_contacts << ',' << c.model_contact_links << ',' << c.gt_pregrasp_collision_free
    << ',' << c.gt_force_closure << ',' << c.gt_epsilon << ',' << c.gt_contacts << ',' << c.contacts_on_inferred << ','
    << c.farthest_from_observed_mm << '\n';
  return s.str();
}

BenchmarkSummary run_benchmark(const BenchmarkParams& bp, const std::vector<BenchmarkConfig>& configs,
                               const std::function<void(const BenchmarkRow&)>& on_row,
                               const std::function<void(const CandidateRow&)>& on_candidate) {
  for (const auto& cfg : configs) cfg.params.validate();
  BenchmarkSummary sum;
  sum.objects = bp.objects;
  ReconstructionParams recon;
  recon.mesh = bp.mesh;
  ObjectGeometryParams setup;
  setup.threads = bp.setup_threads;
  for (const auto& hand_name : bp.hands) {
    const HandModel hand = load_hand(find_hand(hand_name));
    for (const auto& obj : bp.objects) {
      const TriangleMesh mesh = scenegen::benchmark_object_mesh(obj, bp.ycb_dir);
      for (int pose = 0; pose < bp.poses; ++pose)
        for (int view = 0; view < bp.views; ++view) {
          const JudgedScene scene = make_scene(obj, mesh, pose, view, bp, recon);
          // What every configuration plans on, built once per scene: the model, or with
          // --oracle the truth itself, in a frame T where the true table is z = 0.
          TriangleMesh truth_T;
          ObjectGeometry planned_on;
          if (bp.oracle && scene.segmented) {
            truth_T = scene.truth;
            truth_T.transform(table_frame(scene.table_O).cast<float>());
            planned_on = make_object_geometry(sample_surface(truth_T, 3000, 11), truth_T, setup);
          } else if (scene.segmented) {
            planned_on = make_object_geometry(scene.model, setup);
          }
          // The truth the grasps are judged on: in T (table z = 0) when the plan was made there.
          const TriangleMesh& judged_mesh = bp.oracle ? truth_T : scene.truth;
          const Eigen::Vector4d judged_table = bp.oracle ? Eigen::Vector4d(0, 0, 1, 0) : scene.table_O;
          for (const auto& cfg : configs) {
            const BenchmarkSummary::Key key{hand.name, cfg.name};
            BenchmarkSummary::Tally& t = sum.tally[key];
            auto& per_object = sum.holds_by_object[key][obj];
            ++per_object.second;
            ++t.scenes;
            BenchmarkRow row;
            row.hand = hand.name;
            row.config = cfg.name;
            row.object = obj;
            row.pose = pose;
            row.view = view;
            row.observed_to_truth_p50_mm = scene.observed_p50_mm;
            row.model_to_truth_p90_mm = scene.model_p90_mm;
            row.fused_views = bp.views_per_scene;
            row.pose_error_mm = scene.pose_error_mm;
            row.pose_error_deg = scene.pose_error_deg;
            GroundTruthVerdict v;
            if (scene.segmented) {
              ObjectGeometry geometry = planned_on;
              PlannerParams params = cfg.params;
              // The same ranking, not cut.
              if (bp.all_candidates) params.selection.top = std::max(params.selection.top, params.selection.candidates);
              const auto t0 = Clock::now();
              const GraspProblem problem(hand, std::move(geometry), params.problem);
              const PlanResult plan = graspga::plan(problem, params);
              row.plan_ms = scene.segment_ms + ms_since(t0);
              if (!plan.grasps.empty()) {
                row.planned = true;
                const PlannedGrasp& best = plan.grasps[0];
                row.q_mm = best.pregrasp.q_mm;
                row.model_force_closure = best.quality.force_closure;
                row.model_epsilon = best.quality.epsilon;
                row.model_contacts = best.closed.contacts.size();
                row.standoff_mm = 1000.0 * best.start.distance_m;
                row.standoff_clear = best.start.clear;
                EvalWorkspace ws = problem.evaluator().make_workspace();
                EvalExtras extras;
                extras.potential = true;
                row.potential_epsilon =
                    problem.evaluator().evaluate(best.pregrasp.genes.data(), ws, extras).potential_epsilon;
                auto judge = [&](const PlannedGrasp& g) {
                  return judge_on_ground_truth(hand, problem.space(), g, judged_mesh, judged_table, params.wrench());
                };
                v = judge(best);
                bool reachable = false;
                BenchmarkSummary::CandidateTally scratch;
                BenchmarkSummary::CandidateTally& ct = bp.all_candidates ? sum.candidates[key] : scratch;
                for (std::size_t r = 0; bp.all_candidates && r < plan.grasps.size(); ++r) {
                  const PlannedGrasp& g = plan.grasps[r];
                  const GroundTruthVerdict w = r == 0 ? v : judge(g);
                  reachable = reachable || w.success();
                  ct.model_holds += g.holds();
                  ct.model_and_truth_hold += g.holds() && w.success();
                  if (on_candidate) {
                    std::vector<Eigen::Vector3d> contact_points;
                    for (const auto& gc : g.closed.contacts) contact_points.push_back(gc.p_O);
                    const ObservedSupport seen = observed_support(scene.model, contact_points);
                    on_candidate({hand.name,
                                  cfg.name,
                                  obj,
                                  pose,
                                  view,
                                  r,
                                  g.pregrasp.q_mm,
                                  g.holds(),
                                  g.start.clear,
                                  1000.0 * g.start.distance_m,
                                  g.start.approach_O.z(),
                                  g.quality.epsilon,
                                  g.closed.contacts.size(),
                                  g.closed.contact_links.size(),
                                  w.pregrasp_collision_free,
                                  w.force_closure,
                                  w.epsilon,
                                  w.contacts,
                                  static_cast<std::size_t>(seen.on_inferred),
                                  1000.0 * seen.farthest_m});
                  }
                }
                ct.scenes_reachable += reachable;
                if (!bp.pictures_dir.empty()) {
                  TriangleMesh model_O = scene.model.mesh_C;
                  model_O.transform(scene.model.X_CO.inverse());
                  std::string name = hand.name + "_" + cfg.name + "_" + obj + "_p" + std::to_string(pose) + "_v" +
                                     std::to_string(view) + (v.success() ? "_holds" : "_fails") + ".png";
                  std::replace(name.begin(), name.end(), ':', '-');
                  save_scene_picture(bp.pictures_dir + "/" + name, hand, best, v, bp.oracle ? truth_T : model_O,
                                     judged_mesh);
                  std::string page = name.substr(0, name.size() - 4) + ".html";
                  save_scene_page(bp.pictures_dir + "/" + page, page.substr(0, page.size() - 5), hand, best, v,
                                  bp.oracle ? nullptr : &scene.model, bp.oracle ? truth_T : model_O, judged_mesh,
                                  judged_table);
                }
              }
            }
            row.gt_pregrasp_collision_free = v.pregrasp_collision_free;
            row.gt_force_closure = v.force_closure;
            row.gt_epsilon = v.epsilon;
            row.gt_contacts = v.contacts;
            row.gt_collision = v.pregrasp_collision;
            t.planned += row.planned;
            t.success += v.success();
            per_object.first += v.success();
            t.fc += v.force_closure;
            t.free += row.planned && v.pregrasp_collision_free;
            if (row.planned) {
              t.eps.push_back(v.epsilon);
              t.q.push_back(row.q_mm);
            }
            t.ms.push_back(row.plan_ms);
            if (on_row) on_row(row);
          }
        }
    }
  }
  return sum;
}

std::string BenchmarkSummary::markdown() const {
  std::ostringstream md;
  md << "| hand | objective:ranking | scenes | collision-free and in force closure on the truth | force closure | "
        "collision-free | median epsilon | median Q (mm) | median time per plan (ms) | slowest plan (ms) |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [key, t] : tally) {
    const int scenes = t.scenes;  // clang 14 cannot capture a structured binding
    auto pct = [scenes](int n) {
      return std::to_string(static_cast<int>(std::lround(100.0 * n / std::max(1, scenes)))) + "%";
    };
    md << "| " << key.first << " | " << key.second << " | " << t.scenes << " | " << pct(t.success) << " | " << pct(t.fc)
       << " | " << pct(t.free) << " | " << std::setprecision(3) << median(t.eps) << " | " << std::setprecision(1)
       << std::fixed << median(t.q) << " | " << std::setprecision(0) << median(t.ms) << " | "
       << (t.ms.empty() ? 0.0 : *std::max_element(t.ms.begin(), t.ms.end())) << " |\n";
    md.unsetf(std::ios::fixed);
  }
  // Per object: where the grasps hold and where they do not.
  md << "\n| hand | objective:ranking |";
  for (const auto& obj : objects) md << " " << obj << " |";
  md << "\n|---|---|";
  for (std::size_t i = 0; i < objects.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& [key, per_object] : holds_by_object) {
    md << "| " << key.first << " | " << key.second << " |";
    for (const auto& obj : objects) {
      const auto it = per_object.find(obj);
      md << " " << (it == per_object.end() ? 0 : it->second.first) << "/"
         << (it == per_object.end() ? 0 : it->second.second) << " |";
    }
    md << "\n";
  }
  if (!candidates.empty()) {
    md << "\nEvery candidate judged on the truth (candidates.csv):\n\n| hand | objective:ranking | scenes where some "
          "candidate holds | scenes where the top one holds | candidates that hold on the model | of them, on the "
          "truth |\n"
          "|---|---|---|---|---|---|\n";
    for (const auto& [key, ct] : candidates) {
      const Tally& t = tally.at(key);
      md << "| " << key.first << " | " << key.second << " | " << ct.scenes_reachable << " of " << t.scenes << " | "
         << t.success << " | " << ct.model_holds << " | " << ct.model_and_truth_hold << " |\n";
    }
  }
  return md.str();
}

}  // namespace graspga
