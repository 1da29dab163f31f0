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
  /// The expected "up" direction in the camera frame. A camera looking down at a table has
  /// the table normal near -y (optical frame: y points down in the image); the angle between
  /// them is the camera's downward pitch. Give gravity here when it is known (IMU, TF).
  Eigen::Vector3f up_hint_C{0.f, -1.f, 0.f};
  /// The plane normal must lie within this angle of `up_hint_C`: rejects a wall seen
  /// straight on, and walls seen obliquely are rejected by the support test (objects must
  /// stand on the plane, ClusterParams::max_support_gap_m). 75 deg admits cameras pitched
  /// down by up to 75 deg.
  double max_angle_deg = 75.0;
  int max_iterations = 500;
  /// A plane needs at least this fraction of the filtered points to count as the table.
  double min_inlier_fraction = 0.05;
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
};

/// How the target object is chosen among the clusters.
struct TargetSelector {
  enum class Mode { kLargest, kNearest, kIndex, kPixel };
  Mode mode = Mode::kLargest;
  int index = 0;                 ///< with kIndex: the object id (0-based, as in segments.json)
  int pixel_u = 0, pixel_v = 0;  ///< with kPixel: a pixel of an organized input
  /// Parses "largest", "nearest" or an integer K. @throws Error(kUsage).
  static TargetSelector parse(const std::string& text);
};

struct SegmentationParams {
  PreprocessParams preprocess;
  PlaneParams plane;
  ClusterParams cluster;
};

/// A plane n . p + d = 0 with unit normal n oriented towards the camera origin (d > 0).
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
  /// One label per input point: 0 nothing, 1 table, 2 + k object k.
  std::vector<std::uint16_t> labels;
  std::size_t filtered_point_count = 0;
  StageTimes times;
};

/// Segments a table-top scene. Input in the camera optical frame.
/// @throws Error(kEmptyCloud) if filtering leaves no point, Error(kNoPlane) if no plane
/// meets the constraints, Error(kNoObject) if no cluster above the plane passes the bounds.
Scene segment_scene(const Cloud& input, const SegmentationParams& params);

/// The id of the target object. `input` is the cloud given to segment_scene (needed for
/// kPixel). @throws Error(kUsage) for an id out of range or a pixel on no object.
int choose_target(const Scene& scene, const Cloud& input, const TargetSelector& selector);

}  // namespace graspga
