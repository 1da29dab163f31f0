#include "graspga/planner/plan/params.hpp"

#include "graspga/core/parallel.hpp"
#include "graspga/planner/problem/evaluator.hpp"

#include <algorithm>
#include <cmath>

namespace graspga {

template <>
const std::vector<std::pair<std::string, OptimizerKind>>& enum_names<OptimizerKind>() {
  static const std::vector<std::pair<std::string, OptimizerKind>> names{
      {"ga", OptimizerKind::kGa}, {"random", OptimizerKind::kRandom}, {"sa", OptimizerKind::kSa}};
  return names;
}
template <>
const std::vector<std::pair<std::string, ObjectiveKind>>& enum_names<ObjectiveKind>() {
  static const std::vector<std::pair<std::string, ObjectiveKind>> names{
      {"q", ObjectiveKind::kQ}, {"opposition", ObjectiveKind::kOpposition}, {"closure", ObjectiveKind::kClosure}};
  return names;
}
template <>
const std::vector<std::pair<std::string, RankBy>>& enum_names<RankBy>() {
  static const std::vector<std::pair<std::string, RankBy>> names{{"q", RankBy::kQ}, {"epsilon", RankBy::kEpsilon}};
  return names;
}

Termination SearchParams::termination() const {
  Termination t;
  t.max_evaluations = evaluations;
  t.max_generations = generations;
  t.max_seconds = seconds;
  if (!t.max_evaluations && !t.max_generations) t.max_evaluations = kDefaultEvaluations;
  return t;
}

int SearchParams::thread_count() const { return resolve_threads(threads); }

PlannerParams PlannerParams::paper() {
  PlannerParams p;
  p.problem.space = SpaceKind::kPaper;
  p.problem.clearance_m = kGridClearanceM;
  p.search.objective.kind = ObjectiveKind::kQ;
  p.search.restarts = 1;
  p.ranking.by = RankBy::kQ;
  p.execution.standoff_m = 0;
  p.refinement.candidates = 0;
  p.escalation.below = 0;
  return p;
}

void PlannerParams::validate() const {
  check_ranges(*this);
  if (search.ga.population % 2) throw Error(ErrorKind::kUsage, "--population must be even and >= 2");
}

}  // namespace graspga
