// What a plan found, in words: the status, why nothing was found, and when the best grasp
// is weak, what may help.
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "graspga/planner/hand/kinematics.hpp"
#include "graspga/planner/plan/planner.hpp"

namespace graspga {

namespace {

std::string mm(double m) { return std::to_string(static_cast<int>(1000 * m)); }

/// Why no collision-free pregrasp was found, each reason with what may help.
std::vector<std::string> no_pregrasp_reasons(const GraspProblem& problem, const PlannerParams& params,
                                             const PlanResult& r) {
  std::vector<std::string> reasons;
  const HandModel& hand = problem.hand();
  const Eigen::Vector3d& extent = problem.object().extent_O_m;
  const double aperture = open_aperture_m(hand);
  const double width = std::min(extent.x(), extent.y());
  if (width > aperture)
    reasons.push_back("the object is " + mm(width) + " mm across, the open " + hand.name + " spans only " +
                      mm(aperture) + " mm: try a larger hand");
  if (r.search.best.collides && r.search.best.table_collision)
    reasons.push_back(
        "even the best candidate reaches into the table: check the table plane in segments output (--up), "
        "or try --space auto");
  if (r.search.evaluations < 20000)
    reasons.push_back("the budget (" + std::to_string(r.search.evaluations) +
                      " evaluations) is small: try --evaluations 200000");
  if (r.selection.rejected_by_q > 0)
    reasons.push_back("the collision-free candidates have Q above --max-q " +
                      std::to_string(static_cast<int>(params.selection.max_q_mm)) + " mm (best: " +
                      std::to_string(static_cast<int>(r.search.best.q_mm)) + " mm): the hand never got to the object");
  if (reasons.empty())
    reasons.push_back(
        "every candidate found collides with the object or the table: try another --seed or a larger budget");
  return reasons;
}

/// The other hands on the search path, "a or b".
std::string other_hands(const std::string& name) {
  std::vector<std::string> names;
  for (const auto& path : list_hands()) {
    const std::string n = std::filesystem::path(path).stem().string();
    if (n != name && std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  }
  std::string others;
  for (const auto& n : names) others += (others.empty() ? "" : " or ") + n;
  return others;
}

}  // namespace

void diagnose(const GraspProblem& problem, const PlannerParams& params, PlanResult& r) {
  r.diagnosis.clear();
  r.warnings.clear();
  if (r.grasps.empty()) {
    r.status = PlanStatus::kNoPregrasp;
    r.diagnosis = no_pregrasp_reasons(problem, params, r);
    return;
  }
  if (params.ranking.by != RankBy::kEpsilon) {
    r.status = PlanStatus::kRankedByQ;
    return;
  }
  const bool none_hold =
      std::none_of(r.grasps.begin(), r.grasps.end(), [](const PlannedGrasp& g) { return g.holds(); });
  const double eps = r.grasps.front().quality.epsilon;
  const double below = params.escalation.below;
  const bool weak = !none_hold && below > 0 && eps < below;
  r.status = none_hold ? PlanStatus::kNoneHold : weak ? PlanStatus::kWeak : PlanStatus::kHolds;
  if (!none_hold && !weak) return;
  const double height = problem.object().extent_O_m.z();
  const std::string others = other_hands(problem.hand().name);
  const std::string hint = height < 0.03 ? "; the object is " + mm(height) +
                                               " mm tall, and flat objects are often beyond a hand (fingers "
                                               "must reach under its rim without touching the table): try --hand " +
                                               others
                                         : "; try a larger budget (--evaluations), another --seed, or --hand " + others;
  if (none_hold) {
    r.warnings.push_back("none of the " + std::to_string(r.grasps.size()) +
                         " grasps holds on the model (force closure "
                         "with the closed hand collision-free): they are the nearest found" +
                         hint);
  } else {
    std::ostringstream e;
    e << std::setprecision(2) << eps << " < " << below;
    r.warnings.push_back("the best grasp holds on the model only weakly (epsilon " + e.str() +
                         ", --escalate-below): a "
                         "few millimetres of error in the model can undo it on the real object" +
                         hint);
  }
}

}  // namespace graspga
