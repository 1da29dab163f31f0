#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <opencv2/core.hpp>
#include <sstream>

#include "graspga/perception/camera.hpp"
#include "graspga/core/atomic_file.hpp"
#include "graspga/core/error.hpp"
#include "graspga/perception/io.hpp"

namespace graspga {
namespace {

CameraIntrinsics from_matrix(const std::vector<double>& k, int w, int h, const std::string& path) {
  if (k.size() != 9)
    throw Error(ErrorKind::kBadInput, path + ": camera matrix must have 9 entries, found " + std::to_string(k.size()));
  CameraIntrinsics K;
  K.fx = k[0];
  K.cx = k[2];
  K.fy = k[4];
  K.cy = k[5];
  K.width = w;
  K.height = h;
  for (double v : k)
    if (!std::isfinite(v)) throw Error(ErrorKind::kBadInput, path + ": camera matrix has a value that is not finite");
  constexpr int kMaxSide = 100'000;  // pixels: no depth camera comes near it
  if (w < 0 || h < 0 || w > kMaxSide || h > kMaxSide)
    throw Error(ErrorKind::kBadInput, path + ": image size " + std::to_string(w) + " x " + std::to_string(h) +
                                          " (expected width and height from 0 to 100000, 0 = not given)");
  constexpr double kMaxFocal = 1e7, kMaxCentre = 1e6;  // the --fx ... option bounds
  if (std::abs(K.fx) > kMaxFocal || std::abs(K.fy) > kMaxFocal || std::abs(K.cx) > kMaxCentre ||
      std::abs(K.cy) > kMaxCentre)
    throw Error(ErrorKind::kBadInput, path + ": camera matrix out of range (fx=" + std::to_string(K.fx) +
                                          ", fy=" + std::to_string(K.fy) + ", cx=" + std::to_string(K.cx) +
                                          ", cy=" + std::to_string(K.cy) +
                                          "; expected focal lengths up to 1e7 px and a principal point within 1e6 "
                                          "px)");
  if (!K.valid())
    throw Error(ErrorKind::kBadInput, path + ": camera matrix has non-positive focal lengths (fx=" +
                                          std::to_string(K.fx) + ", fy=" + std::to_string(K.fy) + ")");
  return K;
}

CameraIntrinsics load_opencv(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw Error(ErrorKind::kBadInput, path + ": malformed OpenCV calibration file: " + e.what());
  }
  if (!fs.isOpened()) throw Error(ErrorKind::kBadInput, path + ": cannot parse OpenCV calibration file");
  cv::Mat K;
  try {  // OpenCV asserts (throws) when a matrix's data has fewer values than rows x cols
    for (const char* key : {"camera_matrix", "cameraMatrix", "K"}) {
      const cv::FileNode node = fs[key];
      if (node.empty()) continue;
      // OpenCV allocates rows x cols before it reads the data: a malformed size asked for
      // 24 GB (fuzzing). Only a 3 x 3 matrix of 9 values reaches the reader.
      const cv::FileNode rows = node["rows"], cols = node["cols"], data = node["data"];
      if (!node.isMap() || !rows.isInt() || !cols.isInt() || static_cast<int>(rows) != 3 ||
          static_cast<int>(cols) != 3 || !data.isSeq() || data.size() != 9)
        throw Error(ErrorKind::kBadInput,
                    path + ": '" + key + "' must be an opencv-matrix with rows: 3, cols: 3 and 9 data values");
      node >> K;
      if (!K.empty()) break;
    }
  } catch (const cv::Exception&) {
    throw Error(ErrorKind::kBadInput, path +
                                          ": the camera matrix is malformed (its 'data' must hold rows x cols = 9 "
                                          "numbers)");
  }
  if (K.empty() || K.total() != 9)
    throw Error(ErrorKind::kBadInput, path + ": expected a 3x3 'camera_matrix' (or 'cameraMatrix') entry");
  K.convertTo(K, CV_64F);
  std::vector<double> k(K.begin<double>(), K.end<double>());
  int w = 0, h = 0;
  try {
    if (!fs["image_width"].empty()) fs["image_width"] >> w;
    if (!fs["image_height"].empty()) fs["image_height"] >> h;
    if (w == 0 && !fs["imageSize"].empty()) {
      std::vector<int> size;
      fs["imageSize"] >> size;
      if (size.size() == 2) {
        w = size[0];
        h = size[1];
      }
    }
  } catch (const cv::Exception&) {
    throw Error(ErrorKind::kBadInput, path + ": image_width, image_height or imageSize is not an integer");
  }
  return from_matrix(k, w, h, path);
}

CameraIntrinsics load_ros(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw Error(ErrorKind::kBadInput, path + ": malformed YAML: " + e.what());
  }
  if (!root.IsMap()) throw Error(ErrorKind::kBadInput, path + ": expected a YAML mapping (ROS camera_info)");
  try {
    std::vector<double> k;
    if (root["camera_matrix"] && root["camera_matrix"]["data"])
      k = root["camera_matrix"]["data"].as<std::vector<double>>();
    else if (root["K"])
      k = root["K"].as<std::vector<double>>();
    else if (root["k"])
      k = root["k"].as<std::vector<double>>();
    else
      throw Error(ErrorKind::kBadInput,
                  path + ": expected 'camera_matrix: {data: [...]}' (ROS camera_info) or 'K'/'k', found neither");
    int w = 0, h = 0;
    if (root["image_width"])
      w = root["image_width"].as<int>();
    else if (root["width"])
      w = root["width"].as<int>();
    if (root["image_height"])
      h = root["image_height"].as<int>();
    else if (root["height"])
      h = root["height"].as<int>();
    return from_matrix(k, w, h, path);
  } catch (const YAML::Exception& e) {
    throw Error(ErrorKind::kBadInput, path + ": malformed camera_info entry: " + e.what());
  }
}

}  // namespace

