// Reconstruction quality on the generated scenes: distance between the object model's mesh
// and the ground-truth mesh, per mesh method and completion. Prints a markdown table. The
// YCB objects are included when ../shared/data/ycb is beside the source tree.
// Run: build/bin/eval_reconstruction [views=3] [mesh method: all when not given]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "graspga/perception/camera.hpp"
#include "graspga/perception/segmentation.hpp"
#include "graspga/reconstruction/object_model.hpp"
#include "graspga/evaluation/scenegen.hpp"

using namespace graspga;

int main(int argc, char** argv) {
  const int views = argc > 1 ? std::atoi(argv[1]) : 3;
  std::printf(
      "| object | mesh | completion | accuracy median / p90 mm | completeness median / p90 mm | closed | ms |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  const std::string ycb = std::string(GRASPGA_SOURCE_DIR) + "/../shared/data/ycb";
  for (const auto& name : scenegen::benchmark_object_names()) {
    if ((name == "mustard" || name == "gelatin") && !std::filesystem::is_directory(ycb)) continue;
    const TriangleMesh object_mesh = scenegen::benchmark_object_mesh(name, ycb);
    for (MeshMethod mesh :
         {MeshMethod::kConvexHull, MeshMethod::kHeightField, MeshMethod::kPoisson, MeshMethod::kGreedy}) {
      if (argc > 2 && std::string(argv[2]) != to_string(mesh)) continue;
      for (CompletionMethod comp : {CompletionMethod::kNone, CompletionMethod::kMirror}) {
        std::vector<float> acc, cpl;
        double ms = 0;
        bool closed = true;
        for (int v = 0; v < views; ++v) {
          scenegen::ViewParams vp;
          vp.azimuth_deg = -20 + 20 * v;
          vp.elevation_deg = 35 + 10 * v;
          vp.object_yaw_deg = 15 * v;
          auto spec = scenegen::make_tabletop_scene({{name, object_mesh}}, vp, 100 + v);
          auto r = scenegen::render(spec);
          const Cloud cloud = depth_to_cloud(r.depth, spec.K);
          const Scene s = segment_scene(cloud, {});
          ReconstructionParams p;
          p.mesh = mesh;
          p.completion = comp;
          const auto t0 = std::chrono::steady_clock::now();
          const ObjectModel m = build_object_model(s.objects.at(0), s.plane, p);
          ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
          closed = closed && m.mesh_C.open_edge_count() == 0;
          TriangleMesh gt = spec.objects[0].mesh_O;
          gt.transform(spec.X_WC.inverse() * spec.objects[0].X_WO);
          auto a = distances_to_mesh(sample_surface(m.mesh_C, 2000, 1), gt);
          // Completeness over the surface a gripper can touch: not the base on the table.
          std::vector<Eigen::Vector3f> gs;
          for (const auto& q : sample_surface(spec.objects[0].mesh_O, 4000, 2))
            if (q.z() > 0.002f) gs.push_back(spec.X_WC.inverse() * spec.objects[0].X_WO * q);
          auto c = distances_to_mesh(gs, m.mesh_C);
          acc.insert(acc.end(), a.begin(), a.end());
          cpl.insert(cpl.end(), c.begin(), c.end());
        }
        const auto A = summarize(acc), C = summarize(cpl);
        std::printf("| %s | %s | %s | %.1f / %.1f | %.1f / %.1f | %s | %.1f |\n", name.c_str(), to_string(mesh),
                    to_string(comp), 1000 * A.median, 1000 * A.p90, 1000 * C.median, 1000 * C.p90,
                    closed ? "yes" : "no", ms / views);
      }
    }
  }
  return 0;
}
