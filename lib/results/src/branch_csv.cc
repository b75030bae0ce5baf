// A branch as CSV: one row per point, through the CSV writer of csv.h.
#include <cmath>
#include <algorithm>
#include <string>
#include <vector>

#include "hybridgait/results/branch_output.h"
#include "hybridgait/text/atomic_file.h"
#include "hybridgait/text/csv.h"

namespace hybridgait {

std::string BranchToCsv(const Branch& b) {
  Eigen::Index k_mu = 0;
  for (const BranchPoint& p : b.points) k_mu = std::max(k_mu, p.multipliers.size());
  std::vector<std::string> columns{"index", b.parameter};
  columns.insert(columns.end(), b.state_names.begin(), b.state_names.end());
  columns.insert(columns.end(), b.output_names.begin(), b.output_names.end());
  for (Eigen::Index i = 0; i < k_mu; ++i) columns.push_back("abs_mu_" + std::to_string(i + 1));
  columns.emplace_back("stable");
  // Entry i of v, empty where v has none or it is not defined.
  const auto at = [](const Eigen::VectorXd& v, size_t i) {
    return static_cast<Eigen::Index>(i) < v.size() ? FormatCsvCell(v(static_cast<Eigen::Index>(i)))
                                                   : std::string();
  };
  std::vector<std::vector<std::string>> rows;
  rows.reserve(b.points.size());
  for (size_t k = 0; k < b.points.size(); ++k) {
    const BranchPoint& p = b.points[k];
    std::vector<std::string> row{std::to_string(k), FormatCsvCell(p.parameter)};
    for (size_t i = 0; i < b.state_names.size(); ++i) row.push_back(at(p.data.state, i));
    for (size_t i = 0; i < b.output_names.size(); ++i) row.push_back(at(p.data.outputs, i));
    for (Eigen::Index i = 0; i < k_mu; ++i) {
      row.push_back(i < p.multipliers.size() ? FormatCsvCell(std::abs(p.multipliers(i))) : std::string());
    }
    row.emplace_back(p.has_multipliers ? (p.stable ? "true" : "false") : "");
    rows.push_back(std::move(row));
  }
  return FormatCsvCells(columns, rows);
}

void WriteBranchCsv(const std::string& path, const Branch& branch) {
  WriteFileAtomically(path, BranchToCsv(branch));
}

}  // namespace hybridgait
