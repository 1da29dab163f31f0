#include "segment_command.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "graspga/core/atomic_file.hpp"
#include "graspga/core/error.hpp"
#include "graspga/core/mesh.hpp"
#include "graspga/perception/io.hpp"
#include "view_page.hpp"
#include "yaml_config.hpp"

namespace graspga::app {
namespace fs = std::filesystem;
using nlohmann::json;

void add_perception_options(CLI::App& cmd, PerceptionOptions& o) {
  cmd.add_option("INPUT", o.inputs,
                 "PCD or PLY cloud, or a depth image (.png/.tif 16-bit, .tif/.exr 32-bit float metres); several: "
                 "views of one scene, fused in the first one's camera frame (docs/multiview.md)")
      ->required();
  cmd.add_option("--poses", o.poses,
                 "with several views: their camera poses X_WC, a TUM RGB-D trajectory ('timestamp tx ty tz qx qy qz "
                 "qw') or one file per view (4 x 4 matrix text, or YAML with X_WC or position/orientation); default: "
                 "pose.yaml beside each depth image, or each PCD's VIEWPOINT")
      ->delimiter(',');
  cmd.add_flag("!--no-refine", o.fusion.refine,
               "with several views: use the poses as given (no ICP refinement of views 2.. against the first)");
  cmd.add_option("--intrinsics", o.input.intrinsics_path,
                 "camera intrinsics: ROS camera_info YAML or OpenCV calibration YAML (default for a depth image: "
                 "camera_info.yaml beside it, if present)");
  o.pinhole = {cmd.add_option("--fx", o.fx, "focal length x, pixels (with --fy --cx --cy instead of --intrinsics)"),
               cmd.add_option("--fy", o.fy, "focal length y, pixels"),
               cmd.add_option("--cx", o.cx, "principal point x, pixels"),
               cmd.add_option("--cy", o.cy, "principal point y, pixels")};
  cmd.add_option("--rgb", o.input.rgb_path,
                 "colour image aligned with the depth image, for the overlay (default: rgb.png beside a depth image)");
  cmd.add_option("--depth-scale", o.input.depth_units_per_m, "16-bit depth units per metre (1000 = mm; TUM: 5000)")
      ->capture_default_str();
  auto& pp = o.seg.preprocess;
  cmd.add_option("--max-range", pp.max_range_m, "drop points farther than this from the camera, m (0 = off)")
      ->capture_default_str();
  cmd.add_option("--crop", o.crop, "workspace box in the camera frame, m: XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX")
      ->delimiter(',')
      ->expected(6);
  cmd.add_option("--voxel", pp.voxel_leaf_m, "voxel grid leaf, m (0 = off)")->capture_default_str();
  cmd.add_option("--sor-k", pp.sor_mean_k, "statistical outlier removal: neighbours (0 = off)")->capture_default_str();
  cmd.add_option("--sor-std", pp.sor_stddev_mul, "statistical outlier removal: std-dev multiplier")
      ->capture_default_str();
  auto& pl = o.seg.plane;
  cmd.add_option("--plane-dist", pl.distance_threshold_m, "table RANSAC inlier distance, m")->capture_default_str();
  cmd.add_option("--plane-angle", pl.max_angle_deg, "with --up: largest angle between the table normal and it, degrees")
      ->capture_default_str();
  cmd.add_option("--up", o.up,
                 "the table's up direction in the input frame, X,Y,Z (e.g. 0,-1,0 for a level camera, 0,0,1 for a "
                 "world-frame scan); default: found from the scene, whatever the camera's orientation")
      ->delimiter(',')
      ->expected(3);
  cmd.add_flag("--no-table", o.seg.no_table,
               "the input is one object alone (no table): plan on the whole cloud, no completion (also chosen, "
               "with a warning, when no plane carries an object and the cloud is object-sized)");
  auto& cl = o.seg.cluster;
  cmd.add_option("--cluster-tol", cl.tolerance_m, "Euclidean cluster tolerance, m (0 = 2.5 x voxel)")
      ->capture_default_str();
  cmd.add_option("--min-points", cl.min_points, "smallest object, points after downsampling")->capture_default_str();
  cmd.add_option("--min-extent", cl.min_extent_m, "smallest object size (largest side), m")->capture_default_str();
  cmd.add_option("--max-extent", cl.max_extent_m, "largest object size (largest side), m")->capture_default_str();
  cmd.add_option("--min-height", cl.min_height_m, "object points start this high above the table, m")
      ->capture_default_str();
  cmd.add_option("--max-height", cl.max_height_m, "object points end this high above the table, m")
      ->capture_default_str();
  cmd.add_option("--object", o.object,
                 "target object: best (of the objects seen whole, not cut by the image border, crop box or a "
                 "limit and not a fragment, the one with the most pixels), largest (most points), nearest, or an id "
                 "K from segments.json")
      ->capture_default_str();
  cmd.add_option("--object-pixel", o.object_pixel, "target object by a pixel U,V of an organized input")
      ->delimiter(',')
      ->expected(2);
  cmd.add_option("--completion", o.completion,
                 "unseen side: mirror (half turn about a vertical axis; reflected below for an object seen from above; "
                 "carved where the camera saw through) or none")
      ->capture_default_str();
  cmd.add_option("--mesh", o.mesh,
                 "object mesh: hull (closed, convex), heightfield (closed, follows a dished top), poisson (closed), "
                 "greedy (open)")
      ->capture_default_str();
}

namespace {

/// A number from the command line: finite and within [lo, hi]. @throws Error(kUsage).
void check_option(const char* name, double v, double lo, double hi) {
  if (!std::isfinite(v) || v < lo || v > hi)
    throw Error(ErrorKind::kUsage, std::string(name) + " must be a finite number in [" + std::to_string(lo) + ", " +
                                       std::to_string(hi) + "], got " + std::to_string(v));
}

}  // namespace

void PerceptionOptions::finalize() {
  // Given on the command line, whatever the value (a principal point of 0 is valid).
  int given = 0;
  for (const CLI::Option* opt : pinhole) given += opt && opt->count() > 0;
  if (given > 0 && given < 4)
    throw Error(ErrorKind::kUsage,
                "--fx --fy --cx --cy must be given together (got " + std::to_string(given) + " of 4)");
  if (given == 4) {
    check_option("--fx", fx, 1e-6, 1e7);
    check_option("--fy", fy, 1e-6, 1e7);
    check_option("--cx", cx, -1e7, 1e7);
    check_option("--cy", cy, -1e7, 1e7);
    CameraIntrinsics K;
    K.fx = fx;
    K.fy = fy;
    K.cx = cx;
    K.cy = cy;
    input.intrinsics = K;
  }
  if (!inputs.empty()) input.path = inputs[0];
  if (inputs.size() > 1 && !input.rgb_path.empty())
    throw Error(ErrorKind::kUsage,
                "--rgb names one colour image: with several views put rgb.png beside each depth image");
  if (inputs.size() < 2 && !poses.empty())
    throw Error(ErrorKind::kUsage, "--poses is for several views of one scene (one input given)");
  if (world_frame() && inputs.size() < 2 && views_in_memory < 2)
    throw Error(ErrorKind::kUsage,
                "--frame world needs several views with their poses (one input given: its camera frame is the only "
                "frame known)");
  intrinsics_given = input.intrinsics_path;
  input = with_companion_files(input);
  if (!crop.empty()) {
    seg.preprocess.crop_min_m = Eigen::Vector3f(crop[0], crop[1], crop[2]);
    seg.preprocess.crop_max_m = Eigen::Vector3f(crop[3], crop[4], crop[5]);
    if (!seg.preprocess.crop_box_enabled())
      throw Error(ErrorKind::kUsage, "--crop: each minimum must not exceed its maximum");
  }
  if (!up.empty()) {
    Eigen::Vector3f u(up[0], up[1], up[2]);
    if (!(u.norm() > 0)) throw Error(ErrorKind::kUsage, "--up must be a non-zero vector");
    seg.plane.up_hint_C = u.normalized();
  }
  for (float v : crop) check_option("--crop", v, -1e4, 1e4);
  for (float v : up) check_option("--up", v, -1e4, 1e4);
  check_option("--depth-scale", input.depth_units_per_m, 1e-6, 1e9);
  const PreprocessParams& pp = seg.preprocess;
  check_option("--max-range", pp.max_range_m, 0, 1e4);
  check_option("--voxel", pp.voxel_leaf_m, 0, 1);
  check_option("--sor-k", pp.sor_mean_k, 0, 1000);
  check_option("--sor-std", pp.sor_stddev_mul, 0, 1e3);
  check_option("--plane-dist", seg.plane.distance_threshold_m, 1e-6, 1);
  check_option("--plane-angle", seg.plane.max_angle_deg, 0, 90);
  const ClusterParams& cl = seg.cluster;
  check_option("--cluster-tol", cl.tolerance_m, 0, 1);
  check_option("--min-points", cl.min_points, 1, 1e8);
  check_option("--min-extent", cl.min_extent_m, 0, 100);
  check_option("--max-extent", cl.max_extent_m, 0, 100);
  check_option("--min-height", cl.min_height_m, 0, 100);
  check_option("--max-height", cl.max_height_m, 0, 100);
  recon.completion = parse_completion_method(completion);
  recon.mesh = parse_mesh_method(mesh);
}

std::vector<InputSpec> PerceptionOptions::view_specs() const {
  std::vector<InputSpec> out{input};
  for (std::size_t k = 1; k < inputs.size(); ++k) {
    InputSpec s = input;
    s.path = inputs[k];
    s.rgb_path.clear();
    s.intrinsics_path = intrinsics_given;  // else each view's camera_info.yaml
    out.push_back(with_companion_files(s));
  }
  return out;
}

namespace {

std::string decimals(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

/// A pose as its 4 x 4 matrix, row by row.
template <class Scalar>
json matrix(const Eigen::Transform<Scalar, 3, Eigen::Isometry>& X) {
  json m = json::array();
  for (int i = 0; i < 4; ++i) m.push_back(json::array({X(i, 0), X(i, 1), X(i, 2), X(i, 3)}));
  return m;
}

}  // namespace

nlohmann::json views_json(const Perceived& perceived) {
  json views = json::array();
  for (const auto& v : perceived.views)
    views.push_back({{"path", v.name},
                     {"points", v.points},
                     {"X_WC", matrix(v.X_WC)},
                     {"X_FC", matrix(v.X_FC)},
                     {"overlap", v.overlap},
                     {"refined", v.refined},
                     {"constrained_directions", v.constrained_directions},
                     {"free_space_conflicts_before", v.conflicts_before},
                     {"free_space_conflicts_after", v.conflicts_after},
                     {"correction_mm", v.correction_mm},
                     {"correction_deg", v.correction_deg},
                     {"residual_before_mm", v.residual_before_mm},
                     {"residual_mm", v.residual_mm},
                     {"note", v.note}});
  return {{"frame", "F: the first view's camera frame; X_WF is its pose in the poses' world"},
          {"X_WF", matrix(perceived.X_WF)},
          {"fusion_ms", perceived.fusion_ms},
          {"views", views}};
}

Perceived perceive_options(const PerceptionOptions& po) {
  if (!po.multi_view()) return perceive(po.input, po.seg, po.selector());
  return perceive_views(po.view_specs(), po.poses, po.fusion, po.seg, po.selector());
}

TargetSelector PerceptionOptions::selector() const {
  if (!object_pixel.empty()) {
    TargetSelector s;
    s.mode = TargetSelector::Mode::kPixel;
    s.pixel_u = object_pixel[0];
    s.pixel_v = object_pixel[1];
    return s;
  }
  return TargetSelector::parse(object);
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

const std::vector<std::string>& segmentation_outputs() {
  static const std::vector<std::string> names = {"segments.json", "labels.png",   "labels.pcd",
                                                 "overlay.png",   "view.png",     "view.html",
                                                 "object_*.pcd",  "object_*.ply", "object_*.obj"};
  return names;
}

std::vector<std::string> input_files(const InputSpec& in, std::vector<std::string> extra) {
  extra.insert(extra.end(), {in.path, in.intrinsics_path, in.rgb_path});
  return extra;
}

std::vector<std::string> input_files(const PerceptionOptions& po, std::vector<std::string> extra) {
  for (const auto& s : po.view_specs()) extra = input_files(s, extra);
  extra.insert(extra.end(), po.poses.begin(), po.poses.end());
  return extra;
}

namespace {

json vec(const Eigen::Vector3f& v) { return json::array({v.x(), v.y(), v.z()}); }

}  // namespace

json segments_json(const PerceptionOptions& po, const Perceived& perceived, const std::vector<ObjectModel>& models) {
  const LoadedInput& input = perceived.input;
  const Scene& scene = perceived.scene;
  const int target = perceived.target;
  json j;
  j["schema"] = "graspga.segments/1";
  j["input"] = {{"path", po.input.path},
                {"kind", input.kind == InputKind::kDepthImage ? "depth_image"
                         : input.kind == InputKind::kPcd      ? "pcd"
                         : input.kind == InputKind::kMesh     ? "mesh"
                                                              : "ply"},
                {"points", input.cloud.size()},
                {"finite_points", input.cloud.count_finite()},
                {"organized", input.cloud.organized()},
                {"width", input.cloud.width},
                {"height", input.cloud.height}};
  if (!perceived.views.empty()) j["input"]["multi_view"] = views_json(perceived);
  if (input.intrinsics)
    j["input"]["intrinsics"] = {{"fx", input.intrinsics->fx},
                                {"fy", input.intrinsics->fy},
                                {"cx", input.intrinsics->cx},
                                {"cy", input.intrinsics->cy}};
  j["frame"] = "camera optical frame (x right, y down, z forward), metres";
  json candidates = json::array();
  for (const auto& c : scene.candidates)
    candidates.push_back(
        {{"coefficients", {c.plane.normal_C.x(), c.plane.normal_C.y(), c.plane.normal_C.z(), c.plane.d}},
         {"inliers", c.plane.inlier_count},
         {"score", c.score},
         {"objects_complete", c.complete},
         {"objects_cut", c.cut},
         {"furniture", c.furniture}});
  j["plane"] = {
      {"coefficients", {scene.plane.normal_C.x(), scene.plane.normal_C.y(), scene.plane.normal_C.z(), scene.plane.d}},
      {"equation", "a x + b y + c z + d = 0, (a, b, c) unit, up: the side the objects stand on"},
      {"inliers", scene.plane.inlier_count},
      {"has_table", scene.has_table},
      {"up_given", po.seg.plane.up_hint_C.has_value()},
      {"report", scene.plane_report},
      {"candidates", candidates}};
  j["filtered_points"] = scene.filtered_point_count;
  j["target"] = target >= 0 ? json(target) : json(nullptr);
  if (!perceived.target_error.empty()) j["target_error"] = perceived.target_error;
  j["objects"] = json::array();
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const auto& o = scene.objects[k];
    const std::string stem = "object_" + std::to_string(k);
    json e = {{"id", o.id},
              {"label", o.id + 2},
              {"target", o.id == target},
              {"status", o.status()},
              {"cut_by", o.cut_by},
              {"points", o.points_C.size()},
              {"input_points", o.input_point_count},
              {"centroid_m", vec(o.centroid_C)},
              {"bbox_min_m", vec(o.bbox_min_C)},
              {"bbox_max_m", vec(o.bbox_max_C)},
              {"height_above_table_m", o.height_m}};
    if (k < models.size()) {
      const auto& m = models[k];
      const std::size_t inferred = m.points_C.size() - m.observed_count();
      e["model"] = {{"X_CO", matrix(m.X_CO)},
                    {"extent_O_m", vec(m.extent_O)},
                    {"radius_m", m.radius_m},
                    {"observed_points", m.observed_count()},
                    {"inferred_points", inferred},
                    {"inferred_share", m.points_C.empty() ? 0.0 : double(inferred) / double(m.points_C.size())},
                    {"carved_points", m.carved_count},
                    {"free_space", m.free_space},
                    {"completion", to_string(po.recon.completion)},
                    {"completion_done", m.completion},
                    {"mirror_axis_shift_m", m.mirror_shift_m},
                    {"mesh", to_string(po.recon.mesh)},
                    {"mesh_vertices", m.mesh_C.vertices.size()},
                    {"mesh_triangles", m.mesh_C.triangles.size()},
                    {"mesh_open_edges", m.mesh_C.open_edge_count()}};
      e["files"] = {{"cloud", stem + ".pcd"},
                    {"completed_cloud", stem + "_completed.pcd"},
                    {"mesh_ply", stem + ".ply"},
                    {"mesh_obj", stem + ".obj"}};
    }
    j["objects"].push_back(e);
  }
  if (!perceived.warnings.empty()) j["warnings"] = perceived.warnings;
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
  PerceptionOptions po = opt.perception;
  po.finalize();
  // Checked before any work: writable, and nothing there that graspga did not write.
  OutputFolder out(opt.out, segmentation_outputs(), input_files(po, {opt.config}));
  const auto t0 = Clock::now();
  const Perceived perceived = perceive_options(po);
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
