// Image input/output: the codec libraries (image_codecs.cpp) into OpenCV matrices (kept
// inside perception/).
#include <stdexcept>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "graspga/core/atomic_file.hpp"
#include "graspga/core/error.hpp"
#include "graspga/perception/io.hpp"
#include "image_codecs.hpp"
#include "image_write.hpp"

namespace graspga {
namespace {

std::string describe(const cv::Mat& m) {
  const int depth = m.depth();
  const char* d = depth == CV_8U    ? "8-bit unsigned"
                  : depth == CV_16U ? "16-bit unsigned"
                  : depth == CV_16S ? "16-bit signed"
                  : depth == CV_32F ? "32-bit float"
                  : depth == CV_64F ? "64-bit float"
                                    : "other";
  return std::to_string(m.cols) + "x" + std::to_string(m.rows) + ", " + d + ", " + std::to_string(m.channels()) +
         " channel(s)";
}

cv::Mat read_image(const std::string& path, detail::ImageDecode mode, const std::string& what) {
  check_readable_file(path, what);
  std::string ext = std::filesystem::path(path).extension().string();
  for (auto& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  // The decoder is picked by the file's first bytes, and they must match the extension
  // where there is one (a ".png" holding JPEG 2000 once reached OpenJPEG through OpenCV,
  // which ran for more than 10 s on a fuzzed file).
  std::ifstream in(path, std::ios::binary);
  unsigned char magic[8] = {0};
  in.read(reinterpret_cast<char*>(magic), 8);
  const bool png = std::memcmp(magic, "\x89PNG\r\n\x1a\n", 8) == 0;
  const bool tiff = std::memcmp(magic, "II*\0", 4) == 0 || std::memcmp(magic, "MM\0*", 4) == 0;
  const bool exr = std::memcmp(magic, "\x76\x2f\x31\x01", 4) == 0;
  const bool jpeg = magic[0] == 0xff && magic[1] == 0xd8;  // colour images may be JPEG
  const bool ok = ext == ".png"                       ? png
                  : (ext == ".tif" || ext == ".tiff") ? tiff
                  : ext == ".exr"                     ? exr
                  : (ext == ".jpg" || ext == ".jpeg") ? jpeg
                                                      : png || tiff || exr || jpeg;
  if (!ok)
    throw Error(ErrorKind::kBadInput, path + ": cannot decode " + what + ": its content is not a " +
                                          (ext.empty() ? std::string("PNG, TIFF, EXR or JPEG") : ext.substr(1)) +
                                          " image (the first bytes do not match)");
  const detail::ImageFormat format = png    ? detail::ImageFormat::kPng
                                     : tiff ? detail::ImageFormat::kTiff
                                     : exr  ? detail::ImageFormat::kExr
                                            : detail::ImageFormat::kJpeg;
  try {
    return detail::decode_image(path, format, mode);
  } catch (const Error& e) {
    throw Error(ErrorKind::kBadInput, path + ": cannot decode " + what + ": " + e.what());
  }
}

}  // namespace

namespace detail {

void write_image(const std::string& path, const cv::Mat& image, const std::string& what) {
  std::vector<unsigned char> bytes;
  try {
    bytes = encode_png(image);
  } catch (const Error& e) {
    throw Error(ErrorKind::kOutput, path + ": cannot encode the " + what + " (" + e.what() + ")");
  }
  write_file_atomically(path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace detail

DepthImage load_depth_image(const std::string& path, double units_per_m) {
  if (!(units_per_m > 0))
    throw Error(ErrorKind::kUsage, "--depth-scale must be > 0 (units per metre), got " + std::to_string(units_per_m));
  cv::Mat m = read_image(path, detail::ImageDecode::kNative, "depth image");
  if (m.channels() != 1)
    throw Error(ErrorKind::kBadInput,
                path + ": expected a single-channel depth image (16-bit unsigned or 32-bit float), found " +
                    describe(m) + " (a colour image? pass it with --rgb)");
  DepthImage out;
  out.width = m.cols;
  out.height = m.rows;
  out.depth_m.resize(static_cast<std::size_t>(m.cols) * m.rows);
  if (m.depth() == CV_16U) {
    const float scale = static_cast<float>(1.0 / units_per_m);
    for (int v = 0; v < m.rows; ++v)
      for (int u = 0; u < m.cols; ++u)
        out.depth_m[static_cast<std::size_t>(v) * m.cols + u] = m.at<std::uint16_t>(v, u) * scale;
  } else if (m.depth() == CV_32F) {
    for (int v = 0; v < m.rows; ++v)
      for (int u = 0; u < m.cols; ++u) {
        const float z = m.at<float>(v, u);
        out.depth_m[static_cast<std::size_t>(v) * m.cols + u] = std::isfinite(z) && z > 0 ? z : 0.f;
      }
  } else {
    throw Error(ErrorKind::kBadInput,
                path + ": expected a 16-bit unsigned or 32-bit float depth image, found " + describe(m) +
                    (m.depth() == CV_8U ? " (8-bit images cannot hold depth: is this the colour image?)" : ""));
  }
  return out;
}

RgbImage load_rgb_image(const std::string& path) {
  cv::Mat m = read_image(path, detail::ImageDecode::kColour8, "colour image");
  if (m.depth() != CV_8U) m.convertTo(m, CV_8U, m.depth() == CV_16U ? 1.0 / 257.0 : 1.0);
  RgbImage out;
  out.width = m.cols;
  out.height = m.rows;
  out.pixels.resize(static_cast<std::size_t>(m.cols) * m.rows);
  for (int v = 0; v < m.rows; ++v)
    for (int u = 0; u < m.cols; ++u) {
      const cv::Vec3b bgr = m.at<cv::Vec3b>(v, u);
      out.pixels[static_cast<std::size_t>(v) * m.cols + u] = {bgr[2], bgr[1], bgr[0]};
    }
  return out;
}

void save_depth_png_mm(const std::string& path, const DepthImage& depth) {
  cv::Mat m(depth.height, depth.width, CV_16UC1);
  for (int v = 0; v < depth.height; ++v)
    for (int u = 0; u < depth.width; ++u) {
      const float z = depth.at(u, v);
      const double mm = std::isfinite(z) && z > 0 ? std::round(z * 1000.0) : 0.0;
      m.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::min(mm, 65535.0));
    }
  detail::write_image(path, m, "image");
}

void save_rgb_png(const std::string& path, const RgbImage& image) {
  cv::Mat m(image.height, image.width, CV_8UC3);
  for (int v = 0; v < image.height; ++v)
    for (int u = 0; u < image.width; ++u) {
      const Rgb8& c = image.pixels[static_cast<std::size_t>(v) * image.width + u];
      m.at<cv::Vec3b>(v, u) = cv::Vec3b(c[2], c[1], c[0]);
    }
  detail::write_image(path, m, "image");
}

void save_label_png(const std::string& path, int width, int height, const std::vector<std::uint16_t>& labels) {
  if (labels.size() != static_cast<std::size_t>(width) * height)
    throw std::invalid_argument("save_label_png: expected " + std::to_string(width * height) + " labels, got " +
                                std::to_string(labels.size()));
  cv::Mat m(height, width, CV_16UC1);
  std::memcpy(m.data, labels.data(), labels.size() * sizeof(std::uint16_t));
  detail::write_image(path, m, "image");
}

}  // namespace graspga
