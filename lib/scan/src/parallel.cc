#include "hybridgait/scan/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "hybridgait/core/errors.h"
#include "hybridgait/core/option_schema.h"

namespace hybridgait {

int WorkerCount(int requested, long n) {
  long w = requested > 0 ? requested : static_cast<long>(std::thread::hardware_concurrency());
  w = std::max(1L, std::min(w, n));
  return static_cast<int>(w);
}

std::string GridSizeProblem(double points, long max_points) {
  if (!option::kGridPointLimit.Accepts(static_cast<double>(max_points))) {
    return "max_points = " + std::to_string(max_points) + " is out of range; use 1 to 10^7";
  }
  if (points > static_cast<double>(max_points)) {
    return "the grid has " + NumberForMessage(points, 12) + " points, more than max_points = " +
           std::to_string(max_points) + "; use fewer values or raise max_points";
  }
  return "";
}

std::string GridWorkProblem(double points, double strides_per_point) {
  const double strides = points * strides_per_point;
  if (strides <= kMaxGridStrides) return "";
  return "the job would simulate up to " + NumberForMessage(strides, 4) + " strides (" +
         NumberForMessage(points, 12) + " points x " + NumberForMessage(strides_per_point, 12) +
         "), more than the limit of " + NumberForMessage(kMaxGridStrides) +
         "; use fewer points or fewer strides per point";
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
