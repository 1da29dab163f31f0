// Segmentation + meshing of one 640x480 frame (issue: at most 300 ms on the 2-core machine).
// Run: build/bin/bench_segmentation --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <map>

#include "graspga/perception/camera.hpp"
#include "graspga/perception/preprocess.hpp"
#include "graspga/perception/segmentation.hpp"
#include "graspga/reconstruction/object_model.hpp"
#include "graspga/evaluation/scenegen.hpp"

namespace {

const graspga::Cloud& frame(const std::string& scene) {
  static std::map<std::string, graspga::Cloud> cache;
  auto it = cache.find(scene);
  if (it != cache.end()) return it->second;
  std::vector<std::string> names =
      scene == "mixed" ? graspga::scenegen::sample_object_names() : std::vector<std::string>{scene};
  auto spec = graspga::scenegen::make_tabletop_scene(names, {}, 7);
  auto r = graspga::scenegen::render(spec);
  return cache[scene] = graspga::depth_to_cloud(r.depth, spec.K, nullptr);
}

void run(benchmark::State& state, const std::string& scene) {
  const graspga::Cloud& cloud = frame(scene);
  graspga::SegmentationParams params;
  graspga::ReconstructionParams recon;
  graspga::StageTimes sum;
  double recon_ms = 0;
  for (auto _ : state) {
    auto s = graspga::segment_scene(cloud, params);
    auto t0 = std::chrono::steady_clock::now();
    for (const auto& o : s.objects) benchmark::DoNotOptimize(graspga::build_object_model(o, s.plane, recon));
    recon_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    sum.preprocess_ms += s.times.preprocess_ms;
    sum.plane_ms += s.times.plane_ms;
    sum.cluster_ms += s.times.cluster_ms;
    sum.normals_ms += s.times.normals_ms;
    sum.labels_ms += s.times.labels_ms;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["preprocess_ms"] = sum.preprocess_ms / n;
  state.counters["plane_ms"] = sum.plane_ms / n;
  state.counters["clusters_ms"] = sum.cluster_ms / n;
  state.counters["normals_ms"] = sum.normals_ms / n;
  state.counters["labels_ms"] = sum.labels_ms / n;
  state.counters["mesh_ms"] = recon_ms / n;
}

}  // namespace

BENCHMARK_CAPTURE(run, glass_640x480, std::string("glass"))->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(run, mixed4_640x480, std::string("mixed"))->Unit(benchmark::kMillisecond)->MinTime(2.0);

static void preprocess_only(benchmark::State& state) {
  const graspga::Cloud& cloud = frame("glass");
  graspga::PreprocessParams p;
  p.sor_mean_k = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(graspga::preprocess(cloud, p));
}
BENCHMARK(preprocess_only)->Arg(0)->Arg(16)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
