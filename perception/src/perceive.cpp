#include "graspga/perception/perceive.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "graspga/core/error.hpp"

namespace graspga {

namespace fs = std::filesystem;

namespace {

/// The whole cloud (filtered, or as given for a mesh's vertices) as the one object.
Scene object_alone(const Cloud& cloud, const SegmentationParams& params, bool filter) {
  Scene s;
  s.has_table = false;
  const Cloud pts = filter ? preprocess(cloud, params.preprocess) : cloud;
  s.filtered_point_count = pts.size();
  ObjectSegment o;
  o.points_C = pts.points;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& q : o.points_C) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
    sum += q.cast<double>();
  }
  if (o.points_C.empty()) throw Error(ErrorKind::kEmptyCloud, "no finite point in the input");
  o.centroid_C = (sum / static_cast<double>(o.points_C.size())).cast<float>();
  // No normals: build_object_alone() gives the model its own (away from the centroid).
  o.bbox_min_C = lo;
  o.bbox_max_C = hi;
  o.height_m = hi.z() - lo.z();
  s.labels.assign(cloud.size(), 0);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (is_finite(cloud.points[i])) {
      s.labels[i] = 2;
      ++o.input_point_count;
    }
  s.objects.push_back(std::move(o));
  return s;
}

Perceived perceive_impl(LoadedInput input, const SegmentationParams& params, const TargetSelector& target,
                        FreeSpace* free_space) {
  using Clock = std::chrono::steady_clock;
  Perceived p;
  const auto t1 = Clock::now();
  p.input = std::move(input);
  if (p.input.kind == InputKind::kMesh) {
    p.scene = object_alone(p.input.cloud, params, false);
    p.scene.plane_report = "a mesh (" + std::to_string(p.input.mesh.triangles.size()) +
                           " triangles): planned on as given, in its own frame, no table";
  } else if (params.no_table) {
    p.scene = object_alone(p.input.cloud, params, true);
    p.scene.plane_report = "no table (--no-table): the cloud is one object seen alone";
  } else {
    try {
      p.scene = segment_scene(p.input.cloud, params);
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::kNoPlane && e.kind() != ErrorKind::kNoObject) throw;
      Scene alone = object_alone(p.input.cloud, params, true);
      const auto& o = alone.objects[0];
      const float size = (o.bbox_max_C - o.bbox_min_C).maxCoeff();
      if (!(size <= params.cluster.max_extent_m)) throw;
      p.scene = std::move(alone);
      p.scene.plane_report = "no support plane with an object on it, and the whole cloud is object-sized (" +
                             std::to_string(static_cast<int>(std::lround(1000 * size))) +
                             " mm): taken as one object seen alone";
      p.scene.warnings.push_back("no table found (" + std::string(e.what()) +
                                 "): the cloud is planned on as one object alone, with no table and no completion "
                                 "of its unseen side; give --no-table to say so, or --up / --crop if there is a table");
    }
  }
  p.warnings = p.scene.warnings;
  p.free_space = free_space ? std::move(*free_space) : FreeSpace::from_input(p.input.cloud, p.input.intrinsics);
  try {
    p.target = choose_target(p.scene, p.input.cloud, target, &p.warnings);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::kUsage) throw;
    p.target = -1;
    p.target_error = e.what();
  }
  if (p.target >= 0 && p.scene.has_table) {
    // Above the table's own scatter (twice the plane's inlier distance), below the height band's top.
    p.unaccounted_near_target = unaccounted_points_near(
        p.scene, p.input.cloud, p.target, Perceived::kTargetReachM,
        static_cast<float>(2 * params.plane.distance_threshold_m), static_cast<float>(params.cluster.max_height_m));
    const std::size_t own = p.scene.objects[static_cast<std::size_t>(p.target)].input_point_count;
    if (p.unaccounted_near_target >= Perceived::kUnaccountedMin &&
        static_cast<double>(p.unaccounted_near_target) >= Perceived::kUnaccountedShare * static_cast<double>(own))
      p.warnings.push_back(
          std::to_string(p.unaccounted_near_target) + " input points within " +
          std::to_string(static_cast<int>(std::lround(1000 * Perceived::kTargetReachM))) + " mm of target " +
          std::to_string(p.target) + " (which has " + std::to_string(own) +
          ") stand on the table in no object: a neighbour the segmentation did not find, or a support the table "
          "plane missed; the planner neither sees nor avoids it, so check the grasp's clearance there");
  }
  p.segment_ms = std::chrono::duration<double, std::milli>(Clock::now() - t1).count();
  return p;
}

}  // namespace

