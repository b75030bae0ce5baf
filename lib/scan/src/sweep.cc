#include "hybridgait/scan/sweep.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <memory>
#include <mutex>
#include <queue>

#include "hybridgait/core/errors.h"
#include "hybridgait/scan/parallel.h"

namespace hybridgait {

std::vector<double> LinearValues(double lo, double hi, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) {
    v.push_back(i == 0 ? lo : i == n - 1 ? hi : lo + (hi - lo) * static_cast<double>(i) / (n - 1));
  }
  return v;
}

std::vector<double> LogValues(double lo, double hi, int n) {
  std::vector<double> v;
  const double sign = lo < 0 ? -1 : 1;
  const double a = std::log(std::abs(lo)), b = std::log(std::abs(hi));
  for (int i = 0; i < n; ++i) {
    v.push_back(i == 0 ? lo
                : i == n - 1 ? hi
                             : sign * std::exp(a + (b - a) * static_cast<double>(i) / (n - 1)));
  }
  return v;
}

long SweepRowLength(const SweepOptions& options) {
  if (options.axes.size() > 1) return static_cast<long>(options.axes[0].values.size());
  const long n = options.Size();
  // The least b >= 1 with b * b >= n: about as many blocks as points per block (at most a few
  // thousand steps for the largest sweep SweepOptions allows).
  long b = 1;
  while (b * b < n) ++b;
  return b;
}

long SweepOptions::Size() const {
  long n = axes.empty() ? 0 : 1;
  for (const SweepAxis& a : axes) n *= static_cast<long>(a.values.size());
  return n;
}

bool SweepOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& w) {
    if (why) *why = "sweep: " + w;
    return false;
  };
  if (axes.empty() || axes.size() > 2) return fail("sweep one or two parameters, not " + std::to_string(axes.size()));
  if (axes.size() == 2 && axes[0].parameter == axes[1].parameter) {
    return fail("'" + axes[0].parameter + "' is swept twice; sweep two different parameters");
  }
  for (const SweepAxis& a : axes) {
    if (a.parameter.empty()) return fail("a swept parameter has no name; name it");
    if (a.values.empty()) return fail("no values for '" + a.parameter + "'; give at least one");
    for (size_t i = 0; i < a.values.size(); ++i) {
      if (!std::isfinite(a.values[i])) {
        return fail("a value of '" + a.parameter + "' is not finite; give finite values");
      }
      for (size_t k = 0; k < i; ++k) {
        if (a.values[k] == a.values[i]) {
          return fail("'" + a.parameter + "' = " + NumberForMessage(a.values[i]) +
                      " is given twice; give each value once");
        }
      }
    }
  }
  double size = 1;
  for (const SweepAxis& a : axes) size *= static_cast<double>(a.values.size());
  const std::string too_many = GridSizeProblem(size, max_points);
  if (!too_many.empty()) return fail(too_many);
  if (threads < 0 || threads > 1024) {
    return fail("threads = " + std::to_string(threads) + " is out of range; use 0 (all) to 1024");
  }
  return cycle.IsValid(why);
}

namespace {

SweepPoint FromCycle(const CycleResult& c, SweepStart start, int noutputs) {
  SweepPoint pt;
  pt.status = c.status;
  pt.message = c.converged() ? "" : c.message;
  pt.start = start;
  pt.iterations = c.iterations;
  pt.state = c.state;
  pt.discrete_state = c.discrete_state;
  pt.outputs = c.converged() && c.outputs.size() == noutputs
                   ? c.outputs
                   : Eigen::VectorXd::Constant(noutputs, std::numeric_limits<double>::quiet_NaN());
  pt.max_abs_multiplier = std::numeric_limits<double>::quiet_NaN();
  if (c.converged() && c.floquet_computed && c.floquet.ok()) {
    pt.multipliers = c.floquet.NonTrivial();
    pt.max_abs_multiplier = c.floquet.max_abs;
    pt.stable = c.floquet.stable;
  }
  return pt;
}

// The sweep's grid: point k's values and parameters. The chains' rows are a two-parameter sweep's
// rows, or a one-parameter sweep's blocks of n1 consecutive values (the last row shorter), each a
// row of the same dependency graph: point (i, j) is k = j * n1 + i.
struct SweepGrid {
  SweepGrid(const HybridModel& model, const SweepOptions& sweep, const Eigen::VectorXd& base)
      : options(sweep), p(base), two(sweep.axes.size() > 1), n(sweep.Size()),
        n1(SweepRowLength(sweep)), n2((n + n1 - 1) / n1) {
    for (const SweepAxis& a : sweep.axes) index.push_back(model.parameters().IndexOf(a.parameter));
  }
  std::vector<double> ValuesAt(long k) const {
    std::vector<double> v{options.axes[0].values[static_cast<size_t>(two ? k % n1 : k)]};
    if (two) v.push_back(options.axes[1].values[static_cast<size_t>(k / n1)]);
    return v;
  }
  Eigen::VectorXd ParamsAt(long k) const {
    Eigen::VectorXd pk = p;
    const std::vector<double> v = ValuesAt(k);
    for (size_t a = 0; a < v.size(); ++a) pk[index[a]] = v[a];
    return pk;
  }
  // Every grid value in the model's domain, before any work (each axis with the other's first).
  void CheckValues(const HybridModel& model) const {
    for (long i = 0; i < (two ? n1 : n); ++i) model.CheckParameters(ParamsAt(i).data());
    for (long j = 0; two && j < n2; ++j) model.CheckParameters(ParamsAt(j * n1).data());
  }

