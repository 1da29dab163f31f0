#pragma once
/// @file
/// Perception as one call: an input (a cloud, or a depth image with its intrinsics) loaded,
/// the table found, the objects segmented and the target chosen. What `segment`, `plan` and
/// the Python module all start with.
#include "graspga/perception/free_space.hpp"
#include "graspga/perception/input.hpp"
#include "graspga/perception/multiview.hpp"
#include "graspga/perception/segmentation.hpp"

namespace graspga {

/// The files a depth image comes with, where the user named none: `camera_info.yaml` beside
/// the image (the layout of the bundled samples and of graspga-make-scenes) unless
/// intrinsics were given, and `rgb.png` beside it. Clouds (.pcd, .ply) are returned as they
/// are. Only files that exist are filled in.
InputSpec with_companion_files(InputSpec spec);

struct Perceived {
  LoadedInput input;
  Scene scene;
  int target = 0;  ///< the chosen object's id in scene.objects; -1 when the selector matched none
  /// Why no target was chosen (with target == -1): the selector's error, naming the nearest
  /// objects. The scene is still whole, so that a command can write it for the user to see.
  std::string target_error;
  /// What the input's view saw empty, for carving completions (build_object_model).
  FreeSpace free_space;
  /// The scene's doubts and the target's, one line each.
  std::vector<std::string> warnings;
  /// Input points within kTargetReachM of the target that stand on the table in no object
  /// (unaccounted_points_near()): the planner neither sees nor avoids them. A warning when
  /// they are many (kUnaccountedShare of the target's own points, at least kUnaccountedMin).
  std::size_t unaccounted_near_target = 0;
  static constexpr float kTargetReachM = 0.1f;  ///< about a finger's length around the object
  static constexpr double kUnaccountedShare = 0.25;
  static constexpr std::size_t kUnaccountedMin = 200;
  /// Several views (perceive_views()): what the fusion did with each, and the output frame F
  /// (the first view's camera frame) in the poses' world. Empty for one input.
  std::vector<ViewReport> views;
  Eigen::Isometry3d X_WF = Eigen::Isometry3d::Identity();
  double load_ms = 0, segment_ms = 0, fusion_ms = 0;
};

/// Loads `input`, segments it and chooses the target (a selector that matches no object
/// leaves target -1 and says why in target_error).
/// @throws Error(kBadInput, kEmptyCloud, kNoPlane, kNoObject).
Perceived perceive(const InputSpec& input, const SegmentationParams& params, const TargetSelector& target);

/// Several views of one scene (depth images or clouds, each with its companion files as
/// with_companion_files() finds them) with their camera poses (load_view_poses(): from
/// `pose_files`, or each view's own), fused (fuse_views()) into one input in the first view's
/// camera frame, then segmented as one input; normals take the side of the view that saw them
/// and the completion is carved by every view. A PCD whose VIEWPOINT is not the identity has
/// its points in the frame of that pose (PCL's convention): they are put in its camera frame
/// first. @throws as perceive() and load_view_poses(), fuse_views().
Perceived perceive_views(const std::vector<InputSpec>& views, const std::vector<std::string>& pose_files,
                         const FusionParams& fusion, const SegmentationParams& params, const TargetSelector& target);

/// The same with the views' camera poses X_WC given (one per view; rigid_pose() checks a
/// matrix), as Python passes them.
Perceived perceive_views(const std::vector<InputSpec>& views, const std::vector<Eigen::Isometry3d>& X_WC,
                         const FusionParams& fusion, const SegmentationParams& params, const TargetSelector& target);

/// The same for an input already in memory (arrays from Python: make_depth_input(),
/// make_cloud_input()); `load_ms` is 0.
Perceived perceive_loaded(LoadedInput input, const SegmentationParams& params, const TargetSelector& target);

/// Several views already in memory (arrays from Python), in their camera frames, with their
/// poses X_WC and a name each (for messages): fused and segmented as perceive_views() does
/// after loading; `load_ms` is 0.
Perceived perceive_loaded_views(std::vector<LoadedInput> views, const std::vector<Eigen::Isometry3d>& X_WC,
                                const std::vector<std::string>& names, const FusionParams& fusion,
                                const SegmentationParams& params, const TargetSelector& target);

}  // namespace graspga
