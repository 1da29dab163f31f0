#include "evaluate_command.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "graspga/perception/camera.hpp"
#include "graspga/perception/errors.hpp"
#include "graspga/perception/io.hpp"
#include "graspga/perception/segmentation.hpp"
#include "graspga/planner/pipeline.hpp"
#include "graspga/reconstruction/object_model.hpp"
#include "graspga/scenegen/scenegen.hpp"

namespace graspga::app {
namespace fs = std::filesystem;

void add_evaluate_command(CLI::App& app, EvaluateOptions& o) {
  auto* cmd = app.add_subcommand("evaluate", "benchmark: plan on generated scenes from the partial view (the real "
                                             "pipeline), then close the hand on the ground-truth mesh and check force "
                                             "closure and collisions there");
  cmd->add_option("--hands", o.hands, "hands to evaluate")->delimiter(',')->capture_default_str();
  cmd->add_option("--configs", o.configs, "configurations compared: 'paper' (the paper's planner as a whole: Q, one GA run, paper space, "
                                       "1 mm clearance, closed where the search left it, ranked by Q) or OBJECTIVE:RANKING pairs "
                                       "(objective q|opposition|closure, ranking q|epsilon) planned with the other options")
      ->delimiter(',')->capture_default_str();
  cmd->add_option("--objects", o.objects, "glass, saucer, toothpaste, bottle (generated) and mustard, gelatin (YCB meshes)")
      ->delimiter(',')->capture_default_str();
  cmd->add_option("--ycb", o.ycb_dir, "folder with the YCB meshes (mustard_bottle/, gelatin_box/); default: ../shared/data/ycb "
                                      "beside the source tree when present");
  cmd->add_option("--poses", o.poses, "object poses (yaw) per object")->capture_default_str()->check(CLI::Range(1, 50));
  cmd->add_option("--views", o.views, "camera views per pose")->capture_default_str()->check(CLI::Range(1, 50));
  cmd->add_option("--evaluations", o.evaluations, "search budget per plan")->capture_default_str();
  cmd->add_option("--seed", o.seed, "seed of the scenes and the planner")->capture_default_str();
  cmd->add_option("--threads", o.threads, "evaluation threads (0 = all cores)")->capture_default_str();
  cmd->add_option("--friction", o.friction, "friction coefficient of the wrench spaces")->capture_default_str();
  cmd->add_option("--space", o.space, "search space: paper (Table I) or auto (scaled to the object)")->capture_default_str();
  cmd->add_option("--candidates", o.candidates, "with epsilon ranking: distinct candidates closed and scored per plan")
      ->capture_default_str();
  cmd->add_option("--closure-weight", o.closure_weight_mm, "objective closure: mm of Q one unit of potential epsilon is worth")
      ->capture_default_str();
  cmd->add_option("--standoff", o.standoff_mm, "pregrasp standoff: the hand starts this far back along its approach "
                                               "direction and executes the grasp (guarded approach, then closing), mm; 0 = "
                                               "close where the search left it")->capture_default_str();
  cmd->add_option("--restarts", o.restarts, "independent optimiser runs sharing the budget; their candidates are pooled")
      ->capture_default_str()->check(CLI::Range(1, 64));
  cmd->add_option("--hidden-margin", o.hidden_margin_mm, "extra distance kept from the model's inferred (unseen) side, mm")
      ->capture_default_str();
  cmd->add_option("--closure-opposition", o.closure_opposition_mm, "objective closure: also add this weight (mm) x the "
                                                                "opposition objective's imbalance")->capture_default_str();
  cmd->add_option("--robust-shift", o.robust_shift_mm, "with epsilon ranking: re-execute the best grasps from starts "
                                                      "shifted this much sideways and prefer those that still hold, mm; 0: off")
      ->capture_default_str();
  o.refinement.add_to(cmd);
  cmd->add_option("--refine-sigma", o.refine_sigma, "refinement step: standard deviation as a fraction of each gene's range")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--mesh", o.mesh, "object model mesh: hull, heightfield, poisson or greedy (docs/reconstruction.md)")
      ->capture_default_str();
  cmd->add_option("--clearance", o.clearance_mm, "distance the hand keeps from the object model and the table while "
                                                 "searching and closing, mm")->capture_default_str();
  cmd->add_option("--out", o.out, "output folder: results.csv and summary.md")->capture_default_str();
  cmd->add_flag("-q,--quiet", o.quiet, "print only the summary");
  cmd->add_flag("--oracle", o.oracle, "plan on the true mesh instead of the perceived model: what a perfect perception "
                                      "would give (the gap to a normal run is what perception costs)");
  cmd->add_flag("--all-candidates", o.all_candidates, "also judge every ranked candidate of each plan on the truth, not only "
                                                    "the top one: OUT/candidates.csv (how well the model's ranking predicts the truth)");
  cmd->add_flag("--pictures", o.pictures, "also write OUT/pictures/*.png per scene and configuration: the pregrasp and the "
                                          "hand closed on the true object (orange), the true object (blue) and the model "
                                          "(grey, left panel)");
}

namespace {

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
  for (const auto& v : truth_O.vertices) top = std::max(top, v.z());
  const Eigen::Vector3f target(0, 0, 0.5f * top);
  const CameraIntrinsics K = scenegen::centred_intrinsics(400, 300, 500);
  const RgbImage a = scenegen::render_still({model, truth, hand_object(p.start.X_OB, p.start.dofs, false)}, target, 0.7f, K, 0.5f);
  const RgbImage b = scenegen::render_still(
      {truth, v.closed_joints.size() ? hand_object(v.closed_X_OB, v.closed_joints, true) : hand_object(p.start.X_OB, p.start.dofs, false)},
      target, 0.7f, K, 0.5f);
  RgbImage out;
  out.width = a.width + b.width;
  out.height = a.height;
  out.pixels.resize(static_cast<std::size_t>(out.width) * out.height);
  for (int v = 0; v < out.height; ++v)
    for (int u = 0; u < out.width; ++u)
      out.pixels[static_cast<std::size_t>(v) * out.width + u] =
          u < a.width ? a.pixels[static_cast<std::size_t>(v) * a.width + u]
                      : b.pixels[static_cast<std::size_t>(v) * b.width + (u - a.width)];
  save_rgb_png(path, out);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int run_evaluate(const EvaluateOptions& o) {
  if (o.space != "paper" && o.space != "auto") throw Error(ExitCode::kUsage, "--space expects paper or auto, got '" + o.space + "'");
  std::string ycb = o.ycb_dir;
  if (ycb.empty()) ycb = std::string(GRASPGA_SOURCE_DIR) + "/../shared/data/ycb";
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // A configuration: the request, the search space and the clearances it plans with.
  struct Config {
    std::string name;
    PlanRequest req;
    std::string space;
    double clearance_m = 0, hidden_margin_m = 0;
  };
  PlanRequest common;  // the options given (the defaults of `graspga plan` otherwise)
  common.stop.max_evaluations = o.evaluations;
  common.seed = o.seed;
  common.threads = threads;
  common.objective.closure_weight_mm = o.closure_weight_mm;
  common.objective.closure_opposition_weight_mm = o.closure_opposition_mm;
  common.epsilon_candidates = static_cast<std::size_t>(std::max(1, o.candidates));
  common.top = 1;
  common.standoff_m = 0.001 * o.standoff_mm;
  common.restarts = o.restarts;
  common.robust_shift_m = 0.001 * o.robust_shift_mm;
  o.refinement.apply_to(common);
  common.refine_sigma = o.refine_sigma;
  common.wrench.friction = o.friction;
  ReconstructionParams recon;
  recon.mesh = parse_mesh_method(o.mesh);
  std::vector<Config> configs;
  for (const auto& c : o.configs) {
    if (c == "paper") {  // the paper's planner as a whole, whatever the other options say
      Config k{c, PlanRequest::paper(), "paper", 0.001, 0};
      k.req.stop = common.stop;
      k.req.seed = common.seed;
      k.req.threads = common.threads;
      k.req.top = 1;
      k.req.wrench = common.wrench;
      configs.push_back(k);
      continue;
    }
    const auto colon = c.find(':');
    if (colon == std::string::npos)
      throw Error(ExitCode::kUsage, "--configs expects paper or OBJECTIVE:RANKING, got '" + c + "'");
    const std::string rank = c.substr(colon + 1);
    if (rank != "q" && rank != "epsilon") throw Error(ExitCode::kUsage, "--configs: ranking must be q or epsilon, got '" + rank + "'");
    Config k{c, common, o.space, 0.001 * o.clearance_mm, 0.001 * o.hidden_margin_mm};
    k.req.objective.kind = parse_objective(c.substr(0, colon));
    k.req.rank_by_epsilon = rank == "epsilon";
    configs.push_back(k);
  }
  std::error_code ec;
  fs::create_directories(o.out, ec);
  std::ofstream csv(o.out + "/results.csv");
  if (!csv) throw Error(ExitCode::kOutput, o.out + "/results.csv: cannot write");
  csv << "hand,config,object,pose,view,planned,q_mm,potential_epsilon,model_force_closure,model_epsilon,model_contacts,"
         "gt_pregrasp_collision_free,gt_force_closure,gt_epsilon,gt_contacts,observed_to_truth_p50_mm,model_to_truth_p90_mm,standoff_mm,standoff_clear,gt_collision,plan_ms\n";
  if (o.pictures) fs::create_directories(o.out + "/pictures", ec);
  std::ofstream cand_csv;
  if (o.all_candidates) {
    cand_csv.open(o.out + "/candidates.csv");
    if (!cand_csv) throw Error(ExitCode::kOutput, o.out + "/candidates.csv: cannot write");
    cand_csv << "hand,config,object,pose,view,rank,q_mm,model_holds,start_clear,standoff_mm,approach_z,model_epsilon,"
                "model_contacts,model_contact_links,gt_pregrasp_collision_free,gt_force_closure,"
                "gt_epsilon,gt_contacts\n";
  }
  struct Tally {
    int scenes = 0, planned = 0, success = 0, fc = 0, free = 0;
    std::vector<double> eps, q, ms;
  };
  std::map<std::pair<std::string, std::string>, Tally> tally;
  // (hand, config) -> object -> (scenes that hold, scenes)
  std::map<std::pair<std::string, std::string>, std::map<std::string, std::pair<int, int>>> holds_by_object;
  // --all-candidates, per (hand, config): scenes with a candidate that holds on the truth,
  // candidates that hold on the model, and those of them that also hold on the truth.
  struct CandidateTally {
    int scenes_reachable = 0, model_holds = 0, model_and_truth_hold = 0;
  };
  std::map<std::pair<std::string, std::string>, CandidateTally> cand_tally;

  for (const auto& hand_name : o.hands) {
    const HandModel hand = load_hand(find_hand(hand_name));
    for (const auto& obj : o.objects) {
      const TriangleMesh mesh = scenegen::benchmark_object_mesh(obj, ycb);
      for (int pose = 0; pose < o.poses; ++pose)
        for (int view = 0; view < o.views; ++view) {
          scenegen::ViewParams vp = scenegen::sample_view(o.seed + static_cast<std::uint64_t>(pose), view + 1);
          vp.object_yaw_deg = 360.0 * pose / o.poses + 10.0;
          const std::uint64_t scene_seed = scenegen::scene_seed(o.seed + static_cast<std::uint64_t>(pose), view);
          const auto spec = scenegen::make_tabletop_scene({{obj, mesh}}, vp, scene_seed);
          const auto render = scenegen::render(spec);
          const Cloud cloud = depth_to_cloud(render.depth, spec.K);
          const auto t_seg = std::chrono::steady_clock::now();
          Scene scene;
          ObjectModel model;
          bool segmented = true;
          try {
            scene = segment_scene(cloud, {});
            model = build_object_model(scene.objects.at(0), scene.plane, recon);
          } catch (const Error&) {
            segmented = false;
          }
          const double segment_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_seg).count();
          // The truth in the model's object frame.
          const Eigen::Isometry3f X_OC = segmented ? model.X_CO.inverse() : Eigen::Isometry3f::Identity();
          TriangleMesh truth = spec.objects[0].mesh_O;
          truth.transform(X_OC * spec.X_WC.inverse() * spec.objects[0].X_WO);
          const Eigen::Vector3f up_C = spec.X_WC.inverse().linear() * Eigen::Vector3f::UnitZ();
          const Eigen::Vector3f on_table_C = spec.X_WC.inverse() * Eigen::Vector3f::Zero();
          const Eigen::Vector3f up_O = X_OC.linear() * up_C, p_O = X_OC * on_table_C;
          const Eigen::Vector4d table_O(up_O.x(), up_O.y(), up_O.z(), -up_O.dot(p_O));
          // How wrong the model is: its observed points' distance to the truth (sensor noise and
          // frame errors) and all its points' (the completion's error too).
          double observed_p50_mm = 0, model_p90_mm = 0;
          if (segmented) {
            const std::vector<Eigen::Vector3f> pts = model.points_O();
            std::vector<Eigen::Vector3f> seen;
            for (std::size_t i = 0; i < pts.size(); ++i)
              if (model.observed[i]) seen.push_back(pts[i]);
            observed_p50_mm = 1000.0 * summarize(distances_to_mesh(seen, truth)).median;
            model_p90_mm = 1000.0 * summarize(distances_to_mesh(pts, truth)).p90;
          }
          // --oracle: plan on the truth itself, in a frame T where the true table is z = 0.
          TriangleMesh truth_T;
          ObjectGeometry oracle;
          if (o.oracle && segmented) {
            truth_T = truth;
            truth_T.transform(table_frame(table_O).cast<float>());
            oracle = make_object_geometry(sample_surface(truth_T, 3000, 11), truth_T);
          }
          for (const auto& cfg : configs) {
            Tally& t = tally[{hand.name, cfg.name}];
            auto& per_object = holds_by_object[{hand.name, cfg.name}][obj];
            ++per_object.second;
            ++t.scenes;
            bool planned = false, model_fc = false;
            double q = 0, ms = 0, potential = -1, model_eps = 0, standoff_mm = 0;
            bool standoff_clear = false;
            std::size_t model_contacts = 0;
            GroundTruthVerdict v;
            if (segmented) {
              ObjectGeometryParams gp;
              gp.hidden_margin_m = static_cast<float>(cfg.hidden_margin_m);
              const ObjectGeometry geometry = o.oracle ? oracle : make_object_geometry(model, gp);
              const SearchSpace space =
                  cfg.space == "auto" ? SearchSpace::scaled_to_object(hand, geometry.extent_O_m) : SearchSpace::paper(hand);
              QualityParams qp;
              qp.collision_clearance_m = cfg.clearance_m;
              const Evaluator ev(hand, geometry, space, qp);
              PlanRequest req = cfg.req;
              if (o.all_candidates) req.top = std::max(req.top, req.epsilon_candidates);  // the same ranking, not cut
              const auto t0 = std::chrono::steady_clock::now();
              const PlanOutcome plan = plan_grasps(ev, req);
              ms = segment_ms + std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
              if (!plan.grasps.empty()) {
                planned = true;
                const PlannedGrasp& best = plan.grasps[0];
                q = best.pregrasp.q_mm;
                model_fc = best.quality.force_closure;
                model_eps = best.quality.epsilon;
                model_contacts = best.closed.contacts.size();
                standoff_mm = 1000.0 * best.start.distance_m;
                standoff_clear = best.start.clear;
                EvalWorkspace ws = ev.make_workspace();
                EvalExtras extras;
                extras.potential = true;
                potential = ev.evaluate(best.pregrasp.genes.data(), ws, extras).potential_epsilon;
                WrenchQualityParams wq;
                wq.friction = o.friction;
                // The truth the grasps are judged on: in T (table z = 0) when the plan was made there.
                const TriangleMesh& judged_mesh = o.oracle ? truth_T : truth;
                const Eigen::Vector4d judged_table = o.oracle ? Eigen::Vector4d(0, 0, 1, 0) : table_O;
                auto judge = [&](const PlannedGrasp& g) { return judge_on_ground_truth(hand, space, g, judged_mesh, judged_table, wq); };
                v = judge(best);
                bool reachable = false;
                CandidateTally& ct = cand_tally[{hand.name, cfg.name}];
                for (std::size_t r = 0; o.all_candidates && r < plan.grasps.size(); ++r) {
                  const PlannedGrasp& g = plan.grasps[r];
                  const GroundTruthVerdict w = r == 0 ? v : judge(g);
                  reachable = reachable || w.success();
                  ct.model_holds += g.holds();
                  ct.model_and_truth_hold += g.holds() && w.success();
                  cand_csv << hand.name << ',' << cfg.name << ',' << obj << ',' << pose << ',' << view << ',' << r << ','
                           << g.pregrasp.q_mm << ',' << g.holds() << ',' << g.start.clear << ',' << 1000.0 * g.start.distance_m
                           << ',' << g.start.approach_O.z() << ',' << g.quality.epsilon << ','
                           << g.closed.contacts.size() << ',' << g.closed.contact_links.size() << ','
                           << w.pregrasp_collision_free << ',' << w.force_closure << ',' << w.epsilon << ',' << w.contacts << '\n';
                }
                ct.scenes_reachable += reachable;
                if (o.pictures) {
                  TriangleMesh model_O = model.mesh_C;
                  model_O.transform(X_OC);
                  std::string name = hand.name + "_" + cfg.name + "_" + obj + "_p" + std::to_string(pose) + "_v" +
                                     std::to_string(view) + (v.success() ? "_holds" : "_fails") + ".png";
                  std::replace(name.begin(), name.end(), ':', '-');
                  save_scene_picture(o.out + "/pictures/" + name, hand, best, v, o.oracle ? truth_T : model_O, judged_mesh);
                }
              }
            }
            t.planned += planned;
            t.success += v.success();
            per_object.first += v.success();
            t.fc += v.force_closure;
            t.free += planned && v.pregrasp_collision_free;
            if (planned) {
              t.eps.push_back(v.epsilon);
              t.q.push_back(q);
            }
            t.ms.push_back(ms);
            csv << hand.name << ',' << cfg.name << ',' << obj << ',' << pose << ',' << view << ',' << planned << ',' << q << ','
                << potential << ',' << model_fc << ',' << model_eps << ',' << model_contacts << ',' << v.pregrasp_collision_free
                << ',' << v.force_closure << ',' << v.epsilon << ',' << v.contacts << ',' << observed_p50_mm << ',' << model_p90_mm
                << ',' << standoff_mm << ',' << standoff_clear << ',' << v.pregrasp_collision << ',' << ms << '\n';
            if (!o.quiet)
              std::cout << hand.name << " " << cfg.name << " " << obj << " pose " << pose << " view " << view << ": "
                        << (planned ? (v.success() ? "holds" : (v.pregrasp_collision_free ? "no closure" : "collides"))
                                    : "no pregrasp")
                        << " (Q " << std::fixed << std::setprecision(1) << q << " mm, eps " << std::setprecision(3)
                        << v.epsilon << ", " << std::setprecision(0) << ms << " ms)\n";
          }
        }
    }
  }
  std::ostringstream md;
  md << "| hand | objective:ranking | scenes | collision-free and in force closure on the truth | force closure | "
        "collision-free | median epsilon | median Q (mm) | median time per plan (ms) | slowest plan (ms) |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [key, t] : tally) {
    auto pct = [&](int n) { return std::to_string(static_cast<int>(std::lround(100.0 * n / std::max(1, t.scenes)))) + "%"; };
    md << "| " << key.first << " | " << key.second << " | " << t.scenes << " | " << pct(t.success) << " | " << pct(t.fc) << " | "
       << pct(t.free) << " | " << std::setprecision(3) << median(t.eps) << " | " << std::setprecision(1) << std::fixed
       << median(t.q) << " | " << std::setprecision(0) << median(t.ms) << " | "
       << (t.ms.empty() ? 0.0 : *std::max_element(t.ms.begin(), t.ms.end())) << " |\n";
    md.unsetf(std::ios::fixed);
  }
  // Per object: where the grasps hold and where they do not.
  md << "\n| hand | objective:ranking |";
  for (const auto& obj : o.objects) md << " " << obj << " |";
  md << "\n|---|---|";
  for (std::size_t i = 0; i < o.objects.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& [key, objects] : holds_by_object) {
    md << "| " << key.first << " | " << key.second << " |";
    for (const auto& obj : o.objects) {
      const auto it = objects.find(obj);
      md << " " << (it == objects.end() ? 0 : it->second.first) << "/" << (it == objects.end() ? 0 : it->second.second) << " |";
    }
    md << "\n";
  }
  if (o.all_candidates) {
    md << "\nEvery candidate judged on the truth (candidates.csv):\n\n| hand | objective:ranking | scenes where some "
          "candidate holds | scenes where the top one holds | candidates that hold on the model | of them, on the truth |\n"
          "|---|---|---|---|---|---|\n";
    for (const auto& [key, ct] : cand_tally) {
      const Tally& t = tally[key];
      md << "| " << key.first << " | " << key.second << " | " << ct.scenes_reachable << " of " << t.scenes << " | " << t.success
         << " | " << ct.model_holds << " | " << ct.model_and_truth_hold << " |\n";
    }
  }
  std::ofstream(o.out + "/summary.md") << md.str();
  std::cout << md.str();
  return 0;
}

}  // namespace graspga::app
