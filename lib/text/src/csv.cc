#include "hybridgait/text/csv.h"

#include <cmath>
#include <cstdio>
#include <set>

#include "hybridgait/core/errors.h"
#include "hybridgait/text/atomic_file.h"

namespace hybridgait {
namespace {

std::string QuoteName(const std::string& name) {
  if (name.find_first_of(",\"\r\n") == std::string::npos) return name;
  std::string quoted = "\"";
  for (const char c : name) {
    if (c == '"') quoted += '"';  // RFC 4180: a quote inside a quoted field is doubled
    quoted += c;
  }
  return quoted + "\"";
}

// The header line: names checked (non-empty, each once) and quoted where needed.
std::string Header(const std::vector<std::string>& columns) {
  Require(!columns.empty(), "FormatCsv: no columns; give at least one column name");
  std::set<std::string> seen;
  for (const std::string& name : columns) {
    Require(!name.empty(), "FormatCsv: empty column name; give every column a name");
    Require(seen.insert(name).second,
            "FormatCsv: column name '" + name + "' appears twice; name each column once");
  }
  std::string out;
  for (size_t c = 0; c < columns.size(); ++c) {
    if (c > 0) out += ',';
    out += QuoteName(columns[c]);
  }
  return out + '\n';
}

}  // namespace

std::string FormatCsvNumber(double x) {
  Require(std::isfinite(x), "FormatCsvNumber: refusing to write the non-finite value " +
                                std::to_string(x) + " as a result; check the result's status");
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

std::string FormatCsvCell(double x) { return std::isfinite(x) ? FormatCsvNumber(x) : std::string(); }

std::string FormatCsv(const std::vector<std::string>& columns,
                      const Eigen::Ref<const Eigen::MatrixXd>& rows) {
  Require(!columns.empty(), "FormatCsv: no columns; give at least one column name");
  Require(static_cast<size_t>(rows.cols()) == columns.size(),
          "FormatCsv: " + std::to_string(columns.size()) + " column names for rows of " +
              std::to_string(rows.cols()) + " values; give one name per column");
  std::string out = Header(columns);
  for (Eigen::Index r = 0; r < rows.rows(); ++r) {
    for (Eigen::Index c = 0; c < rows.cols(); ++c) {
      Require(std::isfinite(rows(r, c)),
              "FormatCsv: row " + std::to_string(r) + ", column '" +
                  columns[static_cast<size_t>(c)] + "' is " + std::to_string(rows(r, c)) +
                  "; a non-finite value is never written as a result; check the result's status");
    }
  }

  out.reserve(static_cast<size_t>(rows.rows() + 1) * static_cast<size_t>(rows.cols()) * 24);
  char buffer[32];
  for (Eigen::Index r = 0; r < rows.rows(); ++r) {
    for (Eigen::Index c = 0; c < rows.cols(); ++c) {
      if (c > 0) out += ',';
      std::snprintf(buffer, sizeof buffer, "%.17g", rows(r, c));
      out += buffer;
    }
    out += '\n';
  }
  return out;
}

std::string FormatCsvCells(const std::vector<std::string>& columns,
                           const std::vector<std::vector<std::string>>& rows) {
  std::string out = Header(columns);
  for (size_t r = 0; r < rows.size(); ++r) {
    Require(rows[r].size() == columns.size(),
            "FormatCsvCells: row " + std::to_string(r) + " has " + std::to_string(rows[r].size()) +
                " cells for " + std::to_string(columns.size()) + " columns; give one per column");
    for (size_t c = 0; c < rows[r].size(); ++c) {
      if (c > 0) out += ',';
      out += rows[r][c];
    }
    out += '\n';
  }
  return out;
}

void WriteCsvFile(const std::string& path, const std::vector<std::string>& columns,
                  const Eigen::Ref<const Eigen::MatrixXd>& rows) {
  CheckWritablePath(path);
  WriteFileAtomically(path, FormatCsv(columns, rows));
}

}  // namespace hybridgait
