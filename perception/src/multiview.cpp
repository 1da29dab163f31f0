// Several views fused into one input (multiview.hpp): pose files, ICP refinement, merge.
#include "graspga/perception/multiview.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>

#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/common/transforms.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "graspga/core/error.hpp"
#include "graspga/core/parallel.hpp"
#include "graspga/perception/io.hpp"
#include "graspga/perception/pcd_header.hpp"
#include "graspga/perception/segmentation.hpp"
#include "pcl_bridge.hpp"

namespace graspga {

namespace fs = std::filesystem;

namespace {

using PN = pcl::PointNormal;
using PnCloud = pcl::PointCloud<PN>;

[[noreturn]] void bad(const std::string& what, const std::string& msg) {
  throw Error(ErrorKind::kBadInput, what + ": " + msg);
}

std::string read_small_text(const std::string& path, const std::string& what) {
  check_readable_file(path, what);
  constexpr std::uintmax_t kMaxBytes = 64u << 20;  // a long trajectory is a few MB
  if (fs::file_size(path) > kMaxBytes)
    bad(path, "a " + what + " of " + std::to_string(fs::file_size(path)) + " bytes (at most 64 MiB expected)");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The numbers of one line, or false when a word is not a finite number.
bool line_numbers(const std::string& line, std::vector<double>& out) {
  out.clear();
  std::istringstream s(line);
  std::string w;
  while (s >> w) {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(w.c_str(), &end);
    if (errno != 0 || end != w.c_str() + w.size()) return false;
    out.push_back(v);  // NaN and inf parse; rigid_pose() refuses them with the file named
  }
  return true;
}

/// Calls f(line, its 1-based number) for each line of `text` that is neither blank nor a
/// '#' comment.
template <class F>
void for_each_data_line(const std::string& text, F&& f) {
  std::istringstream s(text);
  std::string line;
  for (int n = 1; std::getline(s, line); ++n) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first != std::string::npos && line[first] != '#') f(line, n);
  }
}

bool is_yaml(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  return ext == ".yaml" || ext == ".yml";
}

Eigen::Isometry3d pose_from_yaml(const std::string& path) {
  const std::string text = read_small_text(path, "pose file");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    bad(path, std::string("malformed YAML: ") + e.what());
  }
  if (!root.IsMap()) bad(path, "expected a YAML mapping with X_WC (4 x 4) or position and orientation");
  try {
    if (root["X_WC"]) {
      const YAML::Node m = root["X_WC"];
      if (!m.IsSequence() || m.size() != 4) bad(path, "X_WC: expected 4 rows of 4 numbers");
      Eigen::Matrix4d M;
      for (int i = 0; i < 4; ++i) {
        if (!m[i].IsSequence() || m[i].size() != 4) bad(path, "X_WC: expected 4 rows of 4 numbers");
        for (int j = 0; j < 4; ++j) M(i, j) = m[i][j].as<double>();
      }
      return rigid_pose(M, path + ": X_WC");
    }
    if (root["position"] && root["orientation"]) {
      const YAML::Node p = root["position"], q = root["orientation"];
      for (const char* k : {"x", "y", "z"})
        if (!p[k]) bad(path, std::string("position: expected x, y, z (missing ") + k + ")");
      for (const char* k : {"x", "y", "z", "w"})
        if (!q[k]) bad(path, std::string("orientation: expected a quaternion x, y, z, w (missing ") + k + ")");
      return pose_from_quaternion({p["x"].as<double>(), p["y"].as<double>(), p["z"].as<double>()}, q["w"].as<double>(),
                                  q["x"].as<double>(), q["y"].as<double>(), q["z"].as<double>(), path);
    }
  } catch (const YAML::Exception& e) {
    bad(path, std::string("a pose entry that is not numbers: ") + e.what());
  }
  bad(path, "expected X_WC (a 4 x 4 matrix) or position {x, y, z} and orientation {x, y, z, w}");
}

struct TumPose {
  double stamp;
  Eigen::Isometry3d X_WC;
};

/// The poses of a TUM trajectory; `path` is refused if a line is not 8 numbers.
std::vector<TumPose> read_tum(const std::string& path, const std::string& text) {
  std::vector<TumPose> out;
  std::vector<double> v;
  for_each_data_line(text, [&](const std::string& line, int n) {
    const std::string where = path + ":" + std::to_string(n);
    if (!line_numbers(line, v) || v.size() != 8)
      bad(where,
          "expected 'timestamp tx ty tz qx qy qz qw' (TUM RGB-D trajectory), found '" + line.substr(0, 60) + "'");
    out.push_back({v[0], pose_from_quaternion({v[1], v[2], v[3]}, v[7], v[4], v[5], v[6], where)});
  });
  return out;
}

