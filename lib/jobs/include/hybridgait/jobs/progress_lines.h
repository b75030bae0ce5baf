// The progress lines a long job prints on stderr, one per step, shared by the command line and the
// Python module (quiet=False), so that both print the same lines.
#pragma once

#include <string>

#include "hybridgait/optimize/optimize.h"

namespace hybridgait {

// An optimize job's callback (RunOptimizeJob's `progress`) that prints every evaluation on stderr:
// "optimize: eval N  OBJECTIVE X  violation V  best B" (or "rejected (no gait)"), with the
// stability measure and the start of a multistart run when there are.
OptimizeCallback OptimizeProgressLines(const std::string& objective);

}  // namespace hybridgait
