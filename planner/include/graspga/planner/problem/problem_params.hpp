#pragma once
/// @file
/// What a planning problem (GraspProblem) is built with: its search space, what Q measures
/// to, the clearance and the friction. Fields named by visit() (graspga/core/params.hpp).
#include <string>
#include <utility>
#include <vector>

#include "graspga/core/params.hpp"
#include "graspga/planner/problem/potential_quality.hpp"

namespace graspga {

enum class SpaceKind {
  kPaper,  ///< SearchSpace::paper (Table I ranges)
  kAuto,   ///< SearchSpace::scaled_to_object
};
template <>
const std::vector<std::pair<std::string, SpaceKind>>& enum_names<SpaceKind>();

/// What Q's nearest points are taken from.
enum class QTarget {
  kSurface,  ///< the object's mesh surface (the simulator's energy); its points when it has no mesh
  kPoints,   ///< the object's points (cloud-to-hand distances)
};

/// What GraspProblem is built with (PlannerParams::problem).
struct ProblemParams {
  SpaceKind space = SpaceKind::kAuto;
  QTarget q_to = QTarget::kSurface;
  /// Distance the hand keeps from the object model and the table while searching and
  /// closing. It absorbs the distance grid's error (about 1 mm, kGridClearanceM) and some of
  /// the model's.
  double clearance_m = 0.003;
  /// Coulomb coefficient between the hand and the object: of the search's potential wrench
  /// space (objective closure) and of the closed grasp's wrench space alike.
  double friction = kDefaultFriction;
  bool operator==(const ProblemParams& o) const {
    return space == o.space && q_to == o.q_to && clearance_m == o.clearance_m && friction == o.friction;
  }
};

template <>
const std::vector<std::pair<std::string, QTarget>>& enum_names<QTarget>();

template <class V>
void visit(V& v, ProblemParams& p) {
  v.choice("space", p.space, "search space: paper (Table I ranges, mm) or auto (scaled to the object)");
  v.choice("q-to", p.q_to,
           "Q's nearest points: surface (the object's mesh, as the simulator measures) or points (the object's "
           "cloud)");
  v.length("clearance", p.clearance_m,
           "distance the hand keeps from the object model and the table while searching "
           "and closing, mm (absorbs the distance grid's error)",
           0.0, 0.05);
  v.value("friction", p.friction,
          "friction coefficient between hand and object: of the search's potential wrench "
          "space and of the closed grasp's",
          0.0, 10.0);
}

}  // namespace graspga
