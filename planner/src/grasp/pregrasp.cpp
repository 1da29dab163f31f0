#include "graspga/planner/grasp/pregrasp.hpp"

#include <algorithm>
#include <cmath>

#include "graspga/planner/problem/collision_checker.hpp"

namespace graspga {

PregraspCheck make_pregrasp(const Evaluator& ev, const CollisionChecker& fcl, EvalWorkspace& ws,
                            const std::vector<double>& genes, double max_q_mm, Pregrasp& p) {
  const Evaluation e = ev.evaluate(genes.data(), ws);
  if (e.collides) return PregraspCheck::kCollides;
  if (e.q_mm > max_q_mm) return PregraspCheck::kQTooHigh;
  if (fcl.check(ws.hand).any()) return PregraspCheck::kFcl;
  const HandModel& hand = ev.hand();
  p = Pregrasp{};
  p.genes = genes;
  p.X_OB = ws.hand.X_OL[0];
  p.amplitudes = ws.amplitudes;
  p.dofs = ws.hand.dofs;
  p.joints = ws.hand.joints;
  p.q_mm = e.q_mm;
  p.contact_delta_mm = ws.delta_mm;
  for (std::size_t i = 0; i < hand.contacts.size(); ++i)
    p.contact_distance_mm.push_back(1000.0 * (ws.nearest_O[i] - ws.hand.contact_p_O[i]).norm());
  return PregraspCheck::kOk;
}

PregraspSelection select_pregrasps(const Evaluator& ev, const CollisionChecker& fcl,
                                   const std::vector<Candidate>& candidates, std::size_t top_k, double max_q_mm,
                                   bool sort_by_fitness) {
  PregraspSelection out;
  EvalWorkspace ws = ev.make_workspace();
  std::vector<Candidate> sorted = candidates;
  if (sort_by_fitness)
    std::stable_sort(sorted.begin(), sorted.end(),
                     [](const Candidate& a, const Candidate& b) { return a.fitness < b.fitness; });
  for (const Candidate& c : sorted) {
    if (out.pregrasps.size() >= top_k) break;
    if (c.collides) continue;
    bool seen = false;  // the same candidate offered twice (the best is also in the best list)
    for (const auto& p : out.pregrasps) seen = seen || p.genes == c.genes;
    if (seen) continue;
    ++out.candidates;
    Pregrasp p;
    const PregraspCheck check = make_pregrasp(ev, fcl, ws, c.genes, max_q_mm, p);
    if (check == PregraspCheck::kQTooHigh) ++out.rejected_by_q;
    if (check == PregraspCheck::kFcl) ++out.rejected_by_fcl;
    if (check == PregraspCheck::kOk) out.pregrasps.push_back(std::move(p));
  }
  return out;
}

}  // namespace graspga
