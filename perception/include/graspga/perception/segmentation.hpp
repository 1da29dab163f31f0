#pragma once
/// @file
/// Table-top scene segmentation: support plane by constrained RANSAC, Euclidean clusters
/// above it, per-object normals, and a label for every input point. Camera optical frame,
/// metres.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "graspga/core/cloud.hpp"
#include "graspga/perception/preprocess.hpp"

namespace graspga {

struct PlaneParams {
  /// RANSAC inlier distance to the plane.
  double distance_threshold_m = 0.008;
  /// The table's up direction in the input frame, when it is known (gravity from an IMU or
  /// TF, or `--up`). Without it (the default) the support plane is found whatever the
  /// camera's orientation (tilted, straight down, a world-frame scan): planes of any
  /// orientation are candidates, each scored by the objects of graspable size standing on it
  /// (see segment_scene()). With it, candidates are limited to `max_angle_deg` from it.
  std::optional<Eigen::Vector3f> up_hint_C;
  /// With `up_hint_C`: the plane normal must lie within this angle of it.
  double max_angle_deg = 75.0;
  int max_iterations = 500;
  /// A plane needs at least this fraction of the filtered points to be a candidate.
  double min_inlier_fraction = 0.05;
  /// A support's outline (the convex hull of its inliers) covers at least this area: the
  /// flat cap of a can or a box's face is not a table.
  double min_support_area_m2 = 0.02;
  /// Planes tried, largest first (each found among the points the previous ones left).
  int max_candidates = 4;
  /// The sensors' positions in the input's frame, where they are known (fused views): a
  /// support is seen from the side its objects stand on, so a plane's side with no sensor
  /// 5 cm above it is no candidate (an unorganized cloud's planes are otherwise tried from
  /// both sides). Empty: not known.
  std::vector<Eigen::Vector3f> sensors_C;
};

struct ClusterParams {
  /// Euclidean cluster tolerance; <= 0 means 2.5 x the voxel leaf (or 1 cm without voxels).
  double tolerance_m = 0.0;
  int min_points = 30;
  int max_points = 200000;
  /// Largest side of an object's box above the table must lie in this range.
  double min_extent_m = 0.02;
  double max_extent_m = 0.6;
  /// Height band above the table plane in which object points are searched.
  double min_height_m = 0.006;
  double max_height_m = 0.5;
  /// An object must stand on the plane: its lowest point at most this far above
  /// `min_height_m` (tolerates a base hidden behind a nearer object or missing pixels).
  double max_support_gap_m = 0.03;
  /// Radius of the normal-estimation neighbourhood; <= 0 means 3 x the voxel leaf.
  double normal_radius_m = 0.0;
  /// An object whose largest side is under `fragment_m`, or that stands less than
  /// `fragment_height_m` high (a mark, a sheet, a bump of the surface), or that has fewer
  /// than 2 x `min_points` points, is a fragment: kept, never the default target.
  double fragment_m = 0.03;
  double fragment_height_m = 0.015;
  /// A cluster standing less than this many times the plane's own scatter around it (the
  /// RMS distance of the plane's points within `bump_cell_m` cells of its footprint) is a
  /// bump of that surface, a fragment too: a sensor's noise grows with range (about as its
  /// square for structured light and stereo), and a far floor's ridges stand 15-20 mm high.
  double bump_sigmas = 6.0;
  double bump_cell_m = 0.1;
  /// One object standing on another is split at the top of the lower one (a step in the
  /// silhouette's width above a flat ledge: docs/perception.md).
  bool split_stacks = true;
  /// The upper item of a stack is at least this wide (a bottle's neck on its shoulder is not).
  double stack_min_width_m = 0.045;
};

/// How the target object is chosen among the clusters.
struct TargetSelector {
  /// kBest (the default): the object seen whole (ObjectSegment::complete()) with the most
  /// input points (pixels: the biggest in the picture); where none is, the largest that is
  /// not a fragment, with a warning. kLargest: the most points after downsampling.
  enum class Mode { kBest, kLargest, kNearest, kIndex, kPixel };
  Mode mode = Mode::kBest;
  int index = 0;                 ///< with kIndex: the object id (0-based, as in segments.json)
  int pixel_u = 0, pixel_v = 0;  ///< with kPixel: a pixel of an organized input
  /// Parses "best", "largest", "nearest" or an integer K. @throws Error(kUsage).
  static TargetSelector parse(const std::string& text);
};

struct SegmentationParams {
  PreprocessParams preprocess;
  PlaneParams plane;
  ClusterParams cluster;
  /// The input is one object alone (no table): perceive() takes the filtered cloud as it.
  /// perceive() also does so, with a warning, when no support plane carries an object and
  /// the whole cloud is of object size (at most ClusterParams::max_extent_m).
  bool no_table = false;
  /// For an unorganized input fused from organized views: the points at the edge of what
  /// the views measured that no other view sees well inside its image (fuse_views() finds
  /// them), in the input's frame. They stand for an organized input's image border: an
  /// object reaching them is `cut` by `image_border`.
  std::vector<Eigen::Vector3f> edge_points_C;
  /// Workers that label the input's points (0: all cores); the labels do not depend on it.
  /// One by default: a caller that runs scenes side by side (evaluate) keeps its cores.
  int threads = 1;
};

/// A plane n . p + d = 0 with unit normal n pointing up, to the side the objects stand on
/// (towards the camera origin, d > 0, for a camera's own view).
struct Plane {
  Eigen::Vector3f normal_C{0, 0, 0};
  float d = 0;
  std::size_t inlier_count = 0;
  float signed_distance(const Eigen::Vector3f& p) const { return normal_C.dot(p) + d; }
};

/// One object above the table.
struct ObjectSegment {
  int id = 0;                              ///< 0-based, in order of decreasing point count
  std::vector<Eigen::Vector3f> points_C;   ///< downsampled object points, metres
  std::vector<Eigen::Vector3f> normals_C;  ///< unit normals, oriented towards the camera
  Eigen::Vector3f centroid_C{0, 0, 0};
  Eigen::Vector3f bbox_min_C{0, 0, 0}, bbox_max_C{0, 0, 0};  ///< axis-aligned, camera frame
  float height_m = 0;                                        ///< highest point above the table
  std::size_t input_point_count = 0;                         ///< input points labelled with this object
  /// What may hide part of the object: "image_border" (its pixels reach the edge of an
  /// organized input), "crop_box", "max_range", "height_limit" (it reaches
  /// ClusterParams::max_height_m: furniture, a shelf). Empty: seen whole as far as the
  /// segmentation can tell (the far side is never seen from one view).
  std::vector<std::string> cut_by;
  /// Smaller than anything a hand can grasp (largest side under ClusterParams::fragment_m).
  bool fragment = false;
  bool complete() const { return cut_by.empty() && !fragment; }
  /// "complete", "cut" or "fragment".
  const char* status() const { return fragment ? "fragment" : cut_by.empty() ? "complete" : "cut"; }
};

struct StageTimes {
  double preprocess_ms = 0, plane_ms = 0, cluster_ms = 0, normals_ms = 0, labels_ms = 0;
};

/// The result of segment_scene().
struct Scene {
  Plane plane;
  /// The table's outline: convex hull of the plane inliers, on the plane, in order.
  std::vector<Eigen::Vector3f> table_hull_C;
  std::vector<ObjectSegment> objects;
  /// False for an object alone (an object-only cloud, a mesh): `plane` is then unset.
  bool has_table = true;
  /// One label per input point: 0 nothing, 1 table, 2 + k object k.
  std::vector<std::uint16_t> labels;
  std::size_t filtered_point_count = 0;
  /// Which plane was taken and why, on one line (normal, distance, inliers, objects on it).
  std::string plane_report;
  /// The candidate planes with their scores (see segment_scene()), the chosen one first.
  struct Candidate {
    Plane plane;
    double score = 0;
    int complete = 0, cut = 0, furniture = 0;
  };
  std::vector<Candidate> candidates;
  /// Doubts about the plane (a plane at the angle limit, two planes equally plausible, no
  /// object seen whole on any): one line each, also printed by the commands.
  std::vector<std::string> warnings;
  StageTimes times;
};

/// The edge of what an organized input measured: in each row and column, the first 3 finite
/// pixels from each side within 40 px of the image border. Empty for an unorganized input.
std::vector<Eigen::Vector3f> measured_edge(const Cloud& input);

/// Segments a table-top scene. Input in the camera optical frame (or any frame whose
/// origin is the sensor; a world-frame scan works without `up_hint_C` too).
///
/// The support plane: up to `max_candidates` planes, largest first, each in both senses
/// for an unorganized cloud (only the camera's side for an organized one, which sees the
/// top of its support). Each is scored by what stands on it: the points of objects seen
/// whole, a quarter of those of cut objects, minus half of those of furniture (clusters
/// too big, or reaching the height limit: a floor carries table legs and chairs). The best
/// score wins; a tie keeps the larger plane. The search stops early at the first plane with
/// an object seen whole and no furniture on it (a table top, the largest plane in view).
/// @throws Error(kEmptyCloud) if filtering leaves no point, Error(kNoPlane) if no plane
/// meets the constraints, Error(kNoObject) if no cluster above the plane passes the bounds.
Scene segment_scene(const Cloud& input, const SegmentationParams& params);

/// The id of the target object. `input` is the cloud given to segment_scene (needed for
/// kPixel). Doubts (a target cut or a fragment) are appended to `warnings`.
/// @throws Error(kUsage) for an id out of range or a pixel on no object; the message names
/// the nearest objects.
int choose_target(const Scene& scene, const Cloud& input, const TargetSelector& selector,
                  std::vector<std::string>* warnings = nullptr);

/// The input points that stand on the table around object `id` and belong to no object:
/// within `margin_m` of its box, from `min_height_m` to `max_height_m` above the plane,
/// labelled neither table nor object (Scene::labels). What the segmentation left
/// unaccounted for where a hand closing on that object reaches: a neighbour it did not
/// find, or a support the table plane missed. 0 without a table.
std::size_t unaccounted_points_near(const Scene& scene, const Cloud& input, int id, float margin_m,
                                    float min_height_m, float max_height_m);

}  // namespace graspga
