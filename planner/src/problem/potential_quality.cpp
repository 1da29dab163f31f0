#include "graspga/planner/problem/potential_quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace graspga {

const std::vector<Eigen::Matrix<double, 6, 1>>& wrench_directions() {
  static const std::vector<Eigen::Matrix<double, 6, 1>> dirs = [] {
    std::vector<Eigen::Matrix<double, 6, 1>> out;
    for (int a = 0; a < 6; ++a)
      for (int b = a; b < 6; ++b)
        for (int s = 0; s < (a == b ? 2 : 4); ++s) {
          Eigen::Matrix<double, 6, 1> u = Eigen::Matrix<double, 6, 1>::Zero();
          u[a] = (s & 1) ? -1.0 : 1.0;
          if (b != a) u[b] = (s & 2) ? -1.0 : 1.0;
          out.push_back(u.normalized());
        }
    return out;
  }();
  return dirs;
}

PotentialWrenchSpace::PotentialWrenchSpace(double friction) : friction_(friction) {
  for (const auto& u : wrench_directions()) {
    uf_.push_back(u.head<3>());
    ut_.push_back(u.tail<3>());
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
