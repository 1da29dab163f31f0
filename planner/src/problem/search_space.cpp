#include "graspga/planner/problem/search_space.hpp"

#include <cmath>

#include "graspga/planner/hand/kinematics.hpp"

namespace graspga {
namespace {

GeneBounds pose_bounds(const HandModel& hand, double x, double y, double z_lo, double z_hi) {
  GeneBounds b;
  b.lower = {-x, -y, z_lo, 0.0, -M_PI, 0.0};
  b.upper = {x, y, z_hi, M_PI, M_PI, M_PI};
  b.names = {"Tx_mm", "Ty_mm", "Tz_mm", "theta_rad", "phi_rad", "alpha_rad"};
  for (int e = 0; e < hand.eigengrasp_count(); ++e) {
    b.lower.push_back(hand.eg_lower[e]);
    b.upper.push_back(hand.eg_upper[e]);
    b.names.push_back("EG" + std::to_string(e));
  }
  return b;
}

}  // namespace

double hand_reach_m(const HandModel& hand) {
  HandState s = make_state(hand);
  forward_kinematics(hand, hand.X_BA.inverse(), hand.eg_origin, s);  // approach frame at the origin
  double r = 0;
  for (const auto& p : s.contact_p_O) r = std::max(r, p.norm());
  return r;
}

SearchSpace SearchSpace::paper(const HandModel& hand) {
  SearchSpace s;
  s.bounds_ = pose_bounds(hand, 250, 250, -250, 350);
  return s;
}

SearchSpace SearchSpace::scaled_to_object(const HandModel& hand, const Eigen::Vector3d& extent, bool has_table) {
  const double reach_mm = 1000 * hand_reach_m(hand) + 10;
  SearchSpace s;
  s.bounds_ = pose_bounds(hand, 500 * extent.x() + reach_mm, 500 * extent.y() + reach_mm, has_table ? 0.0 : -reach_mm,
                          1000 * extent.z() + reach_mm);
  return s;
}

Eigen::Isometry3d SearchSpace::base_pose(const HandModel& hand, const double* g) const {
  const double st = std::sin(g[3]);
  const Eigen::Vector3d axis(st * std::cos(g[4]), st * std::sin(g[4]), std::cos(g[3]));
  Eigen::Isometry3d X_OA = Eigen::Isometry3d::Identity();
  X_OA.translation() = 0.001 * Eigen::Vector3d(g[0], g[1], g[2]);
  X_OA.linear() = Eigen::AngleAxisd(g[5], axis).toRotationMatrix();
  return X_OA * hand.X_BA.inverse();
}

std::vector<double> SearchSpace::genes_for(const Eigen::Isometry3d& X_OA, const Eigen::VectorXd& a) const {
  Eigen::AngleAxisd aa(X_OA.linear());
  double alpha = aa.angle();
  Eigen::Vector3d axis = aa.axis();
  if (alpha < 1e-12) axis = Eigen::Vector3d::UnitZ();
  if (axis.z() < -1.0) axis = -axis;
  const double theta = std::acos(std::max(-1.0, std::min(1.0, axis.z())));
  const double phi = std::atan2(axis.y(), axis.x());
  std::vector<double> g{
      1000 * X_OA.translation().x(), 1000 * X_OA.translation().y(), 1000 * X_OA.translation().z(), theta, phi, alpha};
  for (int i = 0; i < a.size(); ++i) g.push_back(a[i]);
  return g;
}

}  // namespace graspga
