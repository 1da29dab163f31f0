#pragma once
/// @file
/// Plain image types (OpenCV stays inside perception's .cpp files).
#include <cstdint>
#include <string>
#include <vector>

#include "graspga/core/cloud.hpp"

namespace graspga {

/// A depth image in metres along the optical axis; 0 or NaN marks an invalid pixel.
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> depth_m;  ///< row-major, `width * height`
  float at(int u, int v) const { return depth_m[static_cast<std::size_t>(v) * width + u]; }
};

/// An 8-bit RGB image, row-major, 3 bytes per pixel in R, G, B order.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<Rgb8> pixels;
  bool empty() const { return pixels.empty(); }
};

/// `a` and `b` side by side (a on the left), as tall as `a`; rows of `b` beyond its height
/// stay black.
RgbImage side_by_side(const RgbImage& a, const RgbImage& b);

}  // namespace graspga
