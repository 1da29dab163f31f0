#pragma once
/// @file
/// The GA's operators as free functions (Table II), so that tests can check each one.
#include <cstdint>
#include <random>
#include <vector>

#include "graspga/core/random.hpp"
#include "graspga/planner/problem/search_space.hpp"

namespace graspga::ga {

// The project's portable random numbers (graspga/core/random.hpp).
using graspga::normal;
using graspga::Rng;
using graspga::uniform;
using graspga::uniform01;
/// A uniform random value for each gene within its range (the GA's initial population, the
/// random planner's samples, the annealer's start).
inline void uniform_genes(const GeneBounds& b, Rng& rng, double* out) {
  for (std::size_t i = 0; i < b.size(); ++i) out[i] = uniform(rng, b.lower[i], b.upper[i]);
}
/// Fisher-Yates shuffle of 0..n-1.
std::vector<int> permutation(int n, Rng& rng);

/// Tournament selection without replacement: `ts` shuffles of the population, each cut into
/// groups of `ts` whose fittest (lowest fitness) enters the mating pool, until the pool holds
/// `fitness.size()` parents. The best individual enters exactly `ts` times (when the size is
/// a multiple of ts).
std::vector<int> tournament_without_replacement(const std::vector<double>& fitness, int ts, Rng& rng);

/// Intermediate recombination (the paper's eq. 4): per gene, a, b ~ U[low, high],
/// child1 = a p1 + (1 - a) p2, child2 = b p2 + (1 - b) p1. Children overwrite c1, c2.
void intermediate_recombination(const double* p1, const double* p2, double* c1, double* c2, std::size_t n, double low,
                                double high, Rng& rng);

/// Gaussian mutation: each gene with probability pm gets N(0, sigma_i) added.
void gaussian_mutation(double* genes, const std::vector<double>& sigma, double pm, Rng& rng);

}  // namespace graspga::ga