  const SweepOptions& options;
  const Eigen::VectorXd& p;
  std::vector<int> index;  // the swept parameters' indices
  const bool two;
  const long n, n1, n2;  // points, row length, rows
};

// The result's axes and names, with n points to fill (from `given` where `done`).
SweepResult EmptySweepResult(const HybridModel& model, const SweepOptions& options, long n,
                             const GridControl<SweepPoint>& control,
                             const std::vector<SweepPoint>* given, std::vector<char>* have) {
  SweepResult result;
  for (const SweepAxis& a : options.axes) {
    result.parameters.push_back(a.parameter);
    result.values.push_back(a.values);
  }
  for (int i = 0; i < model.ny(); ++i) result.state_names.push_back(model.continuous_states()[i].name);
  for (int i = 0; i < model.nz(); ++i) result.discrete_state_names.push_back(model.discrete_states()[i].name);
  for (const auto& o : model.outputs()) result.output_names.push_back(o.name);
  result.points.resize(static_cast<size_t>(n));
  have->assign(static_cast<size_t>(n), 0);
  if (!control.done.empty()) {
    for (long k = 0; k < n; ++k) {
      if (control.done[static_cast<size_t>(k)]) {
        result.points[static_cast<size_t>(k)] = (*given)[static_cast<size_t>(k)];
        (*have)[static_cast<size_t>(k)] = 1;
      }
    }
  }
  return result;
}

// One point with parameters pk: from the chain's last converged point `from` (null: none), then
// from the guess if that fails. Adds the strides simulated to *used.
SweepPoint FindPoint(CycleFinder& finder, const SweepPoint* from, const Eigen::VectorXd& y_guess,
                     const Eigen::VectorXd& z, const Eigen::VectorXd& pk, int noutputs, long* used) {
  if (from == nullptr) {
    const CycleResult c = finder.Find(y_guess, z, pk);
    *used += c.strides_simulated;
    return FromCycle(c, SweepStart::kGuess, noutputs);
  }
  const CycleResult c = finder.Find(from->state, from->discrete_state, pk);
  *used += c.strides_simulated;
  SweepPoint pt = FromCycle(c, SweepStart::kNeighbour, noutputs);
  if (!c.converged()) {
    const CycleResult r = finder.Find(y_guess, z, pk);
    *used += r.strides_simulated;
    if (r.converged()) pt = FromCycle(r, SweepStart::kRetry, noutputs);
  }
  return pt;
}

}  // namespace

