#include "graspga/perception/segmentation.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/common/common.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/project_inliers.h>
#include <pcl/features/normal_3d.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/extract_polygonal_prism_data.h>
#include <pcl/surface/convex_hull.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <tuple>
#include <unordered_map>

#include "graspga/core/error.hpp"
#include "graspga/core/parallel.hpp"
#include "pcl_bridge.hpp"

namespace graspga {
namespace {

using detail::PclCloud;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

struct PlaneCandidate {
  Plane plane;
  pcl::PointIndices::Ptr inliers;
};

/// RANSAC for a plane: of any orientation, or with `up_hint_C` within max_angle of it.
std::optional<PlaneCandidate> fit_plane(const PclCloud::Ptr& cloud, const PlaneParams& p, std::size_t min_inliers) {
  if (cloud->size() < 3) return std::nullopt;
  detail::PlaneRansac ransac;  // deterministic: PCL seeds its RNG with a constant
  if (p.up_hint_C) {
    ransac.axis = p.up_hint_C->normalized();
    ransac.eps_angle_rad = p.max_angle_deg * M_PI / 180.0;
  }
  ransac.threshold_m = p.distance_threshold_m;
  ransac.max_iterations = p.max_iterations;
  ransac.optimize = true;
  PlaneCandidate c;
  c.inliers = std::make_shared<pcl::PointIndices>();
  Eigen::Vector4f coeffs;
  if (!detail::ransac_plane(cloud, ransac, c.inliers->indices, coeffs)) return std::nullopt;
  if (c.inliers->indices.size() < std::max<std::size_t>(min_inliers, 3)) return std::nullopt;
  Eigen::Vector3f n = coeffs.head<3>();
  float d = coeffs[3];
  const float norm = n.norm();
  if (!(norm > 0)) return std::nullopt;
  n /= norm;
  d /= norm;
  if (d < 0) {  // orient towards the camera origin
    n = -n;
    d = -d;
  }
  // setOptimizeCoefficients refits without the angle constraint: check it again.
  if (p.up_hint_C &&
      std::acos(std::clamp(n.dot(p.up_hint_C->normalized()), -1.f, 1.f)) > p.max_angle_deg * M_PI / 180.0)
    return std::nullopt;
  c.plane.normal_C = n;
  c.plane.d = d;
  c.plane.inlier_count = c.inliers->indices.size();
  return c;
}

/// What the status of an object is judged against: the points at the border of an
/// organized input (hashed on a grid of `cell`), the crop box and the range limit.
struct StatusContext {
  std::vector<Eigen::Vector3f> border_points;
  float reach = 0.0075f;  ///< an object point this close to a border point is at the border
  bool crop = false;
  Eigen::Vector3f crop_min{0, 0, 0}, crop_max{0, 0, 0};
  float max_range = 0;
};

}  // namespace

std::vector<Eigen::Vector3f> measured_edge(const Cloud& input) {
  std::vector<Eigen::Vector3f> edge;
  if (!input.organized()) return edge;
  // In each row and column, the first 3 finite pixels from each side, if they are within
  // 40 px of the image border (sensors leave a margin without depth: a Kinect's top rows and
  // left columns).
  const int W = input.width, H = input.height, band = 3, margin = 40;
  auto at = [&](int u, int v) -> const Eigen::Vector3f& { return input.points[static_cast<std::size_t>(v) * W + u]; };
  auto walk = [&](int u, int v, int du, int dv, int steps) {
    int taken = 0;
    for (int k = 0; k < steps && taken < band; ++k, u += du, v += dv) {
      if (!is_finite(at(u, v))) {
        if (taken > 0) return;
        continue;
      }
      edge.push_back(at(u, v));
      ++taken;
    }
  };
  for (int v = 0; v < H; ++v) {
    walk(0, v, 1, 0, std::min(margin, W));
    walk(W - 1, v, -1, 0, std::min(margin, W));
  }
  for (int u = 0; u < W; ++u) {
    walk(u, 0, 0, 1, std::min(margin, H));
    walk(u, H - 1, 0, -1, std::min(margin, H));
  }
  return edge;
}

namespace {

StatusContext make_status_context(const Cloud& input, const SegmentationParams& params) {
  StatusContext ctx;
  const auto& pp = params.preprocess;
  const float leaf = static_cast<float>(pp.voxel_leaf_m > 0 ? pp.voxel_leaf_m : 0.005);
  ctx.reach = 1.5f * leaf;
  ctx.border_points = input.organized() ? measured_edge(input) : params.edge_points_C;
  ctx.crop = pp.crop_box_enabled();
  ctx.crop_min = pp.crop_min_m;
  ctx.crop_max = pp.crop_max_m;
  ctx.max_range = static_cast<float>(pp.max_range_m);
  return ctx;
}

/// Hashed grid of the border points above the table (those on it do not cut an object).
class BorderIndex {
 public:
  BorderIndex(const StatusContext& ctx, const Plane& plane, float min_height) : cell_(ctx.reach) {
    for (const auto& p : ctx.border_points)
      if (plane.signed_distance(p) > 0.5f * min_height) cells_[key(cell(p))].push_back(p);
  }
  bool near(const Eigen::Vector3f& p) const {
    if (cells_.empty()) return false;
    const Eigen::Vector3i c = cell(p);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          auto it = cells_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (const auto& q : it->second)
            if ((q - p).squaredNorm() <= cell_ * cell_) return true;
        }
    return false;
  }

