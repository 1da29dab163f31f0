#include "graspga/planner/problem/evaluator.hpp"

#include <cmath>

namespace graspga {

Evaluator::Evaluator(const HandModel& hand, const ObjectGeometry& object, const SearchSpace& space,
                     QualityParams params)
    : hand_(hand), object_(object), space_(space), params_(params), potential_(params.potential_friction) {}

EvalWorkspace Evaluator::make_workspace() const {
  EvalWorkspace ws;
  ws.hand = make_state(hand_);
  ws.amplitudes = Eigen::VectorXd::Zero(hand_.eigengrasp_count());
  ws.dofs = hand_.eg_origin;
  ws.delta_mm.assign(hand_.contacts.size(), 0.0);
  ws.nearest_O.assign(hand_.contacts.size(), Eigen::Vector3d::Zero());
  ws.potential.assign(hand_.contacts.size(), PotentialContact{});
  return ws;
}

double Evaluator::contact_quality(EvalWorkspace& ws, double* imbalance, bool potential) const {
  const auto& pts = object_.closest.points();
  const bool surface = quality_to_surface();
  double sum = 0, wsum = 0;
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  const double r = std::max(object_.radius_m, 1e-3);
  ws.potential_count = 0;
  for (std::size_t i = 0; i < hand_.contacts.size(); ++i) {
    const Eigen::Vector3f c = ws.hand.contact_p_O[i].cast<float>();
    const Eigen::Vector3d o =
        surface ? (params_.exact ? closest_point_on_mesh(c, object_.mesh_O) : object_.surface.nearest(c)).cast<double>()
                : pts[static_cast<std::size_t>(object_.closest.nearest(c))].cast<double>();
    ws.nearest_O[i] = o;
    const Eigen::Vector3d p = o - c.cast<double>();  // contact -> object
    const double d = p.norm();
    // On the surface (closer than 1 um) the direction is undefined: count it as aligned.
    const double cosang = d > 1e-6 ? ws.hand.contact_n_O[i].dot(p) / d : 1.0;
    const double delta = 1000.0 * d + params_.alignment_weight_mm * (1.0 - cosang);
    ws.delta_mm[i] = delta;
    sum += delta;
    if (imbalance || potential) {
      const double w = std::max(0.0, cosang) * std::exp(-100.0 * d);  // exp(-d / 10 mm)
      const Eigen::Vector3d& f = ws.hand.contact_n_O[i];
      if (imbalance) {
        force += w * f;
        torque += w * (o - object_.centre_O).cross(f) / r;
        wsum += w;
      }
      if (potential && w > 0.05) {
        // The push along the contact-to-nearest-point direction: the inward surface normal at
        // o (the nearest point of a surface lies along its normal); the hand's own normal on
        // the surface, where that direction is undefined.
        PotentialContact& pc = ws.potential[static_cast<std::size_t>(ws.potential_count++)];
        pc.r = (o - object_.centre_O) / r;
        pc.f = d > 1e-6 ? Eigen::Vector3d(p / d) : f;
        pc.w = w;
      }
    }
  }
  if (imbalance) *imbalance = wsum > 1e-9 ? (force.norm() + torque.norm()) / wsum : 2.0;
  return sum / static_cast<double>(hand_.contacts.size());
}

double Evaluator::quality(const Eigen::Isometry3d& X_OB, const Eigen::VectorXd& dofs, EvalWorkspace& ws) const {
  forward_kinematics(hand_, X_OB, dofs, ws.hand);
  return contact_quality(ws, nullptr, false);
}

Evaluation Evaluator::collision(EvalWorkspace& ws, double clearance_m, double table_clearance_m) const {
  Evaluation e;
  const float clear = static_cast<float>(clearance_m);
  const float slack = object_.sdf.spec().cell_m;  // interpolation error of the distance grid
  double deepest = 0;
  for (std::size_t l = 0; l < hand_.links.size(); ++l) {
    const Link& link = hand_.links[l];
    if (link.shapes.empty()) continue;
    const Eigen::Isometry3d& X_OL = ws.hand.X_OL[l];
    bool hit = false;
    // Table (z <= 0 in O): exact, per shape.
    if (object_.has_table)
      for (const auto& s : link.shapes) {
        const double z = shape_lowest_z(s, X_OL * s.X_LS);
        if (z < table_clearance_m) {
          hit = true;
          e.table_collision = true;
          deepest = std::max(deepest, table_clearance_m - z);
        }
      }
    // Object: the link's bounding sphere, then each patch's, then the samples.
    const Eigen::Isometry3f X = X_OL.cast<float>();
    if (object_.sdf.distance(X * link.bound_center_L) > link.bound_radius + slack + clear) {
      e.colliding_links += hit;
      continue;
    }
    for (const auto& patch : link.patches) {
      const float dc = object_.sdf.distance(X * patch.center_L);
      if (dc > patch.radius + slack + clear) continue;  // clear of the object
      if (dc < -(patch.radius + slack)) {               // wholly inside: its centre's depth stands for it
        hit = true;
        deepest = std::max(deepest, static_cast<double>(clear - dc));
        continue;
      }
      // Straddles the surface: samples until the first one inside (the verdict is then known;
      // the depth recorded is that sample's, a lower bound of the patch's deepest).
      for (int i = patch.begin; i < patch.end; ++i) {
        const float d = object_.sdf.distance(X * link.samples_L[static_cast<std::size_t>(i)]);
        if (d < clear) {
          hit = true;
          deepest = std::max(deepest, static_cast<double>(clear - d));
          break;
        }
      }
    }
    e.colliding_links += hit;
  }
  e.collides = e.colliding_links > 0;
  e.penetration_mm = 1000.0 * deepest;
  return e;
}

Evaluation Evaluator::evaluate(const double* genes, EvalWorkspace& ws, EvalExtras extras) const {
  ws.amplitudes = space_.amplitudes(genes);
  eigengrasps_to_dofs(hand_, ws.amplitudes, ws.dofs);
  forward_kinematics(hand_, space_.base_pose(hand_, genes), ws.dofs, ws.hand);
  Evaluation e = collision(ws);
  // A colliding hand's fitness is its penalty: its potential wrench space would not be used,
  // so it is neither gathered nor computed.
  const bool potential = extras.potential && !e.collides;
  double imbalance = 2;
  e.q_mm = contact_quality(ws, extras.imbalance ? &imbalance : nullptr, potential);
  e.imbalance = imbalance;
  if (potential) e.potential_epsilon = potential_.epsilon(ws.potential.data(), ws.potential_count);
  return e;
}

}  // namespace graspga
