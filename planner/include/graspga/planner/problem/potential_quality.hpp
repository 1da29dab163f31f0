#pragma once
/// @file
/// A cheap wrench-space quality for the search's hot path: the potential grasp of the
/// virtual contacts that are near and facing the object, before the hand is closed.
///
/// Each potential contact i pushes with a unit force along f_i (from the hand contact to its
/// nearest object point o_i, the inward surface normal there), scaled by a weight w_i in
/// [0, 1] (near and facing: 1), inside a circular Coulomb cone of coefficient mu. Its torque
/// is (o_i - c) x f / R, with c the object's centre and R its radius (the scaling of
/// wrench_quality). The support function of the set of all these wrenches in a 6D direction
/// u = (u_f, u_tau) is, with g_i = u_f + u_tau x r_i (r_i = (o_i - c) / R),
///
///     h(u) = max_i w_i (g_i . f_i + mu |g_i - (g_i . f_i) f_i|)        (exact for the cone)
///
/// and the L1 epsilon of Ferrari & Canny is min over unit u of h(u): the radius of the
/// largest ball about the origin inside the hull when it contains the origin, minus the
/// origin's distance to the hull otherwise. Here the minimum is taken over a fixed set of 72
/// directions (the 12 axes and the 60 diagonals e_a +- e_b, normalised), so the value is an
/// upper bound of the true one; contacts all pushing into one half-space along an axis are
/// caught exactly (that axis is in the set). No allocation; 1.3 us for 8 contacts (bench_evaluation).
#include <Eigen/Core>
#include <vector>

namespace graspga {

/// The Coulomb coefficient between the hand and the object where none is given: the one
/// default of every friction (the planner's ProblemParams::friction, the search's potential
/// wrench space, the closed grasp's WrenchQualityParams).
constexpr double kDefaultFriction = 1.0;


/// The 72 unit 6D directions (force, torque) both wrench-space bounds start from: the 12
/// axes and the 60 diagonals e_a +- e_b, normalised (PotentialWrenchSpace, and
/// epsilon_upper_bound in grasp_quality.hpp).
const std::vector<Eigen::Matrix<double, 6, 1>>& wrench_directions();

struct PotentialContact {
  Eigen::Vector3d r = Eigen::Vector3d::Zero();   ///< (o_i - c) / R, dimensionless
  Eigen::Vector3d f = Eigen::Vector3d::UnitZ();  ///< unit push direction (into the object)
  double w = 1;                                  ///< weight in [0, 1]
};

class PotentialWrenchSpace {
 public:
  explicit PotentialWrenchSpace(double friction = kDefaultFriction);
  /// The approximate signed L1 epsilon of the contacts (see the file comment); -1 when there
  /// are none. Dimensionless (forces are unit normal forces, torques over R).
  double epsilon(const PotentialContact* contacts, int count) const;
  double friction() const { return friction_; }
  int directions() const { return static_cast<int>(uf_.size()); }

 private:
  double friction_;
  std::vector<Eigen::Vector3d> uf_, ut_;
};

}  // namespace graspga
