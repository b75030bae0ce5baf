// The brute-force bifurcation diagram (Garcia, Chatterjee, Ruina, Coleman 1998, Fig. 4): for each
// value of a parameter, many strides from a start state, the transient dropped, the section
// states that remain recorded, and the attractor's period found where there is one. Values run
// in parallel (one stride map per worker); results are in the order of the values.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/declare_name_table.h"
#include "hybridgait/core/option_schema.h"
#include "hybridgait/core/model.h"
#include "hybridgait/poincare/stride_map.h"
#include "hybridgait/scan/parallel.h"

namespace hybridgait {

namespace option {
// The user-given options of this layer: an orbit diagram's strides (OptionSpec:
// hybridgait/core/option_schema.h; the command line, the study reader and IsValid check them).
inline constexpr OptionSpec kTransientStrides{"transient_strides", OptionType::kInteger, 0, 1e6,
                                              false, "200", "a number of strides",
                                              "Strides simulated and dropped at every value"};
inline constexpr OptionSpec kRecordedStrides{"recorded_strides", OptionType::kInteger, 1, 100000,
                                             false, "64", "a number of strides",
                                             "Strides recorded after the transient"};
}  // namespace option

struct OrbitDiagramOptions {
  std::string parameter;          // the varied parameter, by name
  std::vector<double> values;     // its values, in order (at least one, each finite)
  long max_points = kDefaultGridPoints;  // most values (1..10^7; GridSizeProblem)
  int transient_strides = 200;    // simulated and dropped, 0..10^6
  int recorded_strides = 64;      // recorded after the transient, 1..10^5
  // Two section states are the same point when every section coordinate agrees to
  // tolerance * max(1, |value|); the period is the smallest k <= max_period with x_{n+k} = x_n
  // for every recorded n in this sense. Range (0, 1e-2].
  double tolerance = 1e-7;
  int max_period = 32;            // 1..recorded_strides / 2 (so a period is seen twice)
  int threads = 0;                // 0: one per hardware thread
  // false: every value starts from the given state (values in parallel). true: each value starts
  // from the previous value's last state (from the given one after a fall), as Garcia et al. swept
  // the slope; the values then run one after another, so `threads` does not apply.
  bool follow = false;
  StrideMapOptions map;           // the simulator (strides per map is forced to 1)
  bool IsValid(std::string* why) const;
};

enum class OrbitStatus {
  kPeriodic,   // a period-k attractor (k = period)
  kAperiodic,  // no period up to max_period over the recorded strides (chaos, or slow transient)
  kFell,       // a stride failed (the walker fell) before the recorded strides were complete
};
inline constexpr NamedValue<OrbitStatus> kOrbitStatusNames[] = {
    {OrbitStatus::kPeriodic, "periodic"},
    {OrbitStatus::kAperiodic, "aperiodic"},
    {OrbitStatus::kFell, "fell"},
};
HYBRIDGAIT_NAME_TABLE(OrbitStatus, kOrbitStatuses, "orbit status", kOrbitStatusNames);

struct OrbitDiagramPoint {
  double value = 0;
  OrbitStatus status = OrbitStatus::kFell;
  int period = 0;           // kPeriodic only
  Eigen::MatrixXd states;   // section coordinates x recorded strides (fewer if it fell)
  int strides = 0;          // strides completed in all
  std::string message;      // why it fell (the simulator's reason), else empty
  // The full state after the last completed stride (the start of the next value with `follow`).
  Eigen::VectorXd end_state, end_discrete_state;
};

struct OrbitDiagramResult {
  std::string parameter;
  std::vector<std::string> coordinates;  // names of the rows of each point's `states`
  std::vector<std::string> state_names, discrete_state_names;  // of end_state, end_discrete_state
  std::vector<OrbitDiagramPoint> points;  // in the order of options.values
  long strides_simulated = 0;
};

// Every value starts from (y0, z0) with p, its parameter set to the value. Throws UnknownName /
// InvalidArgument on an unknown parameter or invalid options (before any work); a fall is a
// status of its point.
// With control.done, `given` holds every point, of which the done ones are kept (with `follow`,
// the next value starts from a given point's end state as from a computed one).
OrbitDiagramResult OrbitDiagram(const HybridModel& model, const Eigen::VectorXd& y0,
                                const Eigen::VectorXd& z0, const Eigen::VectorXd& p,
                                const OrbitDiagramOptions& options, const GridControl<OrbitDiagramPoint>& control = {},
                                const std::vector<OrbitDiagramPoint>* given = nullptr);

// The smallest period k in 1..max_period of the columns of `states` (each column a state), where
// column n + k equals column n for every n to tolerance * max(1, |value|); 0 if none.
int DetectPeriod(const Eigen::MatrixXd& states, int max_period, double tolerance);

}  // namespace hybridgait