 private:
  Eigen::Vector3i cell(const Eigen::Vector3f& p) const { return (p / cell_).array().floor().cast<int>(); }
  static std::int64_t key(const Eigen::Vector3i& c) {
    return (static_cast<std::int64_t>(c.x()) * 73856093) ^ (static_cast<std::int64_t>(c.y()) * 19349663) ^
           (static_cast<std::int64_t>(c.z()) * 83492791);
  }
  float cell_;
  std::unordered_map<std::int64_t, std::vector<Eigen::Vector3f>> cells_;
};

/// Orthonormal basis (e1, e2) of the plane, for extents measured along the table.
std::pair<Eigen::Vector3f, Eigen::Vector3f> plane_basis(const Eigen::Vector3f& n) {
  Eigen::Vector3f a = std::abs(n.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY();
  Eigen::Vector3f e1 = (a - a.dot(n) * n).normalized();
  return {e1, n.cross(e1)};
}

/// Inliers in the largest 8-connected region of a 2 cm occupancy grid in the plane.
PclCloud::Ptr largest_connected_part(const PclCloud& cloud, const pcl::PointIndices& inliers, const Plane& plane) {
  Eigen::Vector3f e1, e2;
  std::tie(e1, e2) = plane_basis(plane.normal_C);
  const float cell = 0.02f;
  std::vector<Eigen::Vector2i> coords;
  coords.reserve(inliers.indices.size());
  Eigen::Vector2i lo(INT32_MAX, INT32_MAX), hi(INT32_MIN, INT32_MIN);
  for (int i : inliers.indices) {
    const Eigen::Vector3f p = cloud[static_cast<std::size_t>(i)].getVector3fMap();
    const Eigen::Vector2i c(static_cast<int>(std::floor(p.dot(e1) / cell)),
                            static_cast<int>(std::floor(p.dot(e2) / cell)));
    coords.push_back(c);
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  auto out = std::make_shared<PclCloud>();
  if (coords.empty()) return out;
  const Eigen::Vector2i dims = hi - lo + Eigen::Vector2i::Ones();
  if (static_cast<std::int64_t>(dims.x()) * dims.y() > (1 << 24)) {  // absurd extent: keep all
    for (int i : inliers.indices) out->push_back(cloud[static_cast<std::size_t>(i)]);
    return out;
  }
  std::vector<int> comp(static_cast<std::size_t>(dims.x()) * dims.y(), -1);  // -1 empty, -2 occupied
  for (const auto& c : coords) comp[static_cast<std::size_t>(c.y() - lo.y()) * dims.x() + (c.x() - lo.x())] = -2;
  std::vector<std::size_t> comp_size;
  std::vector<std::size_t> stack;
  for (std::size_t start = 0; start < comp.size(); ++start) {
    if (comp[start] != -2) continue;
    const int id = static_cast<int>(comp_size.size());
    comp_size.push_back(0);
    stack.push_back(start);
    comp[start] = id;
    while (!stack.empty()) {
      const std::size_t k = stack.back();
      stack.pop_back();
      ++comp_size.back();
      const int x = static_cast<int>(k % dims.x()), y = static_cast<int>(k / dims.x());
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= dims.x() || ny >= dims.y()) continue;
          const std::size_t nk = static_cast<std::size_t>(ny) * dims.x() + nx;
          if (comp[nk] == -2) {
            comp[nk] = id;
            stack.push_back(nk);
          }
        }
    }
  }
  const int best = static_cast<int>(std::max_element(comp_size.begin(), comp_size.end()) - comp_size.begin());
  for (std::size_t j = 0; j < coords.size(); ++j) {
    const auto& c = coords[j];
    if (comp[static_cast<std::size_t>(c.y() - lo.y()) * dims.x() + (c.x() - lo.x())] == best)
      out->push_back(cloud[static_cast<std::size_t>(inliers.indices[j])]);
  }
  return out;
}

struct ClusterOutcome {
  std::vector<ObjectSegment> objects;
  std::vector<Eigen::Vector3f> hull_C;
  std::size_t above_points = 0;
  std::size_t clusters_total = 0;
  /// Points of clusters standing on the plane that are too big, or reach the height limit.
  std::size_t furniture_points = 0;
  int furniture = 0;
  /// What stands on the plane, weighed: see segment_scene() in the header.
  double score() const {
    double s = -0.5 * static_cast<double>(furniture_points);
    for (const auto& o : objects)
      if (!o.fragment) s += (o.cut_by.empty() ? 1.0 : 0.25) * static_cast<double>(o.points_C.size());
    return s;
  }
  int complete() const {
    return static_cast<int>(std::count_if(objects.begin(), objects.end(), [](const auto& o) { return o.complete(); }));
  }
};

/// Splits a cluster where one object stands on another: at a height where the silhouette's
/// width steps (by 15 mm and a quarter, over 3 bands of 5 mm on each side) and the lower
/// part's top is a visible ledge around the upper part (60% of its points outside the upper
/// footprint, in its top 15 mm, lie within 5 mm of its top: flat, as a support must be; a
/// bottle's sloped shoulder is not). Each part at least 20 mm tall with `min_points`.
/// Recursive: a stack of three splits twice.
void split_stack(const PclCloud& pts, std::vector<int> idx, const Plane& plane, const ClusterParams& cp,
                 std::vector<pcl::PointIndices>& out, std::vector<bool>& on_object, bool upper_part = false,
                 int depth = 0) {
  Eigen::Vector3f e1, e2;
  std::tie(e1, e2) = plane_basis(plane.normal_C);
  auto coords = [&](int i) {
    const Eigen::Vector3f p = pts[static_cast<std::size_t>(i)].getVector3fMap();
    return Eigen::Vector3f(p.dot(e1), p.dot(e2), plane.signed_distance(p));
  };
  const float band = 0.005f;
  float top = 0;
  for (int i : idx) top = std::max(top, coords(i).z());
  const int bands = static_cast<int>(top / band) + 1;
  auto keep = [&] {
    pcl::PointIndices pi;
    pi.indices = std::move(idx);
    out.push_back(std::move(pi));
    on_object.push_back(upper_part);
  };
  if (depth >= 2 || bands < 8 || bands > 400) return keep();
  std::vector<Eigen::Vector2f> lo(static_cast<std::size_t>(bands), Eigen::Vector2f::Constant(1e9f)),
      hi(static_cast<std::size_t>(bands), Eigen::Vector2f::Constant(-1e9f));
  std::vector<int> count(static_cast<std::size_t>(bands), 0);
  for (int i : idx) {
    const Eigen::Vector3f c = coords(i);
    const auto b = static_cast<std::size_t>(std::clamp(static_cast<int>(c.z() / band), 0, bands - 1));
    lo[b] = lo[b].cwiseMin(c.head<2>());
    hi[b] = hi[b].cwiseMax(c.head<2>());
    ++count[b];
  }
  auto width = [&](int b0, int b1) {  // mean width over bands [b0, b1) that have points
    float sum = 0;
    int n = 0;
    for (int b = std::max(0, b0); b < std::min(bands, b1); ++b)
      if (count[static_cast<std::size_t>(b)] >= 3) {
        sum += (hi[static_cast<std::size_t>(b)] - lo[static_cast<std::size_t>(b)]).maxCoeff();
        ++n;
      }
    return n ? sum / static_cast<float>(n) : -1.f;
  };
  const int min_bands = static_cast<int>(0.02f / band);
  int best_b = -1;
  float best_step = 0;
  for (int b = min_bands; b <= bands - min_bands; ++b) {  // a step between band b-1 and band b
    const float below = width(b - 3, b), above = width(b, b + 3);
    if (below < 0 || above < 0) continue;
    const float step = std::abs(above - below);
    if (step >= std::max(0.015f, 0.25f * std::max(above, below)) && step > best_step) {
      best_step = step;
      best_b = b;
    }
  }
  if (best_b < 0) return keep();
  const float step_h = static_cast<float>(best_b) * band;
  // The upper part's footprint from its points clearly above the step (1 cm cells, dilated by one).
  std::unordered_map<std::int64_t, bool> foot;
  auto cell = [](const Eigen::Vector2f& q, int dx, int dy) {
    return (static_cast<std::int64_t>(std::floor(q.x() / 0.01f)) + dx) * 1000003 +
           (static_cast<std::int64_t>(std::floor(q.y() / 0.01f)) + dy);
  };
  for (int i : idx) {
    const Eigen::Vector3f c = coords(i);
    if (c.z() < step_h + 0.01f) continue;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) foot[cell(c.head<2>(), dx, dy)] = true;
  }
  // The ledge: points near the step outside that footprint; flat when most lie within 5 mm
  // of their top.
  std::vector<int> ledge_idx;
  std::vector<float> ledge;
  for (int i : idx) {
    const Eigen::Vector3f c = coords(i);
    if (c.z() < step_h - 0.02f || c.z() > step_h + 0.015f || foot.count(cell(c.head<2>(), 0, 0))) continue;
    ledge.push_back(c.z());
    ledge_idx.push_back(i);
  }
  if (ledge.size() < 20) return keep();
  std::vector<float> sorted = ledge;
  std::sort(sorted.begin(), sorted.end());
  const float ledge_top = sorted[sorted.size() * 95 / 100];
  // Flat: most of the ledge lies within 5 mm of its top, and faces up (its normals within
  // 30 deg of the table's for half of those: a support; a bottle's shoulder slopes).
  auto part = std::make_shared<PclCloud>();
  for (int i : idx) part->push_back(pts[static_cast<std::size_t>(i)]);
  std::unordered_map<int, std::size_t> local;
  for (std::size_t k = 0; k < idx.size(); ++k) local[idx[k]] = k;
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(part);
  ne.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  ne.setRadiusSearch(0.01);
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);
  std::size_t near_top = 0, facing_up = 0;
  for (std::size_t k = 0; k < ledge_idx.size(); ++k) {
    if (ledge[k] <= ledge_top - 0.005f) continue;
    ++near_top;
    const auto& nn = normals[local[ledge_idx[k]]];
    const Eigen::Vector3f nv(nn.normal_x, nn.normal_y, nn.normal_z);
    facing_up += nv.allFinite() && std::abs(nv.dot(plane.normal_C)) > std::cos(30 * M_PI / 180);
  }
  if (near_top < 0.6 * static_cast<double>(ledge.size()) || near_top < 20 || facing_up < 0.5 * near_top) return keep();
  const float split_h = ledge_top + 0.004f;
  std::vector<int> lower, upper;
  for (int i : idx) (coords(i).z() < split_h ? lower : upper).push_back(i);
  float upper_top = 0;
  Eigen::Vector2f ulo = Eigen::Vector2f::Constant(1e9f), uhi = -ulo;
  for (int i : upper) {
    const Eigen::Vector3f c = coords(i);
    upper_top = std::max(upper_top, c.z());
    ulo = ulo.cwiseMin(c.head<2>());
    uhi = uhi.cwiseMax(c.head<2>());
  }
  // A narrow part on a flat shoulder is a bottle's neck, not an item standing there: an item
  // on top is at least `stack_min_width_m` wide.
  if (static_cast<int>(lower.size()) < cp.min_points || static_cast<int>(upper.size()) < cp.min_points ||
      split_h < 0.02f || upper_top - split_h < 0.02f || (uhi - ulo).maxCoeff() < cp.stack_min_width_m)
    return keep();
  split_stack(pts, std::move(lower), plane, cp, out, on_object, upper_part, depth + 1);
  split_stack(pts, std::move(upper), plane, cp, out, on_object, true, depth + 1);
}

