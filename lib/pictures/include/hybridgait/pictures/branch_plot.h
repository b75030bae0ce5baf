// The branch plot: a continuation branch over its parameter and its largest multiplier, as SVG.
//
// WriteBranchSvg writes atomically (WriteFileAtomically), so a reader never sees a half-written
// file; it throws InvalidArgument or hybridgait::Error naming the path and the reason when the
// file cannot be written.
#pragma once

#include <string>

#include <sstream>
#include <vector>

#include "hybridgait/continuation/continuation.h"
#include "hybridgait/pictures/plot.h"

namespace hybridgait {

struct BranchPlotOptions {
  // Quantity on the vertical axis of the top panel: an output of the branch (Branch::output_names:
  // stride_time, speed, ...) or a state name. Empty: stride_time if every point has one, else the
  // first state.
  std::string y;
  std::string title;  // empty: "<y> along the <parameter> branch"
  std::string x_unit;  // unit of the parameter, shown as "slope [rad]"; empty: none shown
  std::string y_unit;  // unit of y
  int width = 360;    // [px] (plot::Style::kWidth: a paper column)
  int height = 340;   // [px], both panels

  bool IsValid(std::string* why) const;
};

// Two panels over the parameter: the branch (stable parts solid, unstable dashed, parts without
// stability information grey) with the bifurcations marked (fold: square, period doubling:
// triangle, Neimark-Sacker: diamond) and labelled with their parameter value; below, the largest
// multiplier modulus with the line |mu| = 1; in the shared plot style (hybridgait/pictures/plot.h).
// Throws UnknownName if options.y names no quantity, InvalidArgument on an empty branch or invalid
// options.
std::string BranchToSvg(const Branch& branch, const BranchPlotOptions& options = {});

// The marker of a bifurcation of `type` centred at (px, py) [px] (fold: square, period doubling:
// triangle, Neimark-Sacker: diamond, branch point: circle), and its short label (LP, PD, NS, BP),
// shared by the branch plot and the bifurcation diagram.
void BifurcationMarker(std::ostringstream& os, BifurcationType type, double px, double py);
const char* BifurcationShortName(BifurcationType type);
// Line segments through (xs[k], ys[k]) in the panel, each entry with its style: a segment takes
// the style of its ends, split at its middle where they differ; an entry that is a bifurcation
// (is_bif) takes the style of its other end, so that the style changes exactly there.
void DrawStyled(std::ostringstream& os, const plot::Panel& panel, const std::vector<double>& xs,
                const std::vector<double>& ys, const std::vector<plot::Line>& styles,
                const std::vector<bool>& is_bif);

void WriteBranchSvg(const std::string& path, const Branch& branch,
                    const BranchPlotOptions& options = {});

}  // namespace hybridgait
