// Short regressions of the seed's study cases (issue 5): SPHERIC 10 lateral water at the
// quick-start resolution against the measured S1 record, and Kishev et al.'s sway case B at a
// coarse resolution. The full-length studies are in docs/validation.md (tools/slosh-study).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "mps_runs.hpp"

using namespace slosh::test;  // NOLINT(google-build-using-namespace): test helpers

namespace {

struct Series {
  std::vector<double> t, v;
};

/// The SPHERIC 10 release: a URL line, a header, then (time, Pa) rows as min/max pairs per
/// ~5 ms window, not in time order (cases/data/spheric10/README.md): sorted here.
Series read_spheric10(const std::string& file) {
  std::ifstream in(file);
  EXPECT_TRUE(in.good()) << file;
  std::vector<std::pair<double, double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    double a = 0.0, b = 0.0;
    if (ss >> a >> b) rows.emplace_back(a, b);
  }
  std::stable_sort(rows.begin(), rows.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  Series s;
  for (const auto& [a, b] : rows) {
    s.t.push_back(a);
    s.v.push_back(b);
  }
  return s;
}

/// Pearson's correlation of two series of the same length.
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0.0, mb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i] / n;
    mb += b[i] / n;
  }
  double ab = 0.0, aa = 0.0, bb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += (a[i] - ma) * (b[i] - mb);
    aa += (a[i] - ma) * (a[i] - ma);
    bb += (b[i] - mb) * (b[i] - mb);
  }
  return ab / std::sqrt(aa * bb);
}

std::pair<double, double> peak_in(const std::vector<double>& t, const std::vector<double>& v,
                                  double t0, double t1) {
  double best = -1e300, at = NAN;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1 && v[i] > best) {
      best = v[i];
      at = t[i];
    }
  return {best, at};
}

}  // namespace

// cases/spheric10_lateral_water_coarse.json (l0 = 6 mm, 15 particles of depth), rolled by the
// experiment's measured motion (cases/data/spheric10/README.md), the first 2.8 s, one thread.
// Four checks against the measured S1 record:
// - the quasi-static rise as the left wall first goes down (no impact, 0.2-1.4 s): the largest
//   0.1 s mean of S1 within 25% of the measured one (347 Pa). Measured here: 297 Pa (-14%).
//   25%: the 6 mm sensor averages particles within 12 mm of a point 31 mm below the tilted
//   surface, and its free-surface particles hold p = 0 half a spacing below the true surface
//   (rho g l0 / 2 = 29 Pa);
// - the shape in time: the 0.1 s means of S1 from 0.2 to 2.8 s (26 bins: the rise, the dry
//   wall, the impact and the plateau after it) correlate with the measured ones by at least
//   0.85. Measured here: 0.935; with the nominal sine and an assumed 0.4 s ramp-in that the
//   case used before, whose impact came 0.1 s early, 0.662 (a 3 s run, the same bins);
// - the first impact peak (1.9-2.8 s) between 0.5 and 1.5 times the mean of 100 repeats,
//   37.1 mbar. The experiment's own scatter is 20% (7.3 mbar); a peak is a sub-millisecond
//   event that a 6 mm sensor smooths (34.0 mbar here);
// - the impact time within 0.1 s of the released run's 2.375 s (measured here: 2.412 s; with
//   the nominal sine 2.272 s).
// No particle crosses a wall and |volume drift| stays under 1%.
TEST(Spheric10LateralCoarse, S1RiseAndFirstImpactAgainstTheMeasurement) {
  TempDir dir("spheric10-coarse");
  const auto s = run_shipped_case("spheric10_lateral_water_coarse", dir.path().string(),
                                  {"simulation.end_time=2.8", "simulation.snapshot_interval=0",
                                   "simulation.threads=1"});
  ASSERT_EQ(s.at("end_reason"), "completed");
  EXPECT_EQ(s.at("mps").at("wall_crossings").get<int>(), 0);
  EXPECT_LE(std::abs(s.at("volume_drift").get<double>()), 0.01);
  const auto sensors = read_csv(dir / "sensors.csv");
  const auto t = sensors.numbers("time [s]");
  const auto p = sensors.numbers("S1 [Pa]");
  const auto m = read_spheric10(source_path("cases/data/spheric10/lateral_water_1x_S1_pressure_minmax.txt"));
  auto bins = [](const std::vector<double>& tt, const std::vector<double>& v, double t1) {
    std::vector<double> b;
    for (int k = 0; 0.2 + 0.1 * k < t1 - 1e-9; ++k) b.push_back(mean_of(v, tt, 0.2 + 0.1 * k, 0.3 + 0.1 * k));
    return b;
  };
  const auto sim = bins(t, p, 2.8), measured = bins(m.t, m.v, 2.8);
  ASSERT_EQ(sim.size(), 26U);
  const auto rise_of = [](const std::vector<double>& b) { return *std::max_element(b.begin(), b.begin() + 12); };
  const double rise = rise_of(sim), rise_measured = rise_of(measured);
  EXPECT_GT(rise_measured, 300.0) << "the measured record is not what the README describes";
  EXPECT_NEAR(rise / rise_measured, 1.0, 0.25)
      << "quasi-static S1 " << rise << " Pa, measured " << rise_measured << " Pa";
  const double corr = correlation(sim, measured);
  EXPECT_GE(corr, 0.85) << "the 0.1 s means of S1 do not follow the measured record in time";
  const auto [peak, peak_t] = peak_in(t, p, 1.9, 2.8);
  std::printf("SPHERIC 10 coarse: S1 rise %.0f Pa (measured %.0f); 0.1 s means correlate %.3f with "
              "the record; first peak %.0f Pa at %.3f s (measured 3710 +- 730 Pa, released run "
              "2.375 s)\n",
              rise, rise_measured, corr, peak, peak_t);
  EXPECT_GT(peak, 0.5 * 3710.0);
  EXPECT_LT(peak, 1.5 * 3710.0);
  EXPECT_NEAR(peak_t, 2.375, 0.1);
}

