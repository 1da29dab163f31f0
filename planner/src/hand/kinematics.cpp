#include "graspga/planner/hand/kinematics.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace graspga {

HandState make_state(const HandModel& hand) {
  HandState s;
  s.dofs = hand.eg_origin;
  s.joints = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(hand.joints.size()));
  s.X_OL.assign(hand.links.size(), Eigen::Isometry3d::Identity());
  s.contact_p_O.assign(hand.contacts.size(), Eigen::Vector3d::Zero());
  s.contact_n_O.assign(hand.contacts.size(), Eigen::Vector3d::UnitZ());
  return s;
}

void eigengrasps_to_dofs(const HandModel& hand, const Eigen::Ref<const Eigen::VectorXd>& a, Eigen::VectorXd& dofs) {
  if (a.size() != hand.eg_vectors.rows())
    throw std::invalid_argument("eigengrasps_to_dofs: expected " + std::to_string(hand.eg_vectors.rows()) +
                                " amplitudes, got " + std::to_string(a.size()));
  if (dofs.size() != hand.eg_origin.size()) dofs.resize(hand.eg_origin.size());
  dofs.noalias() = hand.eg_origin + hand.eg_vectors.transpose() * a;
  for (int i = 0; i < hand.dof_count(); ++i)
    dofs[i] = std::min(std::max(dofs[i], hand.dofs[static_cast<std::size_t>(i)].lower),
                       hand.dofs[static_cast<std::size_t>(i)].upper);
}

Eigen::VectorXd dofs_to_eigengrasps(const HandModel& hand, const Eigen::VectorXd& dofs) {
  if (dofs.size() != hand.eg_origin.size())
    throw std::invalid_argument("dofs_to_eigengrasps: expected " + std::to_string(hand.eg_origin.size()) +
                                " dofs, got " + std::to_string(dofs.size()));
  return hand.eg_vectors.transpose().colPivHouseholderQr().solve(dofs - hand.eg_origin);
}

void dofs_to_joints(const HandModel& hand, const Eigen::VectorXd& dofs, Eigen::VectorXd& joints) {
  joints.setZero();
  for (std::size_t d = 0; d < hand.dofs.size(); ++d) {
    const double v = std::min(std::max(dofs[static_cast<Eigen::Index>(d)], hand.dofs[d].lower), hand.dofs[d].upper);
    for (const auto& c : hand.dofs[d].couplings) {
      const Joint& j = hand.joints[static_cast<std::size_t>(c.joint)];
      joints[c.joint] = std::min(std::max(c.ratio * v + c.offset, j.lower), j.upper);
    }
  }
}

double shape_lowest_z(const CollisionShape& s, const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  const double zc = X.translation().z();
  switch (s.type) {
    case ShapeType::kBox:
      return zc -
             0.5 * (std::abs(R(2, 0)) * s.size.x() + std::abs(R(2, 1)) * s.size.y() + std::abs(R(2, 2)) * s.size.z());
    case ShapeType::kCylinder: {
      const double az = std::abs(R(2, 2));
      return zc - 0.5 * s.size.y() * az - s.size.x() * std::sqrt(std::max(0.0, 1 - az * az));
    }
    case ShapeType::kSphere:
      return zc - s.size.x();
    case ShapeType::kMesh: {
      const Eigen::Vector3d r = R.row(2).transpose();
      double lo = std::numeric_limits<double>::infinity();
      for (const auto& v : s.mesh->vertices) lo = std::min(lo, r.dot(v.cast<double>()));
      return zc + lo;
    }
  }
  return zc;
}

void forward_kinematics(const HandModel& hand, const Eigen::Isometry3d& X_OB, const Eigen::VectorXd& dofs,
                        HandState& s) {
  for (int i = 0; i < hand.dof_count(); ++i)
    s.dofs[i] = std::min(std::max(dofs[i], hand.dofs[static_cast<std::size_t>(i)].lower),
                         hand.dofs[static_cast<std::size_t>(i)].upper);
  dofs_to_joints(hand, s.dofs, s.joints);
  forward_kinematics_joints(hand, X_OB, s.joints, s);
}

namespace {

void pose_joint_child(const HandModel& hand, std::size_t k, HandState& s) {
  const Joint& j = hand.joints[k];
  Eigen::Isometry3d X = s.X_OL[static_cast<std::size_t>(j.parent_link)] * j.X_PJ;
  const double q = s.joints[static_cast<Eigen::Index>(k)];
  if (j.type == JointType::kRevolute)
    X.rotate(Eigen::AngleAxisd(q, j.axis));
  else if (j.type == JointType::kPrismatic)
    X.translate(q * j.axis);
  s.X_OL[static_cast<std::size_t>(j.child_link)] = X;
}

void pose_contact(const HandModel& hand, std::size_t c, HandState& s) {
  const VirtualContact& vc = hand.contacts[c];
  const Eigen::Isometry3d& X = s.X_OL[static_cast<std::size_t>(vc.link)];
  s.contact_p_O[c] = X * vc.p_L;
  s.contact_n_O[c] = X.linear() * vc.n_L;
}

}  // namespace

void forward_kinematics_joints(const HandModel& hand, const Eigen::Isometry3d& X_OB, const Eigen::VectorXd& joints,
                               HandState& s) {
  if (&joints != &s.joints) s.joints = joints;
  s.X_OL[0] = X_OB;
  for (std::size_t k = 0; k < hand.joints.size(); ++k) pose_joint_child(hand, k, s);
  for (std::size_t c = 0; c < hand.contacts.size(); ++c) pose_contact(hand, c, s);
}

KinematicSubtree kinematic_subtree(const HandModel& hand, const std::vector<int>& changed_joints) {
  // Joints are stored parents first, so one pass marks every joint below a changed one.
  std::vector<bool> moved_link(hand.links.size(), false), in(hand.joints.size(), false);
  for (int k : changed_joints) in[static_cast<std::size_t>(k)] = true;
  KinematicSubtree out;
  for (std::size_t k = 0; k < hand.joints.size(); ++k) {
    const Joint& j = hand.joints[k];
    if (in[k] || moved_link[static_cast<std::size_t>(j.parent_link)]) {
      moved_link[static_cast<std::size_t>(j.child_link)] = true;
      out.joints.push_back(static_cast<int>(k));
    }
  }
  for (std::size_t c = 0; c < hand.contacts.size(); ++c)
    if (moved_link[static_cast<std::size_t>(hand.contacts[c].link)]) out.contacts.push_back(static_cast<int>(c));
  return out;
}

void forward_kinematics_subtree(const HandModel& hand, const KinematicSubtree& subtree, const Eigen::VectorXd& joints,
                                HandState& s) {
  for (int k : subtree.joints) {
    s.joints[k] = joints[k];
    pose_joint_child(hand, static_cast<std::size_t>(k), s);
  }
  for (int c : subtree.contacts) pose_contact(hand, static_cast<std::size_t>(c), s);
}

double open_aperture_m(const HandModel& hand) {
  Eigen::VectorXd dofs = hand.eg_origin;
  for (int i = 0; i < hand.dof_count(); ++i) {
    const Dof& d = hand.dofs[static_cast<std::size_t>(i)];
    if (d.close > 0) dofs[i] = d.lower;
    if (d.close < 0) dofs[i] = d.upper;
  }
  HandState s = make_state(hand);
  forward_kinematics(hand, Eigen::Isometry3d::Identity(), dofs, s);
  double a = 0;
  for (const auto& p : s.contact_p_O)
    for (const auto& q : s.contact_p_O) a = std::max(a, (p - q).norm());
  return a;
}

}  // namespace graspga
