#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include "graspga/perception/camera.hpp"
#include "graspga/core/atomic_file.hpp"
#include "graspga/core/error.hpp"
#include "graspga/perception/io.hpp"

namespace graspga {

void check_intrinsics(const CameraIntrinsics& K, const std::string& path) {
  const int w = K.width, h = K.height;
  if (!std::isfinite(K.fx) || !std::isfinite(K.fy) || !std::isfinite(K.cx) || !std::isfinite(K.cy))
    throw Error(ErrorKind::kBadInput, path + ": camera matrix has a value that is not finite");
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
}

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
  check_intrinsics(K, path);
  return K;
}

// --- OpenCV calibration files, read by the project -------------------------------------
// OpenCV's own FileStorage parser crashed on malformed files (a NUL byte; a file holding only
// "<?xml version=", both found by fuzzing) and allocated what a matrix header declared. The
// two formats OpenCV writes are read here instead: YAML through yaml-cpp, XML by a small
// strict parser of the subset FileStorage writes (elements, attributes, text, comments).

/// What a calibration file gives: the camera matrix's rows, cols and values, and the size.
struct OpenCvCalibration {
  std::vector<double> k;
  int width = 0, height = 0;
};

[[noreturn]] void bad(const std::string& path, const std::string& what) {
  throw Error(ErrorKind::kBadInput, path + ": " + what);
}

/// Whitespace- or comma-separated numbers (an XML element's text, an imageSize).
std::vector<double> numbers(const std::string& text, const std::string& path, const std::string& what) {
  std::vector<double> out;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (std::isspace(static_cast<unsigned char>(text[i])) || text[i] == ',')) ++i;
    if (i == text.size()) break;
    std::size_t j = i;
    while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j])) && text[j] != ',') ++j;
    const std::string tok = text.substr(i, j - i);
    char* end = nullptr;
    const double v = std::strtod(tok.c_str(), &end);
    if (end != tok.c_str() + tok.size()) bad(path, what + ": '" + tok.substr(0, 40) + "' is not a number");
    out.push_back(v);
    if (out.size() > 64) bad(path, what + ": more than 64 values");
    i = j;
  }
  return out;
}

int to_int(double v, const std::string& path, const std::string& what) {
  if (!(std::abs(v) <= 1e9) || v != std::floor(v))
    bad(path, what + ": expected an integer, found " + std::to_string(v));
  return static_cast<int>(v);
}

int integer(const std::string& text, const std::string& path, const std::string& what) {
  const std::vector<double> v = numbers(text, path, what);
  if (v.size() != 1) bad(path, what + ": expected one integer, found '" + text.substr(0, 40) + "'");
  return to_int(v[0], path, what);
}

/// The camera matrix entry of either format, checked: 3 x 3 with 9 values.
void check_matrix(int rows, int cols, const std::vector<double>& data, const std::string& path,
                  const std::string& key) {
  if (rows != 3 || cols != 3 || data.size() != 9)
    bad(path, "'" + key + "' must be an opencv-matrix with rows: 3, cols: 3 and 9 data values (found rows " +
                  std::to_string(rows) + ", cols " + std::to_string(cols) + ", " + std::to_string(data.size()) +
                  " values)");
}

OpenCvCalibration read_opencv_yaml(const std::string& path, const std::string& text) {
  // OpenCV writes the directive "%YAML:1.0", which yaml-cpp does not know: it is dropped.
  YAML::Node root;
  try {
    root = YAML::Load(text.substr(text.find('\n') == std::string::npos ? text.size() : text.find('\n') + 1));
  } catch (const YAML::Exception& e) {
    bad(path, std::string("malformed OpenCV YAML: ") + e.what());
  }
  if (!root.IsMap()) bad(path, "expected a YAML mapping (an OpenCV calibration file)");
  OpenCvCalibration c;
  try {
    for (const char* key : {"camera_matrix", "cameraMatrix", "K"}) {
      const YAML::Node m = root[key];
      if (!m) continue;
      if (!m.IsMap() || !m["rows"] || !m["cols"] || !m["data"] || !m["data"].IsSequence())
        bad(path, std::string("'") + key + "' must be an opencv-matrix with rows, cols and data");
      c.k = m["data"].as<std::vector<double>>();
      check_matrix(m["rows"].as<int>(), m["cols"].as<int>(), c.k, path, key);
      break;
    }
    if (c.k.empty()) bad(path, "expected a 3x3 'camera_matrix' (or 'cameraMatrix') entry");
    if (root["image_width"]) c.width = root["image_width"].as<int>();
    if (root["image_height"]) c.height = root["image_height"].as<int>();
    if (c.width == 0 && root["imageSize"]) {
      const auto size = root["imageSize"].as<std::vector<int>>();
      if (size.size() != 2) bad(path, "imageSize: expected [width, height]");
      c.width = size[0];
      c.height = size[1];
    }
  } catch (const YAML::Exception& e) {
    bad(path, std::string("malformed OpenCV calibration entry: ") + e.what());
  }
  return c;
}

/// The XML subset OpenCV's FileStorage writes: one root element; elements with attributes,
/// text and child elements; comments; the <?xml ...?> declaration.
struct XmlElement {
  std::string name, text;
  std::vector<XmlElement> children;
  const XmlElement* child(const std::string& n) const {
    for (const auto& c : children)
      if (c.name == n) return &c;
    return nullptr;
  }
};

