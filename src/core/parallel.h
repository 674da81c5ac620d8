#pragma once
// The one worker pool of the project: evaluation episodes, scenario runs and sweep
// cells all hand out indices the same way, so their results do not depend on the
// number of threads (each index is computed from its own seed, in any order).
#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace biped::core {

// Calls job(i, state) for every i in [0, n), each once, on up to `threads` threads;
// `make_state()` builds one per-thread state (a plant, a controller) before its first
// index. The first exception stops handing out indices and is rethrown here.
template <typename MakeState, typename Job>
void parallelFor(long n, int threads, MakeState&& make_state, Job&& job) {
  threads = static_cast<int>(std::max<long>(1, std::min<long>(threads, n)));
  std::atomic<long> next{0};
  std::exception_ptr error;
  std::mutex mu;
  auto worker = [&] {
    try {
      auto state = make_state();
      for (long i; (i = next.fetch_add(1)) < n;) job(i, state);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu);
      if (!error) error = std::current_exception();
      next = n;
    }
  };
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace biped::core
