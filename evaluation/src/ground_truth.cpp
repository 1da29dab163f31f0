#include "graspga/evaluation/ground_truth.hpp"

#include "graspga/planner/problem/collision_checker.hpp"

namespace graspga {

Eigen::Isometry3d table_frame(const Eigen::Vector4d& plane_O) {
  const Eigen::Vector3d n = plane_O.head<3>().normalized();
  Eigen::Isometry3d X_TO = Eigen::Isometry3d::Identity();
  X_TO.linear() = Eigen::Quaterniond::FromTwoVectors(n, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_TO.translation() = Eigen::Vector3d(0, 0, plane_O[3] / plane_O.head<3>().norm());
  return X_TO;
}

GroundTruthVerdict judge_on_ground_truth(const HandModel& hand, const SearchSpace& space, const PlannedGrasp& p,
                                         const TriangleMesh& mesh_O, const Eigen::Vector4d& table_O,
                                         const WrenchQualityParams& wrench, double clearance_m) {
  const Eigen::Isometry3d X_TO = table_frame(table_O);
  TriangleMesh mesh_T = mesh_O;
  mesh_T.transform(X_TO.cast<float>());
  const ObjectGeometry truth = make_object_geometry(sample_surface(mesh_T, 6000, 5), mesh_T);
  QualityParams qp;
  qp.collision_clearance_m = clearance_m;
  const Evaluator ev(hand, truth, space, qp);
  GroundTruthVerdict v;
  HandState st = make_state(hand);
  const Eigen::Isometry3d X_TB = X_TO * p.start.X_OB;
  forward_kinematics(hand, X_TB, p.start.dofs, st);
  const CollisionReport hit = CollisionChecker(hand, mesh_T).check(st);
  v.pregrasp_collision_free = !hit.any();
  v.pregrasp_collision = hit.object && hit.table ? "object+table" : hit.object ? "object" : hit.table ? "table" : "";
  const ClosedGrasp g = execute_grasp(ev, X_TB, p.start.dofs, X_TO.linear() * p.start.approach_O, p.approach_max_m);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& q : mesh_T.vertices) centre += q.cast<double>();
  centre /= static_cast<double>(std::max<std::size_t>(1, mesh_T.vertices.size()));
  double r = 1e-3;
  for (const auto& q : mesh_T.vertices) r = std::max(r, (q.cast<double>() - centre).norm());
  // No hull where the bound already proves that the grasp does not hold.
  const WrenchQuality q = epsilon_upper_bound(g.contacts, centre, r, wrench) > 0
                              ? wrench_quality(g.contacts, centre, r, wrench)
                              : WrenchQuality{};
  v.force_closure = q.force_closure;
  v.epsilon = q.epsilon;
  v.contacts = g.contacts.size();
  v.closed_joints = g.state.joints;
  v.closed_X_OB = X_TO.inverse() * g.X_OB;
  return v;
}

}  // namespace graspga
