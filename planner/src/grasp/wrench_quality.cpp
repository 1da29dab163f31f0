#include "graspga/planner/grasp/wrench_quality.hpp"

#include "graspga/planner/problem/potential_quality.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace graspga {

namespace {

/// The wrenches of unit normal forces on each contact's linearised friction cone, 6 values
/// each (force, then torque over the radius), one after the other.
std::vector<double> cone_wrenches(const std::vector<GraspContact>& contacts, const Eigen::Vector3d& centre,
                                  double radius, const WrenchQualityParams& p) {
  std::vector<double> w;
  w.reserve(contacts.size() * static_cast<std::size_t>(p.cone_edges) * 6);
  // The edges' angles are the same for every contact (the bound, the proof and the hull
  // each build these wrenches, the bound for every step of a climb).
  std::vector<std::pair<double, double>> edge(static_cast<std::size_t>(std::max(p.cone_edges, 0)));
  for (int k = 0; k < p.cone_edges; ++k) {
    const double a = 2 * M_PI * k / p.cone_edges;
    edge[static_cast<std::size_t>(k)] = {std::cos(a), std::sin(a)};
  }
  for (const auto& c : contacts) {
    const Eigen::Vector3d n = -c.n_O.normalized();  // the force pushes into the object
    Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    const Eigen::Vector3d r = c.p_O - centre;
    for (const auto& [cos_a, sin_a] : edge) {
      const Eigen::Vector3d f = n + p.friction * (cos_a * t1 + sin_a * t2);
      const Eigen::Vector3d tau = r.cross(f) / std::max(radius, 1e-9);
      for (int i = 0; i < 3; ++i) w.push_back(f[i]);
      for (int i = 0; i < 3; ++i) w.push_back(tau[i]);
    }
  }
  return w;
}

using Vector6d = Eigen::Matrix<double, 6, 1>;

}  // namespace