CameraIntrinsics load_intrinsics(const std::string& path) {
  check_readable_file(path, "intrinsics file");
  // A calibration file is a small text file. OpenCV's parser crashes on some binary content
  // (a NUL inside an XML file, found by fuzzing): anything else is refused first.
  constexpr std::uintmax_t kMaxBytes = 1 << 20;
  if (std::filesystem::file_size(path) > kMaxBytes)
    throw Error(ErrorKind::kBadInput, path + ": an intrinsics file of " +
                                          std::to_string(std::filesystem::file_size(path)) +
                                          " bytes (expected a text file under 1 MiB)");
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 && c != '\n' && c != '\r' && c != '\t')
      throw Error(ErrorKind::kBadInput, path + ": byte " + std::to_string(i) + " is a control character (" +
                                            std::to_string(c) + "): expected a YAML or XML text file");
  }
  const std::string first = text.substr(0, text.find('\n'));
  try {
    if (first.rfind("%YAML:", 0) == 0 || first.rfind("<?xml", 0) == 0) return load_opencv(path);
    return load_ros(path);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {  // OpenCV's parser throws std::length_error on some bytes (fuzzing)
    throw Error(ErrorKind::kBadInput, path + ": malformed intrinsics file (" + e.what() + ")");
  }
}

void save_camera_info_yaml(const std::string& path, const CameraIntrinsics& K, const std::string& camera_name) {
  std::ostringstream out;
  out.precision(10);
  out << "# ROS camera_info (rectified pinhole, no distortion)\n"
      << "image_width: " << K.width << "\nimage_height: " << K.height << "\ncamera_name: " << camera_name
      << "\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [" << K.fx << ", 0, " << K.cx << ", 0, " << K.fy << ", "
      << K.cy << ", 0, 0, 1]\ndistortion_model: plumb_bob\ndistortion_coefficients:\n  rows: 1\n  cols: 5\n"
      << "  data: [0, 0, 0, 0, 0]\nrectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"
      << "projection_matrix:\n  rows: 3\n  cols: 4\n  data: [" << K.fx << ", 0, " << K.cx << ", 0, 0, " << K.fy << ", "
      << K.cy << ", 0, 0, 0, 1, 0]\n";
  write_file_atomically(path, out.str());
}

