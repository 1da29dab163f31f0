#pragma once
/// @file
/// The object model the planner grasps: points and normals (observed and inferred), a
/// closed collision mesh, and the object frame O. Built from one segmented object and its
/// support plane. Inputs and outputs in the camera optical frame C, metres.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "graspga/perception/free_space.hpp"
#include "graspga/perception/perceive.hpp"
#include "graspga/perception/segmentation.hpp"
#include "graspga/core/mesh.hpp"
#include "graspga/core/params.hpp"

namespace graspga {

enum class CompletionMethod {
  kNone,    ///< observed points only
  kMirror,  ///< 180-degree turn about a vertical axis placed behind the visible surface
};

enum class MeshMethod {
  kConvexHull,  ///< qhull over observed + inferred points: closed, convex (the default)
  kPoisson,     ///< PCL Poisson surface reconstruction: closed, follows concavities, slower
  kGreedy,      ///< PCL greedy projection triangulation: open, follows the points closely
  /// The solid between the table and the top of the points over a star-shaped footprint:
  /// closed, follows concavities seen from above (a dish, a bottle's shoulder and neck),
  /// fills undercuts and holes (a rim's underside, a handle's eye). No PCL.
  kHeightField,
};

struct ReconstructionParams {
  CompletionMethod completion = CompletionMethod::kMirror;
  MeshMethod mesh = MeshMethod::kConvexHull;
  /// Mirror axis search: the axis moves from the foot of the visible centroid away from the
  /// camera in steps of `mirror_step_m`, up to `mirror_max_shift_m`; the first position whose
  /// mirrored points hide less than `mirror_max_violation` of themselves in front of the
  /// observed surface (by more than `mirror_visibility_tol_m`) is taken.
  double mirror_step_m = 0.002;
  double mirror_max_shift_m = 0.12;
  double mirror_visibility_tol_m = 0.003;
  double mirror_max_violation = 0.03;
  /// Then up to `mirror_refine_m` further back, the first position hiding at most
  /// `mirror_strict_violation` is taken instead, if there is one.
  double mirror_strict_violation = 0.015;
  double mirror_refine_m = 0.01;
  /// Round objects first: when circles fitted to the visible arcs (1 cm height bands) agree,
  /// the axis goes through their centre (if the mirrored points pass the 3% test there);
  /// otherwise the search above.
  bool mirror_round_fit = true;
  /// Free-space carving: an inferred point that the sensor saw through by more than this
  /// (a surface measured this far behind it along its ray) is removed (FreeSpace).
  double carve_tolerance_m = 0.01;
  /// When the line of sight to the object is within this of the vertical (a camera looking
  /// down on it), the mirror completion reflects the points below instead of turning them
  /// about a vertical axis: the hidden side is the underside.
  double mirror_top_down_deg = 30.0;
  /// Inferred points closer than this to an observed point are dropped as redundant.
  double inferred_min_spacing_m = 0.004;
  /// Poisson octree depth.
  int poisson_depth = 7;
  /// Height-field mesh: angular sectors of the footprint and rings per sector.
  int height_field_sectors = 90;
  int height_field_rings = 16;
  /// The top's grid: the highest point per cell of this size.
  double height_field_cell_m = 0.004;
  /// Its underside follows the points' convex hull, except where that is lower than this
  /// above the table: there the solid goes down to the table (no points are seen so low:
  /// ClusterParams::min_height_m is 6 mm).
  double height_field_ground_band_m = 0.01;
};

struct ObjectModel {
  std::vector<Eigen::Vector3f> points_C;
  std::vector<Eigen::Vector3f> normals_C;  ///< unit, outward
  std::vector<std::uint8_t> observed;      ///< 1 seen by the sensor, 0 inferred by completion
  TriangleMesh mesh_C;                     ///< collision mesh, camera frame
  /// Object frame in the camera frame: origin at the base centre (on the table, centre of
  /// the footprint box), z along the table normal (up), x along the footprint's major axis
  /// pointing away from the camera, y = z x x.
  Eigen::Isometry3f X_CO = Eigen::Isometry3f::Identity();
  Eigen::Vector3f extent_O{0, 0, 0};  ///< box size along O's axes, metres
  float radius_m = 0;                 ///< largest distance from the points' centroid to a point
  /// False for an object seen alone (no support plane): O is then the input frame's axes with
  /// its origin at the bottom centre of the points' box, and there is no table to avoid.
  bool has_table = true;
  Eigen::Vector3f table_normal_C{0, 0, 0};
  float table_d = 0;                    ///< table plane: table_normal_C . p + table_d = 0
  double mirror_shift_m = 0;            ///< where the completion put its axis (0 without completion)
  std::string completion = "none";      ///< what the completion did: a half turn, reflected below, none
  std::size_t carved_count = 0;         ///< inferred points removed: the sensor saw through them
  std::string free_space = "not used";  ///< FreeSpace::why() of the carving
  std::size_t observed_count() const;
  /// Points and normals expressed in O.
  std::vector<Eigen::Vector3f> points_O() const;
};

/// Builds the model. With `free_space` (what the input's view saw empty), inferred points
/// that contradict the observation are carved away before meshing: a completion never puts
/// material where the camera saw through.
/// @throws Error(kNoObject) when the segment has fewer than 4 points or the mesh cannot be
/// built (all points on a line or a plane).
ObjectModel build_object_model(const ObjectSegment& segment, const Plane& plane, const ReconstructionParams& params,
                               const FreeSpace* free_space = nullptr);

/// The model of an object seen alone (an object-only cloud: no table under it). Observed
/// points only (no completion: the unseen side is unknown), normals pointing away from the
/// points' centroid, O = the input frame's axes with its origin at the bottom centre of the
/// points' box, no table. @throws Error(kNoObject) as build_object_model().
ObjectModel build_object_alone(const std::vector<Eigen::Vector3f>& points_C, const ReconstructionParams& params);

/// The model of a given mesh (a CAD or scanned model, in its own frame, metres): the mesh
/// itself for collision, about `samples` area-weighted surface points with their face
/// normals for Q (every point counts as observed), O = the mesh frame's axes with its origin
/// at the bottom centre of its box, no table. @throws Error(kBadInput) for an empty or
/// degenerate mesh.
ObjectModel build_mesh_model(const TriangleMesh& mesh_C, std::size_t samples = 6000, std::uint64_t seed = 1);

/// The model of object `id` of what perceive() returned, by its kind: a mesh input as given
/// (build_mesh_model), an object alone (build_object_alone), or an object on a table
/// (build_object_model, carved by the input's free space).
ObjectModel build_target_model(const Perceived& perceived, int id, const ReconstructionParams& params);

/// For each point given in O (a grasp's contacts): the distance to the nearest observed
/// model point, metres (infinity when nothing was observed). A contact farther than about
/// the point spacing from every observed point lies on inferred surface.
std::vector<double> distance_to_observed_O(const ObjectModel& model, const std::vector<Eigen::Vector3d>& p_O);
/// A contact farther than this from every observed point lies on inferred surface, metres.
inline constexpr double kObservedWithinM = 0.01;
/// How many of the points given in O (a grasp's contacts) lie on observed and on inferred
/// surface (kObservedWithinM), and the farthest one's distance to the observed points
/// (0 when none is given): what grasps.json and evaluate's candidates.csv report.
struct ObservedSupport {
  int on_observed = 0, on_inferred = 0;
  double farthest_m = 0;
};
ObservedSupport observed_support(const ObjectModel& model, const std::vector<Eigen::Vector3d>& p_O);

/// Parses "hull", "heightfield", "poisson", "greedy" / "mirror", "none". @throws Error(kUsage).
template <>
const std::vector<std::pair<std::string, MeshMethod>>& enum_names<MeshMethod>();
template <>
const std::vector<std::pair<std::string, CompletionMethod>>& enum_names<CompletionMethod>();
/// By name (enum_names()). @throws Error(kUsage).
MeshMethod parse_mesh_method(const std::string& s);
CompletionMethod parse_completion_method(const std::string& s);
const char* to_string(MeshMethod m);
const char* to_string(CompletionMethod m);

/// The model's mesh (C) with each vertex coloured by the origin of the model points in its
/// 1 cm cell: `inferred` where the cell holds inferred points and no observed one.
TriangleMesh mesh_by_origin_C(const ObjectModel& model, const Rgb8& observed, const Rgb8& inferred);
/// Writes the model: PLY mesh coloured by vertex origin (observed grey, inferred orange).
void save_object_ply(const std::string& path, const ObjectModel& model);

}  // namespace graspga