class XmlReader {
 public:
  XmlReader(const std::string& text, const std::string& path) : s_(text), path_(path) {}

  XmlElement document() {
    skip_misc();
    if (s_.compare(i_, 5, "<?xml") == 0) {
      const auto end = s_.find("?>", i_);
      if (end == std::string::npos) fail("the <?xml declaration is not closed by ?>");
      i_ = end + 2;
    }
    skip_misc();
    XmlElement root = element(0);
    skip_misc();
    if (i_ != s_.size()) fail("text after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    bad(path_, "malformed OpenCV XML at byte " + std::to_string(i_) + ": " + what);
  }
  bool at_end() const { return i_ >= s_.size(); }
  void skip_space() {
    while (!at_end() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  void skip_misc() {  // whitespace and comments
    for (;;) {
      skip_space();
      if (s_.compare(i_, 4, "<!--") != 0) return;
      const auto end = s_.find("-->", i_ + 4);
      if (end == std::string::npos) fail("a comment is not closed by -->");
      i_ = end + 3;
    }
  }
  std::string name() {
    const std::size_t from = i_;
    while (!at_end() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_' || s_[i_] == '-' ||
                         s_[i_] == '.' || s_[i_] == ':'))
      ++i_;
    if (i_ == from) fail("expected a name");
    return s_.substr(from, i_ - from);
  }
  XmlElement element(int depth) {
    if (depth > 32) fail("elements nested deeper than 32");
    if (at_end() || s_[i_] != '<') fail("expected an element");
    ++i_;
    XmlElement e;
    e.name = name();
    for (;;) {  // attributes
      skip_space();
      if (at_end()) fail("the tag <" + e.name + " is not closed");
      if (s_[i_] == '/' || s_[i_] == '>') break;
      name();
      skip_space();
      if (at_end() || s_[i_] != '=') fail("expected = after an attribute name");
      ++i_;
      skip_space();
      if (at_end() || (s_[i_] != '"' && s_[i_] != '\'')) fail("expected a quoted attribute value");
      const auto end = s_.find(s_[i_], i_ + 1);
      if (end == std::string::npos) fail("an attribute value is not closed");
      i_ = end + 1;
    }
    if (s_[i_] == '/') {
      if (s_.compare(i_, 2, "/>") != 0) fail("expected />");
      i_ += 2;
      return e;
    }
    ++i_;  // '>'
    for (;;) {
      if (at_end()) fail("<" + e.name + "> is not closed");
      if (s_.compare(i_, 4, "<!--") == 0) {
        skip_misc();
      } else if (s_.compare(i_, 2, "</") == 0) {
        i_ += 2;
        if (name() != e.name) fail("</...> does not match <" + e.name + ">");
        skip_space();
        if (at_end() || s_[i_] != '>') fail("expected > closing </" + e.name);
        ++i_;
        return e;
      } else if (s_[i_] == '<') {
        if (e.children.size() > 1000) fail("more than 1000 elements in <" + e.name + ">");
        e.children.push_back(element(depth + 1));
      } else {
        e.text += s_[i_++];
      }
    }
  }

  const std::string& s_;
  const std::string& path_;
  std::size_t i_ = 0;
};

OpenCvCalibration read_opencv_xml(const std::string& path, const std::string& text) {
  const XmlElement root = XmlReader(text, path).document();
  if (root.name != "opencv_storage") bad(path, "expected the root element <opencv_storage>, found <" + root.name + ">");
  OpenCvCalibration c;
  for (const char* key : {"camera_matrix", "cameraMatrix", "K"}) {
    const XmlElement* m = root.child(key);
    if (!m) continue;
    const XmlElement *rows = m->child("rows"), *cols = m->child("cols"), *data = m->child("data");
    if (!rows || !cols || !data)
      bad(path, std::string("'") + key + "' must be an opencv-matrix with rows, cols and data");
    c.k = numbers(data->text, path, std::string(key) + " data");
    check_matrix(integer(rows->text, path, "rows"), integer(cols->text, path, "cols"), c.k, path, key);
    break;
  }
  if (c.k.empty()) bad(path, "expected a 3x3 'camera_matrix' (or 'cameraMatrix') entry");
  if (const XmlElement* w = root.child("image_width")) c.width = integer(w->text, path, "image_width");
  if (const XmlElement* h = root.child("image_height")) c.height = integer(h->text, path, "image_height");
  if (c.width == 0)
    if (const XmlElement* size = root.child("imageSize")) {
      const std::vector<double> v = numbers(size->text, path, "imageSize");
      if (v.size() != 2) bad(path, "imageSize: expected 'width height'");
      c.width = to_int(v[0], path, "imageSize");
      c.height = to_int(v[1], path, "imageSize");
    }
  return c;
}

CameraIntrinsics load_opencv(const std::string& path, const std::string& text) {
  const OpenCvCalibration c = text.rfind("<?xml", 0) == 0 ? read_opencv_xml(path, text) : read_opencv_yaml(path, text);
  return from_matrix(c.k, c.width, c.height, path);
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
  // A calibration file is a small text file: anything else is refused first.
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
    if (first.rfind("%YAML:", 0) == 0 || first.rfind("<?xml", 0) == 0) return load_opencv(path, text);
    return load_ros(path);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {  // a parser's own exception (yaml-cpp's, a conversion)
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
