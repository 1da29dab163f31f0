// PCD input/output (PLY goes through core/src/mesh_io.cpp): read by the project's checked
// reader (pcd_header.cpp) into a PCLPointCloud2, written by the project with liblzf, so that
// graspga does not link PCL's io library (and the 30 libraries it loads: OpenNI, libusb,
// VTK's IO; 30 ms of every start).
#include <stdexcept>
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <fstream>
#include <limits>
#include <sstream>

#include "graspga/core/atomic_file.hpp"
#include "graspga/core/error.hpp"
#include "graspga/core/mesh.hpp"
#include "graspga/perception/io.hpp"
#include "graspga/perception/pcd_header.hpp"

#include <liblzf/lzf.h>

namespace graspga {
namespace {

std::string read_head(const std::string& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::string head(n, '\0');
  in.read(&head[0], static_cast<std::streamsize>(n));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head;
}

const pcl::PCLPointField* find_field(const pcl::PCLPointCloud2& blob, const char* name) {
  for (const auto& f : blob.fields)
    if (f.name == name) return &f;
  return nullptr;
}

double read_scalar(const std::uint8_t* p, std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::FLOAT32: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case pcl::PCLPointField::FLOAT64: {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
    case pcl::PCLPointField::INT8:
      return static_cast<double>(*reinterpret_cast<const std::int8_t*>(p));
    case pcl::PCLPointField::UINT8:
      return static_cast<double>(*p);
    case pcl::PCLPointField::INT16: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case pcl::PCLPointField::UINT16: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case pcl::PCLPointField::INT32: {
      std::int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case pcl::PCLPointField::UINT32: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

/// PCL's datatype of a PCD field; 0 (read as NaN) for 8-byte integers, which PCL 1.13 lacks.
std::uint8_t pcd_datatype(const PcdField& f) {
  switch (f.type == 'F' ? 10 * f.size : (f.type == 'I' ? 100 : 200) + f.size) {
    case 40:
      return pcl::PCLPointField::FLOAT32;
    case 80:
      return pcl::PCLPointField::FLOAT64;
    case 101:
      return pcl::PCLPointField::INT8;
    case 102:
      return pcl::PCLPointField::INT16;
    case 104:
      return pcl::PCLPointField::INT32;
    case 201:
      return pcl::PCLPointField::UINT8;
    case 202:
      return pcl::PCLPointField::UINT16;
    case 204:
      return pcl::PCLPointField::UINT32;
    default:
      return 0;
  }
}

Cloud blob_to_cloud(const pcl::PCLPointCloud2& blob, const std::string& path) {
  const auto* fx = find_field(blob, "x");
  const auto* fy = find_field(blob, "y");
  const auto* fz = find_field(blob, "z");
  if (!fx || !fy || !fz)
    throw Error(ErrorKind::kBadInput, path + ": expected fields x, y, z; the file has none or only some");
  const std::size_t n = static_cast<std::size_t>(blob.width) * blob.height;
  if (blob.data.size() < n * blob.point_step)
    throw Error(ErrorKind::kBadInput, path + ": truncated: header declares " + std::to_string(n) +
                                          " points, data holds " +
                                          std::to_string(blob.point_step ? blob.data.size() / blob.point_step : 0));
  Cloud cloud;
  cloud.width = static_cast<int>(blob.width);
  cloud.height = static_cast<int>(blob.height);
  if (cloud.height <= 1) {
    cloud.height = 1;
    cloud.width = static_cast<int>(n);
  }
  cloud.points.resize(n);
  const auto* nx = find_field(blob, "normal_x");
  const auto* ny = find_field(blob, "normal_y");
  const auto* nz = find_field(blob, "normal_z");
  const bool normals = nx && ny && nz;
  const auto* frgb = find_field(blob, "rgb");
  if (!frgb) frgb = find_field(blob, "rgba");
  // A 4-byte rgb field (float or integer typed) packs 0x00RRGGBB; anything else is ignored.
  const bool colors =
      frgb && (frgb->datatype == pcl::PCLPointField::FLOAT32 || frgb->datatype == pcl::PCLPointField::UINT32 ||
               frgb->datatype == pcl::PCLPointField::INT32);
  if (normals) cloud.normals.resize(n);
  if (colors) cloud.colors.resize(n);
  bool any_color = false;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* base = blob.data.data() + i * blob.point_step;
    cloud.points[i] = Eigen::Vector3f(static_cast<float>(read_scalar(base + fx->offset, fx->datatype)),
                                      static_cast<float>(read_scalar(base + fy->offset, fy->datatype)),
                                      static_cast<float>(read_scalar(base + fz->offset, fz->datatype)));
    if (normals)
      cloud.normals[i] = Eigen::Vector3f(static_cast<float>(read_scalar(base + nx->offset, nx->datatype)),
                                         static_cast<float>(read_scalar(base + ny->offset, ny->datatype)),
                                         static_cast<float>(read_scalar(base + nz->offset, nz->datatype)));
    if (colors) {
      std::uint32_t packed;
      std::memcpy(&packed, base + frgb->offset, 4);
      cloud.colors[i] = {static_cast<std::uint8_t>((packed >> 16) & 0xff),
                         static_cast<std::uint8_t>((packed >> 8) & 0xff), static_cast<std::uint8_t>(packed & 0xff)};
      any_color = any_color || (packed & 0xffffff) != 0;
    }
  }
  if (colors && !any_color) cloud.colors.clear();  // an all-zero rgb field carries no colour
  return cloud;
}

// PCL prints its own diagnostics to stderr; the project reports one line of its own instead.
struct QuietPcl {
  pcl::console::VERBOSITY_LEVEL old = pcl::console::getVerbosityLevel();
  QuietPcl() { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }
  ~QuietPcl() { pcl::console::setVerbosityLevel(old); }
};

/// One column of a PCD file: its name, TYPE and the 4 bytes of point i.
struct PcdColumn {
  const char* name;
  char type;  ///< F float, U unsigned
  std::function<void(std::size_t, char*)> value;
};

/// A PCD file as PCL's binary_compressed writer lays it out (PCL 1.13, pcd_io.cpp; the PCD
/// format, pointclouds.org): the header, "DATA binary_compressed", the compressed and the
/// raw size (little-endian 32-bit), then the columns one after the other (every point's x,
/// then every y, ...) compressed with LZF, liblzf's compressor (Marc Lehmann's format, the
/// one PCL and Open3D read). An empty cloud is a header with "DATA ascii" and no points.
void write_pcd(const std::string& path, const Cloud& c, const std::vector<PcdColumn>& columns) {
  const std::size_t n = c.size();
  std::ostringstream head;
  head << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
  for (const auto& col : columns) head << ' ' << col.name;
  head << "\nSIZE";
  for (std::size_t k = 0; k < columns.size(); ++k) head << " 4";
  head << "\nTYPE";
  for (const auto& col : columns) head << ' ' << col.type;
  head << "\nCOUNT";
  for (std::size_t k = 0; k < columns.size(); ++k) head << " 1";
  head << "\nWIDTH " << (c.organized() ? c.width : n) << "\nHEIGHT " << (c.organized() ? c.height : 1)
       << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\n";
  if (n == 0) {
    write_file_atomically(path, head.str() + "DATA ascii\n");
    return;
  }
  const std::size_t raw_size = 4 * n * columns.size();
  if (raw_size > std::numeric_limits<std::uint32_t>::max())
    throw Error(ErrorKind::kOutput, path + ": cannot encode the PCD file (" + std::to_string(n) +
                                        " points: more than a binary_compressed block holds)");
  std::vector<char> raw(raw_size);
  char* at = raw.data();
  for (const auto& col : columns)
    for (std::size_t i = 0; i < n; ++i, at += 4) col.value(i, at);
  // LZF output can exceed its input by a little (incompressible data): room for that.
  std::vector<char> packed(raw_size + raw_size / 16 + 64);
  const unsigned packed_size =
      lzf_compress(raw.data(), static_cast<unsigned>(raw_size), packed.data(), static_cast<unsigned>(packed.size()));
  if (packed_size == 0) throw Error(ErrorKind::kOutput, path + ": cannot encode the PCD file (LZF failed)");
  std::string bytes = head.str() + "DATA binary_compressed\n";
  const std::uint32_t sizes[2] = {static_cast<std::uint32_t>(packed_size), static_cast<std::uint32_t>(raw_size)};
  bytes.append(reinterpret_cast<const char*>(sizes), sizeof(sizes));
  bytes.append(packed.data(), packed_size);
  write_file_atomically(path, bytes);
}

std::vector<PcdColumn> xyz_columns(const Cloud& c) {
  std::vector<PcdColumn> cols;
  for (int a = 0; a < 3; ++a)
    cols.push_back({a == 0   ? "x"
                    : a == 1 ? "y"
                             : "z",
                    'F', [&c, a](std::size_t i, char* out) { std::memcpy(out, &c.points[i][a], 4); }});
  return cols;
}

/// PCL's packed colour: bytes b, g, r, a (a = 255) of a little-endian 32-bit word.
PcdColumn colour_column(const Cloud& c, const char* name, char type) {
  return {name, type, [&c](std::size_t i, char* out) {
            const Rgb8& rgb = c.colors[i];
            const char bgra[4] = {static_cast<char>(rgb[2]), static_cast<char>(rgb[1]), static_cast<char>(rgb[0]),
                                  static_cast<char>(255)};
            std::memcpy(out, bgra, 4);
          }};
}

void add_normal_columns(std::vector<PcdColumn>& cols, const Cloud& c) {
  for (int a = 0; a < 3; ++a)
    cols.push_back({a == 0   ? "normal_x"
                    : a == 1 ? "normal_y"
                             : "normal_z",
                    'F', [&c, a](std::size_t i, char* out) { std::memcpy(out, &c.normals[i][a], 4); }});
  cols.push_back({"curvature", 'F', [](std::size_t, char* out) { std::memset(out, 0, 4); }});
}

}  // namespace

Cloud load_cloud(const std::string& path) {
  check_readable_file(path, "point cloud");
  const InputKind kind = input_kind(path);
  pcl::PCLPointCloud2 blob;
  QuietPcl quiet;
  if (kind == InputKind::kPcd) {
    // Read by the project, not PCL's reader (pcd_header.hpp says why).
    const PcdHeader header = check_pcd_header(path);
    if (header.points == 0) {
      Cloud empty;  // reported downstream as an empty cloud
      return empty;
    }
    blob.width = static_cast<std::uint32_t>(header.width);
    blob.height = static_cast<std::uint32_t>(header.height);
    blob.point_step = static_cast<std::uint32_t>(header.point_step);
    std::uint32_t offset = 0;
    for (const auto& f : header.fields) {
      pcl::PCLPointField pf;
      pf.name = f.name;
      pf.offset = offset;
      pf.count = static_cast<std::uint32_t>(f.count);
      pf.datatype = pcd_datatype(f);
      blob.fields.push_back(pf);
      offset += static_cast<std::uint32_t>(f.size * f.count);
    }
    blob.data = read_pcd_data(path, header);
  } else if (kind == InputKind::kPly || (kind == InputKind::kMesh && read_head(path, 3) == "ply")) {
    // The project's own checked reader: PCL's aborts on an assertion in its colour callback
    // for some malformed files (issue 18).
    return load_ply_cloud(path);
  } else {
    throw Error(ErrorKind::kBadInput,
                path + ": expected a .pcd or .ply cloud, found an image (use it as a depth image)");
  }
  return blob_to_cloud(blob, path);
}

void save_cloud_pcd(const std::string& path, const Cloud& c) {
  // The point types PCL would write (PointXYZRGBNormal, PointXYZRGBA, PointNormal, PointXYZ):
  // their fields in their order.
  std::vector<PcdColumn> cols = xyz_columns(c);
  if (c.has_colors() && c.has_normals()) {
    cols.push_back(colour_column(c, "rgb", 'F'));
    add_normal_columns(cols, c);
  } else if (c.has_colors()) {
    cols.push_back(colour_column(c, "rgba", 'U'));
  } else if (c.has_normals()) {
    add_normal_columns(cols, c);
  }
  write_pcd(path, c, cols);
}

void save_labeled_pcd(const std::string& path, const Cloud& c, const std::vector<std::uint16_t>& labels) {
  if (labels.size() != c.size())
    throw std::invalid_argument("save_labeled_pcd: expected " + std::to_string(c.size()) + " labels, got " +
                                std::to_string(labels.size()));
  std::vector<PcdColumn> cols = xyz_columns(c);  // PointXYZL
  cols.push_back({"label", 'U', [&labels](std::size_t i, char* out) {
                    const std::uint32_t v = labels[i];
                    std::memcpy(out, &v, 4);
                  }});
  write_pcd(path, c, cols);
}

}  // namespace graspga
