#pragma once
/// @file
/// Readers and writers for clouds and images, dispatched by file extension. Every reader
/// checks the file before any third-party parser sees it (PCL's PCD loader crashes on a
/// 0-byte file) and throws Error(kBadInput) with the file, what was expected and what was
/// found.
#include <cstdint>
#include <string>
#include <vector>

#include "graspga/core/cloud.hpp"
#include "graspga/core/image.hpp"

namespace graspga {

/// kMesh: an object model (.obj, .stl, or a .ply with faces), planned on directly.
enum class InputKind { kPcd, kPly, kDepthImage, kMesh };

/// By extension: .pcd, .ply (a cloud, or a mesh when its header has faces), .obj or .stl,
/// or an image (.png .tif .tiff .exr). @throws Error(kBadInput).
InputKind input_kind(const std::string& path);

/// Loads a PCD (ascii, binary, binary_compressed) or PLY cloud. Keeps the organization,
/// NaN points, colours (`rgb`/`rgba`) and normals (`normal_x..z`) when present.
Cloud load_cloud(const std::string& path);

/// Loads a depth image. 16-bit unsigned (PNG/TIFF) is divided by `units_per_m` (1000: the
/// millimetre convention of OpenNI/RealSense; 5000 for TUM RGB-D). 32-bit float (TIFF/EXR)
/// is in metres and `units_per_m` is ignored. 0 means invalid. @throws Error(kBadInput) for
/// anything else (8-bit or colour images, unreadable files).
DepthImage load_depth_image(const std::string& path, double units_per_m = 1000.0);

/// Loads an 8-bit colour (or grey) image as RGB.
RgbImage load_rgb_image(const std::string& path);

/// Writers. They throw Error(kOutput) when the file cannot be written.
void save_depth_png_mm(const std::string& path, const DepthImage& depth);
void save_rgb_png(const std::string& path, const RgbImage& image);
void save_label_png(const std::string& path, int width, int height, const std::vector<std::uint16_t>& labels);
/// Binary-compressed PCD with x y z, plus rgb / normals when the cloud has them.
void save_cloud_pcd(const std::string& path, const Cloud& cloud);
/// Unorganized PCD with x y z and an extra `label` field (uint32), in the cloud's order.
void save_labeled_pcd(const std::string& path, const Cloud& cloud, const std::vector<std::uint16_t>& labels);

/// Checks that `path` exists, is a regular file, is readable and is not empty.
/// @throws Error(kBadInput) naming the problem.
void check_readable_file(const std::string& path, const std::string& what);

}  // namespace graspga
