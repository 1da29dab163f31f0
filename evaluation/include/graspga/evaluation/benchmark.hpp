#pragma once
/// @file
/// The ground-truth benchmark behind `graspga evaluate`: generated tabletop scenes (objects ×
/// yaw poses × camera views), each planned from its partial view through the real pipeline
/// (segmentation, object model, planner) with every configuration compared, and the top
/// grasp judged on the true mesh (ground_truth.hpp). One row per scene and configuration;
/// tallies per (hand, configuration) and per object.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "graspga/evaluation/scenegen.hpp"
#include "graspga/perception/multiview.hpp"
#include "graspga/planner/plan/params.hpp"
#include "graspga/reconstruction/object_model.hpp"

namespace graspga {

/// A configuration compared: a name and the planner params it plans with.
struct BenchmarkConfig {
  std::string name;
  PlannerParams params;
};
/// "paper": the paper's planner as a whole (PlannerParams::paper(), with the budget, seed,
/// threads and friction of `common`); "OBJECTIVE:RANKING" (objective q|opposition|closure,
/// ranking q|epsilon): `common` with that objective and ranking. @throws Error(kUsage).
BenchmarkConfig parse_benchmark_config(const std::string& spec, const PlannerParams& common);

struct BenchmarkParams {
  std::vector<std::string> hands{"barrett"};
  std::vector<std::string> objects = scenegen::benchmark_object_names();
  std::string ycb_dir;  ///< the YCB meshes (mustard_bottle/, gelatin_box/)
  int poses = 2;        ///< object yaws per object
  int views = 2;        ///< camera views per pose
  /// Views fused into each scene's model (1: a single view); >1: that many cameras around the
  /// table (scenegen::multi_view_poses, with its pose noise), refined and fused (fuse_views).
  int views_per_scene = 1;
  scenegen::MultiViewParams multi_view;
  FusionParams fusion;  ///< how the views are registered and fused
  /// Scenes and planner: the scene of (pose, view) is seeded from seed + pose and view.
  std::uint64_t seed = 1;
  MeshMethod mesh = ReconstructionParams{}.mesh;
  bool oracle = false;          ///< plan on the true mesh instead of the perceived model
  bool all_candidates = false;  ///< judge every ranked candidate on the truth, not only the top one
  std::string pictures_dir;     ///< non-empty: a picture per scene and configuration there
  int setup_threads = 0;        ///< workers that build each scene's grids (0: all cores)
};

/// One scene planned with one configuration and judged on the truth (results.csv).
struct BenchmarkRow {
  std::string hand, config, object;
  int pose = 0, view = 0;
  bool planned = false;
  double q_mm = 0, potential_epsilon = -1;
  bool model_force_closure = false;
  double model_epsilon = 0;
  std::size_t model_contacts = 0;
  bool gt_pregrasp_collision_free = false, gt_force_closure = false;
  double gt_epsilon = 0;
  std::size_t gt_contacts = 0;
  double observed_to_truth_p50_mm = 0, model_to_truth_p90_mm = 0;
  double standoff_mm = 0;
  bool standoff_clear = false;
  std::string gt_collision;
  double plan_ms = 0;  ///< segmentation and planning
  int fused_views = 1;
  /// Multi-view: the largest error of a fused view's pose after refinement (against the truth).
  double pose_error_mm = 0, pose_error_deg = 0;
  bool holds() const { return gt_pregrasp_collision_free && gt_force_closure; }
  /// "holds", "no closure", "collides" or "no pregrasp".
  std::string verdict() const;
};
/// With BenchmarkParams::all_candidates: every ranked candidate of a plan (candidates.csv).
struct CandidateRow {
  std::string hand, config, object;
  int pose = 0, view = 0;
  std::size_t rank = 0;
  double q_mm = 0;
  bool model_holds = false, start_clear = false;
  double standoff_mm = 0, approach_z = 0, model_epsilon = 0;
  std::size_t model_contacts = 0, model_contact_links = 0;
  bool gt_pregrasp_collision_free = false, gt_force_closure = false;
  double gt_epsilon = 0;
  std::size_t gt_contacts = 0;
  /// The closed grasp's contacts on the model farther than 1 cm from every observed point
  /// (on inferred surface), and the farthest one's distance.
  std::size_t contacts_on_inferred = 0;
  double farthest_from_observed_mm = 0;
};

std::string csv_header(const BenchmarkRow*);
std::string csv_line(const BenchmarkRow& row);
std::string csv_header(const CandidateRow*);
std::string csv_line(const CandidateRow& row);

/// The tallies of a run, keyed by (hand, configuration name).
struct BenchmarkSummary {
  struct Tally {
    int scenes = 0, planned = 0, success = 0, fc = 0, free = 0;
    std::vector<double> eps, q, ms;
  };
  struct CandidateTally {
    int scenes_reachable = 0, model_holds = 0, model_and_truth_hold = 0;
  };
  using Key = std::pair<std::string, std::string>;
  std::vector<std::string> objects;
  std::map<Key, Tally> tally;
  std::map<Key, std::map<std::string, std::pair<int, int>>> holds_by_object;  ///< object -> (holds, scenes)
  std::map<Key, CandidateTally> candidates;                                   ///< with all_candidates
  /// The tables of summary.md.
  std::string markdown() const;
};

/// Runs the benchmark. `on_row` is called after each scene and configuration (to write it
/// and show progress), `on_candidate` for each candidate with all_candidates.
/// @throws Error for a hand or YCB mesh that cannot be loaded.
BenchmarkSummary run_benchmark(const BenchmarkParams& params, const std::vector<BenchmarkConfig>& configs,
                               const std::function<void(const BenchmarkRow&)>& on_row,
                               const std::function<void(const CandidateRow&)>& on_candidate = {});

}  // namespace graspga
