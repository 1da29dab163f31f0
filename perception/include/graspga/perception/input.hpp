#pragma once
/// @file
/// One entry point for everything a user can give as sensor input: a PCD/PLY cloud, or a
/// depth image with intrinsics and an optional colour image.
#include <optional>
#include <string>

#include "graspga/core/mesh.hpp"
#include "graspga/perception/camera.hpp"
#include "graspga/perception/io.hpp"

namespace graspga {

struct InputSpec {
  std::string path;                            ///< .pcd, .ply, .obj, .stl, or a depth image (.png .tif .tiff .exr)
  std::string intrinsics_path;                 ///< ROS camera_info or OpenCV YAML; for depth images
  std::optional<CameraIntrinsics> intrinsics;  ///< from --fx --fy --cx --cy; wins over the file
  std::string rgb_path;                        ///< optional colour image, same size as the depth image
  double depth_units_per_m = 1000.0;           ///< 16-bit depth units per metre (1000 = mm, TUM: 5000)
};

struct LoadedInput {
  Cloud cloud;  ///< camera optical frame, metres; organized for images and organized PCDs
  InputKind kind = InputKind::kPcd;
  /// Intrinsics: given for depth images, estimated from the grid of organized clouds,
  /// absent for unorganized clouds.
  std::optional<CameraIntrinsics> intrinsics;
  RgbImage rgb;  ///< the colour image, or the organized cloud's colours; empty if none
  /// kMesh: the object model as read (its own frame, metres); `cloud` holds its vertices.
  TriangleMesh mesh;
};

/// @throws Error(kBadInput) for unreadable/malformed files, missing intrinsics for a depth
/// image, or sizes that disagree.
LoadedInput load_input(const InputSpec& spec);

/// An input from arrays in memory (the Python module), checked as load_input() checks files:
/// a depth image in metres (0, negative or NaN: no reading) with its intrinsics (their size,
/// if given, must be the image's) and an optional colour image of the same size.
/// @throws Error(kBadInput) naming what disagrees.
LoadedInput make_depth_input(DepthImage depth, const CameraIntrinsics& K, RgbImage rgb = {});

/// A cloud in memory (camera frame, metres): organized (height > 1, NaN for no reading) or
/// not; an organized cloud's intrinsics are estimated from its grid as for a PCD file.
/// @throws Error(kBadInput) for sizes that disagree, Error(kEmptyCloud) for no point.
LoadedInput make_cloud_input(Cloud cloud, RgbImage rgb = {});

/// The segmentation drawn over the colour image (or a grey depth rendering when there is
/// none): table tinted blue, each object in its own colour, the target outlined with its
/// box and id. `labels` as in Scene (one per pixel).
RgbImage draw_label_overlay(const LoadedInput& input, const std::vector<std::uint16_t>& labels, int target_id);

}  // namespace graspga
