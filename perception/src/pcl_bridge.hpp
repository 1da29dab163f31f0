#pragma once
// Internal to perception/: conversions between graspga::Cloud and PCL clouds. Never installed,
// never included from a public header.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <optional>

#include "graspga/core/cloud.hpp"
#include "graspga/perception/preprocess.hpp"

namespace graspga::detail {

using PclCloud = pcl::PointCloud<pcl::PointXYZ>;

/// The preprocessing chain on PCL types (shared by preprocess() and segment_scene()).
PclCloud::Ptr preprocess_pcl(const Cloud& input, const PreprocessParams& params);

/// A plane RANSAC (PCL's, pcl_instances.cpp): of any orientation, or with its normal within
/// `eps_angle_rad` of `axis`; `optimize`: the coefficients refitted to the inliers and the
/// inliers selected again.
struct PlaneRansac {
  std::optional<Eigen::Vector3f> axis;
  double eps_angle_rad = 0;
  double threshold_m = 0.01;
  int max_iterations = 50;
  bool optimize = true;
};
/// False, with no inliers, where RANSAC finds no plane. `coefficients`: a, b, c, d of
/// a x + b y + c z + d = 0 (not normalised).
bool ransac_plane(const PclCloud::ConstPtr& cloud, const PlaneRansac& params, pcl::Indices& inliers,
                  Eigen::Vector4f& coefficients);

/// Statistical outlier removal on a grid of `cell` (see preprocess.cpp).
PclCloud::Ptr statistical_outlier_removal(const PclCloud& in, int k, double stddev_mul, float cell);

inline Cloud to_cloud(const PclCloud& in) {
  Cloud out;
  out.points.reserve(in.size());
  for (const auto& p : in.points) out.points.emplace_back(p.x, p.y, p.z);
  out.width = static_cast<int>(out.points.size());
  out.height = 1;
  return out;
}

}  // namespace graspga::detail
