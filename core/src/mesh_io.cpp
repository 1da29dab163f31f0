// Mesh readers for the formats users have their object models in: STL (binary and ASCII)
// and PLY (ASCII and binary, with a face element). Every count is checked against the file's
// size before anything is allocated, and every index against the vertex count.
#include <algorithm>
#include <array>
#include <map>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "graspga/core/error.hpp"
#include "graspga/core/mesh.hpp"

namespace graspga {

namespace {

std::string read_all(const std::string& path, const char* what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(ErrorKind::kBadInput, path + ": " + what + " not found");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorKind::kBadInput, path + ": cannot open the " + what);
  std::ostringstream s;
  s << in.rdbuf();
  std::string data = s.str();
  if (data.empty()) throw Error(ErrorKind::kBadInput, path + ": the " + what + " is empty (0 bytes)");
  return data;
}

void check_finite(const std::string& path, const Eigen::Vector3f& v) {
  if (!v.allFinite()) throw Error(ErrorKind::kBadInput, path + ": a vertex coordinate is not a finite number");
}

/// Welds the 3 x n vertices of a triangle soup by their exact coordinates.
TriangleMesh weld(const std::vector<Eigen::Vector3f>& soup) {
  TriangleMesh m;
  std::map<std::array<float, 3>, int> index;
  std::array<int, 3> tri{};
  for (std::size_t i = 0; i < soup.size(); ++i) {
    const std::array<float, 3> key{soup[i].x(), soup[i].y(), soup[i].z()};
    auto [it, inserted] = index.emplace(key, static_cast<int>(m.vertices.size()));
    if (inserted) m.vertices.push_back(soup[i]);
    tri[i % 3] = it->second;
    if (i % 3 == 2 && tri[0] != tri[1] && tri[1] != tri[2] && tri[0] != tri[2]) m.triangles.push_back(tri);
  }
  return m;
}

TriangleMesh load_stl(const std::string& path) {
  const std::string data = read_all(path, "STL file");
  // Binary: 80-byte header, uint32 count, 50 bytes a triangle. ASCII files also start with
  // "solid", and some binary ones do too: the size decides.
  if (data.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, data.data() + 80, 4);
    if (84 + 50ull * n == data.size()) {
      std::vector<Eigen::Vector3f> soup;
      soup.reserve(3ull * n);
      for (std::uint32_t t = 0; t < n; ++t)
        for (int k = 0; k < 3; ++k) {
          float xyz[3];
          std::memcpy(xyz, data.data() + 84 + 50ull * t + 12 + 12 * k, 12);
          soup.emplace_back(xyz[0], xyz[1], xyz[2]);
          check_finite(path, soup.back());
        }
      TriangleMesh m = weld(soup);
      if (m.triangles.empty()) throw Error(ErrorKind::kBadInput, path + ": binary STL with no usable triangle");
      return m;
    }
  }
  if (data.compare(0, 5, "solid") != 0)
    throw Error(ErrorKind::kBadInput, path +
                                          ": not an STL file (neither 'solid' ASCII nor a binary STL whose size is " +
                                          "84 + 50 x its triangle count; " + std::to_string(data.size()) + " bytes)");
  std::istringstream in(data);
  std::string word;
  std::vector<Eigen::Vector3f> soup;
  while (in >> word) {
    if (word != "vertex") continue;
    Eigen::Vector3f v;
    if (!(in >> v.x() >> v.y() >> v.z()))
      throw Error(ErrorKind::kBadInput, path + ": ASCII STL: 'vertex' not followed by three numbers");
    check_finite(path, v);
    soup.push_back(v);
  }
  if (soup.size() % 3 != 0)
    throw Error(ErrorKind::kBadInput,
                path + ": ASCII STL: " + std::to_string(soup.size()) + " vertices, not a multiple of 3 (truncated?)");
  TriangleMesh m = weld(soup);
  if (m.triangles.empty()) throw Error(ErrorKind::kBadInput, path + ": ASCII STL with no usable triangle");
  return m;
}

/// PLY scalar types and their sizes.
int ply_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

struct PlyProperty {
  std::string name, type, count_type;  ///< count_type non-empty for a list
};
struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> props;
};