ClusterOutcome find_objects(const PclCloud::Ptr& cloud, const PlaneCandidate& pc, const SegmentationParams& params,
                            double tolerance_m, const StatusContext& ctx) {
  ClusterOutcome out;
  const ClusterParams& cp = params.cluster;
  // Table hull: the largest connected part of the inliers (a strip of wall or floor at table
  // height is coplanar but not the table), projected onto the plane, its 2D convex hull.
  auto table = largest_connected_part(*cloud, *pc.inliers, pc.plane);
  auto coeffs = std::make_shared<pcl::ModelCoefficients>();
  coeffs->values = {pc.plane.normal_C.x(), pc.plane.normal_C.y(), pc.plane.normal_C.z(), pc.plane.d};
  pcl::ProjectInliers<pcl::PointXYZ> proj;
  proj.setModelType(pcl::SACMODEL_PLANE);
  proj.setInputCloud(table);
  proj.setModelCoefficients(coeffs);
  auto projected = std::make_shared<PclCloud>();
  proj.filter(*projected);
  pcl::ConvexHull<pcl::PointXYZ> hull;
  hull.setDimension(2);
  hull.setInputCloud(projected);
  auto hull_pts = std::make_shared<PclCloud>();
  hull.reconstruct(*hull_pts);
  if (hull_pts->size() < 3) return out;
  for (const auto& q : *hull_pts) out.hull_C.emplace_back(q.x, q.y, q.z);

  // Points whose foot lies inside the hull (both sides: the sign is handled below) ...
  pcl::ExtractPolygonalPrismData<pcl::PointXYZ> prism;
  prism.setInputCloud(cloud);
  prism.setInputPlanarHull(hull_pts);
  prism.setHeightLimits(-cp.max_height_m, cp.max_height_m);
  pcl::PointIndices inside;
  prism.segment(inside);
  // ... and at a height above the table within [min_height, max_height].
  auto above = std::make_shared<PclCloud>();
  for (int i : inside.indices) {
    const auto& q = (*cloud)[static_cast<std::size_t>(i)];
    const float h = pc.plane.signed_distance(Eigen::Vector3f(q.x, q.y, q.z));
    if (h >= cp.min_height_m && h <= cp.max_height_m) above->push_back(q);
  }
  // Outliers matter for the objects (clusters, meshes), not for the plane fit, which is
  // robust to them: removing them here costs a fraction of a full-frame pass.
  const auto& pp = params.preprocess;
  if (pp.sor_mean_k > 0 && static_cast<int>(above->size()) > pp.sor_mean_k)
    above = detail::statistical_outlier_removal(*above, pp.sor_mean_k, pp.sor_stddev_mul,
                                                static_cast<float>(pp.voxel_leaf_m > 0 ? pp.voxel_leaf_m : 0.01));
  out.above_points = above->size();
  if (above->empty()) return out;

  auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  tree->setInputCloud(above);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance_m);
  ec.setMinClusterSize(cp.min_points);
  ec.setMaxClusterSize(cp.max_points);
  ec.setSearchMethod(tree);
  ec.setInputCloud(above);
  ec.extract(clusters);
  std::vector<bool> on_object(clusters.size(), false);  // split off the top of another: stands on it
  if (cp.split_stacks) {
    std::vector<pcl::PointIndices> split;
    on_object.clear();
    for (auto& cl : clusters) split_stack(*above, std::move(cl.indices), pc.plane, cp, split, on_object);
    clusters = std::move(split);
  }
  out.clusters_total = clusters.size();

  Eigen::Vector3f e1, e2;
  std::tie(e1, e2) = plane_basis(pc.plane.normal_C);
  double hull_area = 0;  // shoelace, in plane coordinates
  for (std::size_t k = 0; k < out.hull_C.size(); ++k) {
    const Eigen::Vector3f& a = out.hull_C[k];
    const Eigen::Vector3f& b = out.hull_C[(k + 1) % out.hull_C.size()];
    hull_area += 0.5 * (double(a.dot(e1)) * b.dot(e2) - double(b.dot(e1)) * a.dot(e2));
  }
  hull_area = std::abs(hull_area);
  // The plane's scatter by cells of the plane: each cell's sum of squared distances and count.
  const float bump_cell = std::max(0.01f, static_cast<float>(cp.bump_cell_m));
  std::unordered_map<std::uint64_t, std::pair<double, int>> scatter;
  auto scatter_key = [](int i, int j) {
    return (std::uint64_t{static_cast<std::uint32_t>(i)} << 32) | static_cast<std::uint32_t>(j);
  };
  auto cell_of = [&](float x) { return static_cast<int>(std::floor(x / bump_cell)); };
  if (cp.bump_sigmas > 0)
    for (const auto& q : *table) {
      const Eigen::Vector3f p(q.x, q.y, q.z);
      const double d = pc.plane.signed_distance(p);
      auto& c = scatter[scatter_key(cell_of(p.dot(e1)), cell_of(p.dot(e2)))];
      c.first += d * d;
      ++c.second;
    }
  // The scatter around a footprint [lo, hi] in (e1, e2): its cells and one more around; 0
  // where too few of the plane's points lie there to tell.
  auto scatter_around = [&](const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
    double sum = 0;
    int count = 0;
    for (int i = cell_of(lo.x()) - 1; i <= cell_of(hi.x()) + 1; ++i)
      for (int j = cell_of(lo.y()) - 1; j <= cell_of(hi.y()) + 1; ++j) {
        const auto it = scatter.find(scatter_key(i, j));
        if (it == scatter.end()) continue;
        sum += it->second.first;
        count += it->second.second;
      }
    return count >= 30 ? std::sqrt(sum / count) : 0.0;
  };
  if (hull_area < params.plane.min_support_area_m2) {  // a cap or a face, not a support
    out.clusters_total = 0;
    return out;
  }
  const BorderIndex border(ctx, pc.plane, static_cast<float>(cp.min_height_m));
  const float reach = ctx.reach;
  for (std::size_t ci = 0; ci < clusters.size(); ++ci) {
    const auto& cl = clusters[ci];
    ObjectSegment obj;
    obj.points_C.reserve(cl.indices.size());
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = Eigen::Vector3f::Constant(-1e9f);
    Eigen::Vector3f plo = lo, phi = hi;  // extents along (e1, e2, n)
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int i : cl.indices) {
      const auto& q = (*above)[static_cast<std::size_t>(i)];
      Eigen::Vector3f p(q.x, q.y, q.z);
      obj.points_C.push_back(p);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
      Eigen::Vector3f t(p.dot(e1), p.dot(e2), pc.plane.signed_distance(p));
      plo = plo.cwiseMin(t);
      phi = phi.cwiseMax(t);
      sum += p.cast<double>();
    }
    // Height from the table (not from the lowest point seen: the base is cut at min_height).
    const float extent = std::max({phi.x() - plo.x(), phi.y() - plo.y(), phi.z()});
    // Floats: not standing on this plane. A round object lying down, seen from above, shows
    // nothing below its widest point: half its width may be hidden.
    const float gap =
        std::max(static_cast<float>(cp.max_support_gap_m), 0.5f * std::min(phi.x() - plo.x(), phi.y() - plo.y()));
    if (plo.z() > static_cast<float>(cp.min_height_m) + gap && !on_object[ci]) continue;
    const bool at_height_limit = phi.z() > static_cast<float>(cp.max_height_m) - reach;
    if (extent > cp.max_extent_m || at_height_limit) {  // furniture: counts against the plane as a table
      out.furniture_points += cl.indices.size();
      ++out.furniture;
      if (extent > cp.max_extent_m) continue;
    }
    if (extent < cp.min_extent_m) continue;
    // A support is larger than what it supports (rejects the cap of a can taken for a table).
    if ((phi.x() - plo.x()) * (phi.y() - plo.y()) > 0.5 * hull_area) continue;
    obj.centroid_C = (sum / static_cast<double>(cl.indices.size())).cast<float>();
    obj.bbox_min_C = lo;
    obj.bbox_max_C = hi;
    obj.height_m = phi.z();
    obj.fragment = extent < cp.fragment_m || phi.z() < cp.fragment_height_m ||
                   static_cast<int>(obj.points_C.size()) < 2 * cp.min_points;
    if (!obj.fragment && cp.bump_sigmas > 0 && phi.z() < 0.1f)  // (tall objects are never bumps)
      obj.fragment = phi.z() < cp.bump_sigmas * scatter_around(plo, phi);
    int at_border = 0;
    bool at_crop = false, at_range = false;
    for (const auto& p : obj.points_C) {
      at_border += at_border < 2 && border.near(p);
      if (ctx.crop)
        at_crop = at_crop || ((p - ctx.crop_min).array() < reach).any() || ((ctx.crop_max - p).array() < reach).any();
      if (ctx.max_range > 0) at_range = at_range || p.norm() > ctx.max_range - reach;
    }
    if (at_border >= 2) obj.cut_by.push_back("image_border");
    if (at_crop) obj.cut_by.push_back("crop_box");
    if (at_range) obj.cut_by.push_back("max_range");
    if (at_height_limit) obj.cut_by.push_back("height_limit");
    out.objects.push_back(std::move(obj));
  }
  std::stable_sort(out.objects.begin(), out.objects.end(), [](const ObjectSegment& a, const ObjectSegment& b) {
    return a.points_C.size() > b.points_C.size();
  });
  for (std::size_t k = 0; k < out.objects.size(); ++k) out.objects[k].id = static_cast<int>(k);
  return out;
}

