#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "graspga/core/error.hpp"
#include "graspga/planner/hand/hand_check.hpp"
#include "graspga/planner/hand/hand_model.hpp"
#include "graspga/planner/hand/kinematics.hpp"
#include "test_support.hpp"

namespace graspga {
namespace {

std::string bundled(const std::string& name) {
  return std::string(GRASPGA_SOURCE_DIR) + "/data/hands/" + name + ".yaml";
}

TEST(Hands, BundledHandsLoadWithTheirCountsAndPassTheCheck) {
  struct Expect {
    const char* name;
    int dofs, egs, contacts;
  };
  for (const Expect& e : {Expect{"barrett", 4, 2, 19}, Expect{"human", 20, 6, 18}, Expect{"parallel", 1, 1, 6}}) {
    const HandModel h = load_hand(bundled(e.name));
    EXPECT_EQ(h.dof_count(), e.dofs) << e.name;
    EXPECT_EQ(h.eigengrasp_count(), e.egs) << e.name;
    EXPECT_EQ(static_cast<int>(h.contacts.size()), e.contacts) << e.name;
    const HandCheckReport r = check_hand(h);
    EXPECT_TRUE(r.ok()) << e.name << ": " << (r.problems.empty() ? "" : r.problems[0]);
  }
  EXPECT_EQ(find_hand("barrett"), bundled("barrett"));
  EXPECT_THROW(find_hand("no_such_hand"), Error);
}

TEST(Hands, HumanEigengraspsAreOrthonormal) {
  const HandModel h = load_hand(bundled("human"));
  const Eigen::MatrixXd G = h.eg_vectors * h.eg_vectors.transpose();
  EXPECT_TRUE(G.isApprox(Eigen::MatrixXd::Identity(6, 6), 1e-5)) << G;
}

/// Copies a bundled hand into a temp folder with one textual substitution in one file.
std::string broken_copy(const std::string& tag, const std::string& file, const std::string& from,
                        const std::string& to) {
  const std::string dir = test::temp_dir("hand_" + tag);
  for (const char* f : {"barrett.yaml", "barrett.urdf"}) {
    std::ifstream in(std::string(GRASPGA_SOURCE_DIR) + "/data/hands/" + f);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    if (file == f) {
      const auto pos = text.find(from);
      EXPECT_NE(pos, std::string::npos) << from;
      text.replace(pos, from.size(), to);
    }
    std::ofstream(dir + "/" + f) << text;
  }
  // The link meshes the URDF names, relative to it.
  std::filesystem::copy(std::string(GRASPGA_SOURCE_DIR) + "/data/hands/barrett", dir + "/barrett",
                        std::filesystem::copy_options::recursive | std::filesystem::copy_options::overwrite_existing);
  return dir + "/barrett.yaml";
}

void expect_load_error(const std::string& path, const std::string& needle) {
  try {
    load_hand(path);
    ADD_FAILURE() << "loaded " << path;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Hands, AJointCycleIsRefusedNotFollowedForever) {
  // The base link made the child of a finger joint: the joints no longer form a tree. The
  // loader used to follow such a cycle for ever, growing about 45 MB/s.
  expect_load_error(broken_copy("cycle", "barrett.urdf", "<child link=\"f2_distal\"/>", "<child link=\"palm\"/>"),
                    "barrett.urdf");
}

TEST(Hands, NonFiniteNumbersAndZeroVectorsAreRefused) {
  // Each used to load (and pass `hands --check`), then fail planning with a misleading exit 8.
  expect_load_error(broken_copy("nan_limit", "barrett.yaml", "limits: [0, 3.14159265359]", "limits: [0, .nan]"),
                    "dof 'spread': a limit is not a finite number");
  expect_load_error(
      broken_copy("inf_ratio", "barrett.yaml", "{joint: f1_spread, ratio: 1,", "{joint: f1_spread, ratio: .inf,"),
      "the ratio or offset of joint 'f1_spread'");
  expect_load_error(broken_copy("zero_approach", "barrett.yaml", "direction: [0, 0, 1]", "direction: [0, 0, 0]"),
                    "approach.direction must be a non-zero vector");
  expect_load_error(broken_copy("nan_contact", "barrett.yaml", "{link: palm, position: [-0.02, -0.01036, 0]",
                                "{link: palm, position: [-0.02, .nan, 0]"),
                    "contact position: not finite");
  // (A NaN in the URDF never reaches the hand: liburdfdom drops the element, and --check then
  // reports the link without its collision shape.)
}

TEST(Hands, MalformedHandFilesNameTheProblem) {
  expect_load_error(broken_copy("joint", "barrett.yaml", "{joint: f1_spread,", "{joint: f1_sprad,"), "f1_sprad");
  expect_load_error(broken_copy("contact", "barrett.yaml", "{link: f3_distal,", "{link: f3_tip,"), "f3_tip");
  expect_load_error(broken_copy("link", "barrett.urdf", "<child link=\"f2_distal\"/>", "<child link=\"f2_nail\"/>"),
                    "barrett.urdf");
  expect_load_error(broken_copy("base", "barrett.yaml", "base_link: palm", "base_link: wrist"), "wrist");
  expect_load_error(broken_copy("origin", "barrett.yaml", "origin: [1.13, 0.79, 0.79, 0.79]", "origin: [1.13, 0.79]"),
                    "expected 4 values");
  expect_load_error(std::string(GRASPGA_SOURCE_DIR) + "/data/hands/missing.yaml", "not found");
}

TEST(Hands, CheckFindsAContactOffTheSurface) {
  HandModel h = load_hand(bundled("barrett"));
  h.contacts[0].p_L.z() += 0.02;  // 2 cm above the palm face
  const HandCheckReport r = check_hand(h);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.problems[0].find("contact 0"), std::string::npos) << r.problems[0];
}

TEST(Kinematics, BarrettFingertipsMatchHandComputedPoses) {
  const HandModel h = load_hand(bundled("barrett"));
  HandState s = make_state(h);
  const double d1 = 0.6, spread = 60 * M_PI / 180;
  Eigen::VectorXd dofs(4);
  dofs << spread, d1, 0.0, 0.0;
  forward_kinematics(h, Eigen::Isometry3d::Identity(), dofs, s);
  const double D = M_PI / 180;
  // The simulator's kinematics (reference-facts section 3): the proximal angle d + 5 deg is
  // measured from the palm plane (flat, pointing outward from the palm centre, at d = 0;
  // closing lifts the finger towards +z), the distal d / 3 + 40 deg further.
  // Thumb F3 (d = 0): outward is -y.
  const Eigen::Vector3d f3_base(0, -0.05, -0.001);
  const Eigen::Vector3d f3_tip = f3_base + 0.07 * Eigen::Vector3d(0, -std::cos(5 * D), std::sin(5 * D)) +
                                 0.055 * Eigen::Vector3d(0, -std::cos(45 * D), std::sin(45 * D));
  const Eigen::Vector3d got = s.X_OL[h.link_index("f3_distal")] * Eigen::Vector3d(0, 0, 0.055);
  EXPECT_LT((got - f3_tip).norm(), 1e-6) << got.transpose() << " vs " << f3_tip.transpose();
  // F1: the spread turns its 50 mm arm by the full spread away from F2 (ratio 1); then the
  // flexion d1 (+5 deg) and the distal at d1 / 3 + 40 deg more.
  const double a = spread, q1 = d1 + 5 * D, q2 = q1 + d1 / 3 + 40 * D;
  const Eigen::Vector3d f1_joint(0.025 + 0.05 * std::sin(a), 0.05 * std::cos(a), -0.001);
  const Eigen::Vector3d outward(std::sin(a), std::cos(a), 0);  // along the arm
  const Eigen::Vector3d f1_tip = f1_joint + 0.07 * (std::cos(q1) * outward + std::sin(q1) * Eigen::Vector3d::UnitZ()) +
                                 0.055 * (std::cos(q2) * outward + std::sin(q2) * Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d got1 = s.X_OL[h.link_index("f1_distal")] * Eigen::Vector3d(0, 0, 0.055);
  EXPECT_LT((got1 - f1_tip).norm(), 1e-6) << got1.transpose() << " vs " << f1_tip.transpose();
  // At 180 deg of spread F1 stands beside the thumb, on the same side of the palm.
  dofs << M_PI, 0.0, 0.0, 0.0;
  forward_kinematics(h, Eigen::Isometry3d::Identity(), dofs, s);
  const Eigen::Vector3d f1_at_180 = s.X_OL[h.link_index("f1_proximal")].translation();
  EXPECT_LT((f1_at_180 - Eigen::Vector3d(0.025, -0.05, -0.001)).norm(), 1e-9) << f1_at_180.transpose();
  dofs << spread, d1, 0.0, 0.0;
  // A base pose moves everything rigidly.
  Eigen::Isometry3d X =
      Eigen::Translation3d(0.1, -0.2, 0.3) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  HandState s2 = make_state(h);
  forward_kinematics(h, X, dofs, s2);
  EXPECT_LT((s2.X_OL[h.link_index("f1_distal")] * Eigen::Vector3d(0, 0, 0.055) - X * f1_tip).norm(), 1e-6);
}

TEST(Kinematics, SubtreeUpdateEqualsTheFullPassToTheBit) {
  // What the closing relies on: after changing one DOF's joints, recomputing only their
  // subtree gives exactly the poses and contacts of a full pass.
  for (const char* name : {"barrett", "human", "parallel"}) {
    const HandModel h = load_hand(bundled(name));
    const Eigen::Isometry3d X_OB =
        Eigen::Translation3d(0.1, -0.2, 0.3) * Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
    Eigen::VectorXd joints = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(h.joints.size()));
    HandState partial = make_state(h), full = make_state(h);
    forward_kinematics_joints(h, X_OB, joints, partial);
    std::size_t moved = 0;
    for (std::size_t d = 0; d < h.dofs.size(); ++d) {
      std::vector<int> changed;
      for (const auto& k : h.dofs[d].couplings) {
        const Joint& j = h.joints[static_cast<std::size_t>(k.joint)];
        joints[k.joint] = j.lower + (0.3 + 0.1 * static_cast<double>(d)) * (j.upper - j.lower);
        changed.push_back(k.joint);
      }
      const KinematicSubtree sub = kinematic_subtree(h, changed);
      moved += sub.joints.size();
      forward_kinematics_subtree(h, sub, joints, partial);
      forward_kinematics_joints(h, X_OB, joints, full);
      for (std::size_t l = 0; l < h.links.size(); ++l)
        EXPECT_TRUE(partial.X_OL[l].matrix() == full.X_OL[l].matrix()) << name << " dof " << d << " link " << l;
      for (std::size_t c = 0; c < h.contacts.size(); ++c) {
        EXPECT_TRUE(partial.contact_p_O[c] == full.contact_p_O[c]) << name << " contact " << c;
        EXPECT_TRUE(partial.contact_n_O[c] == full.contact_n_O[c]) << name << " contact " << c;
      }
      EXPECT_TRUE(partial.joints == full.joints) << name;
    }
    if (h.dofs.size() > 1) {
      EXPECT_LT(moved, h.dofs.size() * h.joints.size()) << name << ": a subtree is not the whole hand";
    }
  }
}

TEST(Kinematics, EigengraspRoundTripAndClamping) {
  for (const char* name : {"barrett", "human"}) {
    const HandModel h = load_hand(bundled(name));
    Eigen::VectorXd a = Eigen::VectorXd::Constant(h.eigengrasp_count(), 0.1);
    Eigen::VectorXd dofs;
    eigengrasps_to_dofs(h, a, dofs);
    const Eigen::VectorXd back = dofs_to_eigengrasps(h, dofs);
    EXPECT_LT((back - a).norm(), 1e-9) << name;
  }
  const HandModel h = load_hand(bundled("barrett"));
  Eigen::VectorXd dofs;
  eigengrasps_to_dofs(h, Eigen::Vector2d(4, 4), dofs);
  EXPECT_NEAR(dofs[0], M_PI, 1e-9);              // spread saturates at 180 deg
  EXPECT_NEAR(dofs[1], 144 * M_PI / 180, 1e-9);  // flexion at 144 deg
  eigengrasps_to_dofs(h, Eigen::Vector2d(-4, -4), dofs);
  EXPECT_DOUBLE_EQ(dofs[0], 0);
  EXPECT_DOUBLE_EQ(dofs[3], 0);
  Eigen::VectorXd joints(static_cast<Eigen::Index>(h.joints.size()));
  dofs_to_joints(h, dofs, joints);
  EXPECT_NEAR(joints[h.joint_index("f1_distal_joint")], 40 * M_PI / 180, 1e-9);
  EXPECT_THROW(eigengrasps_to_dofs(h, Eigen::Vector3d(0, 0, 0), dofs), std::invalid_argument);
}

}  // namespace
}  // namespace graspga
