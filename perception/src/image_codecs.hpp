#pragma once
// Internal to perception/: the image formats graspga reads and writes, through the codec
// libraries themselves (libpng, libtiff, libjpeg, OpenEXR). OpenCV's imgcodecs did this
// before; it drags GDAL and DICOM in with it, about 100 shared libraries whose loading took
// 130 ms of every run (bench: `graspga --version`, 0.25 s with it, 0.12 s without).
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace graspga::detail {

enum class ImageFormat { kPng, kTiff, kExr, kJpeg };

/// What a decode keeps. kNative: the file's own sample type and channel count (grey stays
/// one channel, 16-bit stays 16-bit, float stays float; a palette becomes 3 channels).
/// kColour8: 8-bit, 3 channels, blue-green-red (grey is repeated; alpha is dropped; 16-bit
/// keeps its high byte).
enum class ImageDecode { kNative, kColour8 };

/// Decodes `path` as `format`. Images over 2^28 pixels (or 65535 on a side) are refused
/// before any allocation. @throws Error(kBadInput) saying what is wrong (the caller names
/// the file).
cv::Mat decode_image(const std::string& path, ImageFormat format, ImageDecode mode);

/// A PNG of `image` (CV_8UC1, CV_8UC3 blue-green-red, CV_16UC1) in memory.
/// @throws Error(kOutput) on another type.
std::vector<unsigned char> encode_png(const cv::Mat& image);

}  // namespace graspga::detail