double epsilon_upper_bound(const std::vector<GraspContact>& contacts, const Eigen::Vector3d& centre, double radius,
                           const WrenchQualityParams& p, double stop_at, const Vector6d* hint) {
  const std::vector<double> flat = cone_wrenches(contacts, centre, radius, p);
  const Eigen::Index m = static_cast<Eigen::Index>(flat.size() / 6);
  if (m == 0) return -1.0;
  const Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic>> W(flat.data(), 6, m);
  auto support = [&](const Vector6d& u) { return (u.transpose() * W).maxCoeff(); };
  double best = std::numeric_limits<double>::infinity();
  // Projected gradient descent of a smoothed maximum (log-sum-exp, sharpened in stages) on
  // the unit sphere from u; best becomes the exact support function at the best point
  // visited. Returns true as soon as best <= stop_at.
  Eigen::VectorXd e(m);
  auto descend = [&](Vector6d u) {
    double step = 0.1;
    for (double beta : {20.0, 80.0, 320.0}) {
      auto smooth = [&](const Vector6d& v, Vector6d* grad) {
        const Eigen::VectorXd proj = (v.transpose() * W).transpose();
        const double top = proj.maxCoeff();
        e = (beta * (proj.array() - top)).exp();
        const double sum = e.sum();
        if (grad) *grad = W * e / sum;
        return top + std::log(sum) / beta;
      };
      for (int it = 0; it < 15; ++it) {
        Vector6d g;
        const double f = smooth(u, &g);
        g -= g.dot(u) * u;  // tangent to the sphere
        if (g.norm() < 1e-12) break;
        bool moved = false;
        for (int tries = 0; tries < 6 && !moved; ++tries) {
          const Vector6d v = (u - step * g).normalized();
          if (smooth(v, nullptr) < f) {
            u = v;
            moved = true;
            step *= 1.5;
          } else {
            step *= 0.3;
          }
        }
        if (!moved) break;
        best = std::min(best, support(u));
        if (best <= stop_at) return true;
      }
    }
    return false;
  };
  if (hint && hint->norm() > 0.5) {  // a similar grasp's weakest direction first
    const Vector6d u = hint->normalized();
    best = support(u);
    if (best <= stop_at || descend(u)) return best;
  }
  std::vector<std::pair<double, Vector6d>> starts;
  for (const Vector6d& u : wrench_directions()) starts.emplace_back(support(u), u);
  std::sort(starts.begin(), starts.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  best = std::min(best, starts.front().first);
  if (best <= stop_at) return best;
  for (std::size_t s = 0; s < std::min<std::size_t>(3, starts.size()); ++s)
    if (descend(starts[s].second)) break;
  return best;
}

bool origin_outside_wrench_space(const std::vector<GraspContact>& contacts, const Eigen::Vector3d& centre,
                                 double radius, const WrenchQualityParams& p, int max_iterations) {
  const std::vector<double> flat = cone_wrenches(contacts, centre, radius, p);
  const Eigen::Index m = static_cast<Eigen::Index>(flat.size() / 6);
  if (m == 0) return false;
  const Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic>> W(flat.data(), 6, m);
  const double scale2 = W.colwise().squaredNorm().maxCoeff();
  if (!(scale2 > 0) || !std::isfinite(scale2)) return false;
  // A dot product of 6 terms is within about 6 ulp of |w| |x|: the proof asks for far more.
  const double rel = 1e-10 * std::sqrt(scale2);
  // Wolfe's minimum-norm-point algorithm (Wolfe 1976): x is the nearest point to the origin
  // of the hull of a "corral" of at most 7 wrenches, with convex weights; each major step
  // adds the wrench most opposed to x, each minor step moves x to the nearest point of the
  // corral's affine hull, or as far towards it as the weights stay convex, dropping a wrench.
  // Only the final check matters for the answer: a wrong step can cost a proof, never give a
  // false one.
  // The corral (at most 7 wrenches: 7 points in general position span 6D) and its weights,
  // in fixed-size storage: no allocation per step.
  constexpr int kMaxCorral = 7;
  using Corral = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxCorral>;
  using Weights = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxCorral, 1>;
  using System = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxCorral + 1, kMaxCorral + 1>;
  using SystemVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxCorral + 1, 1>;
  Eigen::Index first = 0;
  W.colwise().squaredNorm().minCoeff(&first);
  std::vector<Eigen::Index> corral{first};
  corral.reserve(kMaxCorral);
  Weights weight = Weights::Ones(1);
  Vector6d x = W.col(first);
  for (int it = 0; it < max_iterations; ++it) {
    const double xx = x.squaredNorm();
    if (xx < 1e-24 * scale2) return false;  // at the origin: inside or on the boundary
    Eigen::Index s = 0;
    const double lowest = (x.transpose() * W).minCoeff(&s);
    if (lowest > rel * std::sqrt(xx)) return true;    // every wrench on x's positive side
    if (xx - lowest <= 1e-14 * scale2) return false;  // x is the nearest point, and it is not a proof
    if (std::find(corral.begin(), corral.end(), s) != corral.end() || corral.size() >= kMaxCorral) return false;
    corral.push_back(s);
    weight.conservativeResize(weight.size() + 1);
    weight[weight.size() - 1] = 0.0;
    for (int minor = 0; minor < kMaxCorral + 1; ++minor) {
      // The nearest point of the corral's affine hull: min |P a|^2 subject to sum(a) = 1.
      const Eigen::Index k = static_cast<Eigen::Index>(corral.size());
      Corral P(6, k);
      for (Eigen::Index j = 0; j < k; ++j) P.col(j) = W.col(corral[static_cast<std::size_t>(j)]);
      System A = System::Zero(k + 1, k + 1);
      A.topLeftCorner(k, k) = P.transpose() * P;
      A.block(0, k, k, 1).setOnes();
      A.block(k, 0, 1, k).setOnes();
      SystemVector rhs = SystemVector::Zero(k + 1);
      rhs[k] = 1.0;
      const Eigen::FullPivLU<System> lu(A);
      if (!lu.isInvertible()) return false;  // affinely dependent corral: give up to the hull
      const Weights alpha = lu.solve(rhs).head(k);
      if (!alpha.allFinite()) return false;
      if ((alpha.array() > 1e-15).all()) {  // inside the corral's hull: the new x
        weight = alpha;
        break;
      }
      // Towards it until a weight reaches 0; that wrench leaves the corral.
      double theta = 1.0;
      for (Eigen::Index j = 0; j < k; ++j)
        if (alpha[j] <= 1e-15 && weight[j] - alpha[j] > 0) theta = std::min(theta, weight[j] / (weight[j] - alpha[j]));
      const Weights moved = (1 - theta) * weight + theta * alpha;
      Eigen::Index kept = 0;
      for (Eigen::Index j = 0; j < k; ++j)
        if (moved[j] > 1e-15) {
          corral[static_cast<std::size_t>(kept)] = corral[static_cast<std::size_t>(j)];
          weight[kept++] = moved[j];
        }
      if (kept == 0) return false;
      corral.resize(static_cast<std::size_t>(kept));
      weight.conservativeResize(kept);
    }
    const double total = weight.sum();
    x.setZero();
    for (std::size_t j = 0; j < corral.size(); ++j)
      x += (weight[static_cast<Eigen::Index>(j)] / total) * W.col(corral[j]);
  }
  return false;
}

namespace {

/// qhull on the wrenches with `options`; fills q's hull-derived fields. Returns qhull's code.
int hull_quality(std::vector<double>& w, const char* options, bool volume, WrenchQuality& q) {
  qhT qh_qh;
  qhT* qh = &qh_qh;
  FILE* devnull = std::fopen("/dev/null", "w");
  qh_zero(qh, devnull);
  char opts[64];
  std::snprintf(opts, sizeof opts, "qhull %s%s", options, volume ? " FA" : "");
  const int rc = qh_new_qhull(qh, 6, q.wrenches, w.data(), False, opts, nullptr, devnull);
  if (rc == 0) {
    double eps = std::numeric_limits<double>::infinity(), beyond = 0;
    bool inside = true;
    facetT* facet;
    const facetT* nearest = nullptr;
    FORALLfacets {
      if (facet->offset >= 0) inside = false;  // the origin is on or beyond this facet
      if (-facet->offset < eps) {
        eps = -facet->offset;
        nearest = facet;
      }
      beyond = std::max(beyond, facet->offset);
    }
    q.has_volume = volume;
    q.volume = volume ? qh->totvol : 0.0;
    q.force_closure = inside && eps > 1e-9;
    q.epsilon = q.force_closure ? eps : 0.0;
    q.margin = q.force_closure ? eps : -beyond;
    if (q.force_closure && nearest)
      for (int i = 0; i < 6; ++i) q.weakest_direction[i] = nearest->normal[i];
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (devnull) std::fclose(devnull);
  return rc;
}

}  // namespace

WrenchQuality wrench_quality(const std::vector<GraspContact>& contacts, const Eigen::Vector3d& centre, double radius,
                             const WrenchQualityParams& p, bool volume) {
  WrenchQuality q;
  std::vector<double> w = cone_wrenches(contacts, centre, radius, p);
  q.wrenches = static_cast<int>(w.size() / 6);
  if (q.wrenches < 7) return q;  // a 6D hull needs at least 7 points
  // Without pre-merging (Q0) first: 2-3x faster on these wrench sets, and the same facet
  // planes to rounding (degenerate facets, e.g. a whole friction cone's edges on one plane,
  // come out triangulated instead of merged, so the nearest plane is the same). Where it
  // meets a precision problem it fails rather than answer wrong; then qhull's default
  // merging, triangulated (Qt), as before. Singular input (wrenches in a subspace: no force
  // closure, e.g. two contacts) fails with either: not retried.
  const int rc = hull_quality(w, "Q0", volume, q);
  if (rc != 0 && rc != qh_ERRsingular) hull_quality(w, "Qt", volume, q);
  return q;
}

}  // namespace graspga
