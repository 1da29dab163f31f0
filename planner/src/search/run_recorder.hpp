#pragma once
// Internal: history rows, progress callbacks and termination, shared by the optimisers.
#include <chrono>
#include <stdexcept>

#include "graspga/planner/search/optimizer.hpp"

namespace graspga::detail {

class RunRecorder {
 public:
  RunRecorder(const Termination& stop, const ProgressCallback& progress, OptimizerResult& result)
      : stop_(stop), progress_(progress), result_(result), t0_(std::chrono::steady_clock::now()) {
    if (!stop.any_set())
      throw std::invalid_argument("no termination condition set (evaluations, generations, time or convergence)");
  }

  /// One generation: the fitness values of its new candidates, the best so far.
  void record(const Candidate* fresh, std::size_t count, std::int64_t evaluations, double best_so_far) {
    HistoryRow row;
    row.generation = static_cast<std::int64_t>(result_.history.size());
    row.evaluations = evaluations;
    double best = std::numeric_limits<double>::infinity(), sum = 0;
    for (std::size_t i = 0; i < count; ++i) {
      best = std::min(best, fresh[i].fitness);
      sum += fresh[i].fitness;
    }
    row.generation_best = best;
    row.generation_mean = count ? sum / static_cast<double>(count) : 0;
    row.best_so_far = best_so_far;
    sum_gen_best_ += best;
    sum_best_so_far_ += best_so_far;
    const double n = static_cast<double>(result_.history.size() + 1);
    row.online = sum_gen_best_ / n;
    row.offline = sum_best_so_far_ / n;
    if (best_so_far < stall_best_ - stop_.stall_tolerance) {
      stall_best_ = best_so_far;
      stall_since_ = row.generation;
    }
    result_.history.push_back(row);
    result_.evaluations = evaluations;
    result_.generations = row.generation;
    if (progress_) progress_(row);
  }

  /// True when a condition is met; sets the result's status and time.
  bool done() {
    result_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    if (stop_.max_evaluations > 0 && result_.evaluations >= stop_.max_evaluations)
      return finish(OptimizerStatus::kEvaluations);
    if (stop_.max_generations > 0 && result_.generations >= stop_.max_generations)
      return finish(OptimizerStatus::kGenerations);
    if (stop_.max_seconds > 0 && result_.seconds >= stop_.max_seconds) return finish(OptimizerStatus::kTime);
    if (stop_.stall_generations > 0 && result_.generations - stall_since_ >= stop_.stall_generations)
      return finish(OptimizerStatus::kConverged);
    return false;
  }

  /// Evaluations still allowed (for the last, partial batch).
  std::int64_t remaining_evaluations() const {
    return stop_.max_evaluations > 0 ? stop_.max_evaluations - result_.evaluations
                                     : std::numeric_limits<std::int64_t>::max();
  }

 private:
  bool finish(OptimizerStatus s) {
    result_.status = s;
    return true;
  }
  Termination stop_;
  ProgressCallback progress_;
  OptimizerResult& result_;
  std::chrono::steady_clock::time_point t0_;
  double sum_gen_best_ = 0, sum_best_so_far_ = 0;
  double stall_best_ = std::numeric_limits<double>::infinity();
  std::int64_t stall_since_ = 0;
};

}  // namespace graspga::detail
