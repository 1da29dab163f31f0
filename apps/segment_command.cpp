#include "segment_command.hpp"

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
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

void add_perception_options(CLI::App& cmd, PerceptionParams& o) {
  cmd.add_option("INPUT", o.inputs,
                 "PCD or PLY cloud, or a depth image (.png/.tif 16-bit, .tif/.exr 32-bit float metres); several: "
                 "views of one scene, fused in the first one's camera frame (docs/multiview.md)")
      ->required();
  CliBinder binder(cmd);
  visit(binder, o);
}

void add_segment_command(CLI::App& app, SegmentOptions& o) {
  auto* cmd = app.add_subcommand("segment",
                                 "find the table and the objects on it; write segments.json, view.html (3-D), labels, "
                                 "object clouds and meshes, and an overlay");
  add_perception_options(*cmd, o.perception);
  cmd->add_option("--out", o.out,
                  "output folder (created; graspga replaces only files it wrote there itself, listed in "
                  ".graspga-outputs)")
      ->required();
  cmd->add_flag("-q,--quiet", o.quiet, "print nothing but errors");
  cmd->add_flag("--print-config", o.print_config, "print the options in force with their units and exit");
  cmd->add_option("--config", o.config, "YAML file with any of these options by long name (flags override it)");
  o.command = cmd;
}

namespace {

std::string decimals(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

}  // namespace

void print_perception(const Perceived& perceived, bool quiet) {
  if (!quiet && !perceived.views.empty()) {
    std::cout << perceived.views.size() << " views fused in the first one's camera frame ("
              << static_cast<int>(perceived.fusion_ms) << " ms):\n";
    for (std::size_t k = 0; k < perceived.views.size(); ++k) {
      const ViewReport& v = perceived.views[k];
      std::cout << "  view " << k << " " << v.name << ": " << v.points << " points";
      if (k > 0)
        std::cout << std::fixed << std::setprecision(1) << ", overlap " << 100 * v.overlap << "%, "
                  << (v.refined ? "refined by " + decimals(v.correction_mm, 1) + " mm " +
                                      decimals(v.correction_deg, 2) + " deg"
                                : std::string("pose as given"))
                  << ", residual " << v.residual_mm << " mm (given pose " << v.residual_before_mm << " mm)"
                  << std::defaultfloat;
      std::cout << "\n";
    }
  }
  if (!quiet) std::cout << perceived.scene.plane_report << "\n";
  for (const auto& w : perceived.warnings) std::cerr << "warning: " << w << "\n";
}

int run_segment(SegmentOptions& opt) {
  using Clock = std::chrono::steady_clock;
  if (!opt.config.empty()) apply_config_file(*opt.command, opt.config);
  if (opt.print_config) {
    std::cout << describe_options(*opt.command);
    return 0;
  }
  PerceptionParams po = opt.perception;
  po.finalize();
  // Checked before any work: writable, and nothing there that graspga did not write.
  OutputFolder out(opt.out, segmentation_outputs(), input_files(po, {opt.config}));
  const auto t0 = Clock::now();
  const Perceived perceived = perceive_source(po);
  const Scene& scene = perceived.scene;
  const int target = perceived.target;
  const auto t2 = Clock::now();
  std::vector<ObjectModel> models;
  for (const auto& obj : scene.objects) models.push_back(build_target_model(perceived, obj.id, po.recon));
  const auto t3 = Clock::now();
  json j = segments_json(po, perceived, models);
  auto ms = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  j["timings_ms"] = {{"load", perceived.load_ms},         {"preprocess", scene.times.preprocess_ms},
                     {"plane", scene.times.plane_ms},     {"clusters", scene.times.cluster_ms},
                     {"normals", scene.times.normals_ms}, {"labels", scene.times.labels_ms},
                     {"reconstruction", ms(t2, t3)}};
  write_segmentation(out, perceived, models, j);
  const auto t4 = Clock::now();
  print_perception(perceived, opt.quiet);
  if (target < 0)
    throw Error(ErrorKind::kUsage, perceived.target_error + " (the segmentation was written to " + opt.out + ")");
  if (!opt.quiet) {
    if (scene.has_table)
      std::cout << "table: " << scene.plane.inlier_count << " inlier points; " << scene.objects.size()
                << " object(s) on it\n";
    else
      std::cout << "no table: one object alone\n";
    for (const auto& ob : scene.objects) {
      std::string cut;
      for (const auto& c : ob.cut_by) cut += (cut.empty() ? " by " : ", ") + c;
      std::cout << "  object " << ob.id << (ob.id == target ? " (target)" : "") << ": " << ob.status() << cut << ", "
                << ob.points_C.size() << " points, " << static_cast<int>(std::lround(ob.height_m * 1000))
                << " mm tall, centroid [" << ob.centroid_C.x() << ", " << ob.centroid_C.y() << ", " << ob.centroid_C.z()
                << "] m\n";
    }
    const auto& m = models[static_cast<std::size_t>(target)];
    std::cout << "target " << target << ": " << m.points_C.size() << " model points (" << m.observed_count()
              << " observed), mesh " << m.mesh_C.triangles.size() << " triangles; wrote "
              << (fs::path(opt.out) / "segments.json").string() << " in " << static_cast<int>(ms(t0, t4)) << " ms\n";
  }
  return 0;
}

}  // namespace graspga::app
