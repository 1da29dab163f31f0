#include "graspga/perception/segmentation.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/project_inliers.h>
#include <pcl/features/normal_3d.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/extract_polygonal_prism_data.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/surface/convex_hull.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "graspga/core/error.hpp"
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

/// RANSAC for a plane whose normal is within max_angle of the up hint, on `cloud`.
std::optional<PlaneCandidate> fit_plane(const PclCloud::Ptr& cloud, const PlaneParams& p, std::size_t min_inliers) {
  if (cloud->size() < 3) return std::nullopt;
  pcl::SACSegmentation<pcl::PointXYZ> seg;  // deterministic: PCL seeds its RNG with a constant
  seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setAxis(p.up_hint_C.normalized());
  seg.setEpsAngle(p.max_angle_deg * M_PI / 180.0);
  seg.setDistanceThreshold(p.distance_threshold_m);
  seg.setMaxIterations(p.max_iterations);
  seg.setOptimizeCoefficients(true);
  seg.setInputCloud(cloud);
  PlaneCandidate c;
  c.inliers = std::make_shared<pcl::PointIndices>();
  pcl::ModelCoefficients coeffs;
  seg.segment(*c.inliers, coeffs);
  if (c.inliers->indices.size() < std::max<std::size_t>(min_inliers, 3) || coeffs.values.size() != 4)
    return std::nullopt;
  Eigen::Vector3f n(coeffs.values[0], coeffs.values[1], coeffs.values[2]);
  float d = coeffs.values[3];
  const float norm = n.norm();
  if (!(norm > 0)) return std::nullopt;
  n /= norm;
  d /= norm;
  if (d < 0) {  // orient towards the camera origin
    n = -n;
    d = -d;
  }
  // setOptimizeCoefficients refits without the angle constraint: check it again.
  if (std::acos(std::clamp(n.dot(p.up_hint_C.normalized()), -1.f, 1.f)) > p.max_angle_deg * M_PI / 180.0)
    return std::nullopt;
  c.plane.normal_C = n;
  c.plane.d = d;
  c.plane.inlier_count = c.inliers->indices.size();
  return c;
}

