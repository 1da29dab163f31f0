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
const std::vector<std::pair<std::string, SpaceKind>>& enum_names<SpaceKind>() {
  static const std::vector<std::pair<std::string, SpaceKind>> names{{"paper", SpaceKind::kPaper},
                                                                    {"auto", SpaceKind::kAuto}};
  return names;
}
template <>
const std::vector<std::pair<std::string, QTarget>>& enum_names<QTarget>() {
  static const std::vector<std::pair<std::string, QTarget>> names{{"surface", QTarget::kSurface},
                                                                  {"points", QTarget::kPoints}};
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

namespace {

/// Checks each field against the range its visit() states.
struct RangeCheck {
  template <class T>
  void value(const char* name, const T& x, const std::string&, T lo, T hi) {
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(x)) throw Error(ErrorKind::kUsage, std::string("--") + name + " must be a finite number");
    }
    if (x < lo || x > hi)
      throw Error(ErrorKind::kUsage, std::string("--") + name + " must be in [" + std::to_string(lo) + ", " +
                                         std::to_string(hi) + "], got " + std::to_string(x));
  }
  void length(const char* name, const double& x, const std::string& help, double lo, double hi) {
    value(name, x, help, lo, hi);
  }
  template <class E>
  void choice(const char*, const E&, const std::string&) {}
  template <class S>
  void group(const char*, S& s) {
    visit(*this, s);
  }
};

}  // namespace

void PlannerParams::validate() const {
  RangeCheck check;
  PlannerParams fields = *this;  // visit() walks mutable fields; the check only reads them
  visit(check, fields);
  if (search.ga.population % 2) throw Error(ErrorKind::kUsage, "--population must be even and >= 2");
}

}  // namespace graspga
