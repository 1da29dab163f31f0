// temporary probe: mirror axis vs the true axis for the benchmark scenes
#include <cstdio>
#include "graspga/perception/camera.hpp"
#include "graspga/perception/segmentation.hpp"
#include "graspga/reconstruction/object_model.hpp"
#include "graspga/scenegen/scenegen.hpp"
using namespace graspga;
int main(int argc, char** argv) {
  const std::string ycb = std::string(GRASPGA_SOURCE_DIR) + "/../shared/data/ycb";
  for (const auto& obj : scenegen::benchmark_object_names()) {
    const TriangleMesh mesh = scenegen::benchmark_object_mesh(obj, ycb);
    for (std::uint64_t seed : {1, 2})
    for (int pose = 0; pose < 3; ++pose)
      for (int view = 0; view < 2; ++view) {
        scenegen::ViewParams vp = scenegen::sample_view(seed + pose, view + 1);
        vp.object_yaw_deg = 360.0 * pose / 3 + 10.0;
        const auto spec = scenegen::make_tabletop_scene({{obj, mesh}}, vp, scenegen::scene_seed(seed + pose, view));
        const auto render = scenegen::render(spec);
        const Cloud cloud = depth_to_cloud(render.depth, spec.K);
        Scene scene = segment_scene(cloud, {});
        ObjectModel m = build_object_model(scene.objects.at(0), scene.plane, {});
        // true axis: object's base centre (mesh centroid xy) in C
        Eigen::Vector3f cen = Eigen::Vector3f::Zero();
        for (auto& v : mesh.vertices) cen += v;
        cen /= mesh.vertices.size();
        cen.z() = 0;
        const Eigen::Vector3f true_C = spec.X_WC.inverse() * spec.objects[0].X_WO * cen;
        const Eigen::Vector3f true_O = m.X_CO.inverse() * true_C;
        TriangleMesh gt = mesh;
        gt.transform(spec.X_WC.inverse() * spec.objects[0].X_WO);
        std::vector<Eigen::Vector3f> inf;
        for (size_t i = 0; i < m.points_C.size(); ++i) if (!m.observed[i]) inf.push_back(m.points_C[i]);
        auto d = summarize(distances_to_mesh(inf, gt));
        std::printf("%s s%d p%d v%d shift %.1f mm, true centre in O (%.1f, %.1f) mm, inferred p50 %.1f p90 %.1f mm\n", obj.c_str(), (int)seed, pose, view,
                    1000 * m.mirror_shift_m, 1000 * true_O.x(), 1000 * true_O.y(), 1000 * d.median, 1000 * d.p90);
      }
  }
}
