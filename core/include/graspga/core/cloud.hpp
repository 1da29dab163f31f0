#pragma once
/// @file
/// The project's own point cloud type. PCL types never cross a module boundary; this plain
/// struct does. Frame: whatever the producer states; every loader in perception/ returns the
/// camera optical frame (x right, y down, z forward), in metres.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace graspga {

using Rgb8 = std::array<std::uint8_t, 3>;

/// A point cloud in metres. Organized clouds keep the sensor's pixel grid: `height > 1`,
/// `points.size() == width * height`, point (u, v) at index `v * width + u`, invalid pixels
/// hold NaN coordinates. Unorganized clouds have `height == 1` and `width == size()`.
struct Cloud {
  std::vector<Eigen::Vector3f> points;   ///< positions, metres
  std::vector<Eigen::Vector3f> normals;  ///< unit normals, empty or one per point
  std::vector<Rgb8> colors;              ///< colours, empty or one per point
  int width = 0;
  int height = 1;

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  bool organized() const { return height > 1; }
  bool has_normals() const { return !normals.empty() && normals.size() == points.size(); }
  bool has_colors() const { return !colors.empty() && colors.size() == points.size(); }
  /// Number of points whose three coordinates are finite.
  std::size_t count_finite() const;
};

/// True when all three coordinates are finite.
inline bool is_finite(const Eigen::Vector3f& p) { return p.allFinite(); }

}  // namespace graspga