/// A file of 16 numbers: a 4 x 4 matrix, row-major.
Eigen::Isometry3d pose_from_matrix_text(const std::string& path) {
  std::vector<double> all, v;
  for_each_data_line(read_small_text(path, "pose file"), [&](const std::string& line, int n) {
    std::string cleaned = line;
    std::replace(cleaned.begin(), cleaned.end(), ',', ' ');
    if (!line_numbers(cleaned, v))
      bad(path + ":" + std::to_string(n), "expected numbers, found '" + line.substr(0, 60) + "'");
    all.insert(all.end(), v.begin(), v.end());
  });
  if (all.size() != 16)
    bad(path,
        "expected a 4 x 4 camera pose X_WC (16 numbers, row-major), found " + std::to_string(all.size()) + " numbers");
  Eigen::Matrix4d M;
  for (int i = 0; i < 16; ++i) M(i / 4, i % 4) = all[static_cast<std::size_t>(i)];
  return rigid_pose(M, path);
}

Eigen::Isometry3d pose_file(const std::string& path) {
  return is_yaml(path) ? pose_from_yaml(path) : pose_from_matrix_text(path);
}

/// A file name that is a TUM timestamp ("1305031102.175304.png"), or false.
bool stamp_of(const std::string& path, double& t) {
  const std::string stem = fs::path(path).stem().string();
  std::vector<double> v;
  if (stem.empty() || !line_numbers(stem, v) || v.size() != 1 || !std::isfinite(v[0])) return false;
  t = v[0];
  return true;
}

PnCloud::Ptr to_pcl(const std::vector<Eigen::Vector3f>& pts) {
  auto c = std::make_shared<PnCloud>();
  c->reserve(pts.size());
  for (const auto& p : pts) {
    PN q;
    q.x = p.x();
    q.y = p.y();
    q.z = p.z();
    q.normal_x = q.normal_y = q.normal_z = 0;
    c->push_back(q);
  }
  return c;
}

/// A view's points within `radius_m` of `centre_F` (all with radius 0) on a voxel grid, with
/// normals turned towards its sensor, then put in F.
PnCloud::Ptr sparse_view(const Cloud& view_C, const Eigen::Isometry3f& X_FC, double voxel_m,
                         const Eigen::Vector3f& centre_F, double radius_m) {
  const Eigen::Vector3f centre_C = X_FC.inverse() * centre_F;
  const float r2 = static_cast<float>(radius_m * radius_m);
  std::vector<Eigen::Vector3f> finite;
  finite.reserve(view_C.size());
  for (const auto& p : view_C.points)
    if (is_finite(p) && (radius_m <= 0 || (p - centre_C).squaredNorm() < r2)) finite.push_back(p);
  auto dense = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  dense->reserve(finite.size());
  for (const auto& p : finite) dense->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  auto sparse = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(dense);
  const float leaf = static_cast<float>(voxel_m);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.filter(*sparse);
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(sparse);
  ne.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  ne.setRadiusSearch(3.0 * voxel_m);
  ne.setViewPoint(0, 0, 0);
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);
  auto out = std::make_shared<PnCloud>();
  out->reserve(sparse->size());
  for (std::size_t i = 0; i < sparse->size(); ++i) {
    const Eigen::Vector3f n(normals[i].normal_x, normals[i].normal_y, normals[i].normal_z);
    if (!n.allFinite() || n.norm() < 0.5f) continue;  // too few neighbours: no plane to slide on
    const Eigen::Vector3f p = X_FC * (*sparse)[i].getVector3fMap();
    const Eigen::Vector3f m = X_FC.linear() * n.normalized();
    PN q;
    q.x = p.x();
    q.y = p.y();
    q.z = p.z();
    q.normal_x = m.x();
    q.normal_y = m.y();
    q.normal_z = m.z();
    q.curvature = normals[i].curvature;
    out->push_back(q);
  }
  return out;
}

struct Agreement {
  double overlap = 0, rms_mm = 0;
};

/// How `src` (under X) lies on `tgt`: the share of its points with a target point within
/// `near_m`, and their RMS point-to-plane distance.
Agreement agreement(const PnCloud& src, const Eigen::Matrix4f& X, const PnCloud& tgt, const pcl::KdTreeFLANN<PN>& tree,
                    double near_m) {
  Agreement a;
  if (src.empty()) return a;
  std::vector<int> idx(1);
  std::vector<float> d2(1);
  std::size_t near = 0;
  double sum = 0;
  const Eigen::Affine3f T(X);
  for (const auto& q : src) {
    PN p = q;
    p.getVector3fMap() = T * q.getVector3fMap();
    if (tree.nearestKSearch(p, 1, idx, d2) < 1 || d2[0] > near_m * near_m) continue;
    ++near;
    const PN& t = tgt[static_cast<std::size_t>(idx[0])];
    const double e = t.getNormalVector3fMap().dot(p.getVector3fMap() - t.getVector3fMap());
    sum += e * e;
  }
  a.overlap = static_cast<double>(near) / static_cast<double>(src.size());
  a.rms_mm = near ? 1000.0 * std::sqrt(sum / static_cast<double>(near)) : 0.0;
  return a;
}

