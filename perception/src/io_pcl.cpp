// PCD input/output (PLY goes through core/src/mesh_io.cpp). The only translation unit that
// includes PCL's io headers.
#include <stdexcept>
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "graspga/core/atomic_file.hpp"
#include "graspga/core/error.hpp"
#include "graspga/core/mesh.hpp"
#include "graspga/perception/io.hpp"
#include "graspga/perception/pcd_header.hpp"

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

template <typename PointT>
void fill_xyz(pcl::PointCloud<PointT>& out, const Cloud& c) {
  out.resize(c.size());
  out.is_dense = c.count_finite() == c.size();
  for (std::size_t i = 0; i < c.size(); ++i) {
    out[i].x = c.points[i].x();
    out[i].y = c.points[i].y();
    out[i].z = c.points[i].z();
  }
  // resize() made it unorganized; restore the grid.
  out.width = static_cast<std::uint32_t>(c.organized() ? c.width : c.size());
  out.height = static_cast<std::uint32_t>(c.organized() ? c.height : 1);
}

template <typename PointT>
void fill_rgb(pcl::PointCloud<PointT>& out, const Cloud& c) {
  for (std::size_t i = 0; i < c.size(); ++i) {
    out[i].r = c.colors[i][0];
    out[i].g = c.colors[i][1];
    out[i].b = c.colors[i][2];
    out[i].a = 255;
  }
}

template <typename PointT>
void fill_normals(pcl::PointCloud<PointT>& out, const Cloud& c) {
  for (std::size_t i = 0; i < c.size(); ++i) {
    out[i].normal_x = c.normals[i].x();
    out[i].normal_y = c.normals[i].y();
    out[i].normal_z = c.normals[i].z();
  }
}

template <typename PointT>
void write_pcd(const std::string& path, const pcl::PointCloud<PointT>& cloud) {
  QuietPcl quiet;
  // Encoded in memory and written through write_file_atomically (every write checked: a
  // full disk is an error, not a truncated file). PCL's compressed writer refuses an empty
  // cloud: an empty cloud is an ASCII header with no points.
  pcl::PCLPointCloud2 blob;
  pcl::toPCLPointCloud2(cloud, blob);
  pcl::PCDWriter writer;
  std::ostringstream bytes;
  int rc = 0;
  try {
    if (cloud.empty())
      bytes << writer.generateHeaderASCII(blob, cloud.sensor_origin_, cloud.sensor_orientation_) << "DATA ascii\n";
    else
      rc = writer.writeBinaryCompressed(bytes, blob, cloud.sensor_origin_, cloud.sensor_orientation_);
  } catch (const std::exception&) {
    rc = -1;
  }
  if (rc != 0) throw Error(ErrorKind::kOutput, path + ": cannot encode the PCD file");
  write_file_atomically(path, bytes.str());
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
  if (c.has_colors() && c.has_normals()) {
    pcl::PointCloud<pcl::PointXYZRGBNormal> out;
    fill_xyz(out, c);
    fill_rgb(out, c);
    fill_normals(out, c);
    write_pcd(path, out);
  } else if (c.has_colors()) {
    pcl::PointCloud<pcl::PointXYZRGBA> out;
    fill_xyz(out, c);
    fill_rgb(out, c);
    write_pcd(path, out);
  } else if (c.has_normals()) {
    pcl::PointCloud<pcl::PointNormal> out;
    fill_xyz(out, c);
    fill_normals(out, c);
    write_pcd(path, out);
  } else {
    pcl::PointCloud<pcl::PointXYZ> out;
    fill_xyz(out, c);
    write_pcd(path, out);
  }
}

void save_labeled_pcd(const std::string& path, const Cloud& c, const std::vector<std::uint16_t>& labels) {
  if (labels.size() != c.size())
    throw std::invalid_argument("save_labeled_pcd: expected " + std::to_string(c.size()) + " labels, got " +
                                std::to_string(labels.size()));
  pcl::PointCloud<pcl::PointXYZL> out;
  fill_xyz(out, c);
  for (std::size_t i = 0; i < c.size(); ++i) out[i].label = labels[i];
  write_pcd(path, out);
}

}  // namespace graspga
