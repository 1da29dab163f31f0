// graspga-make-scenes: writes the synthetic sample scenes (see docs/data.md).
#include <CLI/CLI.hpp>
#include <iostream>
#include <sstream>

#include "graspga/pipeline/exit_codes.hpp"
#include <filesystem>

#include "graspga/core/error.hpp"
#include "graspga/core/mesh.hpp"
#include "graspga/evaluation/scenegen.hpp"

int main(int argc, char** argv) {
  using namespace graspga;
  CLI::App app{
      "graspga-make-scenes: render synthetic table-top scenes with ground truth (depth.png, rgb.png,\n"
      "camera_info.yaml, labels.png, cloud.pcd, object_K.obj, scene.json) into OUT/NAME/."};
  std::string out;
  std::vector<std::string> objects{"glass", "saucer", "toothpaste", "bottle"};
  std::vector<std::string> meshes;
  int views = 1, views_per_scene = 1;
  std::uint64_t seed = 1;
  bool no_pcd = false, mixed = false;
  double distance = 0.8, elevation = 45.0;
  app.add_option("--out", out, "output folder (created)")->required();
  app.add_option("--objects", objects, "objects, one scene each (glass saucer toothpaste bottle)")->delimiter(',');
  app.add_option("--mesh", meshes,
                 "objects from mesh files (.obj/.stl/.ply, metres, standing on their z = 0 side), one scene each, "
                 "named after the file's folder and name; replaces --objects")
      ->check(CLI::ExistingFile);
  app.add_option("--views", views, "camera views per object (azimuth and elevation vary with the seed)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--views-per-scene", views_per_scene,
                 "also write each object as one scene seen by this many cameras around the table (2-8): "
                 "OUT/NAME_mvN/view_K/ with pose.yaml (the given pose, with a calibration error) and "
                 "OUT/NAME_mvN/trajectory.txt (TUM format)")
      ->check(CLI::Range(1, 8));
  app.add_option("--seed", seed, "random seed (noise, view jitter)");
  app.add_option("--distance", distance, "camera distance to the object, metres")->capture_default_str();
  app.add_option("--elevation", elevation, "camera elevation above the table, degrees")->capture_default_str();
  app.add_flag("--mixed", mixed, "also write a scene with the four paper objects side by side ('mixed')");
  app.add_flag("--no-pcd", no_pcd, "do not write cloud.pcd");
  CLI11_PARSE(app, argc, argv);
  try {
    auto one = [&](const auto& names, const std::string& tag, int view) {
      const auto vp = scenegen::sample_view(seed, view, distance, elevation);
      auto spec = scenegen::make_tabletop_scene(names, vp, scenegen::scene_seed(seed, view));
      auto r = scenegen::render(spec);
      std::ostringstream dir;
      dir << out << "/" << tag;
      if (views > 1) dir << "_v" << view;
      scenegen::write_scene(dir.str(), spec, r, !no_pcd);
      std::cout << "wrote " << dir.str() << "\n";
    };
    auto multi = [&](const auto& names, const std::string& tag) {
      if (views_per_scene < 2) return;
      const auto vp = scenegen::sample_view(seed, 0, distance, elevation);
      const auto spec = scenegen::make_tabletop_scene(names, vp, scenegen::scene_seed(seed, 0));
      scenegen::MultiViewParams mv;
      mv.views = views_per_scene;
      mv.distance_m = distance;
      mv.elevation_deg = elevation;
      const std::string dir = out + "/" + tag + "_mv" + std::to_string(views_per_scene);
      scenegen::write_multi_view_scene(dir, spec, scenegen::multi_view_poses(spec, mv, seed), !no_pcd);
      std::cout << "wrote " << dir << " (" << views_per_scene << " views)\n";
    };
    for (const auto& path : meshes) {
      const std::filesystem::path p(path);
      const std::string dir = p.parent_path().filename().string();
      const std::string tag = dir.empty() || dir == "." ? p.stem().string() : dir + "_" + p.stem().string();
      const std::vector<std::pair<std::string, TriangleMesh>> object{{tag, load_mesh(path)}};
      for (int v = 0; v < views; ++v) one(object, tag, v);
      multi(object, tag);
    }
    if (meshes.empty())
      for (const auto& name : objects)
        for (int v = 0; v < views; ++v) one(std::vector<std::string>{name}, name, v);
    if (meshes.empty())
      for (const auto& name : objects) multi(std::vector<std::string>{name}, name);
    if (mixed)
      for (int v = 0; v < views; ++v) one(scenegen::sample_object_names(), "mixed", v);
  } catch (const Error& e) {
    std::cerr << "graspga-make-scenes: " << e.what() << "\n";
    return graspga::exit_code(e.kind());
  }
  return 0;
}