/// Point-to-plane ICP that moves the view only where the scene constrains it: each Gauss-Newton
/// step solves the normal equations in the eigenbasis of their matrix and keeps only the
/// directions whose eigenvalue reaches `kConstrained` of the correspondences' count
/// (rotations scaled by the points' spread), after Zhang, Kaess and Singh, "On degeneracy of
/// optimization-based state estimation problems" (ICRA 2016). Two opposite views of a round
/// object on a table share the table and little else: the table fixes height and tilt, and
/// the slide and turn along it, which no surface constrains, stay as given instead of
/// drifting with the noise. Correspondences: the nearest target point within
/// max_distance_m whose normal agrees within 60 degrees (the far side of a thin wall is
/// not the near side), Huber-weighted at 3 mm. Returns the correction (F to F).
Eigen::Matrix4f point_to_plane(const PnCloud& src, const PnCloud& tgt, const pcl::KdTreeFLANN<PN>& tree,
                               const FusionParams& params, int& constrained, bool& converged) {
  constexpr double kConstrained = 0.03, kHuber = 0.003, kMinCos = 0.5;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& q : src) centre += q.getVector3fMap().cast<double>();
  centre /= std::max<std::size_t>(1, src.size());
  double spread = 0;
  for (const auto& q : src) spread += (q.getVector3fMap().cast<double>() - centre).squaredNorm();
  const double L = std::max(0.05, std::sqrt(spread / std::max<std::size_t>(1, src.size())));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  std::vector<int> idx(1);
  std::vector<float> d2(1);
  converged = false;
  constrained = 0;
  for (int it = 0; it < params.iterations; ++it) {
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    double count = 0;
    for (const auto& q : src) {
      const Eigen::Vector3d p = T * q.getVector3fMap().cast<double>();
      const Eigen::Vector3d np = T.linear() * q.getNormalVector3fMap().cast<double>();
      PN query;
      query.getVector3fMap() = p.cast<float>();
      if (tree.nearestKSearch(query, 1, idx, d2) < 1 || d2[0] > params.max_distance_m * params.max_distance_m) continue;
      const PN& t = tgt[static_cast<std::size_t>(idx[0])];
      const Eigen::Vector3d n = t.getNormalVector3fMap().cast<double>();
      if (n.dot(np) < kMinCos) continue;
      const double e = n.dot(p - t.getVector3fMap().cast<double>());
      const double w = std::abs(e) < kHuber ? 1.0 : kHuber / std::abs(e);
      Eigen::Matrix<double, 6, 1> J;
      J.head<3>() = (p - centre).cross(n) / L;  // a turn of L * angle about the centre
      J.tail<3>() = n;
      H += w * J * J.transpose();
      g += w * J * e;
      count += 1;
    }
    if (count < 50) return T.matrix().cast<float>();  // nothing to register on: as given
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(H);
    Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
    constrained = 0;
    for (int i = 0; i < 6; ++i) {
      if (es.eigenvalues()(i) < kConstrained * count) continue;
      x -= (es.eigenvectors().col(i).dot(g) / es.eigenvalues()(i)) * es.eigenvectors().col(i);
      ++constrained;
    }
    const Eigen::Vector3d w = x.head<3>() / L, v = x.tail<3>();
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    if (w.norm() > 0) step.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    step.translation() = centre - step.linear() * centre + v;
    T = step * T;
    if (v.norm() < 1e-5 && w.norm() < 1e-5) {
      converged = true;
      break;
    }
  }
  converged = converged || constrained > 0;
  return T.matrix().cast<float>();
}

/// The support plane of a view's points (n . p + d = 0, n towards F's origin, the first
/// camera), by PCL's RANSAC; false when no plane holds a fifth of them.
bool support_plane(const PnCloud& pts, Eigen::Vector3f& n, float& d) {
  if (pts.size() < 100) return false;
  auto xyz = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& q : pts) xyz->push_back(pcl::PointXYZ(q.x, q.y, q.z));
  detail::PlaneRansac ransac;
  ransac.threshold_m = 0.008;
  ransac.max_iterations = 200;
  ransac.optimize = true;  // SACSegmentation's default, kept
  pcl::Indices inliers;
  Eigen::Vector4f c;
  if (!detail::ransac_plane(xyz, ransac, inliers, c) || inliers.size() < pts.size() / 5) return false;
  n = c.head<3>();
  d = c[3];
  const float len = n.norm();
  if (!(len > 0)) return false;
  n /= len;
  d /= len;
  if (d < 0) {  // the origin (the first camera) above the plane
    n = -n;
    d = -d;
  }
  return true;
}

