#pragma once
/// @file
/// Pinhole camera intrinsics and the depth image -> organized cloud conversion.
#include <optional>
#include <string>

#include "graspga/core/cloud.hpp"
#include "graspga/core/image.hpp"

namespace graspga {

/// Pinhole intrinsics in pixels (no distortion: depth images from RGB-D drivers are
/// rectified). `width`/`height` are 0 when the source did not state the image size.
struct CameraIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0;
  int height = 0;
  bool valid() const { return fx > 0 && fy > 0; }
};

/// Reads intrinsics from a ROS `camera_info` YAML (`camera_matrix.data` or `K`/`k`,
/// `image_width`/`image_height` or `width`/`height`) or an OpenCV calibration file
/// (`%YAML:1.0`, `camera_matrix` / `cameraMatrix`, `image_width`/`image_height`).
/// @throws Error(kBadInput) naming the file and the missing or malformed key.
CameraIntrinsics load_intrinsics(const std::string& path);

/// Checks intrinsics from any source: finite, focal lengths in (0, 1e7] px, principal point
/// within 1e6 px, image size 0 (not given) to 100,000. @throws Error(kBadInput) naming `source`.
void check_intrinsics(const CameraIntrinsics& K, const std::string& source);

/// Writes a ROS camera_info YAML (what the sample generator ships next to its images).
void save_camera_info_yaml(const std::string& path, const CameraIntrinsics& K, const std::string& camera_name);

/// Back-projects a depth image to an organized cloud in the camera optical frame:
/// z = depth, x = (u - cx) z / fx, y = (v - cy) z / fy. Invalid pixels become NaN points.
/// `rgb`, if given and non-empty, colours the points and must have the depth image's size.
/// @throws Error(kBadInput) when the sizes of image, intrinsics and rgb disagree.
Cloud depth_to_cloud(const DepthImage& depth, const CameraIntrinsics& K, const RgbImage* rgb = nullptr);

/// Projects a camera-frame point to pixel coordinates; nullopt when z <= 0.
std::optional<Eigen::Vector2d> project(const CameraIntrinsics& K, const Eigen::Vector3f& p_C);

/// Least-squares estimate of the intrinsics of an organized cloud from x = (u - cx) z / fx
/// and y = (v - cy) z / fy over its finite points. nullopt if it is not organized or has
/// fewer than 10 finite points.
std::optional<CameraIntrinsics> estimate_intrinsics(const Cloud& organized);

}  // namespace graspga
