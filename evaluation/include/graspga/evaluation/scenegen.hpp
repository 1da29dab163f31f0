#pragma once
/// @file
/// Synthetic table-top scenes with ground truth: the paper's four objects as parametric
/// meshes of real sizes, a table, a floor and a wall, rendered by a z-buffer into a depth
/// image with the effects of a structured-light sensor (Kinect-class). World frame W: z up,
/// the table top at z = 0. Camera frame C: optical (x right, y down, z forward). Metres.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "graspga/perception/camera.hpp"
#include "graspga/core/image.hpp"
#include "graspga/core/mesh.hpp"

namespace graspga::scenegen {

using graspga::make_box;  // shape builders live in reconstruction/mesh.hpp
using graspga::make_revolution;

/// The paper's objects (sizes in docs/data.md): "glass" (72 mm x 120 mm tumbler),
/// "saucer" (150 mm x 20 mm), "toothpaste" (190 x 45 x 40 mm box, lying), "bottle"
/// (70 mm x 240 mm). Base on z = 0, axis along z. @throws Error(kUsage) for another name.
TriangleMesh make_sample_object(const std::string& name);
const std::vector<std::string>& sample_object_names();
/// The benchmark's objects (`graspga evaluate`): the sample objects, then the YCB mustard
/// bottle and gelatin box.
const std::vector<std::string>& benchmark_object_names();
/// A benchmark object's mesh in its own frame: a sample object, or "mustard" / "gelatin"
/// read from `ycb_dir` (mustard_bottle/, gelatin_box/ textured_simple_reoriented.obj).
/// @throws Error(kBadInput) when a YCB mesh is missing, Error(kUsage) for an unknown name.
TriangleMesh benchmark_object_mesh(const std::string& name, const std::string& ycb_dir);

struct SceneObject {
  std::string name;
  TriangleMesh mesh_O;  ///< in the object's own frame, base on z = 0
  Eigen::Isometry3f X_WO = Eigen::Isometry3f::Identity();
  Rgb8 color{200, 200, 200};
};

struct SensorModel {
  bool enabled = true;
  /// Axial noise sigma(z) = a + b (z - 0.4)^2 metres (Nguyen et al. 2012, Kinect).
  double noise_a_m = 0.0012, noise_b_per_m = 0.0019;
  /// Disparity quantisation: baseline x focal x subpixel steps (0.075 m x 525 px x 8).
  double disparity_bf8 = 0.075 * 525.0 * 8.0;
  /// Pixels next to a depth jump larger than this lose their value with probability p_edge.
  double edge_jump_m = 0.03;
  double p_edge_dropout = 0.6;
  double p_random_dropout = 0.003;
};

struct SceneSpec {
  std::vector<SceneObject> objects;
  Eigen::Isometry3f X_WC = Eigen::Isometry3f::Identity();  ///< camera optical frame in W
  CameraIntrinsics K;
  SensorModel sensor;
  Eigen::Vector2f table_size_m{1.2f, 0.9f};
  bool floor_and_wall = true;
  std::uint64_t seed = 1;
};

struct Rendering {
  DepthImage depth;        ///< with sensor effects, quantised to millimetres
  DepthImage ideal_depth;  ///< exact z-buffer depth
  RgbImage rgb;
  std::vector<std::uint16_t> labels;  ///< 0 background, 1 table, 2 + k object k
};

/// Options for make_tabletop_scene().
struct ViewParams {
  double distance_m = 0.8;      ///< camera to the object's mid-height point
  double elevation_deg = 45.0;  ///< above the table plane
  double azimuth_deg = 0.0;     ///< about world z; 0 looks along +x
  double object_yaw_deg = 0.0;
};

/// The view of `graspga-make-scenes` for a seed and a view index: view 0 is the given
/// distance and elevation at azimuth 0; later views jitter azimuth (+-30 deg) and elevation
/// (+-10 deg). `scene_seed` is the seed its noise is drawn from.
ViewParams sample_view(std::uint64_t seed, int view, double distance_m = 0.8, double elevation_deg = 45.0);
std::uint64_t scene_seed(std::uint64_t seed, int view);

/// Objects stood on the table in a row along y (spaced by their sizes), camera looking at
/// the middle, Kinect intrinsics (525 px, 640 x 480).
SceneSpec make_tabletop_scene(const std::vector<std::string>& object_names, const ViewParams& view, std::uint64_t seed);
/// The same with given meshes (e.g. YCB models), each recentred: base on z = 0, footprint
/// box centred on the axis.
SceneSpec make_tabletop_scene(const std::vector<std::pair<std::string, TriangleMesh>>& objects, const ViewParams& view,
                              std::uint64_t seed);

Rendering render(const SceneSpec& spec);

/// Several views of one scene, as a robot with a wrist camera takes them.
struct MultiViewParams {
  int views = 2;
  double distance_m = 0.8;
  double elevation_deg = 45.0;  ///< each view's elevation jitters by +-elevation_jitter_deg
  double elevation_jitter_deg = 5.0;
  double azimuth_jitter_deg = 10.0;  ///< about the even spacing 360 / views (view 0 at azimuth 0)
  /// The error of the poses given with the views, in the camera frame, normal per axis: a
  /// wrist camera's hand-eye calibration error (drawn once per scene, the same for every
  /// view: translation sigma `calibration_m`, a turn of `calibration_deg` about each axis)
  /// and the arm's own error per view (`per_view_m`, `per_view_deg`).
  double calibration_m = 0.002, calibration_deg = 0.5;
  double per_view_m = 0.0005, per_view_deg = 0.1;
};

/// The camera poses X_WC of `spec`'s scene seen by `p.views` cameras spaced around it (view 0
/// where make_tabletop_scene() put the camera when its azimuth is 0), with their jitter from
/// `seed`; and the same poses with the calibration error of `p` (what a user is given).
struct MultiViewPoses {
  std::vector<Eigen::Isometry3f> X_WC_true;
  std::vector<Eigen::Isometry3d> X_WC_given;
};
MultiViewPoses multi_view_poses(const SceneSpec& spec, const MultiViewParams& p, std::uint64_t seed);

/// Scenes beyond a camera looking down at a row of standing objects (the cases real
/// recordings bring: docs/perception.md). Object `k` laid on its side (its axis along world
/// x), centred at (x, y) on the table.
void lay_down(SceneSpec& spec, std::size_t k, float x_m, float y_m);
/// Object `upper` stood on top of object `lower` (centred on its footprint, with a yaw).
void stack_on(SceneSpec& spec, std::size_t upper, std::size_t lower, float yaw_deg = 0.f);
/// The camera straight above (x, y), `height_m` above the table, image x along world y.
void look_straight_down(SceneSpec& spec, float x_m, float y_m, float height_m);

/// A picture (no sensor effects, white background) of `objects` given in a frame whose z = 0
/// is the table, on a square table of side `table_m`, seen by `K` from `distance_m` away along
/// a fixed oblique direction (front left, 35 degrees up) towards `target`. For figures.
RgbImage render_still(const std::vector<SceneObject>& objects, const Eigen::Vector3f& target, float distance_m,
                      const CameraIntrinsics& K, float table_m);
/// Pinhole intrinsics of a width x height image with focal length f (pixels), centred.
CameraIntrinsics centred_intrinsics(int width, int height, double f);

/// Writes OUT/view_K/ (write_scene() of each view, scene.json with its true pose) and each
/// view's given pose beside it (pose.yaml: X_WC), and OUT/trajectory.txt (the given poses as a
/// TUM RGB-D trajectory, timestamps 0, 1, ...): the inputs of a multi-view plan.
void write_multi_view_scene(const std::string& dir, const SceneSpec& spec, const MultiViewPoses& poses,
                            bool with_pcd = false);

/// Writes depth.png (16-bit mm), rgb.png, camera_info.yaml, labels.png, cloud.pcd
/// (organized, from the noisy depth), object_K.obj (ground truth, camera frame) and
/// scene.json (poses, names) into `dir` (created). `with_pcd` false skips cloud.pcd.
void write_scene(const std::string& dir, const SceneSpec& spec, const Rendering& r, bool with_pcd = true);

}  // namespace graspga::scenegen