/// A view's points above the support plane (more than 1 cm: the objects) within the region,
/// in F, on a 3 mm grid, at most `max_points` of them (evenly taken).
std::vector<Eigen::Vector3f> object_points(const Cloud& view_C, const Eigen::Isometry3f& X_FC,
                                           const Eigen::Vector3f& centre_F, double radius_m, const Eigen::Vector3f& n,
                                           float d, std::size_t max_points) {
  auto pts = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  const float r2 = static_cast<float>(radius_m * radius_m);
  for (const auto& p : view_C.points) {
    if (!is_finite(p)) continue;
    const Eigen::Vector3f q = X_FC * p;
    if ((radius_m > 0 && (q - centre_F).squaredNorm() > r2) || n.dot(q) + d < 0.01f) continue;
    pts->push_back(pcl::PointXYZ(q.x(), q.y(), q.z()));
  }
  pcl::PointCloud<pcl::PointXYZ> grid_pts;
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(pts);
  grid.setLeafSize(0.003f, 0.003f, 0.003f);
  grid.filter(grid_pts);
  std::vector<Eigen::Vector3f> out;
  const std::size_t step =
      std::max<std::size_t>(1, (grid_pts.size() + max_points - 1) / std::max<std::size_t>(1, max_points));
  for (std::size_t i = 0; i < grid_pts.size(); i += step) out.push_back(grid_pts[i].getVector3fMap());
  return out;
}

struct SlideResult {
  bool applied = false;
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();  ///< F to F
  double before = 0, after = 0;                         ///< share of points in conflict
};

/// out[i] = f(i) for i in [0, n) on up to `threads` workers (f(i) depends on i alone: the
/// same values as one loop).
template <class T, class F>
std::vector<T> evaluate_all(std::size_t n, int threads, F&& f) {
  std::vector<T> out(n);
  parallel_for(n, threads, [&](std::size_t i, std::size_t) { out[i] = f(i); });
  return out;
}

/// The free-space search of fuse_views(): view k's object points `mine` (in F) and the
/// earlier views' `others` against each other's free space, over slides of +-slide_range_m
/// along the table and turns of +-slide_range_deg about its normal through the objects'
/// centre; coarse then fine. A point conflicts when the other view measured a surface more
/// than 3 mm behind it. The plateau of least conflict is averaged (its centre, not its edge).
SlideResult slide_along_table(const std::vector<Eigen::Vector3f>& mine,
                              const std::vector<std::vector<Eigen::Vector3f>>& others,
                              const std::vector<FreeSpace>& seen, const std::vector<Eigen::Isometry3f>& X_CF,
                              const FreeSpace& own, const Eigen::Isometry3f& X_FC, const Eigen::Vector3f& n, float d,
                              std::size_t k, const FusionParams& params) {
  constexpr float kTol = 0.003f;
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  for (const auto& p : mine) c += p;
  c /= static_cast<float>(mine.size());
  c -= (n.dot(c) + d) * n;  // on the table
  const Eigen::Vector3f e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  std::size_t total = mine.size();
  for (std::size_t j = 0; j < k; ++j) total += others[j].size();
  auto pose = [&](double x, double y, double yaw_deg) {
    Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
    T.linear() = Eigen::AngleAxisf(static_cast<float>(yaw_deg * M_PI / 180), n).toRotationMatrix();
    T.translation() = c - T.linear() * c + static_cast<float>(x) * e1 + static_cast<float>(y) * e2;
    return T;
  };
  // f(free space, a point in that view's camera frame) summed over the pairs of views: view
  // k's points (moved by T) in every earlier view, and theirs in view k.
  auto over_pairs = [&](const Eigen::Isometry3f& T, auto&& f) {
    double sum = 0;
    const Eigen::Isometry3f X_CkF = (T * X_FC).inverse();
    for (std::size_t j = 0; j < k; ++j) {
      for (const auto& p : mine) sum += f(seen[j], X_CF[j] * (T * p));
      for (const auto& q : others[j]) sum += f(own, X_CkF * q);
    }
    return sum;
  };
  auto conflicts = [&](const Eigen::Isometry3f& T) {
    return static_cast<int>(
        over_pairs(T, [&](const FreeSpace& fs, const Eigen::Vector3f& p) { return fs.seen_through(p, kTol) ? 1 : 0; }));
  };
  struct Cand {
    double x, y, yaw;
    int cost;
  };
  auto search = [&](double x0, double y0, double yaw0, double range_m, double step_m, double range_deg,
                    double step_deg) {
    std::vector<Cand> all;
    const int nt = static_cast<int>(std::lround(range_m / step_m)),
              nr = static_cast<int>(std::lround(range_deg / step_deg));
    for (int a = -nr; a <= nr; ++a)
      for (int i = -nt; i <= nt; ++i)
        for (int j = -nt; j <= nt; ++j) all.push_back({x0 + i * step_m, y0 + j * step_m, yaw0 + a * step_deg, 0});
    const std::vector<int> cost = evaluate_all<int>(
        all.size(), params.threads, [&](std::size_t q) { return conflicts(pose(all[q].x, all[q].y, all[q].yaw)); });
    for (std::size_t q = 0; q < all.size(); ++q) all[q].cost = cost[q];
    int best = all[0].cost;
    for (const auto& q : all) best = std::min(best, q.cost);
    const int margin = std::max(2, best / 20);
    Cand mean{0, 0, 0, best};
    int m = 0;
    for (const auto& q : all)
      if (q.cost <= best + margin) {
        mean.x += q.x;
        mean.y += q.y;
        mean.yaw += q.yaw;
        ++m;
      }
    mean.x /= m;
    mean.y /= m;
    mean.yaw /= m;
    return mean;
  };
  SlideResult r;
  const int at_start = conflicts(Eigen::Isometry3f::Identity());
  r.before = static_cast<double>(at_start) / static_cast<double>(total);
  const double R = params.slide_range_m, A = params.slide_range_deg;
  const Cand coarse = search(0, 0, 0, R, R / 10, A, A / 2);
  const Cand fine = search(coarse.x, coarse.y, coarse.yaw, R / 10, R / 40, A / 4, A / 8);
  Cand last = fine;
  {
    // Last, how far points lie in front of the other view's surface (beyond 1 mm, at most
    // 1 cm each), summed: smooth where the count is flat, its least is the pose.
    auto hinge = [&](const Eigen::Isometry3f& T) {
      return over_pairs(T, [](const FreeSpace& fs, const Eigen::Vector3f& p) {
        return std::min(0.01, std::max(0.0, static_cast<double>(fs.clearance(p)) - 0.001));
      });
    };
    double best = hinge(pose(fine.x, fine.y, fine.yaw));
    const double step = R / 100, astep = A / 16;
    std::vector<Cand> around;
    for (int a = -2; a <= 2; ++a)
      for (int i = -6; i <= 6; ++i)
        for (int j = -6; j <= 6; ++j) around.push_back({fine.x + i * step, fine.y + j * step, fine.yaw + a * astep, 0});
    const std::vector<double> h = evaluate_all<double>(around.size(), params.threads, [&](std::size_t q) {
      return hinge(pose(around[q].x, around[q].y, around[q].yaw));
    });
    for (std::size_t q = 0; q < around.size(); ++q)
      if (h[q] < best) {
        best = h[q];
        last = around[q];
      }
  }
  const Eigen::Isometry3f T = pose(last.x, last.y, last.yaw);
  const int at_end = conflicts(T);
  r.after = static_cast<double>(at_end) / static_cast<double>(total);
  if (at_end + std::max(3, at_start / 10) <= at_start) {
    r.applied = true;
    r.T = T;
  } else {
    r.after = r.before;
  }
  return r;
}

