#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "graspga/core/parallel.hpp"

namespace graspga {
namespace {

TEST(Parallel, EveryIndexOnceOnAtMostTheWorkersAsked) {
  for (int threads : {1, 2, 3, 8}) {
    const std::size_t n = 1000;
    std::vector<std::atomic<int>> calls(n);
    std::vector<std::atomic<int>> by_worker(8);
    parallel_for(n, threads, [&](std::size_t i, std::size_t w) {
      ++calls[i];
      ++by_worker[w];
    });
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(calls[i].load(), 1) << "index " << i << ", threads " << threads;
    for (std::size_t w = static_cast<std::size_t>(threads); w < by_worker.size(); ++w)
      EXPECT_EQ(by_worker[w].load(), 0) << "worker " << w << " used with threads " << threads;
  }
}

TEST(Parallel, OneThreadRunsOnTheCaller) {
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<int> elsewhere{0};
  parallel_for(50, 1, [&](std::size_t, std::size_t w) {
    if (std::this_thread::get_id() != caller || w != 0) ++elsewhere;
  });
  EXPECT_EQ(elsewhere.load(), 0);
}

TEST(Parallel, WorkerCountIsBoundedByTheWork) {
  EXPECT_EQ(worker_count(0, 4), 1u);
  EXPECT_EQ(worker_count(3, 8), 3u);
  EXPECT_EQ(worker_count(100, 2), 2u);
  EXPECT_GE(resolve_threads(0), 1);
  EXPECT_EQ(resolve_threads(5), 5);
}

}  // namespace
}  // namespace graspga
