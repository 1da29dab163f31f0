#pragma once
/// @file
/// The optimiser side of the planner, OMPL-style: an Objective (what to minimise, with its
/// bounds and gene repair), Termination conditions that combine, one Optimizer interface
/// (the paper's GA, the random planner, simulated annealing), and a result with a status,
/// the best distinct candidates and the convergence history.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "graspga/planner/problem/search_space.hpp"

namespace graspga {

/// One evaluated candidate. `fitness` is what optimisers minimise: Q (mm) for a
/// collision-free pregrasp, Q plus a penalty growing with penetration otherwise.
struct Candidate {
  std::vector<double> genes;
  double fitness = 0;
  double q_mm = 0;
  bool collides = false;
  bool table_collision = false;
  double penetration_mm = 0;
};

/// What an optimiser minimises. Implementations must be deterministic: the same genes give
/// the same result whatever the thread that evaluates them.
class Objective {
 public:
  virtual ~Objective() = default;
  virtual const GeneBounds& bounds() const = 0;
  /// Brings genes back into their ranges (clamp by default).
  virtual void repair(double* genes) const;
  /// Evaluates `count` candidates whose genes are stored contiguously (count x dimension);
  /// fills fitness, q_mm, collides, penetration_mm of `out[0..count)`.
  virtual void evaluate(const double* genes, std::size_t count, Candidate* out) = 0;
  /// Distance between two candidates for "distinct" lists (>= 0; default: the largest gene
  /// difference relative to its range).
  virtual double distance(const double* a, const double* b) const;
  std::size_t dimension() const { return bounds().size(); }
};

/// Stop when any set condition is met (0 = not set). At least one must be set.
struct Termination {
  std::int64_t max_evaluations = 0;
  std::int64_t max_generations = 0;  ///< a "generation" is one population (GA) or n + 2 evaluations
  double max_seconds = 0;
  /// Converged: the best fitness improved by less than `stall_tolerance` over this many
  /// generations.
  std::int64_t stall_generations = 0;
  double stall_tolerance = 1e-9;
  bool any_set() const {
    return max_evaluations > 0 || max_generations > 0 || max_seconds > 0 || stall_generations > 0;
  }
};

enum class OptimizerStatus { kEvaluations, kGenerations, kTime, kConverged };
const char* to_string(OptimizerStatus s);

/// One row per generation.
struct HistoryRow {
  std::int64_t generation = 0;
  std::int64_t evaluations = 0;  ///< evaluations so far
  double generation_best = 0;    ///< best fitness among this generation's new candidates
  double best_so_far = 0;        ///< best fitness found up to this generation
  double online = 0;             ///< the paper's on-line performance: mean of generation_best so far
  double offline = 0;            ///< off-line performance: mean of best_so_far so far
  double generation_mean = 0;    ///< mean fitness of this generation's new candidates
};

/// The best distinct collision-free candidates (at most `capacity`, best first). A candidate
/// closer than `min_distance` (Objective::distance) to a kept one replaces it only if better.
class BestList {
 public:
  BestList(std::size_t capacity = 20, double min_distance = 0.2) : capacity_(capacity), min_distance_(min_distance) {}
  /// Returns true if `c` was kept. Colliding candidates are never kept.
  bool offer(const Candidate& c, const Objective& objective);
  const std::vector<Candidate>& items() const { return items_; }
  double worst() const;  ///< +inf while not full

 private:
  std::size_t capacity_;
  double min_distance_;
  std::vector<Candidate> items_;
};

struct OptimizerResult {
  OptimizerStatus status = OptimizerStatus::kEvaluations;
  std::string planner;
  Candidate best;                    ///< best candidate seen (may collide if nothing else was found)
  std::vector<Candidate> best_list;  ///< distinct collision-free candidates, best first
  std::vector<HistoryRow> history;
  std::int64_t evaluations = 0;
  std::int64_t generations = 0;
  double seconds = 0;
};

/// Called once per generation (for progress bars); may be empty.
using ProgressCallback = std::function<void(const HistoryRow&)>;

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  virtual std::string name() const = 0;
  /// @throws std::invalid_argument if no termination condition is set.
  virtual OptimizerResult run(Objective& objective, const Termination& stop, std::uint64_t seed,
                              const ProgressCallback& progress = {}) = 0;
};

/// The paper's GA (section III, Algorithm 1, Table II).
struct GaParams {
  int population = 100;  ///< n: the population holds n + 2 (two elitists); n must be even
  double p_crossover = 0.8;
  double p_mutation = 0.1;
  int tournament_size = 2;                                      ///< Ts, tournament selection without replacement
  double recombination_low = -0.25, recombination_high = 1.25;  ///< a_i, b_i ~ U[low, high]
  double mutation_sigma_fraction = 0.2;                         ///< sigma_i = range_i / 5
  std::size_t best_list_size = 20;
  double best_list_min_distance = 0.2;
};
std::unique_ptr<Optimizer> make_ga(const GaParams& params = {});

/// The paper's random planner: uniform samples, in batches of `batch` (one "generation").
std::unique_ptr<Optimizer> make_random_planner(int batch = 102, std::size_t best_list_size = 20);

/// Simulated annealing with the simulator's schedule (reference facts, section 5).
struct SaParams {
  /// The temperature of step k (counted from k0): T = t0 exp(-c (k0 + k)^(1/d)), Ingber's
  /// fast-annealing schedule with the simulator's constants (dimensionless).
  double t0 = 1e6, c = 7, d = 8;
  std::int64_t k0 = 30000;
  /// A worse state is accepted with probability exp(-(its fitness - the current's) x
  /// acceptance_scale / T), fitness in mm.
  double acceptance_scale = 1e-6;
  /// Largest move per gene; empty = the simulator's: 150 mm for positions, pi/5 theta,
  /// pi/2 phi and alpha, a quarter of the range for amplitudes (and range/4 for others).
  std::vector<double> max_jump;
  int batch = 102;  ///< steps per history row
  std::size_t best_list_size = 20;
  double best_list_min_distance = 0.2;
};
std::unique_ptr<Optimizer> make_simulated_annealing(const SaParams& params = {});

enum class OptimizerKind {
  kGa,      ///< the paper's GA
  kRandom,  ///< the paper's random planner, in batches of population + 2
  kSa,      ///< simulated annealing (SaParams)
};
std::unique_ptr<Optimizer> make_optimizer(OptimizerKind kind, const GaParams& ga = {}, const SaParams& sa = {});

}  // namespace graspga
