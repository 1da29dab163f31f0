// The paper's genetic algorithm (section III, Algorithm 1, Table II).
#include <algorithm>
#include <cmath>
#include <limits>

#include "graspga/planner/search/ga_operators.hpp"
#include "graspga/planner/search/optimizer.hpp"
#include "run_recorder.hpp"

namespace graspga {
namespace {

class GeneticAlgorithm final : public Optimizer {
 public:
  explicit GeneticAlgorithm(const GaParams& p) : p_(p) {
    if (p_.population < 2 || p_.population % 2 != 0)
      throw std::invalid_argument("GA population n must be even and >= 2, got " + std::to_string(p_.population));
  }
  std::string name() const override { return "ga"; }

  OptimizerResult run(Objective& obj, const Termination& stop, std::uint64_t seed,
                      const ProgressCallback& progress) override {
    OptimizerResult result;
    result.planner = name();
    detail::RunRecorder rec(stop, progress, result);
    ga::Rng rng(seed);
    const GeneBounds& b = obj.bounds();
    const std::size_t D = b.size();
    const int n = p_.population, N = n + 2;
    std::vector<double> sigma(D);
    for (std::size_t i = 0; i < D; ++i) sigma[i] = p_.mutation_sigma_fraction * (b.upper[i] - b.lower[i]);
    BestList best_list(p_.best_list_size, p_.best_list_min_distance);

    // Initial population: a random number for each gene within its range. An evaluation
    // budget below one population evaluates that many (the search is then a random one) and
    // fills the population with copies of them.
    const int first = stop.max_evaluations > 0 ? static_cast<int>(std::min<std::int64_t>(N, stop.max_evaluations)) : N;
    std::vector<double> genes(static_cast<std::size_t>(N) * D);
    for (int k = 0; k < N; ++k) ga::uniform_genes(b, rng, genes.data() + static_cast<std::size_t>(k) * D);
    std::vector<Candidate> pop(static_cast<std::size_t>(N));
    obj.evaluate(genes.data(), static_cast<std::size_t>(first), pop.data());
    for (int k = 0; k < first; ++k)
      pop[static_cast<std::size_t>(k)].genes.assign(genes.begin() + static_cast<std::ptrdiff_t>(k * D),
                                                    genes.begin() + static_cast<std::ptrdiff_t>((k + 1) * D));
    for (int k = first; k < N; ++k) pop[static_cast<std::size_t>(k)] = pop[static_cast<std::size_t>(k % first)];
    std::int64_t evaluations = first;
    auto [e1, e2] = best_two(pop, 0, pop.size());
    Candidate elite1 = pop[e1], elite2 = pop[e2];
    best_list.offer(elite1, obj);
    best_list.offer(elite2, obj);
    rec.record(pop.data(), static_cast<std::size_t>(first), evaluations, elite1.fitness);

    std::vector<double> fitness(static_cast<std::size_t>(N));
    std::vector<double> child(static_cast<std::size_t>(n) * D);
    std::vector<Candidate> next(static_cast<std::size_t>(N));
    while (!rec.done()) {
      // Mating pool by tournament selection without replacement.
      for (int k = 0; k < N; ++k) fitness[static_cast<std::size_t>(k)] = pop[static_cast<std::size_t>(k)].fitness;
      const std::vector<int> pool = ga::tournament_without_replacement(fitness, p_.tournament_size, rng);
      // Offspring: pairs of parents, crossover with p_c, then mutation of each gene with p_m.
      const int count =
          static_cast<int>(std::min<std::int64_t>(n, std::max<std::int64_t>(2, rec.remaining_evaluations())));
      for (int i = 0; i + 1 < n; i += 2) {
        const double* p1 = pop[static_cast<std::size_t>(pool[static_cast<std::size_t>(i)])].genes.data();
        const double* p2 = pop[static_cast<std::size_t>(pool[static_cast<std::size_t>(i) + 1])].genes.data();
        double* c1 = child.data() + static_cast<std::size_t>(i) * D;
        double* c2 = c1 + D;
        std::copy(p1, p1 + D, c1);
        std::copy(p2, p2 + D, c2);
        if (ga::uniform01(rng) < p_.p_crossover)
          ga::intermediate_recombination(p1, p2, c1, c2, D, p_.recombination_low, p_.recombination_high, rng);
        ga::gaussian_mutation(c1, sigma, p_.p_mutation, rng);
        ga::gaussian_mutation(c2, sigma, p_.p_mutation, rng);
        obj.repair(c1);
        obj.repair(c2);
      }
      obj.evaluate(child.data(), static_cast<std::size_t>(count), next.data());
      for (int k = 0; k < count; ++k)
        next[static_cast<std::size_t>(k)].genes.assign(child.begin() + static_cast<std::ptrdiff_t>(k * D),
                                                       child.begin() + static_cast<std::ptrdiff_t>((k + 1) * D));
      evaluations += count;
      // A budget that ends mid-generation: the unevaluated children keep their parents.
      for (int k = count; k < n; ++k)
        next[static_cast<std::size_t>(k)] = pop[static_cast<std::size_t>(pool[static_cast<std::size_t>(k)])];
      // Elitism: the two best of {current elitists, the offspring's best two} go last.
      const auto [o1, o2] = best_two(next, 0, static_cast<std::size_t>(count));
      Candidate cand[4] = {elite1, elite2, next[o1], next[o2]};
      std::stable_sort(std::begin(cand), std::end(cand),
                       [](const Candidate& a, const Candidate& c) { return a.fitness < c.fitness; });
      elite1 = cand[0];
      elite2 = cand[1];
      next[static_cast<std::size_t>(n)] = elite1;
      next[static_cast<std::size_t>(n) + 1] = elite2;
      if (elite1.fitness < best_list.worst() || elite2.fitness < best_list.worst()) {
        best_list.offer(elite1, obj);
        best_list.offer(elite2, obj);
      }
      rec.record(next.data(), static_cast<std::size_t>(count), evaluations, elite1.fitness);
      std::swap(pop, next);
    }
    result.best = elite1;
    result.best_list = best_list.items();
    return result;
  }

 private:
  static std::pair<std::size_t, std::size_t> best_two(const std::vector<Candidate>& c, std::size_t begin,
                                                      std::size_t end) {
    std::size_t a = begin, b = begin + 1 < end ? begin + 1 : begin;
    if (c[b].fitness < c[a].fitness) std::swap(a, b);
    for (std::size_t k = begin + 2; k < end; ++k) {
      if (c[k].fitness < c[a].fitness) {
        b = a;
        a = k;
      } else if (c[k].fitness < c[b].fitness) {
        b = k;
      }
    }
    return {a, b};
  }
  GaParams p_;
};

}  // namespace

std::unique_ptr<Optimizer> make_ga(const GaParams& params) { return std::make_unique<GeneticAlgorithm>(params); }

}  // namespace graspga
