// The bifurcation diagram of a family of fixed points in one parameter, as a tree of branches:
// the branch continued from a start point, and every branch born at its period doublings (the
// fixed points of the doubled map, SwitchAtPeriodDoubling) and branch points (the second branch,
// SwitchAtBranchPoint), each continued over the same parameter range with its own stability and
// bifurcations, and switched at in turn, up to a period and a depth limit
// (P1 -> P2 -> P4 -> P8 ... for a period-doubling cascade).
//
// Every period doubling and fold gets its normal-form coefficient (ComputeNormalForm); a period
// doubling or branch point that was switched at also gets the side on which its new branch was
// found, and whether that agrees with the normal form (period doubling) or, for a branch point,
// its criticality from the switched branch: supercritical if the new branch lies on the side
// where the old one is unstable.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybridgait/core/option_schema.h"
#include "hybridgait/continuation/branch_switching.h"
#include "hybridgait/continuation/continuation.h"

namespace hybridgait {

namespace option {
// The user-given options of this layer: the bifurcation tree's user-given limits (period doublings
// double the period) (OptionSpec: hybridgait/core/option_schema.h; the command line, the study
// reader and IsValid check them).
inline constexpr OptionSpec kTreeMaxPeriod{"max_period", OptionType::kInteger, 2, 1024, false, "8",
                                       "a period (strides per map, at least 2)",
                                       "Longest period of a branch switched onto"};
inline constexpr OptionSpec kMaxDepth{"max_depth", OptionType::kInteger, 1, 32, false, "3",
                                      "a number of switches",
                                      "Most switches from the first branch to any branch"};
inline constexpr OptionSpec kSwitchAt{"switch_at", OptionType::kReal, -kInf, kInf, false, "0.0151",
                                      "the value of a period doubling or branch point",
                                      "Switch the first branch only at its bifurcation at this value"};
}  // namespace option

// The problem of the map applied `period` times (period 1: the base map), with the same unknowns
// and parameter; the tree keeps each problem while it works on its branches.
using PeriodicProblemFactory = std::function<std::unique_ptr<ContinuationProblem>(int period)>;

struct BifurcationTreeOptions {
  // The branches' continuation; `continuation.target` is the end of the range (required); each
  // new branch goes to whichever end of [start, target] its first step points to, and stops if it
  // leaves the range.
  ContinuationOptions continuation;
  BranchSwitchOptions switching;
  int max_period = 8;  // no branch of a longer period is started (>= 2)
  int max_depth = 3;   // no branch more switches away from the first than this (>= 1)
  bool switch_at_branch_points = true;
  // If set, the first branch is switched only at its period doubling or branch point at this
  // parameter value (within switch_at_tolerance), and the run throws InvalidArgument if it has
  // none there; branches born from it are switched as usual.
  std::optional<double> switch_at;
  double switch_at_tolerance = 1e-6;

  bool IsValid(std::string* why) const;
};

// What the tree adds to one bifurcation of a branch.
struct TreeBifurcation {
  NormalForm normal_form;           // period doubling, fold (other types: kNotApplicable)
  Criticality criticality = Criticality::kNotApplicable;  // the normal form's, or the switch's
  std::vector<int> children;        // ids of the branches switched onto from it
  bool switched = false;            // a switch was tried
  std::string note;                 // why no switch was tried, or why it found no branch
  int switched_side = 0;            // side (sign of parameter - value) of the first new branch
  // Period doubling: the normal form's side agrees with the switched branch's (unset: not both).
  std::optional<bool> agrees;
};

struct TreeBranch {
  int id = 0;
  int parent = -1;   // -1: the first branch
  int period = 1;    // the map is applied this many times per point
  int depth = 0;     // switches from the first branch
  // The bifurcation of the parent it was born at (the first branch: none).
  std::optional<BifurcationType> born_type;
  double born_at = 0;
  int born_index = -1;  // index in the parent's branch.bifurcations
  ContinuationResult result;
  std::vector<TreeBifurcation> bifurcations;  // one per result.branch.bifurcations
};

struct BifurcationTree {
  std::vector<TreeBranch> branches;
  // The first branch reached the end and every switch tried found its branch.
  bool ok = false;
  std::string message;  // the first failure (or a summary)
  long problem_work = 0;  // the problems' WorkCount() over the whole tree (strides)
};

// The tree from the start point x0 at lambda0 (corrected with lambda fixed). `make(period)`
// builds the problem of each period when it is first needed. Throws InvalidArgument on invalid
// options, a start as Continue refuses it, or a switch_at where the first branch has no period
// doubling or branch point.
BifurcationTree ContinueBifurcationTree(const PeriodicProblemFactory& make,
                                        const Eigen::VectorXd& x0, double lambda0,
                                        const BifurcationTreeOptions& options);

}  // namespace hybridgait