/// Where the views look: the point nearest to every optical axis (least squares), when the
/// axes converge (views around a scene); false for near-parallel axes.
bool looked_at(const std::vector<Eigen::Isometry3d>& X_FC, Eigen::Vector3d& c) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& X : X_FC) {
    const Eigen::Vector3d d = X.linear().col(2);
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - d * d.transpose();
    A += P;
    b += P * X.translation();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A);
  if (es.eigenvalues()(0) < 0.02 * static_cast<double>(X_FC.size())) return false;  // axes within ~8 deg
  c = A.ldlt().solve(b);
  return c.allFinite() && c.z() > 0;
}

/// ViewReport's correction: how far D (F to F) moves the point the views look at, and by
/// what angle it turns.
void set_correction(ViewReport& r, const Eigen::Isometry3d& D, const Eigen::Vector3d& centre) {
  r.correction_mm = 1000.0 * (D * centre - centre).norm();
  r.correction_deg = Eigen::AngleAxisd(D.linear()).angle() * 180.0 / M_PI;
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace

Eigen::Isometry3d rigid_pose(const Eigen::Matrix4d& m, const std::string& what) {
  if (!m.allFinite()) bad(what, "the pose has a value that is not a finite number");
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9)
    bad(what, "the pose's last row must be 0 0 0 1");
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  const double ortho = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (ortho > 1e-3)
    bad(what, "the pose is not rigid: its rotation is not orthonormal (|R^T R - I| = " + fixed(ortho, 4) +
                  "; a scale or shear?)");
  if (R.determinant() < 0) bad(what, "the pose is not rigid: its rotation is a reflection (determinant -1)");
  // Re-orthonormalised, so that products of many poses stay rigid.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = svd.matrixU() * svd.matrixV().transpose();
  X.translation() = m.topRightCorner<3, 1>();
  return X;
}

Eigen::Isometry3d pose_from_quaternion(const Eigen::Vector3d& t, double qw, double qx, double qy, double qz,
                                       const std::string& what) {
  const Eigen::Vector4d q(qw, qx, qy, qz);
  if (!t.allFinite() || !q.allFinite()) bad(what, "the pose has a value that is not a finite number");
  if (std::abs(q.norm() - 1.0) > 1e-3)
    bad(what, "the pose is not rigid: its quaternion's norm is " + fixed(q.norm(), 4) + ", not 1");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
  X.translation() = t;
  return X;
}

