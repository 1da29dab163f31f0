#include "graspga/planner/problem/object_geometry.hpp"

#include <algorithm>
#include <future>

#include "graspga/core/parallel.hpp"

namespace graspga {

ObjectGeometry make_object_geometry(const std::vector<Eigen::Vector3f>& points_O, const TriangleMesh& mesh_O,
                                    const ObjectGeometryParams& p) {
  ObjectGeometry g;
  g.points_O = points_O;
  g.mesh_O = mesh_O;
  // The surface field (the longest to build) on a second thread, when there are several,
  // while the grids are built here: they are independent, and each is the same whichever
  // thread builds it.
  const int threads = resolve_threads(p.threads);
  std::future<SurfaceClosestPoint> surface;
  if (p.surface && !mesh_O.empty())
    surface = std::async(threads > 1 ? std::launch::async : std::launch::deferred, [&] {
      return SurfaceClosestPoint(mesh_O, p.closest_point_margin_m, p.surface_cell_m, p.surface_exact_band_m, threads);
    });
  g.closest = ClosestPointGrid(points_O, p.closest_point_margin_m, p.closest_point_cell_m, p.closest_point_exact_band_m,
                               threads);
  g.sdf = SignedDistanceGrid(mesh_O, p.sdf_margin_m, p.sdf_cell_m, threads);
  if (surface.valid()) g.surface = surface.get();
  // Exact distances at the grid's nodes near the surface (the samples' are up to about h/2 off).
  g.sdf.refine(g.surface, p.surface_exact_band_m - p.surface_cell_m);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo, c = Eigen::Vector3f::Zero();
  for (const auto& q : points_O) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
    c += q;
  }
  if (!points_O.empty()) c /= static_cast<float>(points_O.size());
  g.extent_O_m = (hi - lo).cast<double>().cwiseMax(0.0);
  for (const auto& q : points_O) g.radius_m = std::max(g.radius_m, static_cast<double>((q - c).norm()));
  g.centre_O = c.cast<double>();
  return g;
}

ObjectGeometry make_object_geometry(const ObjectModel& m, const ObjectGeometryParams& p) {
  const Eigen::Isometry3f X_OC = m.X_CO.inverse();
  TriangleMesh mesh = m.mesh_C;
  mesh.transform(X_OC);
  ObjectGeometry g = make_object_geometry(m.points_O(), mesh, p);
  g.extent_O_m = m.extent_O.cast<double>();
  g.has_table = m.has_table;
  return g;
}

}  // namespace graspga
