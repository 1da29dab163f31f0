#include "evaluate_command.hpp"

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "graspga/core/atomic_file.hpp"
#include "graspga/core/output_folder.hpp"
#include "graspga/core/error.hpp"
#include "param_binding.hpp"

namespace graspga::app {
namespace fs = std::filesystem;

void add_evaluate_command(CLI::App& app, EvaluateOptions& o) {
  auto* cmd = app.add_subcommand("evaluate",
                                 "benchmark: plan on generated scenes from the partial view (the real "
                                 "pipeline), then close the hand on the ground-truth mesh and check force "
                                 "closure and collisions there");
  BenchmarkParams& b = o.benchmark;
  cmd->add_option("--hands", b.hands, "hands to evaluate")->delimiter(',')->capture_default_str();
  cmd->add_option("--configs", o.configs,
                  "configurations compared: 'paper' (the paper's planner as a whole: Q, one GA run, paper space, "
                  "1 mm clearance, closed where the search left it, ranked by Q) or OBJECTIVE:RANKING pairs "
                  "(objective q|opposition|closure, ranking q|epsilon) planned with the other options")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--objects", b.objects,
                  "glass, saucer, toothpaste, bottle (generated) and mustard, gelatin (YCB meshes)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--ycb", b.ycb_dir,
                  "folder with the YCB meshes (mustard_bottle/, gelatin_box/); default: ../shared/data/ycb "
                  "beside the source tree when present");
  cmd->add_option("--poses", b.poses, "object poses (yaw) per object")->capture_default_str()->check(CLI::Range(1, 50));
  cmd->add_option("--views", b.views, "camera views per pose")->capture_default_str()->check(CLI::Range(1, 50));
  cmd->add_option("--views-per-scene", b.views_per_scene,
                  "views fused into each scene's model: 1 (a single view), or 2-8 cameras around the table (even "
                  "azimuths, the scene's elevation +-5 deg) whose given poses carry a wrist camera's hand-eye "
                  "calibration error (--pose-noise-mm, --pose-noise-deg, the same in every view of a scene) and the "
                  "arm's own (0.5 mm, 0.1 deg per view), refined and fused")
      ->capture_default_str()
      ->check(CLI::Range(1, 8));
  cmd->add_option("--pose-noise-mm", o.pose_noise_mm,
                  "multi-view: sigma of the hand-eye calibration's translation error per axis, mm")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 50.0));
  cmd->add_option("--pose-noise-deg", o.pose_noise_deg,
                  "multi-view: sigma of its rotation error about each axis, degrees")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--arm-noise-mm", o.arm_noise_mm,
                  "multi-view: sigma of each view's own translation error per axis (the arm's), mm")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 50.0));
  cmd->add_option("--arm-noise-deg", o.arm_noise_deg, "multi-view: sigma of each view's own rotation error, degrees")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  cmd->add_flag("!--no-refine", b.fusion.refine,
                "multi-view: fuse the views at their given poses (no registration): with --pose-noise-mm 0 "
                "--pose-noise-deg 0 --arm-noise-mm 0 --arm-noise-deg 0, what perfect poses would give");
  // The planner's options, less those each configuration sets (objective, ranking) and the
  // one grasp judged per plan.
  CliBinder binder(*cmd, {"objective", "rank-by", "top"});
  visit(binder, o.params);
  cmd->add_option("--mesh", o.mesh, "object model mesh: hull, heightfield, poisson or greedy (docs/reconstruction.md)")
      ->capture_default_str();
  cmd->add_option("--out", o.out, "output folder: results.csv and summary.md")->capture_default_str();
  cmd->add_flag("-q,--quiet", o.quiet, "print only the summary");
  cmd->add_flag("--oracle", b.oracle,
                "plan on the true mesh instead of the perceived model: what a perfect perception "
                "would give (the gap to a normal run is what perception costs)");
  cmd->add_flag("--all-candidates", b.all_candidates,
                "also judge every ranked candidate of each plan on the truth, not only "
                "the top one: OUT/candidates.csv (how well the model's ranking predicts the truth)");
  cmd->add_flag("--pictures", o.pictures,
                "also write OUT/pictures/*.png per scene and configuration: the pregrasp and the "
                "hand closed on the true object (orange), the true object (blue) and the model "
                "(grey, left panel); and OUT/pictures/*.html, the same scene in 3-D (view.html's page)");
}

int run_evaluate(EvaluateOptions& o) {
  BenchmarkParams& b = o.benchmark;
  if (b.ycb_dir.empty()) b.ycb_dir = std::string(GRASPGA_SOURCE_DIR) + "/../shared/data/ycb";
  b.seed = o.params.search.seed;
  b.multi_view.calibration_m = o.pose_noise_mm / 1000.0;
  b.multi_view.calibration_deg = o.pose_noise_deg;
  b.multi_view.per_view_m = o.arm_noise_mm / 1000.0;
  b.multi_view.per_view_deg = o.arm_noise_deg;
  b.mesh = parse_mesh_method(o.mesh);
  o.params.search.threads = o.params.search.thread_count();
  b.fusion.threads = o.params.search.threads;
  b.setup_threads = o.params.search.threads;
  std::vector<BenchmarkConfig> configs;
  for (const auto& c : o.configs) configs.push_back(parse_benchmark_config(c, o.params));
  // Checked before any work: writable, and nothing there that graspga did not write.
  OutputFolder out(o.out, {"results.csv", "candidates.csv", "summary.md", "pictures/*"}, {});
  // Each table is written to a temporary file beside it and renamed into place when the
  // run has finished: an interrupted run leaves the previous tables whole.
  AtomicFile results(out.file("results.csv")), candidates(out.file("candidates.csv"));
  std::ofstream csv(results.temp_path());
  if (!csv) throw Error(ErrorKind::kOutput, o.out + "/results.csv: cannot write");
  csv << csv_header(static_cast<const BenchmarkRow*>(nullptr));
  if (o.pictures) {
    b.pictures_dir = o.out + "/pictures";
    std::error_code ec;
    fs::create_directories(b.pictures_dir, ec);
  }
  std::ofstream cand_csv;
  if (b.all_candidates) {
    cand_csv.open(candidates.temp_path());
    if (!cand_csv) throw Error(ErrorKind::kOutput, o.out + "/candidates.csv: cannot write");
    cand_csv << csv_header(static_cast<const CandidateRow*>(nullptr));
  }
  const BenchmarkSummary summary = run_benchmark(
      b, configs,
      [&](const BenchmarkRow& r) {
        csv << csv_line(r) << std::flush;
        if (!o.quiet)
          std::cout << r.hand << " " << r.config << " " << r.object << " pose " << r.pose << " view " << r.view
                    << (r.fused_views > 1 ? " (" + std::to_string(r.fused_views) + " views fused)" : std::string())
                    << ": " << r.verdict() << " (Q " << std::fixed << std::setprecision(1) << r.q_mm << " mm, eps "
                    << std::setprecision(3) << r.gt_epsilon << ", " << std::setprecision(0) << r.plan_ms << " ms)\n";
      },
      [&](const CandidateRow& c) { cand_csv << csv_line(c); });
  csv.close();
  cand_csv.close();
  if (!csv || (b.all_candidates && !cand_csv)) throw Error(ErrorKind::kOutput, o.out + ": cannot write the results");
  results.commit();
  if (b.all_candidates) candidates.commit();
  if (o.pictures) out.adopt("pictures/*");
  const std::string md = summary.markdown();
  write_file_atomically(out.file("summary.md"), md);
  std::cout << md;
  return 0;
}

}  // namespace graspga::app