Eigen::Isometry3d pcd_viewpoint(const std::string& path, bool* present) {
  const PcdHeader h = check_pcd_header(path);
  if (present) *present = h.has_viewpoint;
  const double* v = h.viewpoint;
  return pose_from_quaternion({v[0], v[1], v[2]}, v[3], v[4], v[5], v[6], path + ": VIEWPOINT");
}

std::vector<Eigen::Isometry3d> load_view_poses(const std::vector<std::string>& inputs,
                                               const std::vector<std::string>& pose_files) {
  const std::size_t n = inputs.size();
  std::vector<Eigen::Isometry3d> out;
  if (pose_files.size() == 1 && n > 1) {
    const std::string& path = pose_files[0];
    if (is_yaml(path)) bad(path, "one YAML pose for " + std::to_string(n) + " views: give one pose file per view");
    const std::vector<TumPose> traj = read_tum(path, read_small_text(path, "trajectory file"));
    std::vector<double> stamps(n);
    bool by_stamp = true;
    for (std::size_t k = 0; k < n && by_stamp; ++k) by_stamp = stamp_of(inputs[k], stamps[k]);
    if (by_stamp) {
      for (std::size_t k = 0; k < n; ++k) {
        const TumPose* best = nullptr;
        for (const auto& p : traj)
          if (!best || std::abs(p.stamp - stamps[k]) < std::abs(best->stamp - stamps[k])) best = &p;
        if (!best || std::abs(best->stamp - stamps[k]) > 0.02)
          bad(path, "no pose within 20 ms of " + inputs[k] + "'s timestamp " + fixed(stamps[k], 6) +
                        (best ? " (nearest " + fixed(best->stamp, 6) + ")" : std::string(" (no pose at all)")));
        out.push_back(best->X_WC);
      }
      return out;
    }
    if (traj.size() < n)
      bad(path, std::to_string(traj.size()) + " pose" + (traj.size() == 1 ? "" : "s") + " for " + std::to_string(n) +
                    " views: a trajectory matched by order needs one pose per view");
    if (traj.size() > n)
      bad(path, std::to_string(traj.size()) + " poses for " + std::to_string(n) +
                    " views whose file names are not timestamps: cannot tell which pose is whose (give exactly "
                    "one pose per view, in order, or name the images by their timestamps)");
    for (const auto& p : traj) out.push_back(p.X_WC);
    return out;
  }
  if (!pose_files.empty()) {
    if (pose_files.size() != n)
      bad(pose_files[0], std::to_string(pose_files.size()) + " pose files for " + std::to_string(n) +
                             " views: give one trajectory, or one pose file per view");
    for (const auto& f : pose_files) out.push_back(pose_file(f));
    return out;
  }
  // No pose file: each view's own (a companion pose file, or a PCD's VIEWPOINT).
  bool any_non_identity = false;
  std::vector<std::string> without;
  for (const auto& in : inputs) {
    const fs::path dir = fs::path(in).parent_path();
    const InputKind kind = input_kind(in);
    if (kind == InputKind::kPcd) {
      bool present = false;
      const Eigen::Isometry3d X = pcd_viewpoint(in, &present);
      if (!present) without.push_back(in);
      any_non_identity = any_non_identity || !X.isApprox(Eigen::Isometry3d::Identity(), 1e-12);
      out.push_back(X);
    } else if (fs::is_regular_file(dir / "pose.yaml")) {
      out.push_back(pose_file((dir / "pose.yaml").string()));
      any_non_identity = true;
    } else if (fs::is_regular_file(dir / "pose.txt")) {
      out.push_back(pose_file((dir / "pose.txt").string()));
      any_non_identity = true;
    } else {
      bad(in,
          "no camera pose for this view: give --poses (a TUM trajectory, or a 4 x 4 / YAML file per view), "
          "or put pose.yaml beside it");
    }
  }
  if (!without.empty() && n > 1)
    bad(without[0], "a PCD without VIEWPOINT among " + std::to_string(n) +
                        " clouds given without poses: the sensor pose of each cloud is needed (give --poses)");
  if (n > 1 && !any_non_identity)
    bad(inputs[1], "every one of the " + std::to_string(n) +
                       " clouds has an identity VIEWPOINT: no pose relates them (give --poses, or clouds "
                       "that carry their sensor pose)");
  return out;
}