InputSpec with_companion_files(InputSpec spec) {
  const fs::path path(spec.path);
  if (spec.path.empty() || path.extension() == ".pcd" || path.extension() == ".ply" || path.extension() == ".obj" ||
      path.extension() == ".stl")
    return spec;
  const fs::path dir = path.parent_path();
  if (spec.intrinsics_path.empty() && !spec.intrinsics && fs::is_regular_file(dir / "camera_info.yaml"))
    spec.intrinsics_path = (dir / "camera_info.yaml").string();
  if (spec.rgb_path.empty() && fs::is_regular_file(dir / "rgb.png") && path.filename() != "rgb.png")
    spec.rgb_path = (dir / "rgb.png").string();
  return spec;
}

Perceived perceive(const InputSpec& input, const SegmentationParams& params, const TargetSelector& target) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  LoadedInput loaded = load_input(input);
  const double load_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  Perceived p = perceive_loaded(std::move(loaded), params, target);
  p.load_ms = load_ms;
  return p;
}

Perceived perceive_loaded(LoadedInput input, const SegmentationParams& params, const TargetSelector& target) {
  return perceive_impl(std::move(input), params, target, nullptr);
}

Perceived perceive_views(const std::vector<InputSpec>& specs, const std::vector<std::string>& pose_files,
                         const FusionParams& fusion, const SegmentationParams& params, const TargetSelector& target) {
  std::vector<std::string> names;
  for (const auto& s : specs) names.push_back(s.path);
  return perceive_views(specs, load_view_poses(names, pose_files), fusion, params, target);
}

Perceived perceive_views(const std::vector<InputSpec>& specs, const std::vector<Eigen::Isometry3d>& X_WC,
                         const FusionParams& fusion, const SegmentationParams& params, const TargetSelector& target) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  if (X_WC.size() != specs.size())
    throw Error(ErrorKind::kBadInput, std::to_string(specs.size()) + " views with " + std::to_string(X_WC.size()) +
                                          " poses: expected one camera pose X_WC per view");
  std::vector<std::string> names;
  for (const auto& s : specs) names.push_back(s.path);
  std::vector<LoadedInput> views;
  std::vector<std::string> notes;
  for (const auto& s : specs) {
    LoadedInput v = load_input(with_companion_files(s));
    if (v.kind == InputKind::kPcd) {  // points in the frame of its VIEWPOINT: into its camera frame
      const Eigen::Isometry3f X_CV = pcd_viewpoint(s.path).inverse().cast<float>();
      if (!X_CV.isApprox(Eigen::Isometry3f::Identity(), 1e-9f)) {
        // Unless that puts most points behind the sensor: then the file's points are already
        // in its sensor's frame (PCL's OpenNI grabber writes VIEWPOINT 0 0 0 0 1 0 0 so).
        std::size_t finite = 0, behind = 0;
        for (const auto& q : v.cloud.points)
          if (is_finite(q)) {
            ++finite;
            behind += (X_CV * q).z() <= 0.f;
          }
        if (2 * behind > finite) {
          notes.push_back(s.path + ": its VIEWPOINT would put " +
                          std::to_string(static_cast<int>(100.0 * behind / std::max<std::size_t>(1, finite))) +
                          "% of its points behind the sensor: the points are taken as in the sensor's frame "
                          "already (the VIEWPOINT still gives the view's pose)");
        } else {
          for (auto& q : v.cloud.points) q = X_CV * q;
          for (auto& m : v.cloud.normals) m = X_CV.linear() * m;
          if (v.cloud.organized()) v.intrinsics = estimate_intrinsics(v.cloud);
        }
      }
    }
    views.push_back(std::move(v));
  }
  const double load_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  Perceived p = perceive_loaded_views(std::move(views), X_WC, names, fusion, params, target);
  p.warnings.insert(p.warnings.begin(), notes.begin(), notes.end());
  p.load_ms = load_ms;
  return p;
}

Perceived perceive_loaded_views(std::vector<LoadedInput> views, const std::vector<Eigen::Isometry3d>& X_WC,
                                const std::vector<std::string>& names, const FusionParams& fusion,
                                const SegmentationParams& params, const TargetSelector& target) {
  FusedInput fused = fuse_views(std::move(views), X_WC, names, fusion);
  SegmentationParams seen_from = params;  // the table is seen from above by some camera
  for (const auto& v : fused.views) seen_from.plane.sensors_C.push_back(v.X_FC.translation().cast<float>());
  seen_from.edge_points_C = std::move(fused.edge_points);
  Perceived p = perceive_impl(std::move(fused.input), seen_from, target, &fused.free_space);
  // Normals estimated on merged views face F's origin: turned to the side their view saw.
  for (auto& o : p.scene.objects) orient_like(o.normals_C, o.points_C, fused.oriented);
  p.views = std::move(fused.views);
  p.X_WF = fused.X_WF;
  p.warnings.insert(p.warnings.begin(), fused.warnings.begin(), fused.warnings.end());
  p.load_ms = 0;
  p.fusion_ms = fused.ms;
  return p;
}

}  // namespace graspga
