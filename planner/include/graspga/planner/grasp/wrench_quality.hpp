#pragma once
/// @file
/// The wrench-space quality of a grasp (Ferrari & Canny 1992): the L1 grasp wrench space is
/// the convex hull (qhull) of the contact wrenches of unit normal forces on linearised
/// friction cones; epsilon is the radius of the largest origin-centred ball inside it (0
/// without force closure); volume is its 6D volume. Object frame O, metres; torques divided
/// by the object's radius.
#include <Eigen/Core>
#include <limits>
#include <vector>

#include "graspga/planner/problem/potential_quality.hpp"

namespace graspga {

struct GraspContact {
  Eigen::Vector3d p_O = Eigen::Vector3d::Zero();   ///< on the object surface
  Eigen::Vector3d n_O = Eigen::Vector3d::UnitZ();  ///< object surface normal, outward
  int link = -1;
};

struct WrenchQualityParams {
  double friction = kDefaultFriction;  ///< Coulomb coefficient
  int cone_edges = 8;
};

struct WrenchQuality {
  bool force_closure = false;
  double epsilon = 0;  ///< 0 when the origin is not strictly inside the hull
  double volume = 0;
  bool has_volume = false;  ///< volume was computed (wrench_quality(..., volume = true))
  int wrenches = 0;
  /// Signed: epsilon in force closure; otherwise minus how far the origin lies beyond the
  /// hull's farthest facet plane (a lower bound of its distance to the hull), and -1 when
  /// the wrenches span no full 6D hull (too few, or flat: e.g. no torque about some axis).
  /// How close a grasp is to force closure, for a search.
  double margin = -1;
  /// In force closure: the outward unit normal of the hull's nearest facet, the wrench
  /// direction the grasp resists least (its support function there is epsilon). Zero
  /// otherwise. A good start for the bound of a slightly different grasp (the refinement's
  /// steps).
  Eigen::Matrix<double, 6, 1> weakest_direction = Eigen::Matrix<double, 6, 1>::Zero();
};

/// @param centre_O the object's centre of mass (torque origin); @param radius_m the largest
/// distance from it to the surface (torque scale). @param volume whether to compute the
/// volume too (about a tenth more time; epsilon, margin and the weakest direction are the
/// same without it).
WrenchQuality wrench_quality(const std::vector<GraspContact>& contacts, const Eigen::Vector3d& centre_O,
                             double radius_m, const WrenchQualityParams& params = {}, bool volume = true);

/// An upper bound of wrench_quality(...).epsilon that needs no hull: the smallest support
/// function value h(u) = max_i w_i . u found over unit 6D directions u by a local search
/// (the 72 wrench_directions() as starts, then projected gradient descent on a smoothed
/// maximum from the best three). Every unit u gives h(u) >= epsilon, so the bound is valid
/// however the search ends; a value <= 0 proves that the grasp is not in force closure. The
/// search stops as soon as it finds a value <= stop_at. 0.1-0.4 ms, against 2-40 ms for the
/// hull; meant to skip hulls that cannot matter.
///
/// @param hint a unit 6D direction tried first (a similar grasp's
/// WrenchQuality::weakest_direction), or null. It is evaluated, and descended from, only
/// while no value <= stop_at is found; the search that follows is the one without a hint,
/// so the result is never above the unhinted one.
double epsilon_upper_bound(const std::vector<GraspContact>& contacts, const Eigen::Vector3d& centre_O, double radius_m,
                           const WrenchQualityParams& params = {},
                           double stop_at = -std::numeric_limits<double>::infinity(),
                           const Eigen::Matrix<double, 6, 1>* hint = nullptr);

/// Whether the origin certainly lies outside the grasp wrench space (so the grasp is not in
/// force closure), without the hull: Wolfe's minimum-norm-point algorithm (Wolfe 1976) on the
/// wrenches looks for a direction x with w_i . x > 0 for every wrench w_i, which proves that
/// no convex combination of them is 0. True only with that proof (checked on every wrench,
/// with a margin far above rounding), so a true answer agrees with wrench_quality's
/// force_closure == false; false means "not proven" (the origin inside, on the boundary, too
/// near it, or not reached in `max_iterations` major steps). A few microseconds
/// (bench_evaluation's origin_outside), against 1-40 ms for the hull.
bool origin_outside_wrench_space(const std::vector<GraspContact>& contacts, const Eigen::Vector3d& centre_O,
                                 double radius_m, const WrenchQualityParams& params = {}, int max_iterations = 200);

}  // namespace graspga
