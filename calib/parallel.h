// parallel.h: the one way long work is spread over threads.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace gyrocal {

// Runs task(0) .. task(count - 1) on up to `threads` threads (the calling
// one among them), each task once; tasks are taken in index order, so the
// longest should come first. A task writes only its own results: the
// answer is the same on any number of threads.
template <typename Task>
void RunTasks(size_t count, int threads, const Task& task) {
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t k; (k = next.fetch_add(1)) < count;) task(k);
  };
  const int n_threads = std::max(1, std::min<int>(threads, static_cast<int>(std::min<size_t>(count, 64))));
  std::vector<std::thread> pool;
  for (int t = 1; t < n_threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
}

}  // namespace gyrocal
