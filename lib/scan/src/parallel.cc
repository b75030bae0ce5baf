#include "hybridgait/scan/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace hybridgait {

int WorkerCount(int requested, long n) {
  long w = requested > 0 ? requested : static_cast<long>(std::thread::hardware_concurrency());
  w = std::max(1L, std::min(w, n));
  return static_cast<int>(w);
}

void ParallelFor(long n, int threads, const std::function<void(int worker, long i)>& body) {
  if (n <= 0) return;
  const int workers = WorkerCount(threads, n);
  std::atomic<long> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto run = [&](int worker) {
    for (long i = next++; i < n && !failed; i = next++) {
      try {
        body(worker, i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  if (workers == 1) {
    run(0);
  } else {
    std::vector<std::thread> pool;
    pool.reserve(static_cast<size_t>(workers - 1));
    for (int w = 1; w < workers; ++w) pool.emplace_back(run, w);
    run(0);
    for (std::thread& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace hybridgait