// cases/kishev_sway_case_b.json at l0 = 4 mm (30 particles of depth), the ramp period
// (1.2 s). No data of this experiment are available here, so the check is
// physical: while the forcing ramps in (t < T = 1.175 s) the wave at the left wall is long
// against the depth (k h = 0.63 for the first mode), so the pressure at point A, on the wall at
// the still-water level, is hydrostatic under the local surface: p_A = rho g max(eta, 0) with
// eta from the gauge 10 mm from the wall. Mean |p_A - rho g max(eta, 0)| over the ramp within
// 35% of the mean rho g max(eta, 0). Measured: 0.245. 35%, because the wave is not gentle: it
// rises 73 mm at the wall (0.6 of the fill) by the end of the ramp, where the vertical
// acceleration of the run-up makes the pressure non-hydrostatic, and the sensor averages over
// 2 l0 = 8 mm around A. A sensor in the wrong place or a pressure off by a factor fails it. The
// run completes, no particle crosses a wall and |drift| <= 1%.
TEST(KishevSwayB, PressureAtTheStillWaterLevelIsHydrostaticDuringTheRamp) {
  TempDir dir("kishev-b");
  const auto s = run_shipped_case("kishev_sway_case_b", dir.path().string(),
                                  {"modules[fluid].particle_spacing=0.004", "simulation.end_time=1.2",
                                   "simulation.snapshot_interval=0", "simulation.threads=1"});
  ASSERT_EQ(s.at("end_reason"), "completed");
  EXPECT_EQ(s.at("mps").at("wall_crossings").get<int>(), 0);
  EXPECT_LE(std::abs(s.at("volume_drift").get<double>()), 0.01);
  const auto sensors = read_csv(dir / "sensors.csv");
  const auto gauges = read_csv(dir / "gauges.csv");
  const auto t = sensors.numbers("time [s]");
  const auto pa = sensors.numbers("A [Pa]");
  const auto tg = gauges.numbers("time [s]");
  const auto left = gauges.numbers("left [m]");
  ASSERT_EQ(t.size(), tg.size());
  double diff = 0.0, ref = 0.0, eta_max = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 0.2 || t[i] > 1.175) continue;
    const double eta = left[i] - 0.12;
    eta_max = std::max(eta_max, eta);
    const double hydro = kRho * kG * std::max(eta, 0.0);
    diff += std::abs(pa[i] - hydro);
    ref += hydro;
  }
  std::printf("Kishev B: mean |p_A - rho g eta+| / mean rho g eta+ = %.3f over the ramp; largest "
              "eta at the wall %.1f mm\n",
              diff / ref, 1000.0 * eta_max);
  EXPECT_GT(eta_max, 0.005) << "the ramp should raise the water at the wall";
  EXPECT_LT(diff / ref, 0.35);
}
