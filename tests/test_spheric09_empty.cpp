// SPHERIC benchmark test 9, empty tank (validation-cases.md C): the shipped case
// cases/spheric09_tld_empty.json, the rigid system alone rolled by the measured moving mass, must
// reach a largest |roll| up to 30 s within 5% of the measured empty-tank column (35.9 deg) of
// cases/data/spheric09_tld/T_1-94_A100mm.txt. The phase error against the measurement is computed
// two ways and printed: the phase of the forcing-frequency component fitted over 20-30 s, and the
// lag that maximises the cross-correlation.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "rigid_test_support.hpp"
#include "spheric09_data.hpp"

using slosh::framework::ExitCode;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr double kForcingPeriod = 1.94;  // s, the moving mass's period (validation-cases.md C)
constexpr double kCompareUntil = 30.0;   // s

using Measured = slosh::test::Spheric09Record;

/// Columns 1 (time) and 6 (empty-tank roll, deg) of the data file.
Measured read_measured(const std::string& file) { return slosh::test::read_spheric09(file, 6); }

/// Amplitude and phase (rad) of a sin(w t) + b cos(w t) + c fitted to y over [t0, t1] by least
/// squares: y ~ A sin(w t + phase).
std::pair<double, double> fit_harmonic(const std::vector<double>& t, const std::vector<double>& y,
                                       double w, double t0, double t1) {
  double M[3][3] = {}, r[3] = {};
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t0 || t[i] > t1) continue;
    const double f[3] = {std::sin(w * t[i]), std::cos(w * t[i]), 1.0};
    for (int a = 0; a < 3; ++a) {
      r[a] += f[a] * y[i];
      for (int b = 0; b < 3; ++b) M[a][b] += f[a] * f[b];
    }
  }
  // Gaussian elimination on the 3 x 3 normal equations (well conditioned over 5 periods).
  for (int k = 0; k < 3; ++k)
    for (int i = k + 1; i < 3; ++i) {
      const double q = M[i][k] / M[k][k];
      for (int j = k; j < 3; ++j) M[i][j] -= q * M[k][j];
      r[i] -= q * r[k];
    }
  double x[3];
  for (int i = 2; i >= 0; --i) {
    double s = r[i];
    for (int j = i + 1; j < 3; ++j) s -= M[i][j] * x[j];
    x[i] = s / M[i][i];
  }
  return {std::hypot(x[0], x[1]), std::atan2(x[1], x[0])};
}

}  // namespace

TEST(Spheric09Empty, LargestRollWithinFivePercentOfTheMeasurement) {
  const std::string cases = std::string(SLOSH_SOURCE_DIR) + "/cases";
  const auto raw = slosh::framework::read_json_file(cases + "/spheric09_tld_empty.json");
  ASSERT_FALSE(raw["modules"].dump().find("\"mps\"") != std::string::npos)
      << "the empty case has no fluid module";
  const auto run = slosh::test::run_case(raw, "spheric09_empty", cases);
  ASSERT_EQ(run.code, ExitCode::completed);

  const auto csv = slosh::test::read_csv(run.folder + "/rigid.csv");
  const auto measured = read_measured(cases + "/data/spheric09_tld/T_1-94_A100mm.txt");
  const auto& t = csv["time"];
  std::vector<double> sim_deg;
  double sim_max = 0.0, sim_at = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    sim_deg.push_back(csv["theta"][i] * kDeg);
    if (t[i] <= kCompareUntil + 1e-9 && std::abs(sim_deg.back()) > sim_max) {
      sim_max = std::abs(sim_deg.back());
      sim_at = t[i];
    }
  }
  double meas_max = 0.0, meas_at = 0.0;
  for (std::size_t i = 0; i < measured.time.size(); ++i)
    if (measured.time[i] <= kCompareUntil && std::abs(measured.roll_deg[i]) > meas_max) {
      meas_max = std::abs(measured.roll_deg[i]);
      meas_at = measured.time[i];
    }
  const double peak_error = sim_max / meas_max - 1.0;

  // Phase of the forcing-frequency component over the last five periods before 30 s.
  const double w = 2.0 * std::numbers::pi / kForcingPeriod;
  const auto [amp_s, ph_s] = fit_harmonic(t, sim_deg, w, 20.0, kCompareUntil);
  const auto [amp_m, ph_m] = fit_harmonic(measured.time, measured.roll_deg, w, 20.0, kCompareUntil);
  double phase_error = (ph_s - ph_m) * kDeg;  // positive: the simulation leads
  phase_error -= 360.0 * std::round(phase_error / 360.0);
  // Cross-correlation lag over 2-29 s on the common 1 kHz grid (both series sample t = k ms).
  ASSERT_GE(sim_deg.size(), 29001u);
  int best_lag = 0;
  double best = -1e300;
  for (int lag = -300; lag <= 300; ++lag) {
    double s = 0.0;
    for (int i = 2000; i < 29000; ++i)
      s += sim_deg[static_cast<std::size_t>(i + lag)] *
           measured.roll_deg[static_cast<std::size_t>(i)];
    if (s > best) {
      best = s;
      best_lag = lag;
    }
  }
  std::printf(
      "SPHERIC 9 empty: largest |roll| up to 30 s %.3f deg at %.3f s, measured %.3f deg at %.3f s: "
      "error %+.2f%%\n",
      sim_max, sim_at, meas_max, meas_at, 100.0 * peak_error);
  std::printf(
      "SPHERIC 9 empty: forcing-frequency component over 20-30 s: amplitude %.3f deg (measured "
      "%.3f), "
      "phase error %+.2f deg = %+.1f ms of the %.2f s period (positive: simulation leads)\n",
      amp_s, amp_m, phase_error, phase_error / 360.0 * kForcingPeriod * 1e3, kForcingPeriod);
  std::printf("SPHERIC 9 empty: cross-correlation lag %+d ms (positive: simulation lags)\n",
              best_lag);

  EXPECT_LT(std::abs(peak_error), 0.05);
  // Not asked for by the issue, but a timing drift would show the equation or its forcing is
  // wrong: 5 deg of phase is 27 ms of the 1.94 s period.
  EXPECT_LT(std::abs(phase_error), 5.0);
  EXPECT_NEAR(
      run.summary["rigid"]["tank"]["degrees_of_freedom"]["theta"]["max_abs_deg"].get<double>(),
      sim_max, 1e-9);
}
