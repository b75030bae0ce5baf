// ParallelFor: the points of a grid on several threads, each point computed once by exactly one
// worker. Results are written by index, so they come out in grid order whatever the schedule,
// and a worker's state (its simulator) is its own: no shared mutable state between workers.
#pragma once

#include <functional>

namespace hybridgait {

// Worker threads for `requested` (0: one per hardware thread, at least 1), never more than n.
int WorkerCount(int requested, long n);

// Calls body(worker, i) for every i in [0, n), on WorkerCount(threads, n) workers (worker in
// [0, workers)); points are handed out in increasing order as workers become free. The first
// exception thrown by a body is rethrown here after every worker has stopped (the remaining
// points are not started).
void ParallelFor(long n, int threads, const std::function<void(int worker, long i)>& body);

}  // namespace hybridgait
