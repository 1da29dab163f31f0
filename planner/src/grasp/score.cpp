#include "graspga/planner/grasp/score.hpp"

#include <algorithm>
#include <cmath>

#include "graspga/core/error.hpp"

namespace graspga {

GraspScore score_grasp(const GraspProblem& problem, const Eigen::Isometry3d& X_OB, const Eigen::VectorXd& dofs,
                       const WrenchQualityParams& wrench) {
  const HandModel& hand = problem.hand();
  if (dofs.size() != hand.dof_count())
    throw Error(ErrorKind::kUsage, "hand '" + hand.name + "' has " + std::to_string(hand.dof_count()) + " DOFs, got " +
                                       std::to_string(dofs.size()) + " values");
  QualityParams qp = problem.evaluator().params();
  qp.exact = true;
  const Evaluator exact(hand, problem.object(), problem.space(), qp);
  EvalWorkspace ws = exact.make_workspace();
  GraspScore s;
  s.q_mm = exact.quality(X_OB, dofs, ws);
  s.q_to_surface = exact.quality_to_surface();
  for (std::size_t i = 0; i < hand.contacts.size(); ++i) {
    ContactScore c;
    c.link = hand.links[static_cast<std::size_t>(hand.contacts[i].link)].name;
    c.p_O = ws.hand.contact_p_O[i];
    c.nearest_O = ws.nearest_O[i];
    const Eigen::Vector3d p = c.nearest_O - c.p_O;
    c.distance_mm = 1000.0 * p.norm();
    const double cosang = p.norm() > 1e-9 ? std::clamp(ws.hand.contact_n_O[i].dot(p) / p.norm(), -1.0, 1.0) : 1.0;
    c.angle_deg = std::acos(cosang) * 180.0 / M_PI;
    c.delta_mm = ws.delta_mm[i];
    s.contacts.push_back(c);
  }
  s.collision = problem.collision_checker().check(ws.hand, true);
  s.grid_penetration_mm = problem.evaluator().collision(ws).penetration_mm;
  s.closed = close_hand(problem.evaluator(), X_OB, ws.hand.dofs);
  s.closed_collision = problem.collision_checker().check(s.closed.state);
  s.quality =
      wrench_quality(s.closed.contacts, problem.object().centre_O, std::max(problem.object().radius_m, 1e-3), wrench);
  return s;
}

}  // namespace graspga
