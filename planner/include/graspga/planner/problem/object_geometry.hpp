#pragma once
/// @file
/// The object as the planner sees it: points and mesh in the object frame O (table plane
/// z = 0) with the closest-point and signed-distance grids built from them.
#include <Eigen/Core>
#include <vector>

#include "graspga/core/mesh.hpp"
#include "graspga/planner/problem/object_fields.hpp"
#include "graspga/reconstruction/object_model.hpp"

namespace graspga {

/// The grids built from the object. Q's nearest points come from a closest-point grid of
/// `closest_point_cell_m` cells reaching `closest_point_margin_m` beyond the object's box (the
/// hand's reach); collision from a signed-distance grid of `sdf_cell_m` cells reaching
/// `sdf_margin_m` beyond the mesh's box (beyond the grid, SignedDistanceGrid::distance adds
/// the distance to the grid box).
struct ObjectGeometryParams {
  float closest_point_cell_m = 0.003f;
  float closest_point_margin_m = 0.12f;
  float closest_point_exact_band_m = 0.012f;
  float sdf_cell_m = 0.003f;
  float sdf_margin_m = 0.03f;
  /// Q to the mesh's surface (SurfaceClosestPoint, built when there is a mesh): cells and
  /// the band in which its answer is exact.
  bool surface = true;
  float surface_cell_m = 0.003f;
  float surface_exact_band_m = 0.015f;
  /// Workers that build the grids (0: all cores). The grids do not depend on it.
  int threads = 0;
};

/// The object in its frame O (table plane z = 0), with the grids built from it. Inferred
/// (completed) points and the whole mesh count: they are obstacles too.
struct ObjectGeometry {
  std::vector<Eigen::Vector3f> points_O;
  TriangleMesh mesh_O;
  ClosestPointGrid closest;
  SurfaceClosestPoint surface;  ///< empty without a mesh (or with ObjectGeometryParams::surface off)
  SignedDistanceGrid sdf;
  Eigen::Vector3d extent_O_m{0, 0, 0};
  double radius_m = 0;
  Eigen::Vector3d centre_O{0, 0, 0};  ///< centroid of the points
  /// A table at z = 0 of O (the default). False for an object alone (an object-only cloud,
  /// a mesh): nothing but the object is an obstacle, and the hand may come from below.
  bool has_table = true;
};

ObjectGeometry make_object_geometry(const ObjectModel& model, const ObjectGeometryParams& params = {});
/// For synthetic tests: points and mesh already in O.
ObjectGeometry make_object_geometry(const std::vector<Eigen::Vector3f>& points_O, const TriangleMesh& mesh_O,
                                    const ObjectGeometryParams& params = {});

}  // namespace graspga
