#include "graspga/planner/potential_quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace graspga {

PotentialWrenchSpace::PotentialWrenchSpace(double friction) : friction_(friction) {
  auto add = [&](const Eigen::Matrix<double, 6, 1>& u) {
    const Eigen::Matrix<double, 6, 1> n = u.normalized();
    uf_.push_back(n.head<3>());
    ut_.push_back(n.tail<3>());
  };
  for (int a = 0; a < 6; ++a)
    for (double s : {1.0, -1.0}) {
      Eigen::Matrix<double, 6, 1> u = Eigen::Matrix<double, 6, 1>::Zero();
      u[a] = s;
      add(u);
    }
  for (int a = 0; a < 6; ++a)
    for (int b = a + 1; b < 6; ++b)
      for (double sa : {1.0, -1.0})
        for (double sb : {1.0, -1.0}) {
          Eigen::Matrix<double, 6, 1> u = Eigen::Matrix<double, 6, 1>::Zero();
          u[a] = sa;
          u[b] = sb;
          add(u);
        }
}

double PotentialWrenchSpace::epsilon(const PotentialContact* c, int count) const {
  if (count <= 0) return -1.0;
  double best = std::numeric_limits<double>::infinity();
  const double mu = friction_;
  for (std::size_t k = 0; k < uf_.size(); ++k) {
    const Eigen::Vector3d& uf = uf_[k];
    const Eigen::Vector3d& ut = ut_[k];
    double h = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < count; ++i) {
      const Eigen::Vector3d g = uf + ut.cross(c[i].r);
      const double gn = g.dot(c[i].f);
      const double t2 = std::max(0.0, g.squaredNorm() - gn * gn);
      h = std::max(h, c[i].w * (gn + mu * std::sqrt(t2)));
      if (h >= best) break;  // this direction cannot lower the minimum
    }
    best = std::min(best, h);
  }
  return best;
}

}  // namespace graspga
