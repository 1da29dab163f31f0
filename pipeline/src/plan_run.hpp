#pragma once
// What a plan's outputs are made of, shared by result_json.cpp and outputs.cpp (private).
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "graspga/pipeline/pipeline.hpp"

namespace graspga::detail {

/// Everything a plan's outputs are made of.
struct PlanRun {
  const PerceptionParams& perception;
  const PlannerParams& params;
  const Perceived& perceived;
  const ObjectModel& model;
  const GraspProblem& problem;
  const PlanResult& result;
};

inline nlohmann::json vec3(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

/// A pose: its position, its quaternion (x, y, z, w: the order named in the key) and its
/// 4 x 4 matrix.
nlohmann::json pose_json(const Eigen::Isometry3d& X);

/// grasps.json (docs/formats.md), less its timings.
nlohmann::json grasps_json(const PlanRun& run);

}  // namespace graspga::detail