void estimate_normals(ObjectSegment& obj, double radius_m) {
  auto pts = std::make_shared<PclCloud>();
  for (const auto& p : obj.points_C) pts->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(pts);
  ne.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  ne.setRadiusSearch(radius_m);
  ne.setViewPoint(0, 0, 0);  // the sensor is at the camera frame's origin
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);
  obj.normals_C.resize(obj.points_C.size());
  for (std::size_t i = 0; i < obj.points_C.size(); ++i) {
    Eigen::Vector3f n(normals[i].normal_x, normals[i].normal_y, normals[i].normal_z);
    // Too few neighbours: fall back to the direction towards the sensor.
    obj.normals_C[i] = n.allFinite() && n.norm() > 0.5f ? n.normalized() : (-obj.points_C[i]).normalized();
  }
}

void label_input(const Cloud& input, Scene& scene, const SegmentationParams& params, double tolerance_m) {
  scene.labels.assign(input.size(), 0);
  const Plane& plane = scene.plane;
  const float table_band = static_cast<float>(params.plane.distance_threshold_m);
  // Object pixels reach down to about half the table band: below that a point is the table.
  const float object_floor = 0.5f * table_band;
  const float r = static_cast<float>(tolerance_m);
  // The table label only inside the table's outline (a floor or wall at table height is not
  // the table): a convex polygon test in plane coordinates.
  Eigen::Vector3f e1, e2;
  std::tie(e1, e2) = plane_basis(plane.normal_C);
  std::vector<Eigen::Vector2f> hull;
  for (const auto& q : scene.table_hull_C) hull.emplace_back(q.dot(e1), q.dot(e2));
  float orientation = 0;
  for (std::size_t k = 0; k < hull.size(); ++k) {
    const auto& a = hull[k];
    const auto& b = hull[(k + 1) % hull.size()];
    orientation += a.x() * b.y() - a.y() * b.x();
  }
  auto inside_table = [&](const Eigen::Vector3f& p) {
    const Eigen::Vector2f q(p.dot(e1), p.dot(e2));
    for (std::size_t k = 0; k < hull.size(); ++k) {
      const Eigen::Vector2f a = hull[k], b = hull[(k + 1) % hull.size()];
      const float cross = (b.x() - a.x()) * (q.y() - a.y()) - (b.y() - a.y()) * (q.x() - a.x());
      if (cross * orientation < 0) return false;
    }
    return true;
  };
  auto all = std::make_shared<PclCloud>();
  std::vector<std::uint16_t> owner;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = Eigen::Vector3f::Constant(-1e9f);
  for (const auto& obj : scene.objects) {
    for (const auto& p : obj.points_C) {
      all->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
      owner.push_back(static_cast<std::uint16_t>(obj.id + 2));
    }
    lo = lo.cwiseMin(obj.bbox_min_C);
    hi = hi.cwiseMax(obj.bbox_max_C);
  }
  // Object boxes reach down to the table: grow them by the tolerance and the cut-off height.
  const Eigen::Vector3f pad = Eigen::Vector3f::Constant(r + static_cast<float>(params.cluster.min_height_m));
  lo -= pad;
  hi += pad;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(all);
  // Each point on its own (the tree's queries are const): blocks of rows on any worker.
  constexpr std::size_t kBlock = 4096;
  parallel_for((input.size() + kBlock - 1) / kBlock, params.threads, [&](std::size_t b, std::size_t) {
    std::vector<int> idx(1);
    std::vector<float> d2(1);
    for (std::size_t i = b * kBlock; i < std::min(input.size(), (b + 1) * kBlock); ++i) {
      const Eigen::Vector3f& p = input.points[i];
      if (!is_finite(p)) continue;
      const float h = plane.signed_distance(p);
      if (h > object_floor && (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all() &&
          tree.nearestKSearch(pcl::PointXYZ(p.x(), p.y(), p.z()), 1, idx, d2) == 1 && d2[0] <= r * r) {
        scene.labels[i] = owner[static_cast<std::size_t>(idx[0])];
        continue;
      }
      if (std::abs(h) <= table_band && inside_table(p)) scene.labels[i] = 1;
    }
  });
  for (auto& obj : scene.objects) obj.input_point_count = 0;
  for (auto l : scene.labels)
    if (l >= 2) ++scene.objects[l - 2].input_point_count;
}

}  // namespace