SweepResult Sweep(const HybridModel& model, const Eigen::VectorXd& y_guess, const Eigen::VectorXd& z,
                  const Eigen::VectorXd& p, const SweepOptions& options, const GridControl<SweepPoint>& control,
                  const std::vector<SweepPoint>* given) {
  std::string why;
  Require(options.IsValid(&why), why);
  Require(y_guess.size() == model.ny() && z.size() == model.nz() && p.size() == model.np(),
          "sweep: the guess, discrete state or parameters have the wrong size for model " + model.name());
  const SweepGrid grid(model, options, p);
  const long n = grid.n, n1 = grid.n1, n2 = grid.n2;
  grid.CheckValues(model);
  const bool resuming = !control.done.empty();
  Require(!resuming || (static_cast<long>(control.done.size()) == n && given != nullptr &&
                        static_cast<long>(given->size()) == n),
          "sweep: the points to resume from do not match the grid of " + std::to_string(n) + " points");

  CycleOptions cycle_options = options.cycle;
  cycle_options.compute_floquet = true;

  const int noutputs = model.num_outputs();
  std::vector<char> have;  // char: written by several threads
  SweepResult result = EmptySweepResult(model, options, n, control, given, &have);

  std::mutex report_mutex;
  const int workers = WorkerCount(options.threads, n2);
  std::vector<long> strides(static_cast<size_t>(workers), 0);
  // One point k from the chain's last converged point `prev` (-1: none), on worker w's finder.
  auto compute = [&](CycleFinder& finder, long k, long prev, size_t w) {
    long used = 0;
    SweepPoint pt = FindPoint(finder, prev >= 0 ? &result.points[static_cast<size_t>(prev)] : nullptr,
                              y_guess, z, grid.ParamsAt(k), noutputs, &used);
    pt.values = grid.ValuesAt(k);
    strides[w] += used;
    result.points[static_cast<size_t>(k)] = std::move(pt);
    have[static_cast<size_t>(k)] = 1;
    if (control.on_point && (!control.mine || control.mine(k))) {
      std::lock_guard<std::mutex> lock(report_mutex);
      control.on_point(k, result.points[static_cast<size_t>(k)]);
    }
  };
  // Column points are computed by every process (every row starts from its column point), unless
  // the processes hand the column's start on to each other (send_start / receive_start): then
  // each column point is computed by the process whose row it starts, once.
  const bool hand_off = control.mine && control.send_start && control.receive_start;
  auto is_mine = [&](long k) { return !control.mine || control.mine(k) || (k % n1 == 0 && !hand_off); };

  // The chains as a dependency graph, run as soon as each point's start is known: point (i, j)
  // (k = j * n1 + i) is ready once (i - 1, j) is done, column point (0, j) once (0, j - 1) is. A
  // point's start is fixed by the graph alone (the last converged point before it in its chain),
  // so the result is the same on any number of workers and in any order; only the waiting
  // differs. Row j starts as soon as its column point is done, while the column goes on: the
  // serial part is one point (one-parameter blocks: the column of about sqrt(n) block starts
  // and the last block's fill, against n / workers).
  // Ready points are taken column first, then the row point with the most of its row left.
  std::vector<long> chain_prev(static_cast<size_t>(n2), -1);  // row j's last converged point
  long column_prev = -1;                                      // the column's
  auto ready_before = [&](long a, long b) {  // priority_queue: true if a runs after b
    const long ia = a % n1, ib = b % n1;
    if ((ia == 0) != (ib == 0)) return ia != 0;
    return ia != ib ? ia > ib : a > b;
  };
  std::priority_queue<long, std::vector<long>, decltype(ready_before)> ready(ready_before);
  ready.push(0);
  long remaining = n;
  std::atomic<bool> stop{false};  // set at once by a worker that throws, seen by the others
  std::mutex queue_mutex;
  std::condition_variable wake;
  std::vector<std::unique_ptr<CycleFinder>> finders(static_cast<size_t>(workers));
  // The first finder checks the names and options, before any work.
  finders[0] = std::make_unique<CycleFinder>(model, cycle_options);
  ParallelFor(workers, workers, [&](int w, long) {
    auto& finder = finders[static_cast<size_t>(w)];
    std::unique_lock<std::mutex> lock(queue_mutex);
    // Runs f with the queue unlocked; if f throws, every worker is told to stop and the exception
    // goes on to ParallelFor.
    auto unlocked = [&](auto&& f) {
      lock.unlock();
      try {
        f();
      } catch (...) {
        stop = true;
        lock.lock();
        wake.notify_all();
        throw;
      }
      lock.lock();
    };
    while (true) {
      wake.wait(lock, [&] { return stop || remaining == 0 || !ready.empty(); });
      if (stop || remaining == 0) return;
      const long k = ready.top();
      ready.pop();
      const long i = k % n1, j = k / n1;
      // The chain's start, read under the lock (written by the point before, under the lock).
      const long prev = i == 0 ? column_prev : chain_prev[static_cast<size_t>(j)];
      const bool run = !have[static_cast<size_t>(k)] && is_mine(k);
      if (run) {
        unlocked([&] {
          if (!finder) finder = std::make_unique<CycleFinder>(model, cycle_options);
          compute(*finder, k, prev, static_cast<size_t>(w));
        });
      }
      // A point not computed here (another process's) ends this process's chain knowledge, so
      // `mine` must give whole rows (as the MPI split does).
      const bool converged =
          have[static_cast<size_t>(k)] && result.points[static_cast<size_t>(k)].converged();
      if (i == 0) {
        if (converged) column_prev = k;
        chain_prev[static_cast<size_t>(j)] = converged ? k : -1;
        if (hand_off && j + 1 < n2 && control.mine(k) != control.mine(k + n1)) {
          // The next column point is another process's, or this point was: the column's start
          // goes to it, or comes from it, before that point is ready here. The chain is a line,
          // so at most one of these is under way in a process at a time.
          unlocked([&] {
            if (control.mine(k)) {
              control.send_start(k + n1, column_prev,
                                 column_prev >= 0 ? &result.points[static_cast<size_t>(column_prev)] : nullptr);
            } else {
              SweepPoint start;
              const long s = control.receive_start(k + n1, &start);
              if (s < -1 || s >= k + n1 || (s >= 0 && s % n1 != 0)) {
                throw Error("sweep: the column's start received for point " + std::to_string(k + n1) +
                            " is not a column point before it");
              }
              lock.lock();
              column_prev = s;
              if (s >= 0) {
                result.points[static_cast<size_t>(s)] = std::move(start);
                have[static_cast<size_t>(s)] = 1;
              }
              lock.unlock();
            }
          });
        }
        if (j + 1 < n2) ready.push(k + n1);
      } else if (converged) {
        chain_prev[static_cast<size_t>(j)] = k;
      }
      if (i + 1 < n1 && k + 1 < n) ready.push(k + 1);
      --remaining;
      wake.notify_all();
    }
  });
  for (long s : strides) result.strides_simulated += s;
  return result;
}

}  // namespace hybridgait
