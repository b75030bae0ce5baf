// The scan layer's results as files: JSON documents, CSV (one row per point), and one point as a
// one-line JSON record (the checkpoint of a grid run, and the message between MPI ranks) that
// reads back bit for bit. Their pictures are in hybridgait/pictures/scan_pictures.h.
//
// Nothing here depends on the schedule: no timings, host names or dates, so the same results give
// the same bytes.
#pragma once

#include <string>
#include <vector>

#include "hybridgait/scan/basin.h"
#include "hybridgait/scan/orbit_diagram.h"
#include "hybridgait/scan/sweep.h"
#include "hybridgait/text/json.h"

namespace hybridgait {

// One point, keyed by names: {"index": k, ...}. Doubles in shortest round-trip form; NaN as null.
Json SweepPointToJson(const SweepResult& r, long k);
Json BasinCellToJson(const BasinResult& r, const std::vector<std::string>& state_names, long k);
Json OrbitPointToJson(const OrbitDiagramResult& r, long k);
// The inverse, into r.points[k] / r.cells[k] (k from the record's "index", which must lie in the
// grid); r must have its names and size already. Returns k. Throws InvalidArgument naming the
// missing or malformed field.
long SweepPointFromJson(const Json& j, SweepResult* r);
long BasinCellFromJson(const Json& j, const std::vector<std::string>& state_names, BasinResult* r);
long OrbitPointFromJson(const Json& j, OrbitDiagramResult* r);

// The documents' tallies: a sweep's points that converged and that are stable ("converged",
// "stable"), and a basin's fraction of cells that return to the cycle ("return_fraction").
struct SweepTally {
  long converged = 0, stable = 0;
};
SweepTally TallySweep(const SweepResult& r);
double ReturnFraction(const BasinResult& r);

// The documents: every point in grid order and a tally.
Json SweepToJson(const SweepResult& r);
Json BasinToJson(const BasinResult& r, const std::vector<std::string>& state_names,
                 const Eigen::VectorXd& cycle);
Json OrbitDiagramToJson(const OrbitDiagramResult& r);

// CSV: sweep and basin one row per grid point; the orbit diagram one row per recorded section
// state (a value that fell before recording has one row with empty states). Empty cells where a
// number is not defined (a point that did not converge).
std::string SweepToCsv(const SweepResult& r);
std::string BasinToCsv(const BasinResult& r, const std::vector<std::string>& state_names);
std::string OrbitDiagramToCsv(const OrbitDiagramResult& r);

}  // namespace hybridgait
