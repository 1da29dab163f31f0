#pragma once
/// @file
/// Validation of a loaded hand (`graspga hands NAME --check`).
#include <string>
#include <vector>

#include "graspga/planner/hand/hand_model.hpp"

namespace graspga {

struct HandCheckReport {
  std::vector<std::string> problems;  ///< the hand is unusable or wrong as written
  std::vector<std::string> warnings;  ///< worth a look, not fatal
  bool ok() const { return problems.empty(); }
};

/// Checks: every DOF's range maps into its joints' limits; the eigengrasp origin lies within
/// the DOF limits and the eigengrasps are independent; every virtual contact lies on the
/// surface of its link's collision shapes (within 3 mm) with its normal pointing out; no
/// two non-adjacent links collide at the rest posture (each DOF at the value nearest 0);
/// links touching at the eigengrasp origin are reported as warnings.
HandCheckReport check_hand(const HandModel& hand);

/// Signed distance from a point (in the link frame) to the link's shapes; negative inside.
double link_signed_distance(const Link& link, const Eigen::Vector3d& p_L);

}  // namespace graspga
