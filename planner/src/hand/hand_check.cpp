#include "graspga/planner/hand/hand_check.hpp"

#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <sstream>

#include "graspga/planner/problem/collision_checker.hpp"
#include "graspga/planner/hand/kinematics.hpp"

namespace graspga {
namespace {

double shape_signed_distance(const CollisionShape& s, const Eigen::Vector3d& p_L) {
  const Eigen::Vector3d p = s.X_LS.inverse() * p_L;
  switch (s.type) {
    case ShapeType::kBox: {
      const Eigen::Vector3d q = p.cwiseAbs() - 0.5 * s.size;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case ShapeType::kCylinder: {
      const Eigen::Vector2d q(std::hypot(p.x(), p.y()) - s.size.x(), std::abs(p.z()) - 0.5 * s.size.y());
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case ShapeType::kSphere:
      return p.norm() - s.size.x();
    case ShapeType::kMesh: {
      // Unsigned distance to the nearest triangle, negative when p is behind that triangle's
      // face (inside a closed, outward-oriented mesh; exact away from edges).
      const TriangleMesh& m = *s.mesh;
      const Eigen::Vector3f q = p.cast<float>();
      float best = std::numeric_limits<float>::infinity(), side = 1;
      for (const auto& t : m.triangles) {
        const Eigen::Vector3f& a = m.vertices[t[0]];
        const Eigen::Vector3f c = closest_point_on_triangle(q, a, m.vertices[t[1]], m.vertices[t[2]]);
        const float d = (q - c).norm();
        if (d < best - 1e-7f) {
          best = d;
          side = (m.vertices[t[1]] - a).cross(m.vertices[t[2]] - a).dot(q - c) < 0 ? -1.f : 1.f;
        }
      }
      return static_cast<double>(side * best);
    }
  }
  return std::numeric_limits<double>::infinity();
}

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(4);
  o << v;
  return o.str();
}

}  // namespace

double link_signed_distance(const Link& link, const Eigen::Vector3d& p_L) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& s : link.shapes) d = std::min(d, shape_signed_distance(s, p_L));
  return d;
}

HandCheckReport check_hand(const HandModel& hand) {
  HandCheckReport r;
  for (const auto& d : hand.dofs)
    for (const auto& c : d.couplings) {
      const Joint& j = hand.joints[static_cast<std::size_t>(c.joint)];
      const double a = c.ratio * d.lower + c.offset, b = c.ratio * d.upper + c.offset;
      const double lo = std::min(a, b), hi = std::max(a, b);
      if (lo < j.lower - 1e-6 || hi > j.upper + 1e-6)
        r.warnings.push_back("dof '" + d.name + "' drives joint '" + j.name + "' over [" + fmt(lo) + ", " + fmt(hi) +
                             "], beyond its limits [" + fmt(j.lower) + ", " + fmt(j.upper) + "]: it will be clamped");
    }
  for (int i = 0; i < hand.dof_count(); ++i) {
    const auto& d = hand.dofs[static_cast<std::size_t>(i)];
    if (hand.eg_origin[i] < d.lower - 1e-9 || hand.eg_origin[i] > d.upper + 1e-9)
      r.problems.push_back("eigengrasp origin " + fmt(hand.eg_origin[i]) + " of dof '" + d.name + "' is outside [" +
                           fmt(d.lower) + ", " + fmt(d.upper) + "]");
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(hand.eg_vectors.transpose());
  if (qr.rank() < hand.eg_vectors.rows())
    r.problems.push_back("the eigengrasps are linearly dependent (rank " + std::to_string(qr.rank()) + " of " +
                         std::to_string(hand.eg_vectors.rows()) + ")");
  for (std::size_t i = 0; i < hand.contacts.size(); ++i) {
    const auto& c = hand.contacts[i];
    const Link& link = hand.links[static_cast<std::size_t>(c.link)];
    if (link.shapes.empty()) {
      r.problems.push_back("contact " + std::to_string(i) + " is on link '" + link.name +
                           "', which has no collision shape");
      continue;
    }
    const double d = link_signed_distance(link, c.p_L);
    if (std::abs(d) > 0.003)
      r.problems.push_back("contact " + std::to_string(i) + " on '" + link.name + "' is " + fmt(1000 * d) +
                           " mm from the link's surface (expected within 3 mm)");
    else if (link_signed_distance(link, c.p_L + 0.002 * c.n_L) <= d)
      r.problems.push_back("contact " + std::to_string(i) + " on '" + link.name +
                           "' has a normal pointing into the link");
  }
  // Self-collision: at the rest posture (every DOF at the value nearest 0 within its limits,
  // the open hand) it is a modelling error; at the eigengrasp origin fingers may meet (the
  // Barrett's do at half closure), which the planner's collision test sees anyway.
  const CollisionChecker checker(hand, TriangleMesh{}, false);
  HandState s = make_state(hand);
  Eigen::VectorXd rest(hand.dof_count());
  for (int i = 0; i < hand.dof_count(); ++i)
    rest[i] = std::min(std::max(0.0, hand.dofs[static_cast<std::size_t>(i)].lower),
                       hand.dofs[static_cast<std::size_t>(i)].upper);
  forward_kinematics(hand, Eigen::Isometry3d::Identity(), rest, s);
  for (const auto& [a, b] : checker.check(s, true).self_pairs)
    r.problems.push_back("links '" + a + "' and '" + b + "' collide at the rest posture (DOFs nearest 0)");
  forward_kinematics(hand, Eigen::Isometry3d::Identity(), hand.eg_origin, s);
  for (const auto& [a, b] : checker.check(s, true).self_pairs)
    r.warnings.push_back("links '" + a + "' and '" + b + "' touch at the eigengrasp origin posture");
  return r;
}

}  // namespace graspga
