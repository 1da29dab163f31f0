#pragma once
/// @file
/// Several views of one scene (depth images or clouds, each with its camera pose) fused into
/// one input: the poses read from the files users have (a TUM RGB-D trajectory, a 4 x 4
/// matrix or YAML file per view, a PCD's VIEWPOINT), refined by point-to-plane ICP (PCL's
/// registration) where a hand-eye calibration leaves a few millimetres and a degree, the
/// points of every view put in the first camera's frame, and what every view saw empty kept
/// for carving. Frames: W the poses' world, C_k view k's camera optical frame, F = C_0 the
/// fused input's frame (the output frame). Metres.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "graspga/perception/free_space.hpp"
#include "graspga/perception/input.hpp"

namespace graspga {

/// Checks a 4 x 4 camera pose and returns it as a rigid transform: finite, last row
/// 0 0 0 1, rotation orthonormal (|R^T R - I| < 1e-3) with determinant +1.
/// @throws Error(kBadInput) naming `what` and what is wrong.
Eigen::Isometry3d rigid_pose(const Eigen::Matrix4d& m, const std::string& what);

/// A pose from a position and a unit quaternion (w, x, y, z); the quaternion's norm must be
/// within 1e-3 of 1 (it is then normalised). @throws Error(kBadInput).
Eigen::Isometry3d pose_from_quaternion(const Eigen::Vector3d& t, double qw, double qx, double qy, double qz,
                                       const std::string& what);

/// The camera poses X_WC of `inputs` (one per input, in order) from `pose_files`:
/// - one file in the TUM RGB-D trajectory format (lines `timestamp tx ty tz qx qy qz qw`,
///   `#` comments): matched to the inputs by timestamp when every input's file name is one
///   (TUM's `1305031102.175304.png`; nearest pose within 20 ms), otherwise by order, which
///   needs exactly one pose per input;
/// - one file per input: a 4 x 4 matrix as 16 numbers (row-major, text), or YAML with
///   `X_WC` (4 x 4, row-major nested list) or `position: {x, y, z}` and
///   `orientation: {x, y, z, w}` (a ROS pose);
/// - none: each input's companion `pose.yaml` / `pose.txt` beside it (the layout of
///   graspga-make-scenes), or for PCD clouds their VIEWPOINT.
/// @throws Error(kBadInput): fewer poses than inputs, a pose that is not rigid or not finite,
/// a timestamp with no pose near it, clouds with no pose at all (no VIEWPOINT, or identity in
/// every one of several clouds).
std::vector<Eigen::Isometry3d> load_view_poses(const std::vector<std::string>& inputs,
                                               const std::vector<std::string>& pose_files);

/// A PCD file's VIEWPOINT as a pose (identity when the line is absent); `present` says which.
Eigen::Isometry3d pcd_viewpoint(const std::string& path, bool* present = nullptr);

struct FusionParams {
  bool refine = true;                ///< refine views 1.. against the views before them (ICP)
  double voxel_m = 0.008;            ///< the registration's (and overlap test's) point spacing
  double max_distance_m = 0.02;      ///< ICP correspondences farther apart are ignored
  int iterations = 30;               ///< ICP iterations at most
  int max_source_points = 3000;      ///< points of the moving view the ICP uses (evenly taken)
  double max_correction_m = 0.03;    ///< a refinement moving the scene more than this is refused
  double max_correction_deg = 5.0;   ///< or turning it more than this
  double overlap_distance_m = 0.01;  ///< a view's point with another view's this near overlaps
  double min_overlap = 0.05;         ///< views overlapping less than this share of points: error
  /// Registration and overlap look only at points this near the point the views' optical
  /// axes converge on (the scene); all points when the axes do not converge.
  double region_radius_m = 0.4;
  /// Then, along the table, what each view saw empty places the others (fuse_views()):
  /// slides up to this far and turns up to this much about the table normal are searched.
  double slide_range_m = 0.025, slide_range_deg = 2.0;
  std::size_t silhouette_points = 1500;  ///< object points of each view in that search
  int threads = 0;  ///< workers for that search (0: all cores); the fusion does not depend on it
};

/// What the fusion did with one view.
struct ViewReport {
  std::string name;                                        ///< the input's file, or "view K"
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();  ///< as given
  Eigen::Isometry3d X_FC = Eigen::Isometry3d::Identity();  ///< as used (refined), in F
  std::size_t points = 0;                                  ///< finite points of the view
  double overlap = 1.0;                                    ///< share of its points near the views before it
  bool refined = false;                                    ///< the ICP correction was applied
  int constrained_directions = 0;  ///< of the 6 pose directions, how many the surfaces constrained
  /// Share of the objects' points of this view and the ones before that lie where another
  /// view saw through, before and after the slide along the table.
  double conflicts_before = 0, conflicts_after = 0;
  /// What the registration changed: how far it moved the point the views look at, and the turn.
  double correction_mm = 0, correction_deg = 0;
  double residual_mm = 0;         ///< RMS point-to-plane distance to the views before it, after
  double residual_before_mm = 0;  ///< the same with the given pose
  std::string note;               ///< why a refinement was not applied, or empty
};

struct FusedInput {
  LoadedInput input;     ///< every view's points in F (unorganized; colours kept); kind of view 0
  FreeSpace free_space;  ///< what any view saw empty, queried in F
  /// Points (every view's, at voxel_m) with normals oriented towards the view that saw them, in
  /// F: orient_like() uses them to give segmented normals their side.
  Cloud oriented;
  std::vector<ViewReport> views;
  /// The points at the edge of what a view measured (measured_edge()) that no other view
  /// sees well inside its image, in F: where an object may go on beyond every view.
  std::vector<Eigen::Vector3f> edge_points;
  Eigen::Isometry3d X_WF = Eigen::Isometry3d::Identity();  ///< F in the poses' world (= X_WC of view 0)
  std::vector<std::string> warnings;
  double ms = 0;
};

/// Fuses `views` (each as loaded: camera frame C_k) with their poses X_WC (one each).
/// @throws Error(kBadInput) for counts that differ, fewer than 2 views, a mesh among them, or
/// a view that does not overlap the ones before it; Error(kEmptyCloud) for a view with no
/// point.
FusedInput fuse_views(std::vector<LoadedInput> views, const std::vector<Eigen::Isometry3d>& X_WC,
                      const std::vector<std::string>& names, const FusionParams& params);

/// Gives each normal the side of the nearest oriented point (within 2 cm; farther normals are
/// left as they are): after fusion, a normal estimated on merged views is turned towards
/// the sensor that saw its surface, not towards F's origin.
void orient_like(std::vector<Eigen::Vector3f>& normals, const std::vector<Eigen::Vector3f>& points,
                 const Cloud& oriented);

}  // namespace graspga
