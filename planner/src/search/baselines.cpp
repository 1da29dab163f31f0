// The baselines: the paper's random planner and the simulator's simulated annealing.
#include <algorithm>
#include <cmath>
#include <limits>

#include "graspga/planner/search/ga_operators.hpp"
#include "graspga/planner/search/optimizer.hpp"
#include "run_recorder.hpp"

namespace graspga {
namespace {

class RandomPlanner final : public Optimizer {
 public:
  RandomPlanner(int batch, std::size_t list) : batch_(std::max(1, batch)), list_(list) {}
  std::string name() const override { return "random"; }

  OptimizerResult run(Objective& obj, const Termination& stop, std::uint64_t seed,
                      const ProgressCallback& progress) override {
    OptimizerResult result;
    result.planner = name();
    detail::RunRecorder rec(stop, progress, result);
    ga::Rng rng(seed);
    const GeneBounds& b = obj.bounds();
    const std::size_t D = b.size();
    BestList best_list(list_);
    std::vector<double> genes(static_cast<std::size_t>(batch_) * D);
    std::vector<Candidate> c(static_cast<std::size_t>(batch_));
    Candidate best;
    best.fitness = std::numeric_limits<double>::infinity();
    std::int64_t evaluations = 0;
    do {
      const int count = static_cast<int>(std::min<std::int64_t>(batch_, rec.remaining_evaluations()));
      for (int k = 0; k < count; ++k) ga::uniform_genes(b, rng, genes.data() + static_cast<std::size_t>(k) * D);
      obj.evaluate(genes.data(), static_cast<std::size_t>(count), c.data());
      for (int k = 0; k < count; ++k) {
        c[static_cast<std::size_t>(k)].genes.assign(genes.begin() + static_cast<std::ptrdiff_t>(k * D),
                                                    genes.begin() + static_cast<std::ptrdiff_t>((k + 1) * D));
        if (c[static_cast<std::size_t>(k)].fitness < best.fitness) best = c[static_cast<std::size_t>(k)];
        if (c[static_cast<std::size_t>(k)].fitness < best_list.worst())
          best_list.offer(c[static_cast<std::size_t>(k)], obj);
      }
      evaluations += count;
      rec.record(c.data(), static_cast<std::size_t>(count), evaluations, best.fitness);
    } while (!rec.done());
    result.best = best;
    result.best_list = best_list.items();
    return result;
  }

 private:
  int batch_;
  std::size_t list_;
};

class SimulatedAnnealing final : public Optimizer {
 public:
  explicit SimulatedAnnealing(const SaParams& p) : p_(p) {}
  std::string name() const override { return "sa"; }

  OptimizerResult run(Objective& obj, const Termination& stop, std::uint64_t seed,
                      const ProgressCallback& progress) override {
    OptimizerResult result;
    result.planner = name();
    detail::RunRecorder rec(stop, progress, result);
    ga::Rng rng(seed);
    const GeneBounds& b = obj.bounds();
    const std::size_t D = b.size();
    std::vector<double> jump = p_.max_jump;
    if (jump.size() != D) {  // the simulator's defaults (reference facts, section 5)
      jump.assign(D, 0.0);
      for (std::size_t i = 0; i < D; ++i) jump[i] = 0.25 * (b.upper[i] - b.lower[i]);
      if (D >= 6 && b.names.size() == D && b.names[0] == "Tx_mm") {
        jump[0] = jump[1] = jump[2] = 150.0;
        jump[3] = M_PI / 5;
        jump[4] = jump[5] = M_PI / 2;
      }
    }
    BestList best_list(p_.best_list_size, p_.best_list_min_distance);
    Candidate cur;
    cur.genes.resize(D);
    ga::uniform_genes(b, rng, cur.genes.data());
    obj.evaluate(cur.genes.data(), 1, &cur);
    Candidate best = cur, next;
    next.genes.resize(D);
    std::int64_t evaluations = 1, step = 0;
    std::vector<Candidate> batch;
    batch.reserve(static_cast<std::size_t>(p_.batch));
    batch.push_back(cur);
    best_list.offer(cur, obj);
    while (true) {
      if (static_cast<int>(batch.size()) >= p_.batch) {
        rec.record(batch.data(), batch.size(), evaluations, best.fitness);
        batch.clear();
        if (rec.done()) break;
      }
      // The batch holds the evaluations not recorded yet: stop when they use up the budget.
      if (rec.remaining_evaluations() <= static_cast<std::int64_t>(batch.size())) {
        if (!batch.empty()) rec.record(batch.data(), batch.size(), evaluations, best.fitness);
        rec.done();
        break;
      }
      const double k = static_cast<double>(p_.k0 + step++);
      const double T = p_.t0 * std::exp(-p_.c * std::pow(k, 1.0 / p_.d));
      for (std::size_t i = 0; i < D; ++i) {  // Ingber's fast-annealing neighbour
        const double u = ga::uniform01(rng);
        const double e = std::abs(2 * u - 1);
        const double y = (u < 0.5 ? -1.0 : 1.0) * T * (std::pow(1.0 + 1.0 / T, e) - 1.0);
        next.genes[i] = cur.genes[i] + y * jump[i];
      }
      obj.repair(next.genes.data());
      obj.evaluate(next.genes.data(), 1, &next);
      ++evaluations;
      batch.push_back(next);
      // The simulator rejects colliding states; from a colliding start any improvement goes.
      bool accept;
      if (next.collides && !cur.collides)
        accept = false;
      else if (next.fitness <= cur.fitness)
        accept = true;
      else
        accept = ga::uniform01(rng) < std::exp((cur.fitness - next.fitness) * p_.acceptance_scale / T);
      if (accept) cur = next;
      if (cur.fitness < best.fitness) best = cur;
      if (!next.collides && next.fitness < best_list.worst()) best_list.offer(next, obj);
    }
    result.best = best;
    result.best_list = best_list.items();
    return result;
  }

 private:
  SaParams p_;
};

}  // namespace

std::unique_ptr<Optimizer> make_random_planner(int batch, std::size_t list) {
  return std::make_unique<RandomPlanner>(batch, list);
}
std::unique_ptr<Optimizer> make_simulated_annealing(const SaParams& params) {
  return std::make_unique<SimulatedAnnealing>(params);
}

}  // namespace graspga
