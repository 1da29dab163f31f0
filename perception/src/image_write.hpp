#pragma once
// Internal to perception/: an OpenCV image encoded as PNG in memory (image_codecs.hpp) and
// written through write_file_atomically, whose every write is checked: a full disk is an
// error, never a truncated picture.
#include <opencv2/core.hpp>
#include <string>

namespace graspga::detail {

/// @throws Error(kOutput) naming `path` and `what`.
void write_image(const std::string& path, const cv::Mat& image, const std::string& what);

}  // namespace graspga::detail
