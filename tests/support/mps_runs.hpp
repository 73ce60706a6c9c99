#pragma once
// Helpers of the MPS physics regressions: run a shipped case, and the series measures the
// checks and docs share (running-mean noise, fitted frequency).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "slosh/framework/case.hpp"
#include "slosh/framework/kernel.hpp"
#include "test_support.hpp"

namespace slosh::test {

namespace fw = slosh::framework;

inline constexpr double kRho = 998.2, kG = 9.81;

/// Runs cases/NAME.json with overrides, outputs in `out`; returns the summary.
inline fw::Json run_shipped_case(const std::string& name, const std::string& out,
                          const std::vector<std::string>& overrides = {}) {
  const auto file = slosh::test::source_path("cases/" + name + ".json");
  auto cfg = fw::load_case(file, overrides);
  fw::RunOptions o;
  o.case_name = name;
  o.case_dir = slosh::test::source_path("cases");
  o.output_dir = out;
  o.quiet = true;
  fw::Simulation sim(cfg, o);
  EXPECT_EQ(sim.run(), fw::ExitCode::completed) << sim.summary().dump(2);
  return sim.summary();
}

inline double mean_of(const std::vector<double>& v, const std::vector<double>& t, double from, double to) {
  double s = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (t[i] >= from && t[i] <= to) {
      s += v[i];
      ++n;
    }
  return n ? s / static_cast<double>(n) : NAN;
}

/// Standard deviation of a series about its running mean over `window` seconds, in [from, to]
/// (the noise measure of docs/pressure-noise.md).
inline double noise_of(const std::vector<double>& v, const std::vector<double>& t, double window, double from,
                double to) {
  double sum = 0.0, sum2 = 0.0;
  std::size_t n = 0;
  std::size_t lo = 0, hi = 0;
  double acc = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    while (hi < v.size() && t[hi] <= t[i] + 0.5 * window) acc += v[hi++];
    while (lo < hi && t[lo] < t[i] - 0.5 * window) acc -= v[lo++];
    if (t[i] < from || t[i] > to || t[i] - 0.5 * window < t.front() || t[i] + 0.5 * window > t.back()) continue;
    const double d = v[i] - acc / static_cast<double>(hi - lo);
    sum += d;
    sum2 += d * d;
    ++n;
  }
  if (n < 2) return NAN;
  const double m = sum / static_cast<double>(n);
  return std::sqrt(std::max(0.0, sum2 / static_cast<double>(n) - m * m));
}

/// Least-squares fit of e(t) ~ a sin(w t) + b cos(w t) + c over a frequency window: the
/// frequency with the smallest residual, refined by golden section.
inline double fitted_frequency(const std::vector<double>& t, const std::vector<double>& e, double w_lo, double w_hi) {
  auto residual = [&](double w) {
    double s11 = 0, s12 = 0, s13 = 0, s22 = 0, s23 = 0, s33 = 0, r1 = 0, r2 = 0, r3 = 0, ee = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double a = std::sin(w * t[i]), b = std::cos(w * t[i]);
      s11 += a * a; s12 += a * b; s13 += a; s22 += b * b; s23 += b; s33 += 1.0;
      r1 += a * e[i]; r2 += b * e[i]; r3 += e[i]; ee += e[i] * e[i];
    }
    // solve the 3x3 normal equations by Cramer's rule
    const double det = s11 * (s22 * s33 - s23 * s23) - s12 * (s12 * s33 - s23 * s13) + s13 * (s12 * s23 - s22 * s13);
    const double x1 = (r1 * (s22 * s33 - s23 * s23) - s12 * (r2 * s33 - s23 * r3) + s13 * (r2 * s23 - s22 * r3)) / det;
    const double x2 = (s11 * (r2 * s33 - s23 * r3) - r1 * (s12 * s33 - s23 * s13) + s13 * (s12 * r3 - r2 * s13)) / det;
    const double x3 = (s11 * (s22 * r3 - r2 * s23) - s12 * (s12 * r3 - r2 * s13) + r1 * (s12 * s23 - s22 * s13)) / det;
    return ee - (x1 * r1 + x2 * r2 + x3 * r3);
  };
  double best = w_lo, best_r = residual(w_lo);
  for (int k = 1; k <= 400; ++k) {
    const double w = w_lo + (w_hi - w_lo) * k / 400.0;
    const double r = residual(w);
    if (r < best_r) { best_r = r; best = w; }
  }
  double a = best - (w_hi - w_lo) / 400.0, b = best + (w_hi - w_lo) / 400.0;
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int k = 0; k < 60; ++k) {
    const double c = b - phi * (b - a), d = a + phi * (b - a);
    if (residual(c) < residual(d)) b = d; else a = c;
  }
  return 0.5 * (a + b);
}

inline std::vector<std::pair<double, double>> read_pairs(const std::string& file) {
  std::ifstream in(file);
  std::vector<std::pair<double, double>> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::string a, b;
    ss >> a >> b;
    if (a == "NaN" || a == "nan") continue;
    out.emplace_back(std::stod(a), std::stod(b));
  }
  return out;
}

}  // namespace slosh::test