/// Orthonormal basis (e1, e2) of the plane, for extents measured along the table.
std::pair<Eigen::Vector3f, Eigen::Vector3f> plane_basis(const Eigen::Vector3f& n) {
  Eigen::Vector3f a = std::abs(n.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY();
  Eigen::Vector3f e1 = (a - a.dot(n) * n).normalized();
  return {e1, n.cross(e1)};
}

/// Inliers in the largest 8-connected region of a 2 cm occupancy grid in the plane.
PclCloud::Ptr largest_connected_part(const PclCloud& cloud, const pcl::PointIndices& inliers, const Plane& plane) {
  const auto [e1, e2] = plane_basis(plane.normal_C);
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
};

ClusterOutcome find_objects(const PclCloud::Ptr& cloud, const PlaneCandidate& pc, const SegmentationParams& params,
                            double tolerance_m) {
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
  out.clusters_total = clusters.size();

  const auto [e1, e2] = plane_basis(pc.plane.normal_C);
  double hull_area = 0;  // shoelace, in plane coordinates
  for (std::size_t k = 0; k < out.hull_C.size(); ++k) {
    const Eigen::Vector3f& a = out.hull_C[k];
    const Eigen::Vector3f& b = out.hull_C[(k + 1) % out.hull_C.size()];
    hull_area += 0.5 * (double(a.dot(e1)) * b.dot(e2) - double(b.dot(e1)) * a.dot(e2));
  }
  hull_area = std::abs(hull_area);
  for (const auto& cl : clusters) {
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
    if (extent < cp.min_extent_m || extent > cp.max_extent_m) continue;
    if (plo.z() > cp.min_height_m + cp.max_support_gap_m) continue;  // floats: not standing on this plane
    // A support is larger than what it supports (rejects the cap of a can taken for a table).
    if ((phi.x() - plo.x()) * (phi.y() - plo.y()) > 0.5 * hull_area) continue;
    obj.centroid_C = (sum / static_cast<double>(cl.indices.size())).cast<float>();
    obj.bbox_min_C = lo;
    obj.bbox_max_C = hi;
    obj.height_m = phi.z();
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
  const auto [e1, e2] = plane_basis(plane.normal_C);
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
  std::vector<int> idx(1);
  std::vector<float> d2(1);
  for (std::size_t i = 0; i < input.size(); ++i) {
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
  for (auto& obj : scene.objects) obj.input_point_count = 0;
  for (auto l : scene.labels)
    if (l >= 2) ++scene.objects[l - 2].input_point_count;
}

}  // namespace

TargetSelector TargetSelector::parse(const std::string& text) {
  TargetSelector s;
  if (text == "largest") return s;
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
  throw Error(ErrorKind::kUsage, "--object expects 'largest', 'nearest' or an object id K >= 0, got '" + text + "'");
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

  // Up to three horizontal planes, largest first: the first with objects on it is the table
  // (a floor seen past the table edge, or a shelf, may be larger but carry nothing).
  PclCloud::Ptr remaining = cloud;
  std::optional<PlaneCandidate> chosen;
  ClusterOutcome outcome;
  std::string tried;
  for (int attempt = 0; attempt < 3; ++attempt) {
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
    ClusterOutcome o = find_objects(cloud, full, params, tolerance);
    scene.times.cluster_ms += ms_since(t2);
    tried += (tried.empty() ? "" : "; ") + std::to_string(full.plane.inlier_count) + " inliers, " +
             std::to_string(o.above_points) + " points above, " + std::to_string(o.clusters_total) + " clusters, " +
             std::to_string(o.objects.size()) + " standing on it within the size bounds";
    if (!chosen) {  // keep the largest plane for the error message and fallback
      chosen = full;
      outcome = o;
    }
    if (!o.objects.empty()) {
      chosen = full;
      outcome = std::move(o);
      break;
    }
    // Remove this plane's inliers and look for the next one.
    auto rest = std::make_shared<PclCloud>();
    pcl::ExtractIndices<pcl::PointXYZ> ex;
    ex.setInputCloud(remaining);
    ex.setIndices(cand->inliers);
    ex.setNegative(true);
    ex.filter(*rest);
    remaining = rest;
  }
  if (!chosen) {
    std::size_t behind = 0;
    for (const auto& q : *cloud) behind += q.z < 0;
    const std::string hint =
        2 * behind > cloud->size()
            ? "; most points have z < 0: this cloud is not in the camera optical frame (z forward), "
              "give the table's up direction in its frame with --up"
            : "";
    throw Error(ErrorKind::kNoPlane,
                "no support plane: no plane within " + std::to_string(static_cast<int>(params.plane.max_angle_deg)) +
                    " deg of the up direction holds " +
                    std::to_string(static_cast<int>(100 * params.plane.min_inlier_fraction)) + "% of the " +
                    std::to_string(cloud->size()) +
                    " filtered points (is the camera looking down at a table? see --up, --plane-angle, --max-range)" +
                    hint);
  }
  scene.plane = chosen->plane;
  scene.table_hull_C = outcome.hull_C;
  if (outcome.objects.empty())
    throw Error(ErrorKind::kNoObject, "a support plane was found but no object on it (" + tried + "; size bounds " +
                                          std::to_string(params.cluster.min_extent_m) + ".." +
                                          std::to_string(params.cluster.max_extent_m) + " m, at least " +
                                          std::to_string(params.cluster.min_points) + " points)");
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

int choose_target(const Scene& scene, const Cloud& input, const TargetSelector& sel) {
  using Mode = TargetSelector::Mode;
  if (scene.objects.empty()) throw Error(ErrorKind::kNoObject, "no object to choose from");
  switch (sel.mode) {
    case Mode::kLargest:
      return 0;  // objects are sorted by size
    case Mode::kNearest: {
      int best = 0;
      for (const auto& o : scene.objects)
        if (o.centroid_C.norm() < scene.objects[static_cast<std::size_t>(best)].centroid_C.norm()) best = o.id;
      return best;
    }
    case Mode::kIndex:
      if (sel.index < 0 || sel.index >= static_cast<int>(scene.objects.size()))
        throw Error(ErrorKind::kUsage, "--object " + std::to_string(sel.index) + ": only " +
                                           std::to_string(scene.objects.size()) + " object(s) found (ids 0.." +
                                           std::to_string(scene.objects.size() - 1) + ")");
      return sel.index;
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
      if (best < 0)
        throw Error(ErrorKind::kUsage, "--object-pixel " + std::to_string(sel.pixel_u) + "," +
                                           std::to_string(sel.pixel_v) + ": no object within 10 px of that pixel");
      return best;
    }
  }
  return 0;
}

}  // namespace graspga