TargetSelector TargetSelector::parse(const std::string& text) {
  TargetSelector s;
  if (text == "best") return s;
  if (text == "largest") {
    s.mode = Mode::kLargest;
    return s;
  }
  if (text == "nearest") {
    s.mode = Mode::kNearest;
    return s;
  }
  try {
    std::size_t used = 0;
    const int k = std::stoi(text, &used);
    if (used == text.size() && k >= 0) {
      s.mode = Mode::kIndex;
      s.index = k;
      return s;
    }
  } catch (const std::exception&) {
  }
  throw Error(ErrorKind::kUsage,
              "--object expects 'best', 'largest', 'nearest' or an object id K >= 0, got '" + text + "'");
}

Scene segment_scene(const Cloud& input, const SegmentationParams& params) {
  Scene scene;
  auto t0 = Clock::now();
  PreprocessParams frame_params = params.preprocess;
  frame_params.sor_mean_k = 0;  // applied to the points above the table instead (find_objects)
  PclCloud::Ptr cloud = detail::preprocess_pcl(input, frame_params);
  scene.filtered_point_count = cloud->size();
  scene.times.preprocess_ms = ms_since(t0);
  const double leaf = params.preprocess.voxel_leaf_m;
  const double tolerance = params.cluster.tolerance_m > 0 ? params.cluster.tolerance_m : (leaf > 0 ? 2.5 * leaf : 0.01);
  const std::size_t min_inliers =
      static_cast<std::size_t>(params.plane.min_inlier_fraction * static_cast<double>(cloud->size()));

  // Candidate planes, largest first, each scored by what stands on it (see the header).
  const bool auto_up = !params.plane.up_hint_C;
  const bool both_senses = auto_up && !input.organized();  // an organized view sees its support's top
  const StatusContext ctx = make_status_context(input, params);
  struct Scored {
    PlaneCandidate plane;
    ClusterOutcome outcome;
  };
  std::vector<Scored> scored;
  // A cloud no larger than an object (an object scanned alone, as PCL's correspondence-grouping
  // milk carton) has planes too: its own faces. A support holds what stands on it over its
  // outline, while an object's face has the rest of the object beside its outline. In such a
  // cloud, a plane with less than half of the points above it over its outline is a face and
  // no candidate. (What lies below a plane says nothing: a table's apron or legs, seen from a
  // low view past its edge, are below a support too.)
  pcl::PointXYZ lo, hi;
  if (!cloud->empty()) pcl::getMinMax3D(*cloud, lo, hi);
  const float cloud_extent = cloud->empty() ? 0.f : (hi.getVector3fMap() - lo.getVector3fMap()).maxCoeff();
  const bool object_sized = cloud_extent <= params.cluster.max_extent_m;
  int faces = 0;
  auto is_face = [&](const Plane& plane, const ClusterOutcome& o) {
    if (!object_sized) return false;
    std::size_t above = 0;
    for (const auto& q : *cloud) {
      const float h = plane.signed_distance(Eigen::Vector3f(q.x, q.y, q.z));
      above += h >= params.cluster.min_height_m && h <= params.cluster.max_height_m;
    }
    return 2 * o.above_points < above;
  };
  PclCloud::Ptr remaining = cloud;
  const int max_planes = std::max(1, params.plane.max_candidates);
  for (int attempt = 0; attempt < max_planes; ++attempt) {
    auto t1 = Clock::now();
    auto cand = fit_plane(remaining, params.plane, min_inliers);
    scene.times.plane_ms += ms_since(t1);
    if (!cand) break;
    // Objects are searched in the whole filtered cloud, inliers mapped back to it.
    auto t2 = Clock::now();
    PlaneCandidate full = *cand;
    if (remaining != cloud) {
      full.inliers = std::make_shared<pcl::PointIndices>();
      for (std::size_t i = 0; i < cloud->size(); ++i) {
        const auto& q = (*cloud)[i];
        if (std::abs(full.plane.signed_distance(Eigen::Vector3f(q.x, q.y, q.z))) <= params.plane.distance_threshold_m)
          full.inliers->indices.push_back(static_cast<int>(i));
      }
    }
    const std::size_t this_plane = scored.size();  // its senses' entries start here
    for (int sense = 0; sense < (both_senses ? 2 : 1); ++sense) {
      PlaneCandidate oriented = full;
      if (sense == 1) {
        oriented.plane.normal_C = -full.plane.normal_C;
        oriented.plane.d = -full.plane.d;
      }
      // A camera's own view never stands on its support: a plane through the sensor is seen edge-on.
      if (input.organized() && oriented.plane.d < 0.05f) continue;
      const auto& sensors = params.plane.sensors_C;
      if (!sensors.empty() && std::none_of(sensors.begin(), sensors.end(), [&](const Eigen::Vector3f& o) {
            return oriented.plane.signed_distance(o) >= 0.05f;
          }))
        continue;
      ClusterOutcome o = find_objects(cloud, oriented, params, tolerance, ctx);
      if (is_face(oriented.plane, o)) {
        ++faces;
        continue;
      }
      scored.push_back({std::move(oriented), std::move(o)});
    }
    scene.times.cluster_ms += ms_since(t2);
    // The first plane with an object seen whole on it and no furniture is the table (the
    // common case: a table top larger than anything else in view): no need to look further.
    // A floor carries furniture, a wall nothing: those make the search go on. (Either sense
    // of the plane, for an unorganized cloud.)
    if (std::any_of(scored.begin() + static_cast<std::ptrdiff_t>(this_plane), scored.end(),
                    [](const Scored& c) { return c.outcome.complete() > 0 && c.outcome.furniture == 0; }))
      break;
    // Remove this plane's inliers and look for the next one.
    auto rest = std::make_shared<PclCloud>();
    pcl::ExtractIndices<pcl::PointXYZ> ex;
    ex.setInputCloud(remaining);
    ex.setIndices(cand->inliers);
    ex.setNegative(true);
    ex.filter(*rest);
    remaining = rest;
  }
  if (scored.empty() && faces > 0)
    throw Error(ErrorKind::kNoPlane,
                "no support plane: the cloud is object-sized (" +
                    std::to_string(static_cast<int>(std::lround(1000 * cloud_extent))) + " mm) and " +
                    (faces == 1 ? "its one plane has" : "each of its " + std::to_string(faces) + " planes has") +
                    " most of the cloud below it or beside its outline: faces of an object, not a table");
  if (scored.empty()) {
    std::size_t behind = 0;
    for (const auto& q : *cloud) behind += q.z < 0;
    const std::string hint =
        !auto_up && 2 * behind > cloud->size()
            ? "; most points have z < 0: this cloud is not in the camera optical frame (z forward), "
              "give the table's up direction in its frame with --up"
            : "";
    const std::string where = auto_up
                                  ? std::string("no plane")
                                  : "no plane within " + std::to_string(static_cast<int>(params.plane.max_angle_deg)) +
                                        " deg of the up direction";
    throw Error(ErrorKind::kNoPlane, "no support plane: " + where + " holds " +
                                         std::to_string(static_cast<int>(100 * params.plane.min_inlier_fraction)) +
                                         "% of the " + std::to_string(cloud->size()) +
                                         " filtered points (is there a table in view? see --max-range, --crop" +
                                         (auto_up ? ", --up" : ", --up, --plane-angle") + ")" + hint);
  }
  // The best score; a tie keeps the earlier (larger) plane.
  std::size_t best = 0;
  for (std::size_t k = 1; k < scored.size(); ++k)
    if (scored[k].outcome.score() > scored[best].outcome.score()) best = k;
  const bool any_object = std::any_of(scored.begin(), scored.end(), [](const Scored& c) {
    return std::any_of(c.outcome.objects.begin(), c.outcome.objects.end(), [](const auto& o) { return !o.fragment; });
  });
  if (scored[best].outcome.score() <= 0 && any_object) {
    // Nothing seen whole anywhere: the plane with the most object points (not fragments).
    auto points = [](const ClusterOutcome& o) {
      std::size_t n = 0;
      for (const auto& ob : o.objects) n += ob.fragment ? 0 : ob.points_C.size();
      return n;
    };
    best = 0;
    for (std::size_t k = 1; k < scored.size(); ++k)
      if (points(scored[k].outcome) > points(scored[best].outcome)) best = k;
  }
  for (std::size_t k = 0; k < scored.size(); ++k) {
    const std::size_t i = k == 0 ? best : (k <= best ? k - 1 : k);
    const auto& o = scored[i].outcome;
    Scene::Candidate c;
    c.plane = scored[i].plane.plane;
    c.score = o.score();
    c.complete = o.complete();
    c.cut = static_cast<int>(o.objects.size()) - c.complete;
    c.furniture = o.furniture;
    scene.candidates.push_back(c);
  }
  // What was tried, for an error: how many planes (each side counted), and the largest's
  // counts (one clause, not one per plane: a cloud of an object alone tries eight).
  auto tried = [&] {
    std::size_t top = 0;
    for (std::size_t i = 1; i < scored.size(); ++i)
      if (scored[i].plane.plane.inlier_count > scored[top].plane.plane.inlier_count) top = i;
    const ClusterOutcome& o = scored[top].outcome;
    return std::to_string(scored.size()) + (scored.size() == 1 ? " plane" : " planes") +
           " tried; the largest: " + std::to_string(scored[top].plane.plane.inlier_count) + " inliers, " +
           std::to_string(o.above_points) + " points above it in " + std::to_string(o.clusters_total) + " clusters, " +
           std::to_string(o.objects.size()) + " of them within the size bounds" +
           (faces > 0 ? "; " + std::to_string(faces) + " more taken for faces of an object-sized cloud" : "");
  };
  const PlaneCandidate& chosen = scored[best].plane;
  ClusterOutcome& outcome = scored[best].outcome;
  scene.plane = chosen.plane;
  scene.table_hull_C = outcome.hull_C;
  // Nothing stands on any plane. Without an up direction a wall is as much a plane as an
  // empty table: the largest plane facing a level camera's up (within 75 deg of -y) is taken
  // for a table (no object on it), anything else for no support plane at all.
  if (auto_up &&
      std::none_of(scored.begin(), scored.end(), [](const Scored& c) { return !c.outcome.objects.empty(); }) &&
      scored[0].plane.plane.normal_C.dot(Eigen::Vector3f(0, -1, 0)) < std::cos(75 * M_PI / 180))
    throw Error(ErrorKind::kNoPlane, "no support plane: no object stands on any plane found (" + tried() +
                                         "); is there a table in view? see --up, --crop, --max-range, --no-table");
  if (outcome.objects.empty())
    throw Error(ErrorKind::kNoObject,
                "a support plane was found but no object on it (" + tried() + "; size bounds " +
                    std::to_string(static_cast<int>(std::lround(1000 * params.cluster.min_extent_m))) + ".." +
                    std::to_string(static_cast<int>(std::lround(1000 * params.cluster.max_extent_m))) +
                    " mm, at least " + std::to_string(params.cluster.min_points) + " points)");
  {  // The one line that says which plane was taken and why, and the doubts about it.
    const Eigen::Vector3f& n = scene.plane.normal_C;
    char line[400];
    std::snprintf(line, sizeof line,
                  "support plane: normal (%.3f, %.3f, %.3f), %.3f m from the origin, %zu inliers; %zu object(s) on "
                  "it, %d seen whole%s; best of %zu candidate(s)%s",
                  n.x(), n.y(), n.z(), scene.plane.d, scene.plane.inlier_count, outcome.objects.size(),
                  outcome.complete(),
                  outcome.furniture ? (", " + std::to_string(outcome.furniture) + " furniture").c_str() : "",
                  scored.size(), auto_up ? " (no up direction given)" : " (within --plane-angle of --up)");
    scene.plane_report = line;
    if (outcome.complete() == 0)
      scene.warnings.push_back(
          "support plane doubtful: no object on any candidate plane is seen whole (cut by the "
          "image border, the crop box or a limit, or a fragment); check segments.json and the "
          "overlay, give --up or --crop");
    if (scene.candidates.size() > 1) {
      const Scene::Candidate& a = scene.candidates[0];
      for (std::size_t k = 1; k < scene.candidates.size(); ++k) {
        const Scene::Candidate& c = scene.candidates[k];
        const bool same = c.plane.normal_C.dot(a.plane.normal_C) > std::cos(10 * M_PI / 180) &&
                          std::abs(c.plane.d - a.plane.d) < 0.03f;
        if (!same && a.score > 0 && c.score >= 0.5 * a.score && c.complete > 0) {
          std::snprintf(line, sizeof line,
                        "support plane doubtful: another plane, normal (%.3f, %.3f, %.3f) at %.3f m, carries %d "
                        "object(s) seen whole (score %.0f against %.0f); give --up to choose",
                        c.plane.normal_C.x(), c.plane.normal_C.y(), c.plane.normal_C.z(), c.plane.d, c.complete,
                        c.score, a.score);
          scene.warnings.push_back(line);
          break;
        }
      }
    }
    if (params.plane.up_hint_C) {
      const double angle = std::acos(std::clamp(n.dot(params.plane.up_hint_C->normalized()), -1.f, 1.f)) * 180.0 / M_PI;
      if (angle > params.plane.max_angle_deg - 3.0) {
        std::snprintf(line, sizeof line,
                      "support plane doubtful: its normal is %.1f deg from --up, at the --plane-angle limit of %.0f "
                      "deg (a plane cut at an angle through the scene?)",
                      angle, params.plane.max_angle_deg);
        scene.warnings.push_back(line);
      }
    }
  }
  scene.objects = std::move(outcome.objects);

  auto t3 = Clock::now();
  const double radius =
      params.cluster.normal_radius_m > 0 ? params.cluster.normal_radius_m : (leaf > 0 ? 3 * leaf : 0.015);
  for (auto& obj : scene.objects) estimate_normals(obj, radius);
  scene.times.normals_ms = ms_since(t3);

  auto t4 = Clock::now();
  label_input(input, scene, params, tolerance);
  scene.times.labels_ms = ms_since(t4);
  return scene;
}

