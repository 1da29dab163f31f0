// graspga-experiments: the paper's experiments reproduced (docs/results.md).
//   fig5   GA vs the random planner over evaluations (Barrett, glass): CSV + PNG
//   table3 the p_c x p_m x n grid, 5 runs each: CSV + heat map PNG
//   fig6   Barrett and the human hand x the four objects, 5 runs: CSV + a picture of each best
//   holdable  how rare grasps that hold are: random pregrasps on each true mesh, executed
// Every run is seeded (run r uses seed r + 1); the object models come from generated depth
// frames through the real pipeline (segmentation, completion, hull).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "graspga/perception/camera.hpp"
#include "graspga/core/error.hpp"
#include "graspga/perception/plot.hpp"
#include "graspga/perception/segmentation.hpp"
#include "graspga/planner/problem/collision_checker.hpp"
#include "graspga/planner/hand/hand_mesh.hpp"
#include "graspga/planner/search/grasp_objective.hpp"
#include "graspga/planner/plan/planner.hpp"
#include "graspga/planner/grasp/pregrasp.hpp"
#include "graspga/evaluation/scenegen.hpp"

using namespace graspga;
namespace fs = std::filesystem;

namespace {

std::string hand_file(const std::string& name) { return std::string(GRASPGA_DATA_DIR) + "/hands/" + name + ".yaml"; }

struct ObjectCase {
  ObjectModel model;
  ObjectGeometry geometry;
};

const ObjectCase& object_case(const std::string& name) {
  static std::map<std::string, std::unique_ptr<ObjectCase>> cache;
  auto& slot = cache[name];
  if (!slot) {
    slot = std::make_unique<ObjectCase>();
    auto spec = scenegen::make_tabletop_scene({name}, {}, 1);
    auto r = scenegen::render(spec);
    const Scene s = segment_scene(depth_to_cloud(r.depth, spec.K), {});
    slot->model = build_object_model(s.objects.at(0), s.plane, {});
    slot->geometry = make_object_geometry(slot->model);
  }
  return *slot;
}

/// The paper's problem: Table I's space, the grid's clearance.
ProblemParams paper_problem() { return PlannerParams::paper().problem; }

OptimizerResult run_planner(OptimizerKind planner, const HandModel& hand, const ObjectGeometry& obj, std::int64_t evals,
                            std::uint64_t seed, int threads, const GaParams& ga = {}) {
  const GraspProblem problem(hand, obj, paper_problem());
  GraspObjective objective(problem.evaluator(), threads);
  Termination stop;
  stop.max_evaluations = evals;
  return make_optimizer(planner, ga)->run(objective, stop, seed);
}

// --- pictures of a pregrasp (the generator's z-buffer renderer) --------------------------

void render_pregrasp(const std::string& path, const HandModel& hand, const ObjectCase& oc, const Candidate& best) {
  const SearchSpace space = SearchSpace::paper(hand);
  HandState st = make_state(hand);
  Eigen::VectorXd a = space.amplitudes(best.genes.data());
  Eigen::VectorXd dofs;
  eigengrasps_to_dofs(hand, a, dofs);
  forward_kinematics(hand, space.base_pose(hand, best.genes.data()), dofs, st);
  scenegen::SceneObject obj;
  obj.name = "object";
  obj.mesh_O = oc.geometry.mesh_O;
  obj.color = {150, 190, 220};
  scenegen::SceneObject handobj;
  handobj.name = "hand";
  handobj.color = {230, 150, 60};
  handobj.mesh_O = hand_mesh(hand, st);
  const Eigen::Vector3f target(0, 0, 0.5f * static_cast<float>(oc.geometry.extent_O_m.z()));
  const RgbImage still =
      scenegen::render_still({obj, handobj}, target, 0.75f, scenegen::centred_intrinsics(640, 480, 700), 0.6f);
  cv::Mat img(still.height, still.width, CV_8UC3);
  for (int v = 0; v < still.height; ++v)
    for (int u = 0; u < still.width; ++u) {
      const auto& p = still.pixels[static_cast<std::size_t>(v) * still.width + u];
      img.at<cv::Vec3b>(v, u) = cv::Vec3b(p[2], p[1], p[0]);
    }
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s  Q = %.2f mm (mean of %zu contacts)", hand.name.c_str(), best.q_mm,
                hand.contacts.size());
  cv::putText(img, buf, {10, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::imwrite(path, img);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"graspga-experiments: the paper's experiments (Fig. 5, Table III, Fig. 6) as CSV and PNG"};
  app.require_subcommand(1);
  std::string out = "out/experiments";
  int threads = 2, runs = 5;
  std::int64_t evaluations = 1000000, generations = 10000;
  app.add_option("--out", out, "output folder")->capture_default_str();
  app.add_option("--threads", threads, "evaluation threads")->capture_default_str();
  auto* fig5 = app.add_subcommand("fig5", "GA vs random planner over evaluations, Barrett hand and the glass");
  fig5->add_option("--evaluations", evaluations, "budget of each planner")->capture_default_str();
  auto* table3 = app.add_subcommand("table3", "the parameter grid p_c x p_m x n, runs each");
  table3->add_option("--generations", generations, "generations per run (the paper: 10000)")->capture_default_str();
  table3->add_option("--runs", runs, "runs per cell")->capture_default_str();
  auto* fig6 = app.add_subcommand("fig6", "Barrett and human hand x glass, saucer, toothpaste, bottle");
  fig6->add_option("--generations", generations, "generations per run")->capture_default_str();
  fig6->add_option("--runs", runs, "runs per combination")->capture_default_str();
  std::string fig6_planner = "ga";
  fig6->add_option("--planner", fig6_planner,
                   "ga (the paper's) or sa (the simulator's annealing at the same evaluations: generations x 102)")
      ->capture_default_str();
  int samples = 20000;
  auto* holdable = app.add_subcommand("holdable",
                                      "how rare grasps that hold are: random collision-free pregrasps on each true "
                                      "mesh, executed as the planner does (20 mm standoff, approach, auto-grasp)");
  holdable->add_option("--samples", samples, "random pregrasps per hand and object")->capture_default_str();
  std::vector<std::int64_t> budgets{87000, 1000000};
  int cyl_threads = 1;
  auto* cylinder = app.add_subcommand(
      "cylinder",
      "the paper's mode (Q, Table I space, 1 mm clearance) with the Barrett on the simulator's 70 x 120 mm capped "
      "cylinder, all-round (its mesh, on the table) and as a single view (generated depth frame, pipeline): GA and "
      "the simulator's annealing at equal evaluations, seeds 1..runs");
  cylinder->add_option("--evaluations", budgets, "budgets, comma-separated")->delimiter(',')->capture_default_str();
  cylinder->add_option("--runs", runs, "seeds per budget")->capture_default_str();
  cylinder->add_option("--run-threads", cyl_threads, "evaluation threads of each run (timed)")->capture_default_str();
  GaParams cyl_ga;
  cylinder->add_option("--pc", cyl_ga.p_crossover, "GA crossover probability")->capture_default_str();
  cylinder->add_option("--pm", cyl_ga.p_mutation, "GA mutation probability per gene")->capture_default_str();
  cylinder->add_option("--population", cyl_ga.population, "GA population n (even)")->capture_default_str();
  std::string cyl_object = "cylinder";
  cylinder->add_option("--object", cyl_object, "another generated object instead (glass, saucer, toothpaste, bottle)")
      ->capture_default_str();
  double cyl_clearance_mm = 1000 * kGridClearanceM;
  cylinder->add_option("--clearance", cyl_clearance_mm, "the search's clearance, mm (the paper preset's: 1)")
      ->capture_default_str();
  CollisionPenalty cyl_penalty;
  cylinder->add_option("--penalty-offset", cyl_penalty.offset_mm, "fitness added to a colliding candidate, mm")
      ->capture_default_str();
  cylinder->add_option("--penalty-per-mm", cyl_penalty.per_mm, "and per mm of penetration")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  fs::create_directories(out);
  const auto t0 = std::chrono::steady_clock::now();

  if (fig5->parsed()) {
    const HandModel hand = load_hand(hand_file("barrett"));
    const ObjectCase& glass = object_case("glass");
    std::ofstream csv(out + "/fig5_" + std::to_string(evaluations) + ".csv");
    csv << "planner,generation,evaluations,generation_best_q_mm,best_so_far_q_mm,online_q_mm,offline_q_mm\n";
    std::vector<PlotSeries> series;
    const Rgb8 colours[4] = {{30, 80, 200}, {90, 170, 240}, {200, 40, 40}, {240, 120, 120}};
    int c = 0;
    for (const std::string planner : {"ga", "random"}) {
      const OptimizerResult r =
          run_planner(parse_enum<OptimizerKind>(planner, "planner"), hand, glass.geometry, evaluations, 1, threads);
      PlotSeries on{planner + " on-line", {}, {}, colours[c++]}, off{planner + " off-line", {}, {}, colours[c++]};
      for (const auto& h : r.history) {
        csv << planner << ',' << h.generation << ',' << h.evaluations << ',' << h.generation_best << ','
            << h.best_so_far << ',' << h.online << ',' << h.offline << '\n';
        on.x.push_back(static_cast<double>(h.evaluations));
        on.y.push_back(h.online);
        off.x.push_back(static_cast<double>(h.evaluations));
        off.y.push_back(h.offline);
      }
      series.push_back(on);
      series.push_back(off);
      std::printf("fig5 %s: best Q %.3f mm after %lld evaluations (%.1f s)\n", planner.c_str(), r.best.fitness,
                  static_cast<long long>(r.evaluations), r.seconds);
    }
    save_line_plot(
        out + "/fig5_" + std::to_string(evaluations) + ".png",
        "On-line and off-line performance, Barrett hand, glass (" + std::to_string(evaluations) + " evaluations)",
        "function evaluations", "Q (mm)", series, 120);
  }

  if (table3->parsed()) {
    const HandModel hand = load_hand(hand_file("barrett"));
    const ObjectCase& glass = object_case("glass");
    const std::vector<double> pcs{0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9};
    const std::vector<double> pms{0.01, 0.05, 0.08, 0.10, 0.12, 0.2, 0.3, 0.4};
    std::ofstream csv(out + "/table3.csv");
    csv << "p_c,p_m,n,generations,runs,mean_best_q_mm\n";
    std::map<std::tuple<double, double, int>, double> cell;
    for (int n : {50, 100})
      for (double pc : pcs)
        for (double pm : pms) {
          GaParams gp;
          gp.population = n;
          gp.p_crossover = pc;
          gp.p_mutation = pm;
          std::vector<double> q;
          const GraspProblem problem(hand, glass.geometry, paper_problem());
          for (int r = 0; r < runs; ++r) {
            GraspObjective objective(problem.evaluator(), threads);
            Termination stop;
            stop.max_generations = generations;
            q.push_back(make_ga(gp)->run(objective, stop, static_cast<std::uint64_t>(r + 1)).best.fitness);
          }
          cell[{pc, pm, n}] = mean(q);
          csv << pc << ',' << pm << ',' << n << ',' << generations << ',' << runs << ',' << mean(q) << '\n';
          std::printf("table3 n=%d p_c=%.2f p_m=%.2f: %.3f\n", n, pc, pm, mean(q));
          std::fflush(stdout);
        }
    // Heat map: rows p_c (and n), columns p_m; green low Q, red high.
    const int cw = 90, ch = 34, L = 150, T = 60;
    cv::Mat img(T + ch * 14 + 40, L + cw * 8 + 20, CV_8UC3, cv::Scalar(255, 255, 255));
    double lo = 1e9, hi = 0;
    for (const auto& [k, v] : cell) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    int row = 0;
    for (double pc : pcs)
      for (int n : {50, 100}) {
        char lab[32];
        std::snprintf(lab, sizeof lab, "p_c %.2f n %d", pc, n);
        cv::putText(img, lab, {8, T + ch * row + 22}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
                    cv::LINE_AA);
        for (std::size_t j = 0; j < pms.size(); ++j) {
          const double v = cell[{pc, pms[j], n}];
          const double t = hi > lo ? (v - lo) / (hi - lo) : 0;
          const cv::Rect rc(L + cw * static_cast<int>(j), T + ch * row, cw - 2, ch - 2);
          cv::rectangle(img, rc, cv::Scalar(60, 200 * (1 - t) + 40, 200 * t + 40), cv::FILLED);
          char txt[16];
          std::snprintf(txt, sizeof txt, "%.2f", v);
          cv::putText(img, txt, {rc.x + 18, rc.y + 22}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
                      cv::LINE_AA);
        }
        ++row;
      }
    for (std::size_t j = 0; j < pms.size(); ++j) {
      char txt[16];
      std::snprintf(txt, sizeof txt, "p_m %.2f", pms[j]);
      cv::putText(img, txt, {L + cw * static_cast<int>(j) + 8, T - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                  cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    }
    cv::putText(
        img, "mean best Q (mm) of " + std::to_string(runs) + " runs x " + std::to_string(generations) + " generations",
        {8, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::imwrite(out + "/table3.png", img);
  }

  if (cylinder->parsed()) {
    const HandModel hand = load_hand(hand_file("barrett"));
    // All-round: the mesh itself on the table (z = 0), Q to its surface; single view: the
    // pipeline's model of a generated frame (mirror completion, hull), Q to that surface.
    ObjectCase round;
    const TriangleMesh mesh = scenegen::make_sample_object(cyl_object);
    round.geometry = make_object_geometry(sample_surface(mesh, 6000, 1), mesh);
    const std::vector<std::pair<std::string, const ObjectCase*>> views{{"all-round", &round},
                                                                       {"single-view", &object_case(cyl_object)}};
    std::ofstream csv(out + "/" + cyl_object + ".csv");
    csv << "view,planner,evaluations,seed,best_q_mm,seconds,threads\n";
    for (const auto& [vname, oc] : views) {
      ProblemParams pp = paper_problem();
      pp.clearance_m = 0.001 * cyl_clearance_mm;
      const GraspProblem problem(hand, oc->geometry, pp);
      for (const std::int64_t evals : budgets)
        for (const OptimizerKind planner : {OptimizerKind::kGa, OptimizerKind::kSa}) {
          std::vector<double> q, secs, raw;
          for (int r = 0; r < runs; ++r) {
            GraspObjective objective(problem.evaluator(), cyl_threads, ObjectiveParams{ObjectiveKind::kQ}, cyl_penalty);
            Termination stop;
            stop.max_evaluations = evals;
            const auto a = std::chrono::steady_clock::now();
            const OptimizerResult res =
                make_optimizer(planner, cyl_ga)->run(objective, stop, static_cast<std::uint64_t>(r + 1));
            const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
            std::vector<Candidate> list = res.best_list;
            list.push_back(res.best);
            const PregraspSelection sel =
                select_pregrasps(problem.evaluator(), problem.collision_checker(), list, list.size());
            const double best = sel.pregrasps.empty() ? std::nan("") : sel.pregrasps[0].q_mm;
            q.push_back(best);
            secs.push_back(s);
            raw.push_back(res.best.collides ? std::nan("") : res.best.q_mm);
            csv << vname << ',' << enum_name(planner) << ',' << evals << ',' << r + 1 << ',' << best << ',' << s << ','
                << cyl_threads << '\n';
          }
          auto median = [](std::vector<double> v) {
            std::sort(v.begin(), v.end());
            return v.empty()      ? std::nan("")
                   : v.size() % 2 ? v[v.size() / 2]
                                  : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
          };
          std::printf("%s %s %s %lld evaluations: median best Q %.2f mm (runs:", cyl_object.c_str(), vname.c_str(),
                      enum_name(planner).c_str(), static_cast<long long>(evals), median(q));
          for (double x : q) std::printf(" %.2f", x);
          std::printf("), median %.2f s per run on %d thread(s); the search's own best (grid):", median(secs),
                      cyl_threads);
          for (double x : raw) std::printf(" %.2f", x);
          std::printf("\n");
          std::fflush(stdout);
        }
    }
  }
  if (fig6->parsed()) {
    const std::string tag = fig6_planner == "sa" ? "fig6_sa" : "fig6";
    std::ofstream csv(out + "/" + tag + ".csv");
    csv << "hand,object,runs_with_a_result,generations,mean_best_q_mm,best_q_mm,fcl_rejected_of_examined\n";
    for (const std::string hname : {"barrett", "human"}) {
      const HandModel hand = load_hand(hand_file(hname));
      for (const auto& oname : scenegen::sample_object_names()) {
        const ObjectCase& oc = object_case(oname);
        std::vector<double> q;
        Candidate best;
        best.fitness = 1e18;
        std::size_t examined = 0, rejected = 0;
        const GraspProblem problem(hand, oc.geometry, paper_problem());
        for (int r = 0; r < runs; ++r) {
          GraspObjective objective(problem.evaluator(), threads);
          Termination stop;
          const bool sa = fig6_planner == "sa";
          if (sa)
            stop.max_evaluations = generations * 102;
          else
            stop.max_generations = generations;
          const OptimizerResult res = (sa ? make_optimizer(OptimizerKind::kSa, {}) : make_ga())
                                          ->run(objective, stop, static_cast<std::uint64_t>(r + 1));
          // The final word on collision: FCL, over the run's best list.
          std::vector<Candidate> list = res.best_list;
          list.push_back(res.best);
          const PregraspSelection sel =
              select_pregrasps(problem.evaluator(), problem.collision_checker(), list, list.size());
          examined += sel.candidates;
          rejected += sel.rejected_by_fcl;
          if (sel.pregrasps.empty()) continue;
          q.push_back(sel.pregrasps[0].q_mm);
          if (q.back() < best.fitness) {
            best.genes = sel.pregrasps[0].genes;
            best.fitness = best.q_mm = q.back();
          }
        }
        csv << hname << ',' << oname << ',' << q.size() << ',' << generations << ',' << mean(q) << ',' << best.fitness
            << ',' << rejected << '/' << examined << '\n';
        std::printf("%s %s x %s: mean best Q %.3f mm over %zu runs, best %.3f (candidates FCL rejected: %zu of %zu)\n",
                    tag.c_str(), hname.c_str(), oname.c_str(), mean(q), q.size(), best.fitness, rejected, examined);
        std::fflush(stdout);
        if (!q.empty()) render_pregrasp(out + "/" + tag + "_" + hname + "_" + oname + ".png", hand, oc, best);
      }
    }
  }
  if (holdable->parsed()) {
    // Each object's true mesh on the table (z = 0 in O), planned on directly: no perception.
    // Uniform genes in the auto space, 3 mm clearance (the planner's defaults); the grasp is
    // executed from a standoff as plan_grasps does, and holds when the closed hand is
    // FCL-free and in force closure (mu = 1).
    std::ofstream csv(out + "/holdable.csv");
    csv << "hand,object,sampler,samples,collision_free,hold,hold_share_of_collision_free\n";
    const std::string ycb = std::string(GRASPGA_SOURCE_DIR) + "/../shared/data/ycb";
    std::vector<std::pair<std::string, TriangleMesh>> objects;
    for (const auto& name : scenegen::benchmark_object_names()) {
      TriangleMesh m;
      try {
        m = scenegen::benchmark_object_mesh(name, ycb);
      } catch (const Error&) {
        continue;  // a YCB mesh that is not there
      }
      float zmin = 1e9f;  // on the table (z = 0)
      for (const auto& v : m.vertices) zmin = std::min(zmin, v.z());
      m.transform(Eigen::Isometry3f(Eigen::Translation3f(0, 0, -zmin)));
      objects.emplace_back(name, m);
    }
    for (const std::string hname : {"barrett", "human", "parallel"}) {
      const HandModel hand = load_hand(hand_file(hname));
      for (const auto& [oname, mesh] : objects) {
        const GraspProblem problem(hand, make_object_geometry(sample_surface(mesh, 6000, 5), mesh), ProblemParams{});
        const ObjectGeometry& truth = problem.object();
        const SearchSpace& space = problem.space();
        const Evaluator& ev = problem.evaluator();
        const CollisionChecker& fcl = problem.collision_checker();
        const ExecutionParams ex;
        EvalWorkspace ws = ev.make_workspace();
        std::mt19937_64 rng(7);
        const GeneBounds& b = space.bounds();
        std::vector<double> genes(b.size());
        // Two samplers: uniform genes in the whole space, and approaches to the surface: a
        // random surface point, the approach within 30 deg of its inward normal, the palm 0 to
        // 60 mm off along it, a random roll and random amplitudes.
        const std::vector<Eigen::Vector3f> surface = sample_surface(mesh, 4000, 3);
        std::uniform_real_distribution<double> U(0, 1);
        long free[2] = {0, 0}, hold[2] = {0, 0};
        for (int sampler = 0; sampler < 2; ++sampler)
          for (int i = 0; i < samples; ++i) {
            if (sampler == 0) {
              for (std::size_t k = 0; k < b.size(); ++k) genes[k] = b.lower[k] + (b.upper[k] - b.lower[k]) * U(rng);
            } else {
              const Eigen::Vector3f& p =
                  surface[static_cast<std::size_t>(U(rng) * static_cast<double>(surface.size() - 1))];
              const Eigen::Vector3d n = truth.sdf.normal(p, 0.002f).cast<double>();
              // One draw per declarator (argument order is the compiler's; GCC's kept).
              const double tz = U(rng) - 0.5, ty = U(rng) - 0.5, tx = U(rng) - 0.5;
              Eigen::Vector3d tilt = Eigen::Vector3d(tx, ty, tz).cross(n);
              if (tilt.norm() < 1e-9) tilt = n.unitOrthogonal();
              const Eigen::Vector3d a = Eigen::AngleAxisd(M_PI / 6 * U(rng), tilt.normalized()) * (-n);
              Eigen::Isometry3d X_OA = Eigen::Isometry3d::Identity();
              const Eigen::Matrix3d R =
                  Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), a).toRotationMatrix();
              X_OA.linear() = R * Eigen::AngleAxisd(2 * M_PI * U(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
              X_OA.translation() = p.cast<double>() - (0.06 * U(rng)) * a;
              Eigen::VectorXd amp(hand.eigengrasp_count());
              for (int k = 0; k < amp.size(); ++k) {
                const std::size_t g = static_cast<std::size_t>(SearchSpace::kPoseGenes + k);
                amp[k] = b.lower[g] + (b.upper[g] - b.lower[g]) * U(rng);
              }
              genes = space.genes_for(X_OA, amp);
            }
            if (ev.evaluate(genes.data(), ws).collides) continue;
            ++free[sampler];
            const Eigen::Isometry3d X = space.base_pose(hand, genes.data());
            const Eigen::VectorXd dofs = ws.dofs;
            const Standoff start = make_standoff(ev, X, dofs, ex.standoff_m, ex.start_clearance_m);
            const ClosedGrasp g =
                execute_grasp(ev, start.X_OB, start.dofs, start.approach_O, start.distance_m + ex.approach_extra_m);
            if (g.contacts.size() < 2 || fcl.check(g.state).any()) continue;
            hold[sampler] += wrench_quality(g.contacts, truth.centre_O, truth.radius_m).force_closure;
          }
        for (int sampler = 0; sampler < 2; ++sampler) {
          const char* sname = sampler == 0 ? "uniform" : "surface";
          csv << hname << ',' << oname << ',' << sname << ',' << samples << ',' << free[sampler] << ',' << hold[sampler]
              << ',' << (free[sampler] ? static_cast<double>(hold[sampler]) / free[sampler] : 0.0) << '\n';
          std::printf("holdable %s x %s, %s: %ld of %d pregrasps collision-free, %ld of them hold (%.2f%%)\n",
                      hname.c_str(), oname.c_str(), sname, free[sampler], samples, hold[sampler],
                      free[sampler] ? 100.0 * hold[sampler] / free[sampler] : 0.0);
        }
        std::fflush(stdout);
      }
    }
  }
  std::printf("done in %.1f s; outputs in %s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), out.c_str());
  return 0;
}
