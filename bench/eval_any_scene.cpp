// Issue 15's cases on generated scenes with ground truth, run with the defaults (no flags):
// top-down cameras, lying objects, clutter cut by the image border, a world-frame scan, an
// object-only cloud, a stack. For each: is the table right (normal within 3 deg, offset
// within 1 cm of the truth), is the target the object a user would pick (the largest object
// in full view: IoU of its labels above 0.5), objects found / visible, and the default
// Barrett plan: its status, how many of the closed grasp's contacts lie within 1 cm of the
// true object surface, the time. Prints a markdown table.
// Run: build/bin/eval_any_scene [seed=1]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "graspga/core/error.hpp"
#include "graspga/evaluation/scenegen.hpp"
#include "graspga/perception/camera.hpp"
#include "graspga/perception/free_space.hpp"
#include "graspga/perception/segmentation.hpp"
#include "graspga/planner/hand/hand_model.hpp"
#include "graspga/planner/plan/planner.hpp"
#include "graspga/planner/problem/grasp_problem.hpp"
#include "graspga/reconstruction/object_model.hpp"

using namespace graspga;
using Clock = std::chrono::steady_clock;

namespace {

struct Case {
  std::string name;
  scenegen::SceneSpec spec;
  int intended = 0;          ///< the scene object a user would pick: the most pixels in full view (set from the truth)
  bool world_frame = false;  ///< give the cloud in W, unorganized, as a laser scan would be
  bool object_only = false;  ///< only the intended object's surface, all round (no table)
};

std::vector<Case> make_cases(std::uint64_t seed) {
  using scenegen::make_tabletop_scene;
  using V = std::vector<std::string>;
  std::vector<Case> cases;
  {
    Case c{"tabletop, glass (reference)", make_tabletop_scene(V{"glass"}, {}, seed)};
    cases.push_back(c);
  }
  {
    Case c{"top-down, bottle lying", make_tabletop_scene(V{"bottle"}, {}, seed)};
    scenegen::lay_down(c.spec, 0, 0.f, 0.f);
    scenegen::look_straight_down(c.spec, 0.04f, 0.03f, 0.7f);
    cases.push_back(c);
  }
  {
    Case c{"top-down off-centre, bottle lying", make_tabletop_scene(V{"bottle"}, {}, seed)};
    scenegen::lay_down(c.spec, 0, 0.f, 0.f);
    scenegen::look_straight_down(c.spec, -0.18f, 0.12f, 0.65f);
    cases.push_back(c);
  }
  {
    Case c{"top-down, glass + box lying", make_tabletop_scene(V{"glass", "toothpaste"}, {}, seed)};
    scenegen::look_straight_down(c.spec, 0.f, 0.f, 0.8f);
    c.intended = 1;  // the box: more pixels from above
    cases.push_back(c);
  }
  {
    scenegen::ViewParams v;
    v.elevation_deg = 40;
    Case c{"oblique, bottle lying", make_tabletop_scene(V{"bottle"}, v, seed)};
    scenegen::lay_down(c.spec, 0, 0.f, 0.f);
    cases.push_back(c);
  }
  {
    scenegen::ViewParams v;
    v.distance_m = 0.6;
    Case c{"clutter cut by the border", make_tabletop_scene(V{"bottle", "glass"}, v, seed)};
    const Eigen::Vector3f left_W = c.spec.X_WC.linear() * Eigen::Vector3f(-1, 0, 0);
    const Eigen::Vector3f glass_W = c.spec.objects[1].X_WO.translation();
    Eigen::Vector3f at = glass_W + left_W * (0.6f * 319.5f / 525.f);
    at.z() = 0;
    c.spec.objects[0].X_WO.translation() = at;
    c.spec.objects[1].X_WO.translation() = glass_W + left_W * 0.05f;
    c.intended = 1;
    cases.push_back(c);
  }
  {
    Case c{"world-frame scan, glass + box", make_tabletop_scene(V{"glass", "toothpaste"}, {}, seed)};
    c.spec.table_size_m = Eigen::Vector2f(0.8f, 0.6f);
    c.world_frame = true;
    c.intended = 1;
    cases.push_back(c);
  }
  {
    Case c{"object only, glass all round", make_tabletop_scene(V{"glass"}, {}, seed)};
    c.object_only = true;
    cases.push_back(c);
  }
  {
    Case c{"stack, glass on box", make_tabletop_scene(V{"toothpaste", "glass"}, {}, seed)};
    scenegen::stack_on(c.spec, 1, 0, 30.f);
    c.intended = 0;
    cases.push_back(c);
  }
  return cases;
}

}  // namespace