class PlyCursor {
 public:
  PlyCursor(const std::string& path, const std::string& data, std::size_t pos, bool ascii, bool big_endian)
      : path_(path), data_(data), pos_(pos), ascii_(ascii), big_(big_endian) {
    if (ascii_) text_.str(data_.substr(pos_));
  }
  double read(const std::string& type) {
    if (ascii_) {
      double v;
      if (!(text_ >> v)) throw Error(ErrorKind::kBadInput, path_ + ": PLY body ends early or holds a non-number");
      return v;
    }
    const int n = ply_size(type);
    if (pos_ + static_cast<std::size_t>(n) > data_.size())
      throw Error(ErrorKind::kBadInput, path_ + ": PLY body is truncated");
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    if (big_) std::reverse(b, b + n);
    auto as = [&](auto x) {
      std::memcpy(&x, b, sizeof x);
      return static_cast<double>(x);
    };
    if (type == "char" || type == "int8") return as(std::int8_t{});
    if (type == "uchar" || type == "uint8") return as(std::uint8_t{});
    if (type == "short" || type == "int16") return as(std::int16_t{});
    if (type == "ushort" || type == "uint16") return as(std::uint16_t{});
    if (type == "int" || type == "int32") return as(std::int32_t{});
    if (type == "uint" || type == "uint32") return as(std::uint32_t{});
    if (type == "float" || type == "float32") return as(float{});
    return as(double{});
  }

 private:
  const std::string& path_;
  const std::string& data_;
  std::size_t pos_;
  bool ascii_, big_;
  std::istringstream text_;
};

}  // namespace

bool ply_has_faces(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  for (int k = 0; k < 200 && std::getline(in, line); ++k) {
    std::istringstream ss(line);
    std::string a, b;
    std::uint64_t n = 0;
    if (ss >> a >> b >> n && a == "element" && b == "face") return n > 0;
    if (line.rfind("end_header", 0) == 0) break;
  }
  return false;
}

