#pragma once
/// @file
/// Precomputed object geometry for the evaluation hot path, in the object frame O (metres):
/// a closest-point grid over the object's points (for the quality Q) and a signed distance
/// grid of its closed mesh (for collision). Built once per object, read-only afterwards.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "graspga/core/mesh.hpp"

namespace graspga {

/// A regular grid of cubic cells: cell (i, j, k) has its centre at origin + h (i, j, k).
struct GridSpec {
  Eigen::Vector3f origin{0, 0, 0};
  float cell_m = 0.003f;
  Eigen::Vector3i dims{0, 0, 0};
  std::size_t size() const { return static_cast<std::size_t>(dims.x()) * dims.y() * dims.z(); }
  /// Covers [lo - margin, hi + margin].
  static GridSpec around(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, float margin_m, float cell_m);
  Eigen::Vector3i cell_of(const Eigen::Vector3f& p) const;  ///< clamped into the grid
  std::size_t linear(const Eigen::Vector3i& c) const {
    return (static_cast<std::size_t>(c.z()) * dims.y() + c.y()) * dims.x() + c.x();
  }
  Eigen::Vector3f centre(const Eigen::Vector3i& c) const { return origin + cell_m * c.cast<float>(); }
};

/// Nearest object point for any query. Far from the object: an exact Euclidean distance
/// transform of the points' cells (Felzenszwalb & Huttenlocher) keeps, per cell, the point
/// whose cell is nearest, and a query compares the points stored in its cell and its 6 face
/// neighbours; the distance returned exceeds the true one by at most 2 sqrt(3) h (h = cell
/// size). Near the object (that estimate below `exact_band_m`), where the direction to the
/// point matters to Q's alignment term, the answer is exact: the points in buckets within the
/// estimated distance are searched. Outside the grid the query is clamped to the nearest
/// boundary cell (the point found is then not the nearest; such contacts are more than the
/// margin away from the object).
class ClosestPointGrid {
 public:
  ClosestPointGrid() = default;
  /// `threads`: workers for the distance transform (0: all cores); the grid does not depend on it.
  ClosestPointGrid(const std::vector<Eigen::Vector3f>& points_O, float margin_m, float cell_m,
                   float exact_band_m = 0.012f, int threads = 0);
  /// Index into the points of the (approximately) nearest point to p. Does not allocate.
  int nearest(const Eigen::Vector3f& p) const;
  const GridSpec& spec() const { return spec_; }
  const std::vector<Eigen::Vector3f>& points() const { return points_; }

 private:
  GridSpec spec_;
  std::vector<Eigen::Vector3f> points_;
  std::vector<std::int32_t> nearest_;
  // Exact search near the object: points bucketed in cells of `bucket_m` (CSR layout).
  float exact_band_m_ = 0;
  float bucket_m_ = 0.006f;
  GridSpec buckets_;
  std::vector<std::int32_t> bucket_start_, bucket_points_;
};

/// The nearest point of a mesh's surface, for Q (the simulator's energy measures to the exact
/// closest point of the object's mesh, reference-facts section 1). A grid of `cell_m` cells
/// reaching `margin_m` beyond the mesh's box. Cells whose centre is within `exact_band_m` of
/// the surface hold every triangle that can be nearest to a point of the cell (those within
/// d(centre) + sqrt(3) h of the centre): there the answer is exact. Farther cells hold the
/// triangle nearest their centre (from a distance transform of surface samples) and a query
/// takes the best of its cell's and the 6 face neighbours' triangles: a point of that surface,
/// at most sqrt(3) h + the sample spacing farther than the nearest (bench_evaluation measures
/// the error). Outside the grid a query is clamped to the boundary cell (approximate too).
class SurfaceClosestPoint {
 public:
  SurfaceClosestPoint() = default;
  /// `threads`: workers for the set-up (0: all cores); the field does not depend on it.
  SurfaceClosestPoint(const TriangleMesh& mesh, float margin_m, float cell_m, float exact_band_m = 0.02f,
                      int threads = 0);
  bool empty() const { return tri_.empty(); }
  /// A point on the surface nearest to p (exact near the surface, see above). Does not allocate.
  Eigen::Vector3f nearest(const Eigen::Vector3f& p) const;
  const GridSpec& spec() const { return spec_; }
  float exact_band_m() const { return exact_band_m_; }
  std::size_t triangle_count() const { return tri_.size(); }
  /// Mean number of candidate triangles per band cell (what a query near the surface tests).
  double mean_candidates() const;

 private:
  struct Tri {
    Eigen::Vector3f a, b, c;
  };
  Eigen::Vector3f on_triangle(const Eigen::Vector3f& p, std::int32_t t, float& d2) const;
  GridSpec spec_;
  std::vector<Tri> tri_;
  std::vector<std::int32_t> cell_tri_;  ///< per cell: the triangle nearest its centre
  /// Band cells: CSR lists of candidate triangles; start[k] == start[k + 1] outside the band.
  std::vector<std::int32_t> cand_start_, cand_;
  std::vector<float> cand_d_;  ///< each candidate's distance to its cell's centre (ascending per cell)
  float exact_band_m_ = 0;
};

/// Signed distance to a closed mesh (negative inside), sampled at cell centres and
/// interpolated trilinearly. Inside/outside by ray parity along z; distances to the mesh
/// surface sampled at h/2 spacing, so values are within about h of the truth near the surface.
class SignedDistanceGrid {
 public:
  SignedDistanceGrid() = default;
  /// `threads`: workers for the distance transform (0: all cores); the grid does not depend on it.
  SignedDistanceGrid(const TriangleMesh& mesh_O, float margin_m, float cell_m, int threads = 0);
  /// Signed distance in metres (outside the grid: the distance to the grid box plus the
  /// boundary value, an over-estimate that is always positive there).
  float distance(const Eigen::Vector3f& p) const;
  /// The outward unit normal at p: the distance's central differences `step_m` apart (half a
  /// cell when 0); +z where they vanish.
  Eigen::Vector3f normal(const Eigen::Vector3f& p, float step_m = 0) const;
  const GridSpec& spec() const { return spec_; }
  /// Replaces the sampled distance of every node within `band_m` of the surface by the
  /// distance to `surface`'s nearest point (exact there when band_m is within its exact band),
  /// keeping the sign: the grid's error near the surface is then the interpolation's alone.
  void refine(const SurfaceClosestPoint& surface, float band_m);
  /// A Lipschitz constant of distance(): |distance(p) - distance(q)| <= slope_bound() |p - q|
  /// for any p, q. Inside the grid the interpolant's gradient is bounded cell by cell from its
  /// corner samples (for an exact distance field that gives at most sqrt 3); outside, the
  /// distance to the box adds 1. What conservative advancement needs: a point that moves by
  /// at most s changes its distance by at most slope_bound() * s.
  float slope_bound() const { return slope_bound_; }

 private:
  void update_slope_bound();
  GridSpec spec_;
  std::vector<float> sdf_;
  float slope_bound_ = 0;
};

}  // namespace graspga