namespace {

/// "object 1 (complete, 412 px away), object 0 (cut, 530 px away)": the objects nearest a
/// pixel, by their labelled pixels' centroid.
std::string nearest_objects(const Scene& scene, const Cloud& input, int u0, int v0) {
  std::vector<Eigen::Vector3d> acc(scene.objects.size(), Eigen::Vector3d::Zero());
  for (int v = 0; v < input.height; ++v)
    for (int u = 0; u < input.width; ++u) {
      const auto l = scene.labels[static_cast<std::size_t>(v) * input.width + u];
      if (l >= 2 && l - 2 < static_cast<int>(acc.size())) acc[l - 2] += Eigen::Vector3d(u, v, 1);
    }
  std::vector<std::pair<double, int>> by_distance;
  for (std::size_t k = 0; k < acc.size(); ++k)
    if (acc[k].z() > 0)
      by_distance.emplace_back((acc[k].head<2>() / acc[k].z() - Eigen::Vector2d(u0, v0)).norm(), static_cast<int>(k));
  std::sort(by_distance.begin(), by_distance.end());
  std::string out;
  for (std::size_t k = 0; k < by_distance.size() && k < 3; ++k) {
    const auto& o = scene.objects[static_cast<std::size_t>(by_distance[k].second)];
    out += (k ? ", " : "") + std::string("object ") + std::to_string(o.id) + " (" + o.status() + ", centre " +
           std::to_string(static_cast<int>(std::lround(by_distance[k].first))) + " px away)";
  }
  return out.empty() ? "no object has pixels in this image" : "nearest: " + out;
}

std::string describe(const ObjectSegment& o) {
  std::string why;
  for (const auto& c : o.cut_by) why += (why.empty() ? "" : ", ") + c;
  return "object " + std::to_string(o.id) + " (" + std::to_string(o.points_C.size()) + " points) is " +
         (o.fragment ? std::string("a fragment (largest side under the fragment size)") : "cut by " + why);
}

}  // namespace

