#pragma once
/// @file
/// The pipeline from a source to a plan: perception (one input or several views, from files
/// or from memory), the target's model, the problem, the planner, and grasps.json. The CLI,
/// the Python module, `evaluate` and `batch` all run it.
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "graspga/core/error.hpp"
#include "graspga/pipeline/params.hpp"
#include "graspga/planner/plan/planner.hpp"
#include "graspga/planner/problem/grasp_problem.hpp"
#include "graspga/reconstruction/object_model.hpp"

namespace graspga {

/// Where the scene comes from. Empty: the files of PerceptionParams::inputs (one input, or
/// several views with PerceptionParams::poses or each view's own pose file). Otherwise
/// inputs already in memory (arrays): one, or several views with a pose X_WC each.
struct Source {
  std::vector<LoadedInput> inputs;
  /// With several views: each camera's pose X_WC in a world the views share (metres). For
  /// the files of PerceptionParams::inputs too, instead of pose files.
  std::vector<Eigen::Isometry3d> X_WC;
};

/// The scene perceived: segmented, its target chosen (perceived.target < 0 with
/// target_error when there is none). `params` as finalize()d.
/// @throws Error as perceive() and perceive_views().
Perceived perceive_source(const PerceptionParams& params, Source source = {});

/// A plan from a perceived input to its result, everything owned together (GraspProblem is
/// neither copied nor moved): what `plan` writes its files from, and what Python returns.
struct PlanProducts {
  PerceptionParams perception;  ///< as resolved (finalize() applied)
  PlannerParams params;
  Perceived perceived;
  std::unique_ptr<ObjectModel> model;
  std::unique_ptr<GraspProblem> problem;
  PlanResult result;
  /// grasps.json (docs/formats.md) less `timings_ms`.
  nlohmann::json grasps;
  double reconstruction_ms = 0, problem_setup_ms = 0;
  /// grasps.json's `timings_ms`, with `write_ms` (0 when nothing was written) and `total_ms`.
  nlohmann::json timings(double write_ms, double total_ms) const;
};

/// Models the perceived target, builds the problem and plans: the steps of a plan after
/// perception. `perceived.target` must be an object's id (>= 0).
std::unique_ptr<PlanProducts> plan_perceived(const PerceptionParams& perception, const PlannerParams& params,
                                             HandModel hand, Perceived perceived,
                                             const ProgressCallback& progress = {});

/// The Error(kNoPregrasp) that a plan ends with when no pregrasp was found: the evaluations
/// and the diagnosis on one line.
Error no_pregrasp_error(const PlanResult& result);

/// The files a run reads (its output folder never writes over them): the input, its
/// intrinsics and colour image, and `extra` (the config file, the hand's files).
std::vector<std::string> input_files(const InputSpec& in, std::vector<std::string> extra);
/// Every view's files and the pose files too.
std::vector<std::string> input_files(const PerceptionParams& params, std::vector<std::string> extra);

}  // namespace graspga
