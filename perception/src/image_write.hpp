#pragma once
// Internal to perception/: an OpenCV image encoded in memory (the format from the name's
// extension) and written through write_file_atomically, whose every write is checked: a
// full disk is an error, never a truncated picture (cv::imwrite does not report a short
// write).
#include <opencv2/core.hpp>
#include <string>

namespace graspga::detail {

/// @throws Error(kOutput) naming `path` and `what`.
void write_image(const std::string& path, const cv::Mat& image, const std::string& what);

}  // namespace graspga::detail