Cloud depth_to_cloud(const DepthImage& depth, const CameraIntrinsics& K, const RgbImage* rgb) {
  if (!K.valid())
    throw Error(ErrorKind::kBadInput,
                "depth image given without valid intrinsics (use --intrinsics or --fx --fy --cx --cy)");
  if (K.width > 0 && K.height > 0 && (K.width != depth.width || K.height != depth.height))
    throw Error(ErrorKind::kBadInput, "depth image is " + std::to_string(depth.width) + "x" +
                                          std::to_string(depth.height) + " but the intrinsics are for " +
                                          std::to_string(K.width) + "x" + std::to_string(K.height));
  const bool colour = rgb && !rgb->empty();
  if (colour && (rgb->width != depth.width || rgb->height != depth.height))
    throw Error(ErrorKind::kBadInput, "colour image is " + std::to_string(rgb->width) + "x" +
                                          std::to_string(rgb->height) + " but the depth image is " +
                                          std::to_string(depth.width) + "x" + std::to_string(depth.height));
  Cloud c;
  c.width = depth.width;
  c.height = depth.height;
  c.points.resize(static_cast<std::size_t>(depth.width) * depth.height);
  if (colour) c.colors = rgb->pixels;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < depth.height; ++v)
    for (int u = 0; u < depth.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * depth.width + u;
      const float z = depth.depth_m[i];
      if (!(z > 0) || !std::isfinite(z)) {
        c.points[i] = Eigen::Vector3f(nan, nan, nan);
        continue;
      }
      c.points[i] =
          Eigen::Vector3f(static_cast<float>((u - K.cx) * z / K.fx), static_cast<float>((v - K.cy) * z / K.fy), z);
    }
  return c;
}

std::optional<Eigen::Vector2d> project(const CameraIntrinsics& K, const Eigen::Vector3f& p) {
  if (!(p.z() > 0)) return std::nullopt;
  return Eigen::Vector2d(K.fx * p.x() / p.z() + K.cx, K.fy * p.y() / p.z() + K.cy);
}

std::optional<CameraIntrinsics> estimate_intrinsics(const Cloud& c) {
  if (!c.organized()) return std::nullopt;
  // x/z = u/fx - cx/fx: a line in u, fitted by least squares (same for y/z in v).
  double su = 0, suu = 0, sx = 0, sux = 0, sv = 0, svv = 0, sy = 0, svy = 0;
  std::size_t n = 0;
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u) {
      const Eigen::Vector3f& p = c.points[static_cast<std::size_t>(v) * c.width + u];
      if (!is_finite(p) || p.z() <= 0) continue;
      const double a = p.x() / p.z(), b = p.y() / p.z();
      su += u;
      suu += double(u) * u;
      sx += a;
      sux += u * a;
      sv += v;
      svv += double(v) * v;
      sy += b;
      svy += v * b;
      ++n;
    }
  if (n < 10) return std::nullopt;
  const double N = static_cast<double>(n);
  const double slope_u = (N * sux - su * sx) / (N * suu - su * su);
  const double icpt_u = (sx - slope_u * su) / N;
  const double slope_v = (N * svy - sv * sy) / (N * svv - sv * sv);
  const double icpt_v = (sy - slope_v * sv) / N;
  CameraIntrinsics K;
  K.fx = 1.0 / slope_u;
  K.cx = -icpt_u * K.fx;
  K.fy = 1.0 / slope_v;
  K.cy = -icpt_v * K.fy;
  K.width = c.width;
  K.height = c.height;
  if (!K.valid()) return std::nullopt;
  return K;
}

}  // namespace graspga