FusedInput fuse_views(std::vector<LoadedInput> views, const std::vector<Eigen::Isometry3d>& X_WC,
                      const std::vector<std::string>& names, const FusionParams& params) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = views.size();
  if (n < 2) throw Error(ErrorKind::kBadInput, "fusion needs at least 2 views, got " + std::to_string(n));
  if (X_WC.size() != n || names.size() != n)
    throw Error(ErrorKind::kBadInput, std::to_string(n) + " views with " + std::to_string(X_WC.size()) + " poses");
  FusedInput f;
  f.X_WF = X_WC[0];
  f.views.resize(n);
  std::vector<FreeSpace> seen;
  std::vector<Eigen::Isometry3f> X_CF;
  auto target = std::make_shared<PnCloud>();
  // Registration where the views look (the scene, not the room around it): within
  // `region_radius_m` of the point their optical axes converge on.
  std::vector<Eigen::Isometry3d> X_FC_given;
  for (const auto& X : X_WC) X_FC_given.push_back(X_WC[0].inverse() * X);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  const double radius = looked_at(X_FC_given, centre) ? params.region_radius_m : 0.0;
  Eigen::Vector3f plane_n = Eigen::Vector3f::Zero();
  float plane_d = 0;
  bool have_plane = false;
  std::vector<std::vector<Eigen::Vector3f>> objects_F(n);  // each view's object points, in F as placed
  for (std::size_t k = 0; k < n; ++k) {
    ViewReport& r = f.views[k];
    bool objects_placed = false;  // objects_F[k] already holds this view's points at X_FC
    r.name = names[k];
    r.X_WC = X_WC[k];
    if (views[k].kind == InputKind::kMesh)
      throw Error(ErrorKind::kBadInput,
                  names[k] + ": a mesh cannot be one of several views (give depth images or clouds)");
    r.points = views[k].cloud.count_finite();
    if (r.points == 0) throw Error(ErrorKind::kEmptyCloud, names[k] + ": the view has no finite point");
    Eigen::Isometry3d X_FC = X_WC[0].inverse() * X_WC[k];
    PnCloud::Ptr src = sparse_view(views[k].cloud, X_FC.cast<float>(), params.voxel_m, centre.cast<float>(), radius);
    FreeSpace own = FreeSpace::from_input(views[k].cloud, views[k].intrinsics);
    if (k == 0) have_plane = support_plane(*src, plane_n, plane_d);
    if (k > 0) {
      pcl::KdTreeFLANN<PN> tree;
      tree.setInputCloud(target);
      const Agreement before = agreement(*src, Eigen::Matrix4f::Identity(), *target, tree, params.overlap_distance_m);
      r.overlap = before.overlap;
      r.residual_before_mm = r.residual_mm = before.rms_mm;
      if (before.overlap < params.min_overlap)
        throw Error(ErrorKind::kBadInput,
                    names[k] + ": this view does not overlap the views before it (" + fixed(100 * before.overlap, 1) +
                        "% of its points within " + fixed(1000 * params.overlap_distance_m, 0) +
                        " mm of theirs, at least " + fixed(100 * params.min_overlap, 0) +
                        "% needed): are the poses in the same world frame, and X_WC (camera in world), not its "
                        "inverse?");
      if (params.refine) {
        // At most `max_source_points` of the view move (every m-th): the cost is one nearest
        // neighbour search per source point and iteration.
        auto moving = src;
        if (src->size() > static_cast<std::size_t>(params.max_source_points)) {
          moving = std::make_shared<PnCloud>();
          const std::size_t step = (src->size() + params.max_source_points - 1) / params.max_source_points;
          for (std::size_t i = 0; i < src->size(); i += step) moving->push_back((*src)[i]);
        }
        int constrained = 0;
        bool converged = false;
        const Eigen::Matrix4f T = point_to_plane(*moving, *target, tree, params, constrained, converged);
        r.constrained_directions = constrained;
        const Eigen::Isometry3d D(T.cast<double>());
        set_correction(r, D, centre);  // where the views look, not at the camera
        const Agreement after = agreement(*src, T, *target, tree, params.overlap_distance_m);
        if (!converged || !T.allFinite()) {
          r.note = "the registration did not converge: the given pose is used";
        } else if (r.correction_mm > 1000.0 * params.max_correction_m || r.correction_deg > params.max_correction_deg) {
          r.note = "the registration would move the view by " + fixed(r.correction_mm, 1) + " mm and " +
                   fixed(r.correction_deg, 2) + " deg, more than a calibration error: the given pose is used";
        } else if (after.rms_mm > before.rms_mm) {
          r.note = "the registration did not bring the view closer: the given pose is used";
        } else {
          r.refined = true;
          r.residual_mm = after.rms_mm;
          X_FC = D * X_FC;
          pcl::transformPointCloudWithNormals(*src, *src, T);
        }
        // Along the table, where no surface is shared (opposite views of a round object),
        // what each view saw empty places the other: the slide and turn along the table that
        // puts fewest points of one view where another saw through.
        if (r.refined && have_plane && own.known()) {
          objects_F[k] = object_points(views[k].cloud, X_FC.cast<float>(), centre.cast<float>(), radius, plane_n,
                                       plane_d, params.silhouette_points);
          objects_placed = true;
          const std::vector<Eigen::Vector3f>& mine = objects_F[k];
          bool others = false;
          for (std::size_t j = 0; j < k; ++j) others = others || !objects_F[j].empty();
          if (mine.size() >= 50 && others) {
            const SlideResult sr =
                slide_along_table(mine, objects_F, seen, X_CF, own, X_FC.cast<float>(), plane_n, plane_d, k, params);
            r.conflicts_before = sr.before;
            r.conflicts_after = sr.after;
            if (sr.applied) {
              objects_placed = false;  // placed again below, at the new pose
              X_FC = sr.T.cast<double>() * X_FC;
              pcl::transformPointCloudWithNormals(*src, *src, sr.T.matrix());
              set_correction(r, X_FC * X_FC_given[k].inverse(), centre);
              r.residual_mm =
                  agreement(*src, Eigen::Matrix4f::Identity(), *target, tree, params.overlap_distance_m).rms_mm;
            }
          }
        }
        if (!r.refined) {
          f.warnings.push_back(names[k] + ": " + r.note + " (residual " + fixed(r.residual_mm, 1) + " mm)");
        }
      }
    }
    r.X_FC = X_FC;
    *target += *src;
    if (have_plane && !objects_placed)
      objects_F[k] = object_points(views[k].cloud, X_FC.cast<float>(), centre.cast<float>(), radius, plane_n, plane_d,
                                   params.silhouette_points);
    seen.push_back(std::move(own));
    X_CF.push_back(X_FC.inverse().cast<float>());
  }
  // Every view's points in F; colours only when every view has them.
  bool colours = true;
  std::size_t total = 0;
  for (const auto& v : views) {
    colours = colours && v.cloud.has_colors();
    total += v.cloud.size();
  }
  LoadedInput& in = f.input;
  in.kind = views[0].kind;
  in.cloud.points.reserve(total);
  if (colours) in.cloud.colors.reserve(total);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Isometry3f X = f.views[k].X_FC.cast<float>();
    const Cloud& c = views[k].cloud;
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (!is_finite(c.points[i])) continue;
      in.cloud.points.push_back(X * c.points[i]);
      if (colours) in.cloud.colors.push_back(c.colors[i]);
    }
  }
  in.cloud.width = static_cast<int>(in.cloud.points.size());
  in.cloud.height = 1;
  // The edge of what each view measured where no other view measured anything well inside its
  // image (10 px from its border; anything within 3 px, a depth edge's dropout aside): an
  // object reaching there may go on beyond every view (segmentation's `cut` by
  // `image_border`). Another view that measured there saw on, or saw what hides the rest (as
  // any one view may).
  const int inside_px = 10, near_px = 3;
  auto measured_near = [&](std::size_t j, const Eigen::Vector3f& p_F) {
    const Cloud& c = views[j].cloud;
    const auto& K = views[j].intrinsics;
    if (!c.organized() || !K || !K->valid()) return false;
    const auto uv = project(*K, X_CF[j] * p_F);
    if (!uv || !(uv->x() >= inside_px && uv->x() <= c.width - 1 - inside_px && uv->y() >= inside_px &&
                 uv->y() <= c.height - 1 - inside_px))
      return false;
    const int u0 = static_cast<int>(std::lround(uv->x())), v0 = static_cast<int>(std::lround(uv->y()));
    for (int dv = -near_px; dv <= near_px; ++dv)
      for (int du = -near_px; du <= near_px; ++du)
        if (is_finite(c.points[static_cast<std::size_t>(v0 + dv) * c.width + (u0 + du)])) return true;
    return false;
  };
  for (std::size_t k = 0; k < n; ++k)
    for (const Eigen::Vector3f& p_C : measured_edge(views[k].cloud)) {
      const Eigen::Vector3f p_F = f.views[k].X_FC.cast<float>() * p_C;
      bool covered = false;
      for (std::size_t j = 0; j < n && !covered; ++j) covered = j != k && measured_near(j, p_F);
      if (!covered) f.edge_points.push_back(p_F);
    }
  f.free_space = FreeSpace::combine(std::move(seen), X_CF);
  f.oriented.points.reserve(target->size());
  f.oriented.normals.reserve(target->size());
  for (const auto& q : *target) {
    f.oriented.points.push_back(q.getVector3fMap());
    f.oriented.normals.push_back(q.getNormalVector3fMap());
  }
  f.oriented.width = static_cast<int>(f.oriented.points.size());
  f.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return f;
}

void orient_like(std::vector<Eigen::Vector3f>& normals, const std::vector<Eigen::Vector3f>& points,
                 const Cloud& oriented) {
  if (oriented.empty() || !oriented.has_normals()) return;
  auto ref = to_pcl(oriented.points);
  pcl::KdTreeFLANN<PN> tree;
  tree.setInputCloud(ref);
  std::vector<int> idx(1);
  std::vector<float> d2(1);
  for (std::size_t i = 0; i < points.size() && i < normals.size(); ++i) {
    PN q;
    q.getVector3fMap() = points[i];
    if (tree.nearestKSearch(q, 1, idx, d2) < 1 || d2[0] > 0.02f * 0.02f) continue;
    if (normals[i].dot(oriented.normals[static_cast<std::size_t>(idx[0])]) < 0) normals[i] = -normals[i];
  }
}

}  // namespace graspga
