#pragma once
// Least-squares fits of sinusoids of known frequencies to a time series, for the tests that
// compare a forced response with theory or measurement: y(t) ~ c + sum_k (a_k sin w_k t +
// b_k cos w_k t) over [t0, t1]. A forced response is read off its own frequency with the free
// modes (their frequencies in `omegas` too) fitted out, not from peaks (validation-cases.md A4).
#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace slosh::test {

struct SinusoidFit {
  std::vector<double> sin_coefficient, cos_coefficient;  ///< a_k, b_k, one per omega
  double constant = 0.0;
  double rms_residual = 0.0;
  std::size_t samples = 0;
  /// Amplitude and phase of component k: a sin + b cos = A sin(w t + phase).
  [[nodiscard]] double amplitude(std::size_t k) const {
    return std::hypot(sin_coefficient[k], cos_coefficient[k]);
  }
  [[nodiscard]] double phase(std::size_t k) const {
    return std::atan2(cos_coefficient[k], sin_coefficient[k]);
  }
};

/// Fits c + sum_k (a_k sin w_k t + b_k cos w_k t) to the samples with t in [t0, t1].
inline SinusoidFit fit_sinusoids(const std::vector<double>& t, const std::vector<double>& y,
                                 const std::vector<double>& omegas, double t0, double t1) {
  const auto m = static_cast<Eigen::Index>(2 * omegas.size() + 1);
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) rows.push_back(i);
  if (rows.size() < static_cast<std::size_t>(3 * m))
    throw std::runtime_error("fit_sinusoids: too few samples in the window");
  Eigen::MatrixXd a(static_cast<Eigen::Index>(rows.size()), m);
  Eigen::VectorXd b(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto ri = static_cast<Eigen::Index>(r);
    const double ti = t[rows[r]];
    for (std::size_t k = 0; k < omegas.size(); ++k) {
      a(ri, static_cast<Eigen::Index>(2 * k)) = std::sin(omegas[k] * ti);
      a(ri, static_cast<Eigen::Index>(2 * k + 1)) = std::cos(omegas[k] * ti);
    }
    a(ri, m - 1) = 1.0;
    b(ri) = y[rows[r]];
  }
  const Eigen::VectorXd x = a.colPivHouseholderQr().solve(b);
  SinusoidFit f;
  for (std::size_t k = 0; k < omegas.size(); ++k) {
    f.sin_coefficient.push_back(x(static_cast<Eigen::Index>(2 * k)));
    f.cos_coefficient.push_back(x(static_cast<Eigen::Index>(2 * k + 1)));
  }
  f.constant = x(m - 1);
  f.rms_residual = std::sqrt((a * x - b).squaredNorm() / static_cast<double>(rows.size()));
  f.samples = rows.size();
  return f;
}

}  // namespace slosh::test
