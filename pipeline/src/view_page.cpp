#include "view_page.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "graspga/perception/scene_view.hpp"

namespace graspga {

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

PageView virtual_view(const Perceived& perceived, const ObjectModel& model) {
  const Eigen::Vector3f up_C = model.X_CO.linear().col(2);
  const Eigen::Vector3f target_C = model.X_CO * Eigen::Vector3f(0, 0, 0.5f * model.extent_O.z());
  const bool from_origin =
      perceived.scene.has_table && (perceived.input.cloud.organized() || perceived.free_space.known());
  const float distance = std::max(0.45f, 5.f * model.radius_m);
  PageView v;
  v.K.fx = v.K.fy = 525;
  v.K.cx = 319.5;
  v.K.cy = 239.5;
  v.K.width = 640;
  v.K.height = 480;
  v.X_CV = view_camera(target_C, up_C, from_origin, distance);
  v.real_camera = false;
  v.orbit_target_C = target_C;
  return v;
}

PageView page_view(const Perceived& perceived, const ObjectModel& model) {
  const auto& in = perceived.input;
  if (!(in.cloud.organized() && in.intrinsics && in.intrinsics->valid() && in.kind != InputKind::kMesh))
    return virtual_view(perceived, model);
  PageView v;
  v.K = *in.intrinsics;
  if (v.K.width <= 0 || v.K.height <= 0) {
    v.K.width = in.cloud.width;
    v.K.height = in.cloud.height;
  }
  v.X_CV = Eigen::Isometry3f::Identity();
  v.real_camera = true;
  v.orbit_target_C = model.X_CO * Eigen::Vector3f(0, 0, 0.5f * model.extent_O.z());
  return v;
}

namespace {

PageMesh table_mesh(const Scene& scene) {
  PageMesh m;
  m.layer = "table";
  m.color = {190, 195, 215};
  m.opacity = 0.45f;
  const auto& hull = scene.table_hull_C;
  if (!scene.has_table || hull.size() < 3) return m;
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
  for (const auto& p : hull) centre += p;
  centre /= static_cast<float>(hull.size());
  m.mesh_C.vertices.push_back(centre);
  m.mesh_C.vertices.insert(m.mesh_C.vertices.end(), hull.begin(), hull.end());
  const int n = static_cast<int>(hull.size());
  for (int k = 0; k < n; ++k) m.mesh_C.triangles.push_back({0, 1 + k, 1 + (k + 1) % n});
  return m;
}

PageLines frustum_lines(const CameraIntrinsics& K, float depth_m) {
  PageLines l{"camera frustum", {}, {90, 90, 90}};
  const float w = static_cast<float>(K.width), h = static_cast<float>(K.height);
  std::vector<Eigen::Vector3f> c;
  for (const auto& [u, v] : {std::pair<float, float>{0, 0}, {w, 0}, {w, h}, {0, h}})
    c.emplace_back(depth_m * (u - static_cast<float>(K.cx)) / static_cast<float>(K.fx),
                   depth_m * (v - static_cast<float>(K.cy)) / static_cast<float>(K.fy), depth_m);
  for (int k = 0; k < 4; ++k) {
    l.segments_C.insert(l.segments_C.end(), {Eigen::Vector3f::Zero(), c[static_cast<std::size_t>(k)]});
    l.segments_C.insert(l.segments_C.end(), {c[static_cast<std::size_t>(k)], c[static_cast<std::size_t>((k + 1) % 4)]});
  }
  return l;
}

}  // namespace

PageMesh model_page_mesh(const ObjectModel& model, const std::string& layer, const Rgb8& observed,
                         const Rgb8& inferred) {
  return {layer, mesh_by_origin_C(model, observed, inferred), observed, 1.f, false};
}

ScenePage scene_page(const Perceived& perceived, const ObjectModel& focus, bool by_label) {
  ScenePage page;
  page.view = page_view(perceived, focus);
  const Cloud& cloud = perceived.input.cloud;
  if (perceived.input.kind != InputKind::kMesh) {
    // Decimated for display only, coloured as the pictures are: an organized cloud on a grid
    // of every s-th row and column (even coverage), an unorganized one every k-th point.
    PagePoints pts;
    pts.layer = "scene points";
    const std::size_t finite = cloud.count_finite();
    const auto& labels = perceived.scene.labels;
    auto take = [&](std::size_t i) {
      const Rgb8 base = cloud.has_colors() ? cloud.colors[i] : Rgb8{150, 150, 150};
      pts.points_C.push_back(cloud.points[i]);
      pts.colors.push_back(by_label && i < labels.size() ? label_color(labels[i], base, perceived.target) : base);
    };
    std::size_t every = 1;
    if (cloud.organized()) {
      every = 1;
      while (finite / (every * every) > kPagePoints) ++every;
      for (int v = 0; v < cloud.height; v += static_cast<int>(every))
        for (int u = 0; u < cloud.width; u += static_cast<int>(every)) {
          const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(cloud.width) + u;
          if (is_finite(cloud.points[i])) take(i);
        }
    } else {
      every = std::max<std::size_t>(1, (finite + kPagePoints - 1) / kPagePoints);
      std::size_t k = 0;
      for (std::size_t i = 0; i < cloud.size(); ++i)
        if (is_finite(cloud.points[i]) && k++ % every == 0) take(i);
    }
    // A point's drawn size: about its spacing (three.js scales a point by half the canvas
    // height over its depth, not by the focal length: 5 mm at 1 m covers a 640 px pixel).
    const float z = std::abs(page.view.orbit_target_C.z());
    const float spacing = static_cast<float>(cloud.organized() ? every : std::sqrt(static_cast<double>(every)));
    pts.size_m = std::clamp(0.005f * z * spacing, 0.003f, 0.02f);
    std::string drawn = std::to_string(pts.points_C.size()) + " of " + std::to_string(finite);
    if (every > 1)
      drawn += cloud.organized() ? " (one row and column in " + std::to_string(every) + ")"
                                 : " (one point in " + std::to_string(every) + ")";
    page.facts.push_back({"points drawn", drawn});
    page.clouds.push_back(std::move(pts));
  }
  if (perceived.scene.has_table) page.meshes.push_back(table_mesh(perceived.scene));
  if (page.view.real_camera)
    page.lines.push_back(frustum_lines(page.view.K, std::clamp(0.3f * page.view.orbit_target_C.z(), 0.05f, 0.3f)));
  return page;
}

ScenePage segmentation_page(const std::string& input_path, const Perceived& perceived,
                            const std::vector<ObjectModel>& models) {
  const Scene& scene = perceived.scene;
  const int shown = perceived.target >= 0 ? perceived.target : 0;
  ScenePage page = scene_page(perceived, models[static_cast<std::size_t>(shown)], true);
  page.title = "graspga segment: " + std::filesystem::path(input_path).filename().string();
  page.facts.insert(page.facts.begin(),
                    {{"table", scene.has_table ? std::to_string(scene.plane.inlier_count) + " inlier points" : "none"},
                     {"objects", std::to_string(scene.objects.size())},
                     {"target", perceived.target >= 0 ? "object " + std::to_string(perceived.target) : "none"}});
  page.notes = perceived.warnings;
  if (!perceived.target_error.empty()) page.notes.push_back(perceived.target_error);
  // Each object's model in its colour of the overlay (the target's inferred surface paler),
  // the others paler still.
  auto pale = [](const Rgb8& c, int parts) {
    Rgb8 out;
    for (int i = 0; i < 3; ++i) out[i] = static_cast<std::uint8_t>((c[i] + parts * 235) / (parts + 1));
    return out;
  };
  for (std::size_t k = 0; k < models.size(); ++k) {
    const Rgb8 c = object_color(static_cast<int>(k));
    page.meshes.push_back(static_cast<int>(k) == perceived.target
                              ? model_page_mesh(models[k], "object models", c, pale(c, 1))
                              : model_page_mesh(models[k], "object models", pale(c, 1), pale(c, 2)));
  }
  page.items_heading = "objects";
  for (const auto& o : scene.objects) {
    PageItem it;
    it.label = "object " + std::to_string(o.id) + (o.id == perceived.target ? " (target)" : "") + ": " + o.status() +
               ", " + std::to_string(static_cast<int>(std::lround(1000 * o.height_m))) + " mm tall";
    std::string cut;
    for (const auto& c : o.cut_by) cut += (cut.empty() ? "" : ", ") + c;
    const Eigen::Vector3f size = 1000 * (o.bbox_max_C - o.bbox_min_C);
    it.facts = {{"status", o.status()},
                {"cut by", cut.empty() ? "-" : cut},
                {"points", std::to_string(o.points_C.size()) + " (input " + std::to_string(o.input_point_count) + ")"},
                {"height above table", fixed(1000 * o.height_m, 0) + " mm"},
                {"box in C", fixed(size.x(), 0) + " x " + fixed(size.y(), 0) + " x " + fixed(size.z(), 0) + " mm"},
                {"centroid in C", fixed(o.centroid_C.x(), 3) + ", " + fixed(o.centroid_C.y(), 3) + ", " +
                                      fixed(o.centroid_C.z(), 3) + " m"}};
    if (static_cast<std::size_t>(o.id) < models.size()) {
      const ObjectModel& m = models[static_cast<std::size_t>(o.id)];
      it.facts.push_back({"model points", std::to_string(m.points_C.size()) + " (" +
                                              std::to_string(m.observed_count()) + " observed)"});
    }
    it.lines.push_back(box_lines(o.bbox_min_C, o.bbox_max_C, "object boxes", object_color(o.id)));
    page.items.push_back(std::move(it));
  }
  page.selected_item = shown;
  return page;
}

}  // namespace graspga