int choose_target(const Scene& scene, const Cloud& input, const TargetSelector& sel,
                  std::vector<std::string>* warnings) {
  using Mode = TargetSelector::Mode;
  if (scene.objects.empty()) throw Error(ErrorKind::kNoObject, "no object to choose from");
  auto doubt = [&](int id, const std::string& why) {
    const auto& o = scene.objects[static_cast<std::size_t>(id)];
    if (warnings && !o.complete()) warnings->push_back("target doubtful: " + describe(o) + why);
    return id;
  };
  switch (sel.mode) {
    case Mode::kBest: {
      // The biggest in the picture: the most input points (pixels), not the most voxels (a
      // glass seen from above shows its inside too).
      int best = -1;
      for (const auto& o : scene.objects)
        if (o.complete() &&
            (best < 0 || o.input_point_count > scene.objects[static_cast<std::size_t>(best)].input_point_count))
          best = o.id;
      if (best >= 0) return best;
      for (const auto& o : scene.objects)
        if (!o.fragment) return doubt(o.id, "; no object is seen whole, so the largest was taken");
      return doubt(0, "; every object is a fragment");
    }
    case Mode::kLargest:
      return doubt(0, "");  // objects are sorted by size
    case Mode::kNearest: {
      int best = 0;
      for (const auto& o : scene.objects)
        if (o.centroid_C.norm() < scene.objects[static_cast<std::size_t>(best)].centroid_C.norm()) best = o.id;
      return doubt(best, "");
    }
    case Mode::kIndex:
      if (sel.index < 0 || sel.index >= static_cast<int>(scene.objects.size()))
        throw Error(ErrorKind::kUsage, "--object " + std::to_string(sel.index) + ": only " +
                                           std::to_string(scene.objects.size()) + " object(s) found (ids 0.." +
                                           std::to_string(scene.objects.size() - 1) + ")");
      return doubt(sel.index, "");
    case Mode::kPixel: {
      if (!input.organized())
        throw Error(ErrorKind::kUsage, "--object-pixel needs an organized cloud or a depth image");
      if (sel.pixel_u < 0 || sel.pixel_v < 0 || sel.pixel_u >= input.width || sel.pixel_v >= input.height)
        throw Error(ErrorKind::kUsage, "--object-pixel " + std::to_string(sel.pixel_u) + "," +
                                           std::to_string(sel.pixel_v) + " is outside the " +
                                           std::to_string(input.width) + "x" + std::to_string(input.height) + " image");
      // The pixel itself, else the nearest object pixel within 10 px.
      int best = -1;
      long best_d2 = 101;
      for (int dv = -10; dv <= 10; ++dv)
        for (int du = -10; du <= 10; ++du) {
          const int u = sel.pixel_u + du, v = sel.pixel_v + dv;
          if (u < 0 || v < 0 || u >= input.width || v >= input.height) continue;
          const auto l = scene.labels[static_cast<std::size_t>(v) * input.width + u];
          const long d2 = long(du) * du + long(dv) * dv;
          if (l >= 2 && d2 < best_d2) {
            best_d2 = d2;
            best = l - 2;
          }
        }
      if (best < 0) {
        const auto l = scene.labels[static_cast<std::size_t>(sel.pixel_v) * input.width + sel.pixel_u];
        throw Error(ErrorKind::kUsage,
                    "--object-pixel " + std::to_string(sel.pixel_u) + "," + std::to_string(sel.pixel_v) +
                        ": no object within 10 px of that pixel (it is " +
                        (l == 1 ? "on the table" : "neither table nor object: background, or missing depth") + "); " +
                        nearest_objects(scene, input, sel.pixel_u, sel.pixel_v));
      }
      return doubt(best, "");
    }
  }
  return 0;
}

std::size_t unaccounted_points_near(const Scene& scene, const Cloud& input, int id, float margin_m,
                                    float min_height_m, float max_height_m) {
  if (!scene.has_table || id < 0 || static_cast<std::size_t>(id) >= scene.objects.size() ||
      scene.labels.size() != input.size())
    return 0;
  const ObjectSegment& o = scene.objects[static_cast<std::size_t>(id)];
  const Eigen::Vector3f lo = o.bbox_min_C.array() - margin_m, hi = o.bbox_max_C.array() + margin_m;
  std::size_t count = 0;
  for (std::size_t i = 0; i < input.size(); ++i) {
    if (scene.labels[i] != 0) continue;
    const Eigen::Vector3f& p = input.points[i];
    if (!is_finite(p) || (p.array() < lo.array()).any() || (p.array() > hi.array()).any()) continue;
    const float h = scene.plane.signed_distance(p);
    count += h >= min_height_m && h <= max_height_m;
  }
  return count;
}

}  // namespace graspga
