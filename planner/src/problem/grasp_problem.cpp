#include "graspga/planner/problem/grasp_problem.hpp"

namespace graspga {

namespace {

QualityParams quality_params(const ProblemParams& p) {
  QualityParams q;
  q.collision_clearance_m = p.clearance_m;
  q.potential_friction = p.friction;
  q.to_surface = p.q_to == QTarget::kSurface;
  return q;
}

ObjectGeometryParams geometry_params(const ProblemParams& p, int threads) {
  ObjectGeometryParams g;
  g.surface = p.q_to == QTarget::kSurface;
  g.threads = threads;
  return g;
}

}  // namespace

SearchSpace make_search_space(SpaceKind kind, const HandModel& hand, const Eigen::Vector3d& extent_O_m,
                              bool has_table) {
  return kind == SpaceKind::kAuto ? SearchSpace::scaled_to_object(hand, extent_O_m, has_table)
                                  : SearchSpace::paper(hand);
}

GraspProblem::GraspProblem(HandModel hand, ObjectGeometry object, const ProblemParams& params)
    : params_(params),
      hand_(std::move(hand)),
      object_(std::move(object)),
      space_(make_search_space(params.space, hand_, object_.extent_O_m, object_.has_table)),
      evaluator_(hand_, object_, space_, quality_params(params)),
      fcl_(hand_, object_.mesh_O, object_.has_table) {}

GraspProblem::GraspProblem(HandModel hand, const ObjectModel& model, const ProblemParams& params, int setup_threads)
    : GraspProblem(std::move(hand), make_object_geometry(model, geometry_params(params, setup_threads)), params) {}

}  // namespace graspga