int main(int argc, char** argv) {
  const std::uint64_t seed = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1;
  const HandModel barrett = load_hand(find_hand("barrett"));
  std::printf(
      "| case | table ok | target ok (IoU) | objects found / visible | plan status | contacts within 1 cm of the "
      "object | warnings | ms |\n|---|---|---|---|---|---|---|---|\n");
  for (Case& c : make_cases(seed)) {
    const auto t0 = Clock::now();
    const scenegen::Rendering r = scenegen::render(c.spec);
    Cloud cloud = depth_to_cloud(r.depth, c.spec.K, &r.rgb);
    std::vector<std::uint16_t> truth = r.labels;
    if (!c.object_only) {  // the user's pick: the object with the most pixels among those in full view
      const int W = c.spec.K.width, H = c.spec.K.height;
      std::vector<std::size_t> pixels(c.spec.objects.size(), 0);
      std::vector<bool> at_border(c.spec.objects.size(), false);
      for (int v = 0; v < H; ++v)
        for (int u = 0; u < W; ++u) {
          const int l = truth[static_cast<std::size_t>(v) * W + u] - 2;
          if (l < 0) continue;
          ++pixels[static_cast<std::size_t>(l)];
          if (u < 3 || v < 3 || u >= W - 3 || v >= H - 3) at_border[static_cast<std::size_t>(l)] = true;
        }
      c.intended = -1;
      for (std::size_t k = 0; k < pixels.size(); ++k)
        if (!at_border[k] && (c.intended < 0 || pixels[k] > pixels[static_cast<std::size_t>(c.intended)]))
          c.intended = static_cast<int>(k);
      if (c.intended < 0) c.intended = 0;
    }
    const Eigen::Vector3f up_C = c.spec.X_WC.inverse().linear() * Eigen::Vector3f::UnitZ();
    const float table_d_C = -up_C.dot(c.spec.X_WC.inverse() * Eigen::Vector3f::Zero());
    Eigen::Vector3f up_true = up_C;
    float d_true = table_d_C;
    Eigen::Isometry3f X_frame = c.spec.X_WC.inverse();  // the cloud's frame from W
    if (c.world_frame || c.object_only) {
      Cloud out;
      std::vector<std::uint16_t> lab;
      if (c.object_only) {
        out.points = sample_surface(c.spec.objects[static_cast<std::size_t>(c.intended)].mesh_O, 5000, seed);
        lab.assign(out.points.size(), static_cast<std::uint16_t>(2 + c.intended));
        X_frame = c.spec.objects[static_cast<std::size_t>(c.intended)].X_WO.inverse();
      } else {
        for (std::size_t i = 0; i < cloud.size(); ++i)
          if (is_finite(cloud.points[i]) && cloud.points[i].norm() < 2.0f) {
            out.points.push_back(c.spec.X_WC * cloud.points[i]);
            lab.push_back(truth[i]);
          }
        X_frame = Eigen::Isometry3f::Identity();
        up_true = Eigen::Vector3f::UnitZ();
        d_true = 0;
      }
      out.width = static_cast<int>(out.size());
      cloud = std::move(out);
      truth = std::move(lab);
    }
    std::size_t visible = 0, intended_pixels = 0;
    for (std::size_t k = 0; k < c.spec.objects.size(); ++k) {
      const auto n =
          static_cast<std::size_t>(std::count(truth.begin(), truth.end(), static_cast<std::uint16_t>(2 + k)));
      visible += n >= 200;
      if (static_cast<int>(k) == c.intended) intended_pixels = n;
    }
    std::string table = "-", target = "-", found = "-", status = "-", contacts = "-", warnings;
    try {
      Scene scene;
      bool has_table = true;
      try {
        scene = segment_scene(cloud, {});
      } catch (const Error& e) {
        if (!c.object_only) throw;
        has_table = false;
      }
      ObjectModel model;
      if (has_table) {
        const bool plane_ok =
            scene.plane.normal_C.dot(up_true) > std::cos(3.0 * M_PI / 180) && std::abs(scene.plane.d - d_true) < 0.01f;
        table = plane_ok ? "yes" : "no";
        std::vector<std::string> w = scene.warnings;
        const int id = choose_target(scene, cloud, {}, &w);
        std::size_t inter = 0, uni = 0;
        for (std::size_t i = 0; i < truth.size(); ++i) {
          const bool p = scene.labels[i] == id + 2, t = truth[i] == 2 + c.intended;
          inter += p && t;
          uni += p || t;
        }
        const double iou = uni ? static_cast<double>(inter) / static_cast<double>(uni) : 0;
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s (%.2f)", iou > 0.5 ? "yes" : "no", iou);
        target = buf;
        found = std::to_string(scene.objects.size()) + " / " + std::to_string(visible);
        for (const auto& s : w) warnings += (warnings.empty() ? "" : "; ") + s.substr(0, s.find(':'));
        const FreeSpace free = FreeSpace::from_input(cloud, c.world_frame ? std::nullopt : std::optional(c.spec.K));
        model = build_object_model(scene.objects[static_cast<std::size_t>(id)], scene.plane, {}, &free);
      } else {
        table = "none (object alone)";
        target = "yes (the cloud)";
        found = "1 / 1";
        model = build_object_alone(preprocess(cloud, {}).points, {});
      }
      (void)intended_pixels;
      PlannerParams params;
      params.search.seed = seed;
      params.search.threads = 1;
      const GraspProblem problem(barrett, model, params.problem);
      const PlanResult result = plan(problem, params);
      status = to_string(result.status);
      if (!result.grasps.empty()) {
        TriangleMesh truth_mesh = c.spec.objects[static_cast<std::size_t>(c.intended)].mesh_O;
        truth_mesh.transform(X_frame * c.spec.objects[static_cast<std::size_t>(c.intended)].X_WO);
        std::vector<Eigen::Vector3f> pts;
        for (const auto& gc : result.grasps[0].closed.contacts) pts.push_back(model.X_CO * gc.p_O.cast<float>());
        const auto d = distances_to_mesh(pts, truth_mesh);
        const auto near = std::count_if(d.begin(), d.end(), [](float x) { return x <= 0.01f; });
        contacts = std::to_string(near) + " of " + std::to_string(d.size());
      }
    } catch (const Error& e) {
      status = std::string("error: ") + e.what();
      status = status.substr(0, 80);
    }
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    std::printf("| %s | %s | %s | %s | %s | %s | %s | %.0f |\n", c.name.c_str(), table.c_str(), target.c_str(),
                found.c_str(), status.c_str(), contacts.c_str(), warnings.empty() ? "-" : warnings.c_str(), ms);
    std::fflush(stdout);
  }
  return 0;
}