namespace {

/// A PLY file's vertices (with colours and normals when every vertex has them) and faces.
struct PlyData {
  TriangleMesh mesh;
  std::vector<Rgb8> colors;
  std::vector<Eigen::Vector3f> normals;
};

PlyData read_ply(const std::string& path) {
  const std::string data = read_all(path, "PLY file");
  const std::size_t end = data.find("end_header");
  if (data.compare(0, 3, "ply") != 0 || end == std::string::npos || end > 65536)
    throw Error(ErrorKind::kBadInput, path + ": not a PLY file (expected 'ply' and an 'end_header' line)");
  std::size_t body = data.find('\n', end);
  if (body == std::string::npos) throw Error(ErrorKind::kBadInput, path + ": PLY header without a body");
  ++body;
  std::istringstream header(data.substr(0, end));
  std::string line, format;
  std::vector<PlyElement> elements;
  while (std::getline(header, line)) {
    std::istringstream ss(line);
    std::string w;
    ss >> w;
    if (w == "format") {
      ss >> format;
    } else if (w == "element") {
      PlyElement e;
      if (!(ss >> e.name >> e.count)) throw Error(ErrorKind::kBadInput, path + ": PLY header: bad 'element' line");
      elements.push_back(e);
    } else if (w == "property") {
      if (elements.empty()) throw Error(ErrorKind::kBadInput, path + ": PLY header: a property before any element");
      PlyProperty p;
      ss >> p.type;
      if (p.type == "list") ss >> p.count_type >> p.type;
      ss >> p.name;
      if (!ply_size(p.type) || (!p.count_type.empty() && !ply_size(p.count_type)))
        throw Error(ErrorKind::kBadInput, path + ": PLY header: unknown property type in '" + line + "'");
      elements.back().props.push_back(p);
    }
  }
  const bool ascii = format == "ascii";
  if (!ascii && format != "binary_little_endian" && format != "binary_big_endian")
    throw Error(ErrorKind::kBadInput, path + ": PLY format '" + format + "' (expected ascii or binary)");
  // Every element needs at least a byte (binary) or two characters (ASCII) per item: a count
  // beyond that is a lie, refused before anything is allocated.
  const std::uint64_t room = data.size() - body;
  for (const auto& e : elements)
    if (e.count > room)
      throw Error(ErrorKind::kBadInput, path + ": PLY element '" + e.name + "' claims " + std::to_string(e.count) +
                                            " items in a " + std::to_string(room) + "-byte body");
  PlyCursor cur(path, data, body, ascii, format == "binary_big_endian");
  PlyData out;
  TriangleMesh& m = out.mesh;
  for (const auto& e : elements) {
    int ix = -1, iy = -1, iz = -1, ir = -1, ig = -1, ib = -1, inx = -1, iny = -1, inz = -1;
    for (std::size_t k = 0; k < e.props.size(); ++k) {
      const std::string& n = e.props[k].name;
      const int kk = static_cast<int>(k);
      if (n == "x") ix = kk;
      if (n == "y") iy = kk;
      if (n == "z") iz = kk;
      if (n == "red" || n == "r") ir = kk;
      if (n == "green" || n == "g") ig = kk;
      if (n == "blue" || n == "b") ib = kk;
      if (n == "nx" || n == "normal_x") inx = kk;
      if (n == "ny" || n == "normal_y") iny = kk;
      if (n == "nz" || n == "normal_z") inz = kk;
    }
    const bool colors = e.name == "vertex" && ir >= 0 && ig >= 0 && ib >= 0;
    const bool normals = e.name == "vertex" && inx >= 0 && iny >= 0 && inz >= 0;
    if (e.name == "vertex" && (ix < 0 || iy < 0 || iz < 0))
      throw Error(ErrorKind::kBadInput, path + ": PLY vertex element without x, y and z");
    for (std::uint64_t i = 0; i < e.count; ++i) {
      Eigen::Vector3f v(0, 0, 0), nv(0, 0, 0);
      double rgb[3] = {0, 0, 0};
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const PlyProperty& p = e.props[k];
        if (p.count_type.empty()) {
          const double x = cur.read(p.type);
          const int kk = static_cast<int>(k);
          if (kk == ix) v.x() = static_cast<float>(x);
          if (kk == iy) v.y() = static_cast<float>(x);
          if (kk == iz) v.z() = static_cast<float>(x);
          if (kk == inx) nv.x() = static_cast<float>(x);
          if (kk == iny) nv.y() = static_cast<float>(x);
          if (kk == inz) nv.z() = static_cast<float>(x);
          if (kk == ir) rgb[0] = x;
          if (kk == ig) rgb[1] = x;
          if (kk == ib) rgb[2] = x;
          continue;
        }
        const double n = cur.read(p.count_type);
        if (!(n >= 0 && n <= 1000))
          throw Error(ErrorKind::kBadInput,
                      path + ": PLY list of " + std::to_string(n) + " items (expected 0 to 1000)");
        std::vector<int> idx;
        for (int j = 0; j < static_cast<int>(n); ++j) {
          const double v = cur.read(p.type);  // a float or huge value: no int to cast it to
          if (!(v >= -1e9 && v <= 1e9 && v == std::floor(v)))
            throw Error(ErrorKind::kBadInput,
                        path + ": PLY list entry " + std::to_string(v) + " of '" + p.name + "' is not an index");
          idx.push_back(static_cast<int>(v));
        }
        if (e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index")) {
          for (int j : idx)
            if (j < 0 || j >= static_cast<int>(m.vertices.size()))
              throw Error(ErrorKind::kBadInput, path + ": PLY face index " + std::to_string(j) + " out of range (" +
                                                    std::to_string(m.vertices.size()) + " vertices)");
          for (std::size_t j = 2; j < idx.size(); ++j) m.triangles.push_back({idx[0], idx[j - 1], idx[j]});
        }
      }
      if (e.name == "vertex") {
        m.vertices.push_back(v);  // NaN points are kept: a cloud may hold them
        if (colors) {
          const bool unit = ply_size(e.props[static_cast<std::size_t>(ir)].type) >= 4;  // float colours in [0, 1]
          Rgb8 c;
          for (int a = 0; a < 3; ++a)
            c[static_cast<std::size_t>(a)] = static_cast<std::uint8_t>(  // NaN: 0 (casting it is UB)
                std::isnan(rgb[a]) ? 0.0 : std::clamp(unit ? 255.0 * rgb[a] : rgb[a], 0.0, 255.0));
          out.colors.push_back(c);
        }
        if (normals) out.normals.push_back(nv);
      }
    }
  }
  return out;
}

}  // namespace

Cloud load_ply_cloud(const std::string& path) {
  PlyData d = read_ply(path);
  Cloud c;
  c.points = std::move(d.mesh.vertices);
  c.width = static_cast<int>(c.points.size());
  c.height = 1;
  if (d.colors.size() == c.points.size()) c.colors = std::move(d.colors);
  if (d.normals.size() == c.points.size()) c.normals = std::move(d.normals);
  return c;
}

TriangleMesh load_ply_mesh(const std::string& path) {
  PlyData d = read_ply(path);
  TriangleMesh& m = d.mesh;
  for (const auto& v : m.vertices) check_finite(path, v);
  if (m.triangles.empty()) throw Error(ErrorKind::kBadInput, path + ": PLY file with no faces");
  return m;
}

TriangleMesh load_mesh(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".stl") return load_stl(path);
  if (ext == ".ply") return load_ply_mesh(path);
  if (ext == ".obj") {
    read_all(path, "OBJ file");  // exists, is a file, is not empty
    return load_obj(path);
  }
  throw Error(ErrorKind::kBadInput, path + ": unknown mesh type '" + ext + "' (expected .obj, .ply or .stl)");
}

}  // namespace graspga
