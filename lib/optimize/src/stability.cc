#include "hybridgait/optimize/stability.h"

#include <cmath>
#include <limits>
#include <string>

#include "hybridgait/core/errors.h"

namespace hybridgait {

double SpectralRadiusBound(const Eigen::Ref<const Eigen::MatrixXd>& m, int k) {
  Require(m.rows() == m.cols(), "the stability measure needs a square matrix, not " +
                                    std::to_string(m.rows()) + " x " + std::to_string(m.cols()));
  Require(k >= 1 && (k & (k - 1)) == 0,
          "the stability measure's power " + std::to_string(k) + " is not a power of two");
  if (!m.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  // M^(2^j) = exp(log_scale) a with ||a||_F = 1.
  double norm = m.norm();
  if (norm == 0) return 0;
  Eigen::MatrixXd a = m / norm;
  double log_scale = std::log(norm);
  for (int power = 1; power < k; power *= 2) {
    a = (a * a).eval();
    norm = a.norm();
    if (norm == 0) return 0;
    a /= norm;
    log_scale = 2 * log_scale + std::log(norm);
  }
  return std::exp(log_scale / k);
}

}  // namespace hybridgait
