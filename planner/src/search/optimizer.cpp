#include "graspga/planner/search/optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "graspga/core/error.hpp"
#include "graspga/planner/search/ga_operators.hpp"

namespace graspga {

void Objective::repair(double* g) const {
  const GeneBounds& b = bounds();
  for (std::size_t i = 0; i < b.size(); ++i) g[i] = std::min(std::max(g[i], b.lower[i]), b.upper[i]);
}

double Objective::distance(const double* a, const double* b) const {
  const GeneBounds& bd = bounds();
  double d = 0;
  for (std::size_t i = 0; i < bd.size(); ++i) {
    const double r = bd.upper[i] - bd.lower[i];
    if (r > 0) d = std::max(d, std::abs(a[i] - b[i]) / r);
  }
  return d;
}

const char* to_string(OptimizerStatus s) {
  switch (s) {
    case OptimizerStatus::kEvaluations:
      return "evaluation budget reached";
    case OptimizerStatus::kGenerations:
      return "generation limit reached";
    case OptimizerStatus::kTime:
      return "time limit reached";
    case OptimizerStatus::kConverged:
      return "converged";
  }
  return "?";
}

double BestList::worst() const {
  return items_.size() < capacity_ ? std::numeric_limits<double>::infinity() : items_.back().fitness;
}

bool BestList::offer(const Candidate& c, const Objective& objective) {
  if (c.collides || capacity_ == 0) return false;
  for (auto& it : items_)
    if (objective.distance(it.genes.data(), c.genes.data()) < min_distance_) {
      if (c.fitness >= it.fitness) return false;
      it = c;  // a better version of a kept pregrasp
      std::stable_sort(items_.begin(), items_.end(),
                       [](const Candidate& a, const Candidate& b) { return a.fitness < b.fitness; });
      return true;
    }
  if (c.fitness >= worst()) return false;
  items_.insert(std::upper_bound(items_.begin(), items_.end(), c,
                                 [](const Candidate& a, const Candidate& b) { return a.fitness < b.fitness; }),
                c);
  if (items_.size() > capacity_) items_.pop_back();
  return true;
}

namespace ga {

std::vector<int> permutation(int n, Rng& rng) {
  std::vector<int> p(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) p[static_cast<std::size_t>(i)] = i;
  for (int i = n - 1; i > 0; --i) {
    const int j = static_cast<int>(rng() % static_cast<std::uint64_t>(i + 1));
    std::swap(p[static_cast<std::size_t>(i)], p[static_cast<std::size_t>(j)]);
  }
  return p;
}

std::vector<int> tournament_without_replacement(const std::vector<double>& f, int ts, Rng& rng) {
  const int n = static_cast<int>(f.size());
  std::vector<int> pool;
  pool.reserve(f.size());
  ts = std::max(1, std::min(ts, n));
  while (static_cast<int>(pool.size()) < n) {
    const std::vector<int> p = permutation(n, rng);
    for (int g = 0; g + ts <= n && static_cast<int>(pool.size()) < n; g += ts) {
      int best = p[static_cast<std::size_t>(g)];
      for (int k = 1; k < ts; ++k) {
        const int c = p[static_cast<std::size_t>(g + k)];
        if (f[static_cast<std::size_t>(c)] < f[static_cast<std::size_t>(best)]) best = c;
      }
      pool.push_back(best);
    }
  }
  return pool;
}

void intermediate_recombination(const double* p1, const double* p2, double* c1, double* c2, std::size_t n, double lo,
                                double hi, Rng& rng) {
  for (std::size_t i = 0; i < n; ++i) {
    const double a = uniform(rng, lo, hi), b = uniform(rng, lo, hi);
    const double x = p1[i], y = p2[i];
    c1[i] = a * x + (1 - a) * y;
    c2[i] = b * y + (1 - b) * x;
  }
}

void gaussian_mutation(double* g, const std::vector<double>& sigma, double pm, Rng& rng) {
  for (std::size_t i = 0; i < sigma.size(); ++i)
    if (uniform01(rng) < pm) g[i] += sigma[i] * normal(rng);
}

}  // namespace ga

std::unique_ptr<Optimizer> make_optimizer(OptimizerKind kind, const GaParams& ga, const SaParams& sa) {
  switch (kind) {
    case OptimizerKind::kGa:
      return make_ga(ga);
    case OptimizerKind::kRandom:
      return make_random_planner(ga.population + 2, ga.best_list_size);
    case OptimizerKind::kSa:
      return make_simulated_annealing(sa);
  }
  return make_ga(ga);
}

}  // namespace graspga
