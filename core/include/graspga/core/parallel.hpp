#pragma once
/// @file
/// Work split over threads, for the stages whose parts are independent (the grasps executed
/// and refined, the distance transform's lines, the surface field's cells, the fusion's
/// candidate poses). The callers' results never depend on the thread count: each part
/// writes only its own output, and what a part computes does not depend on which worker
/// runs it. (The search's evaluation pool, which lives for a whole run, is its own:
/// planner/src/search/grasp_objective.cpp.)
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace graspga {

/// A thread count as the options give it: > 0 as given, 0 (or less) all cores.
inline int resolve_threads(int threads) {
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

/// The number of workers parallel_for(n, threads, ...) uses: at most n, at least 1.
inline std::size_t worker_count(std::size_t n, int threads) {
  return std::max<std::size_t>(1, std::min<std::size_t>(n, static_cast<std::size_t>(resolve_threads(threads))));
}

/// Calls f(i, w) for i in [0, n) on worker_count(n, threads) workers w = 0, 1, ... (worker 0
/// is the calling thread), each taking the next index as it finishes one. What f(i, w)
/// computes must not depend on w or on the order of the calls (w only picks scratch space).
/// threads = 1 runs everything on the calling thread.
template <class F>
void parallel_for(std::size_t n, int threads, F&& f) {
  const std::size_t workers = worker_count(n, threads);
  std::atomic<std::size_t> next{0};
  auto work = [&](std::size_t w) {
    for (std::size_t i = next++; i < n; i = next++) f(i, w);
  };
  std::vector<std::thread> pool;
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& th : pool) th.join();
}

}  // namespace graspga
