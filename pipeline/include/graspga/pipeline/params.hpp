#pragma once
/// @file
/// The parameters of the whole pipeline, by stage: perception (the input, the fusion of
/// several views, the segmentation, the target), reconstruction, the hand and the planner.
/// Each field is named once in a visit() (graspga/core/params.hpp): the CLI's options,
/// `--config`, `--print-config`, the Python keywords and the JSON echo all come from it.
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "graspga/core/params.hpp"
#include "graspga/perception/multiview.hpp"
#include "graspga/perception/perceive.hpp"
#include "graspga/planner/plan/params.hpp"
#include "graspga/reconstruction/object_model.hpp"

namespace graspga {

/// The frame grasps.json and scene.ply are written in (several views).
enum class OutputFrame {
  kCamera,  ///< the first view's camera frame (the *_world poses beside)
  kWorld,   ///< the views' world W (the poses' frame)
};
template <>
const std::vector<std::pair<std::string, OutputFrame>>& enum_names<OutputFrame>();

/// Everything perception and reconstruction take. The input files are `inputs` (one, or
/// several views of one scene); finalize() turns the typed values (crop, up, the pinhole,
/// the companion files) into the stages' params.
struct PerceptionParams {
  InputSpec input;  ///< the (first) input, with its companion files after finalize()
  /// As given: one input, or several views of one scene.
  std::vector<std::string> inputs;
  std::vector<std::string> poses;  ///< a TUM trajectory, or a pose file per view
  FusionParams fusion;
  std::string intrinsics_given;  ///< the intrinsics file as given (finalize()): for every view
  std::optional<double> fx, fy, cx, cy;  ///< a pinhole instead of an intrinsics file, pixels
  SegmentationParams seg;
  ReconstructionParams recon;
  std::vector<float> crop, up;
  std::string object = "best";
  std::vector<int> object_pixel;
  OutputFrame frame = OutputFrame::kCamera;
  bool world_frame() const { return frame == OutputFrame::kWorld; }
  /// Views given in memory rather than as `inputs` (arrays): for finalize()'s checks.
  std::size_t views_in_memory = 0;
  /// Applies the typed values to the stages' params and checks what no single field's range
  /// can (the pinhole given whole, a crop box's order). @throws Error(kUsage).
  void finalize();
  TargetSelector selector() const;
  /// Several views given (finalize() applied).
  bool multi_view() const { return inputs.size() > 1; }
  /// The views as inputs (each with its companion files), the first being `input`.
  std::vector<InputSpec> view_specs() const;
};

/// The parameters of a plan from sensor data: perception, the hand, the planner.
struct PipelineParams {
  PerceptionParams perception;
  std::string hand = "barrett";
  PlannerParams planner;
  /// The paper's planner as a whole (PlannerParams::paper() over the fields not given).
  bool paper = false;
  /// A YAML file of options by name (read_config()); given options win over it.
  std::string config;
};

// ---- the fields, with their names (the CLI's long option names) ----

template <class V>
void visit(V& v, PerceptionParams& p) {
  v.texts("poses", p.poses,
          "with several views: their camera poses X_WC, a TUM RGB-D trajectory ('timestamp tx ty tz qx qy qz qw') or "
          "one file per view (4 x 4 matrix text, or YAML with X_WC or position/orientation); default: pose.yaml "
          "beside each depth image, or each PCD's VIEWPOINT");
  v.flag("no-refine", p.fusion.refine,
         "with several views: use the poses as given (no ICP refinement of views 2.. against the first)", true);
  v.text("intrinsics", p.input.intrinsics_path,
         "camera intrinsics: ROS camera_info YAML or OpenCV calibration YAML (default for a depth image: "
         "camera_info.yaml beside it, if present)");
  v.optional("fx", p.fx, "focal length x, pixels (with --fy --cx --cy instead of --intrinsics)", 1e-6, 1e7);
  v.optional("fy", p.fy, "focal length y, pixels", 1e-6, 1e7);
  v.optional("cx", p.cx, "principal point x, pixels", -1e7, 1e7);
  v.optional("cy", p.cy, "principal point y, pixels", -1e7, 1e7);
  v.text("rgb", p.input.rgb_path,
         "colour image aligned with the depth image, for the overlay (default: rgb.png beside a depth image)");
  v.value("depth-scale", p.input.depth_units_per_m, "16-bit depth units per metre (1000 = mm; TUM: 5000)", 1e-6, 1e9);
  auto& pp = p.seg.preprocess;
  v.value("max-range", pp.max_range_m, "drop points farther than this from the camera, m (0 = off)", 0.0, 1e4);
  v.numbers("crop", p.crop, "workspace box in the camera frame, m: XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX", 6, -1e4f, 1e4f);
  v.value("voxel", pp.voxel_leaf_m, "voxel grid leaf, m (0 = off)", 0.0, 1.0);
  v.value("sor-k", pp.sor_mean_k, "statistical outlier removal: neighbours (0 = off)", 0, 1000);
  v.value("sor-std", pp.sor_stddev_mul, "statistical outlier removal: std-dev multiplier", 0.0, 1e3);
  auto& pl = p.seg.plane;
  v.value("plane-dist", pl.distance_threshold_m, "table RANSAC inlier distance, m", 1e-6, 1.0);
  v.value("plane-angle", pl.max_angle_deg, "with --up: largest angle between the table normal and it, degrees", 0.0,
          90.0);
  v.numbers("up", p.up,
            "the table's up direction in the input frame, X,Y,Z (e.g. 0,-1,0 for a level camera, 0,0,1 for a "
            "world-frame scan); default: found from the scene, whatever the camera's orientation",
            3, -1e4f, 1e4f);
  v.flag("no-table", p.seg.no_table,
         "the input is one object alone (no table): plan on the whole cloud, no completion (also chosen, with a "
         "warning, when no plane carries an object and the cloud is object-sized)");
  auto& cl = p.seg.cluster;
  v.value("cluster-tol", cl.tolerance_m, "Euclidean cluster tolerance, m (0 = 2.5 x voxel)", 0.0, 1.0);
  v.value("min-points", cl.min_points, "smallest object, points after downsampling", 1, 100'000'000);
  v.value("min-extent", cl.min_extent_m, "smallest object size (largest side), m", 0.0, 100.0);
  v.value("max-extent", cl.max_extent_m, "largest object size (largest side), m", 0.0, 100.0);
  v.value("min-height", cl.min_height_m, "object points start this high above the table, m", 0.0, 100.0);
  v.value("max-height", cl.max_height_m, "object points end this high above the table, m", 0.0, 100.0);
  v.text("object", p.object,
         "target object: best (of the objects seen whole, not cut by the image border, crop box or a limit and not "
         "a fragment, the one with the most pixels), largest (most points), nearest, or an id K from segments.json");
  v.numbers("object-pixel", p.object_pixel, "target object by a pixel U,V of an organized input", 2, -1'000'000,
            1'000'000);
  v.choice("completion", p.recon.completion,
           "unseen side: mirror (half turn about a vertical axis; reflected below for an object seen from above; "
           "carved where the camera saw through) or none");
  v.choice("mesh", p.recon.mesh,
           "object mesh: hull (closed, convex), heightfield (closed, follows a dished top), poisson (closed), greedy "
           "(open)");
}

/// The hand (a name or a sidecar), then the planner's stages. Perception's fields are
/// visited apart (they are common to `segment` and `plan`), and so is `frame` (plan only).
template <class V>
void visit_plan(V& v, PipelineParams& p) {
  v.text("hand", p.hand, "hand: barrett, human, parallel, a name on GRASPGA_HAND_PATH, or a sidecar .yaml");
  visit(v, p.planner);
}
template <class V>
void visit_frame(V& v, PerceptionParams& p) {
  v.choice("frame", p.frame,
           "several views: the frame of the poses in grasps.json and of scene.ply: camera (the first view's camera "
           "frame; the *_world poses beside them) or world (the views' world W, the poses' frame)");
}
/// Every field of a plan, in the CLI's order.
template <class V>
void visit(V& v, PipelineParams& p) {
  v.group("perception", p.perception);
  visit_plan(v, p);
  visit_frame(v, p.perception);
}

/// A plan's perception params, finalize()d, its threads (the planner's `threads`) handed to
/// the fusion and the labelling. @throws Error(kUsage).
PerceptionParams plan_perception(const PipelineParams& params);

/// The option names of every field of `params`.
template <class P>
std::set<std::string> param_names(const P& params) {
  std::set<std::string> names;
  for (const ParamField& f : param_fields(params)) names.insert(f.name);
  return names;
}

/// A config file's entries: option names (without dashes) and their values as text, in the
/// file's order. Nested maps are read as their entries (a `params` echo of grasps.json reads
/// back). @throws Error(kBadInput) for a missing file, Error(kUsage) for a malformed one.
std::vector<std::pair<std::string, std::vector<std::string>>> read_config(const std::string& path);

/// Options given by name, as the command line gives them (each name once, its values as
/// typed), applied to `params` over `config` (PipelineParams::config: the file's entries for
/// the names not given) and then the paper's preset (the planner's fields neither given nor
/// in the file). `given_elsewhere`: names given on a command line bound to the same fields
/// (they are kept). @returns the names given or in the file.
/// @throws Error(kUsage) for an unknown name or a bad value.
std::set<std::string> resolve_params(PipelineParams& params,
                                     const std::vector<std::pair<std::string, std::vector<std::string>>>& given,
                                     const std::set<std::string>& given_elsewhere = {});

/// Options as a command line types them (`--max-q 30`, `--no-table`, `--crop a,b,c,d,e,f`)
/// as entries for resolve_params(); `--paper` and `--config FILE` among them.
/// @throws Error(kUsage) for an unknown option, a missing value, an option given twice.
std::vector<std::pair<std::string, std::vector<std::string>>> parse_option_args(
    const PipelineParams& params, const std::vector<std::string>& args);
/// The params of such options resolved (the Python keywords): defaults, the options, the
/// config file, the paper's preset; the planner's checked. `named`: the names given or in
/// the file (for describe_params()). @throws Error(kUsage).
PipelineParams params_from_args(const std::vector<std::string>& args, std::set<std::string>* named = nullptr);

/// The same for `segment`'s options: perception's only. @throws Error(kUsage).
PerceptionParams perception_from_args(const std::vector<std::string>& args);

/// A YAML double-quoted scalar (as --print-config writes values).
std::string yaml_quoted(const std::string& v);

/// `plan --print-config`'s lines for `params`: `name: "value"  # help` (with " (default)"
/// for a field not in `given`), a field that is not set as a comment.
std::string describe_params(const PipelineParams& params, const std::set<std::string>& given);

}  // namespace graspga
