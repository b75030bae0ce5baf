#include "hybridgait/jobs/progress_lines.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

namespace hybridgait {
OptimizeCallback OptimizeProgressLines(const std::string& objective) {
  return [objective](const OptimizeProgress& p) {
    char line[200];
    if (p.rejected) {
      std::snprintf(line, sizeof line, "optimize: eval %4d  rejected (no gait)  best %.10g",
                    p.evaluation, p.best);
    } else {
      std::snprintf(line, sizeof line, "optimize: eval %4d  %s %.10g  violation %.2e  best %.10g",
                    p.evaluation, objective.c_str(), p.objective, p.violation, p.best);
    }
    std::cerr << line;
    if (std::isfinite(p.stability)) {
      std::snprintf(line, sizeof line, "  stability %.10g", p.stability);
      std::cerr << line;
    }
    if (p.start > 0) std::cerr << "  (start " << p.start << ")";
    std::cerr << std::endl;
  };
}

}  // namespace hybridgait
