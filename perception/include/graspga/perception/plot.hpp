#pragma once
/// @file
/// Image outputs drawn with OpenCV (kept inside perception/src): line plots and points
/// projected into a camera image.
#include <string>
#include <vector>

#include "graspga/perception/camera.hpp"
#include "graspga/core/image.hpp"

namespace graspga {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  Rgb8 colour{200, 60, 30};
};

/// A PNG line plot; y is cut at `ymax` (<= 0: the largest value). @throws Error(kOutput).
void save_line_plot(const std::string& path, const std::string& title, const std::string& xlabel,
                    const std::string& ylabel, const std::vector<PlotSeries>& series, double ymax = 0);

/// Draws camera-frame points (metres) into a copy of `image` through the intrinsics, as
/// filled discs of `radius_px`, nearer points over farther ones. Returns the pixels hit.
std::size_t draw_points(RgbImage& image, const CameraIntrinsics& K, const std::vector<Eigen::Vector3f>& points_C,
                        const Rgb8& colour, int radius_px = 2);

}  // namespace graspga
