// The paper's full GA run: 10,000 generations x 100 individuals (about 1,000,000 evaluations),
// Barrett hand, the glass as the pipeline models it. Target: at most 10 s on the 2-core machine.
// Run: build/bin/bench_ga   (one run per thread count; --benchmark_filter=.../1 for one)
#include <benchmark/benchmark.h>

#include "graspga/perception/camera.hpp"
#include "graspga/perception/segmentation.hpp"
#include "graspga/planner/search/grasp_objective.hpp"
#include "graspga/evaluation/scenegen.hpp"

namespace {
using namespace graspga;

struct Glass {
  HandModel hand = load_hand(std::string(GRASPGA_DATA_DIR) + "/hands/barrett.yaml");
  ObjectGeometry object;
  SearchSpace space = SearchSpace::paper(hand);
  std::unique_ptr<Evaluator> ev;
  Glass() {
    auto spec = scenegen::make_tabletop_scene({"glass"}, {}, 1);
    auto r = scenegen::render(spec);
    const Scene s = segment_scene(depth_to_cloud(r.depth, spec.K), {});
    object = make_object_geometry(build_object_model(s.objects.at(0), s.plane, {}));
    ev = std::make_unique<Evaluator>(hand, object, space);
  }
};

void paper_run(benchmark::State& state) {
  static Glass g;
  const int threads = static_cast<int>(state.range(0));
  const std::int64_t generations = state.range(1);
  double q = 0;
  std::int64_t evaluations = 0;
  for (auto _ : state) {
    GraspObjective obj(*g.ev, threads);
    Termination stop;
    stop.max_generations = generations;
    const OptimizerResult r = make_ga()->run(obj, stop, 1);
    q = r.best.fitness;
    evaluations = r.evaluations;
  }
  state.counters["best_Q_mm"] = q;
  state.counters["evaluations"] = static_cast<double>(evaluations);
  state.counters["evals_per_s"] = benchmark::Counter(
      static_cast<double>(evaluations) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(paper_run)->Args({1, 10000})->Args({2, 10000})->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK_MAIN();
