#pragma once
/// @file
/// The grasp planning objective: the Evaluator behind the Optimizer interface, evaluated in
/// parallel with one workspace per thread. Results do not depend on the thread count: each
/// candidate's evaluation is independent and the optimisers draw all random numbers on the
/// calling thread.
#include <memory>

#include "graspga/planner/problem/evaluator.hpp"
#include "graspga/planner/search/optimizer.hpp"

namespace graspga {

/// fitness = Q for a collision-free candidate; Q + offset + per_mm x penetration otherwise,
/// so that any collision-free candidate beats any colliding one and deeper is worse.
struct CollisionPenalty {
  double offset_mm = 1000.0;
  double per_mm = 10.0;
};

/// What the search minimises (before the collision penalty).
enum class ObjectiveKind {
  kQ,           ///< the paper's Q
  kOpposition,  ///< Q + opposition_weight_mm x Evaluation::imbalance: near, facing contacts that oppose
  /// Q - closure_weight_mm x max(0, Evaluation::potential_epsilon): the paper's Q until the
  /// near, facing contacts' potential wrench space contains the origin, then a reward that
  /// grows with its epsilon.
  kClosure,
};
struct ObjectiveParams {
  ObjectiveKind kind = ObjectiveKind::kQ;
  double opposition_weight_mm = 25.0;
  double closure_weight_mm = 200.0;
};

class GraspObjective final : public Objective {
 public:
  /// @param threads evaluation threads (>= 1; the calling thread is one of them).
  GraspObjective(const Evaluator& evaluator, int threads = 1, ObjectiveParams objective = {},
                 CollisionPenalty penalty = {});
  ~GraspObjective() override;

  const GeneBounds& bounds() const override;
  /// Positions and amplitudes are clamped. theta and alpha are reflected at their bounds and
  /// phi wrapped, each with the change of the other angles that leaves the rotation the same
  /// (theta -> -theta with phi + pi; alpha -> -alpha or 2 pi - alpha with the axis reversed):
  /// the chromosome stays in range without a jump of the hand's pose.
  void repair(double* genes) const override;
  void evaluate(const double* genes, std::size_t count, Candidate* out) override;
  /// max(translation difference / object radius, half the rotation angle between them / pi),
  /// the simulator's distance between states (reference facts, section 5).
  double distance(const double* a, const double* b) const override;

  const Evaluator& evaluator() const { return evaluator_; }
  int threads() const;

 private:
  struct Pool;
  const Evaluator& evaluator_;
  CollisionPenalty penalty_;
  std::unique_ptr<Pool> pool_;
};

}  // namespace graspga
