// A branch as CSV: one row per point.
#include <cmath>
#include <sstream>

#include "hybridgait/io/atomic_file.h"
#include "hybridgait/io/branch_output.h"
#include "hybridgait/io/csv.h"

namespace hybridgait {

namespace {

// A CSV cell: empty where the value is not defined.
std::string Cell(double v) { return std::isfinite(v) ? FormatCsvNumber(v) : std::string(); }

}  // namespace

std::string BranchToCsv(const Branch& b) {
  Eigen::Index k_mu = 0;
  for (const BranchPoint& p : b.points) k_mu = std::max(k_mu, p.multipliers.size());
  std::ostringstream os;
  os << "index," << b.parameter;
  for (const std::string& name : b.state_names) os << ',' << name;
  for (const std::string& name : b.output_names) os << ',' << name;
  for (Eigen::Index i = 0; i < k_mu; ++i) os << ",abs_mu_" << (i + 1);
  os << ",stable\n";
  for (size_t k = 0; k < b.points.size(); ++k) {
    const BranchPoint& p = b.points[k];
    os << k << ',' << Cell(p.parameter);
    for (size_t i = 0; i < b.state_names.size(); ++i) {
      os << ',';
      if (static_cast<Eigen::Index>(i) < p.data.state.size()) {
        os << Cell(p.data.state(static_cast<Eigen::Index>(i)));
      }
    }
    for (size_t i = 0; i < b.output_names.size(); ++i) {
      os << ',';
      if (static_cast<Eigen::Index>(i) < p.data.outputs.size()) {
        os << Cell(p.data.outputs(static_cast<Eigen::Index>(i)));
      }
    }
    for (Eigen::Index i = 0; i < k_mu; ++i) {
      os << ',';
      if (i < p.multipliers.size()) os << Cell(std::abs(p.multipliers(i)));
    }
    os << ',' << (p.has_multipliers ? (p.stable ? "true" : "false") : "") << '\n';
  }
  return os.str();
}

void WriteBranchCsv(const std::string& path, const Branch& branch) {
  WriteFileAtomically(path, BranchToCsv(branch));
}

}  // namespace hybridgait
