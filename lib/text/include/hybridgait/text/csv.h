// CSV results: one header line of column names, then one line per row of numbers.
//
// Numbers are printed with %.17g, so that reading them back gives the same doubles bit for bit.
// A non-finite number is never written as if it were a result: formatting refuses it (throws
// InvalidArgument naming the row and column), so the caller must check the result's status first.
// Names that contain a comma, a quote or a line break are quoted as in RFC 4180.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace hybridgait {

// "%.17g" of a finite x. Throws InvalidArgument if x is not finite.
std::string FormatCsvNumber(double x);

// FormatCsvNumber of a finite x; an empty cell (an empty string) for a non-finite one, a value that
// is not defined (a multiplier a point has none of).
std::string FormatCsvCell(double x);

// The whole CSV text: `columns` as the header, then the rows of `rows` (rows.cols() must equal
// columns.size()). Lines end with '\n'. Throws InvalidArgument on a size mismatch, an empty or
// repeated column name, or a non-finite entry ("row 3, column 'dphi' is nan; ...").
std::string FormatCsv(const std::vector<std::string>& columns,
                      const Eigen::Ref<const Eigen::MatrixXd>& rows);

// The same header line, then rows of cells already formatted (numbers by FormatCsvNumber, an
// empty cell for a value that is not defined, a word such as "true"); each row must have one cell
// per column. For tables that mix numbers with such cells (a continuation branch).
std::string FormatCsvCells(const std::vector<std::string>& columns,
                           const std::vector<std::vector<std::string>>& rows);

// FormatCsv, then WriteFileAtomically(path, ...). Nothing is written if formatting fails.
void WriteCsvFile(const std::string& path, const std::vector<std::string>& columns,
                  const Eigen::Ref<const Eigen::MatrixXd>& rows);

}  // namespace hybridgait
