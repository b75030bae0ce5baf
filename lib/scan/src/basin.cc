#include "hybridgait/scan/basin.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>

#include "hybridgait/core/errors.h"
#include "hybridgait/scan/orbit_diagram.h"
#include "hybridgait/scan/parallel.h"

namespace hybridgait {

bool BasinOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& w) {
    if (why) *why = "basin: " + w;
    return false;
  };
  if (x_state.empty() || y_state.empty()) return fail("name two section coordinates (x and y)");
  if (x_state == y_state) return fail("x and y are both '" + x_state + "'; name two different coordinates");
  if (!(std::isfinite(x_lo) && std::isfinite(x_hi) && std::isfinite(y_lo) && std::isfinite(y_hi))) {
    return fail("a grid end is not finite; give finite ranges");
  }
  if (!(x_lo < x_hi) || !(y_lo < y_hi)) return fail("an empty or inverted range; give lo < hi");
  if (nx < 2 || ny < 2 || nx > 2000 || ny > 2000) {
    return fail("a grid of " + std::to_string(nx) + " x " + std::to_string(ny) +
                " points is out of range; use 2 to 2000 per axis");
  }
  const std::string too_many = GridSizeProblem(static_cast<double>(nx) * ny, max_points);
  if (!too_many.empty()) return fail(too_many);
  if (max_strides < 1 || max_strides > 100000) {
    return fail("max_strides = " + std::to_string(max_strides) + " is out of range; use 1 to 100000");
  }
  const std::string too_long = GridWorkProblem(static_cast<double>(nx) * ny, max_strides);
  if (!too_long.empty()) return fail(too_long);
  if (!(tolerance > 0 && tolerance <= 1e-2)) {
    return fail("tolerance = " + NumberForMessage(tolerance) + " is out of range; use (0, 1e-2]");
  }
  if (max_period < 1 || 2 * max_period > max_strides) {
    return fail("max_period = " + std::to_string(max_period) +
                " is out of range; use 1 to max_strides / 2");
  }
  if (threads < 0 || threads > 1024) {
    return fail("threads = " + std::to_string(threads) + " is out of range; use 0 (all) to 1024");
  }
  return map.IsValid(why);
}

namespace {

double Axis(double lo, double hi, int n, int i) {
  return i == n - 1 ? hi : lo + (hi - lo) * static_cast<double>(i) / (n - 1);
}

bool Near(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const std::vector<int>& coords,
          double tol) {
  for (int i : coords) {
    if (!(std::abs(a[i] - b[i]) <= tol * std::max(1.0, std::abs(b[i])))) return false;
  }
  return true;
}

}  // namespace

BasinResult Basin(const HybridModel& model, const Eigen::VectorXd& cycle, const Eigen::VectorXd& z,
                  const Eigen::VectorXd& p, const BasinOptions& options, const GridControl<BasinCell>& control,
                  const std::vector<BasinCell>* given) {
  std::string why;
  Require(options.IsValid(&why), why);
  Require(cycle.size() == model.ny() && z.size() == model.nz() && p.size() == model.np(),
          "basin: the cycle's state, discrete state or parameters have the wrong size for model " +
              model.name());
  model.CheckParameters(p.data());
  StrideMapOptions map_options = options.map;
  map_options.strides = 1;
  const StrideMap probe(model, map_options);
  const std::vector<int>& coords = probe.section_states();
  auto section_index = [&](const std::string& name) {
    const int i = model.continuous_states().IndexOf(name);
    Require(std::find(coords.begin(), coords.end(), i) != coords.end(),
            "basin: '" + name + "' is not a coordinate of the section of " + model.name() +
                " (it is dependent or fixed); choose one of the section's own states");
    return i;
  };
  const int ix = section_index(options.x_state), iy = section_index(options.y_state);

  BasinResult result;
  result.x_state = options.x_state;
  result.y_state = options.y_state;
  for (int i = 0; i < options.nx; ++i) result.x.push_back(Axis(options.x_lo, options.x_hi, options.nx, i));
  for (int j = 0; j < options.ny; ++j) result.y.push_back(Axis(options.y_lo, options.y_hi, options.ny, j));
  const long n = static_cast<long>(options.nx) * options.ny;
  result.cells.resize(static_cast<size_t>(n));
  const bool resuming = !control.done.empty();
  Require(!resuming || (static_cast<long>(control.done.size()) == n && given != nullptr &&
                        static_cast<long>(given->size()) == n),
          "basin: the cells to resume from do not match the grid of " + std::to_string(n) + " cells");
  std::mutex report_mutex;
  const Eigen::VectorXd target = probe.Complete(cycle, z, p);
  const int workers = WorkerCount(options.threads, n);
  std::vector<std::unique_ptr<StrideMap>> maps(static_cast<size_t>(workers));
  std::vector<long> strides(static_cast<size_t>(workers), 0);
  auto ComputeCell = [&](int w, long cell_index) {
    auto& map = maps[static_cast<size_t>(w)];
    if (!map) map = std::make_unique<StrideMap>(model, map_options);
    BasinCell& cell = result.cells[static_cast<size_t>(cell_index)];
    Eigen::VectorXd y = cycle, zz = z;
    y[ix] = result.x[static_cast<size_t>(cell_index % options.nx)];
    y[iy] = result.y[static_cast<size_t>(cell_index / options.nx)];
    // The last strides' section states, for the period of another gait.
    const int keep = 2 * options.max_period;
    Eigen::MatrixXd recent(static_cast<Eigen::Index>(coords.size()), keep);
    StrideResult r;
    for (int s = 0; s < options.max_strides; ++s) {
      map->Apply(y, zz, p, &r);
      if (!r.ok()) {
        cell.outcome = BasinOutcome::kFalls;
        cell.message = r.message;
        break;
      }
      ++cell.strides;
      y = r.y_end;
      zz = r.z_end;
      if (Near(y, target, coords, options.tolerance)) {
        cell.outcome = BasinOutcome::kReturns;
        break;
      }
      for (size_t c = 0; c < coords.size(); ++c) {
        recent(static_cast<Eigen::Index>(c), s % keep) = y[coords[c]];
      }
    }
    strides[static_cast<size_t>(w)] += cell.strides;
    cell.final_state = y;
    if (cell.outcome != BasinOutcome::kUndecided || cell.strides < keep) return;
    // In stride order: column s % keep held stride s.
    Eigen::MatrixXd ordered(recent.rows(), keep);
    for (int c = 0; c < keep; ++c) ordered.col(c) = recent.col((cell.strides + c) % keep);
    cell.period = DetectPeriod(ordered, options.max_period, options.tolerance);
    if (cell.period > 0) cell.outcome = BasinOutcome::kOtherGait;
  };
  ParallelFor(n, workers, [&](int w, long cell_index) {
    if (resuming && control.done[static_cast<size_t>(cell_index)]) {
      result.cells[static_cast<size_t>(cell_index)] = (*given)[static_cast<size_t>(cell_index)];
      return;
    }
    if (control.mine && !control.mine(cell_index)) return;
    ComputeCell(w, cell_index);
    if (control.on_point) {
      std::lock_guard<std::mutex> lock(report_mutex);
      control.on_point(cell_index, result.cells[static_cast<size_t>(cell_index)]);
    }
  });
  long returned = 0;
  for (const BasinCell& c : result.cells) returned += c.outcome == BasinOutcome::kReturns;
  result.return_fraction = static_cast<double>(returned) / static_cast<double>(n);
  for (long s : strides) result.strides_simulated += s;
  return result;
}

}  // namespace hybridgait
