// The evaluation hot path must not allocate: global operator new is counted around it.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "graspga/planner/problem/evaluator.hpp"
#include "graspga/planner/search/grasp_objective.hpp"
#include "graspga/evaluation/scenegen.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n ? n : 1);
}
// Every form that can free what the two above return goes to free(): the nothrow form is
// what std::stable_sort's temporary buffer uses (ASan reported new-vs-free otherwise).
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace graspga {
namespace {

TEST(HotPath, TheCounterSeesAllocations) {
  const long before = g_allocations.load();
  auto* v = new std::vector<int>(10);
  delete v;
  EXPECT_GE(g_allocations.load() - before, 2);
}

TEST(HotPath, EvaluateDoesNotAllocate) {
  for (const char* name : {"barrett", "human", "parallel"}) {
    const HandModel hand = load_hand(std::string(GRASPGA_SOURCE_DIR) + "/data/hands/" + name + ".yaml");
    const TriangleMesh glass = scenegen::make_sample_object("glass");
    const ObjectGeometry obj = make_object_geometry(sample_surface(glass, 2000, 1), glass);
    const SearchSpace space = SearchSpace::paper(hand);
    const Evaluator ev(hand, obj, space);
    EvalWorkspace ws = ev.make_workspace();
    std::vector<double> genes(space.dimension());
    std::mt19937 rng(5);
    std::vector<std::vector<double>> all;
    for (int k = 0; k < 200; ++k) {
      for (std::size_t i = 0; i < genes.size(); ++i)
        genes[i] = std::uniform_real_distribution<double>(space.bounds().lower[i], space.bounds().upper[i])(rng);
      genes[0] *= 0.2;  // near the object as well as far from it
      genes[1] *= 0.2;
      genes[2] = std::abs(genes[2]) * 0.4;
      all.push_back(genes);
    }
    // And the best candidates of a short search: near the object, collision-free.
    {
      GraspObjective objective(ev, 1);
      Termination stop;
      stop.max_evaluations = 5000;
      const OptimizerResult r = make_optimizer(OptimizerKind::kGa, GaParams{})->run(objective, stop, 3);
      for (const auto& c : r.best_list) all.push_back(c.genes);
    }
    const long before = g_allocations.load();
    double sink = 0;
    for (const auto& g : all) sink += ev.evaluate(g.data(), ws).q_mm;
    // With the extra measures of the opposition and closure objectives too.
    EvalExtras extras;
    extras.imbalance = extras.potential = true;
    int potentials = 0;
    for (const auto& g : all) potentials += ev.evaluate(g.data(), ws, extras).potential_epsilon > -1;
    EXPECT_EQ(g_allocations.load() - before, 0) << name;
    EXPECT_GT(potentials, 0) << name << ": some candidates have near contacts";
    EXPECT_GT(sink, 0);
  }
}

}  // namespace
}  // namespace graspga
