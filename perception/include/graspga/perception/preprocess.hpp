#pragma once
/// @file
/// Cloud clean-up before segmentation: workspace crop, NaN removal, voxel downsampling and
/// statistical outlier removal. Distances in metres, camera optical frame.
#include <Eigen/Core>

#include "graspga/core/cloud.hpp"

namespace graspga {

struct PreprocessParams {
  /// Points farther than this from the camera origin are dropped; <= 0 disables.
  double max_range_m = 2.0;
  /// Optional workspace box in the camera frame; disabled while min > max on any axis.
  Eigen::Vector3f crop_min_m{1, 1, 1};
  Eigen::Vector3f crop_max_m{-1, -1, -1};
  /// Voxel grid leaf size (one point per occupied voxel, at the centroid); <= 0 disables.
  double voxel_leaf_m = 0.005;
  /// Statistical outlier removal: neighbours considered and the std-dev multiplier of the
  /// mean neighbour distance beyond which a point is dropped; sor_mean_k <= 0 disables.
  int sor_mean_k = 8;
  double sor_stddev_mul = 2.5;

  bool crop_box_enabled() const { return (crop_min_m.array() <= crop_max_m.array()).all(); }
};

/// Returns an unorganized cloud of finite points inside the workspace, downsampled and with
/// outliers removed (colours kept when present, normals dropped).
/// @throws Error(kEmptyCloud) when no point is left, naming the stage that emptied it.
Cloud preprocess(const Cloud& input, const PreprocessParams& params);

}  // namespace graspga
