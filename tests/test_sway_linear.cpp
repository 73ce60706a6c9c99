// Small-amplitude forced sway against Faltinsen's linear steady solution (validation-cases.md
// A4; Faltinsen 1978): cases/sway_linear.json, A / L = 0.01, omega = 0.696 omega_1. The forced
// part of the antisymmetric free-surface elevation at the gauges, (right - left) / 2, is fitted
// by least squares on sin/cos at the forcing frequency together with sin/cos at the first free
// mode (its frequency scanned over +-10% of linear theory: the particle model's own free
// frequency differs by a few per cent) and a constant, over the window after the quintic ramp-in.
// Theory is evaluated at the gauges' abscissae. The free surface must be in phase with the
// forcing displacement: eta ~ +sin(omega t) at the right wall below resonance.
//
// test_sway_linear (default suite, `physics`): l0 = 12.5 mm (20 particles per depth), 0.5 s of
//   relaxation and 3 forcing periods after the ramp; a regression with a looser bound (below).
// test_sway_linear_long (`long`, opt-in): the case as shipped, l0 = 5 mm, 6.5 periods after the
//   ramp: the issue's 10% criterion. Its run folder stays in test_output/sway_linear_long. And the
//   shallow 0.9 m tank at l0 = 4 mm (about 12 minutes on one thread).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "harmonic_fit.hpp"
#include "rigid_test_support.hpp"

using slosh::framework::ExitCode;
using slosh::framework::Json;

namespace {

constexpr double kG = 9.81;
constexpr double kPi = std::numbers::pi;

struct SwayCase {
  double length, depth, amplitude, period, ramp, left_x, right_x;
};

SwayCase read_sway_case(const Json& c) {
  const auto& rigid = c["modules"][0];
  const auto& fluid = c["modules"][1];
  const auto& s = rigid["motion"]["x"]["sinusoid"];
  return {fluid["scene"]["tank"]["length"].get<double>(),
          fluid["scene"]["fluid_blocks"][0]["y"][1].get<double>(),
          s["amplitude"].get<double>(),
          s["period"].get<double>(),
          s["ramp_duration"].get<double>(),
          fluid["gauges"][0]["x"].get<double>(),
          fluid["gauges"][1]["x"].get<double>()};
}

/// Faltinsen's steady elevation amplitude at x (from the tank centre): eta = E(x) sin(omega t).
double faltinsen_amplitude(const SwayCase& c, double x) {
  const double w = 2.0 * kPi / c.period;
  double sum = 0.0;
  for (int n = 0; n < 400; ++n) {
    const double k = (2 * n + 1) * kPi / c.length;
    const double wn2 = kG * k * std::tanh(k * c.depth);
    const double b = 4.0 * (n % 2 == 0 ? 1.0 : -1.0) / (c.length * k * k);
    sum += b * wn2 / (wn2 - w * w) * std::sin(k * x);
  }
  return c.amplitude * w * w / kG * sum;
}

double first_mode_omega(const SwayCase& c) {
  const double k = kPi / c.length;
  return std::sqrt(kG * k * std::tanh(k * c.depth));
}

struct SwayResult {
  double theory, amplitude, phase_deg, free_amplitude, free_omega_ratio, rms, wall_s;
};

SwayResult run_and_fit(const std::vector<std::string>& overrides, const std::string& name) {
  const std::string cases = std::string(SLOSH_SOURCE_DIR) + "/cases";
  auto raw = slosh::framework::read_json_file(cases + "/sway_linear.json");
  for (const auto& o : overrides) slosh::framework::apply_override(raw, o);
  const SwayCase c = read_sway_case(raw);
  const auto run = slosh::test::run_case(raw, name, cases);
  EXPECT_EQ(run.code, ExitCode::completed) << run.summary.dump(2);
  const auto g = slosh::test::read_csv(run.folder + "/gauges.csv");
  std::vector<double> anti;
  for (std::size_t i = 0; i < g.rows(); ++i) anti.push_back(0.5 * (g["right"][i] - g["left"][i]));
  const double end = g["time"].back();
  const double w = 2.0 * kPi / c.period, w1 = first_mode_omega(c);

  // Scan the free mode's frequency; keep the fit with the smallest residual.
  slosh::test::SinusoidFit best;
  double best_ratio = 1.0;
  for (double ratio = 0.90; ratio <= 1.1001; ratio += 0.0025) {
    const auto f = slosh::test::fit_sinusoids(g["time"], anti, {w, ratio * w1}, c.ramp, end);
    if (best.samples == 0 || f.rms_residual < best.rms_residual) {
      best = f;
      best_ratio = ratio;
    }
  }
  SwayResult r;
  r.theory = faltinsen_amplitude(c, c.right_x - 0.5 * c.length);
  r.amplitude = best.amplitude(0);
  r.phase_deg = best.phase(0) * 180.0 / kPi;
  r.free_amplitude = best.amplitude(1);
  r.free_omega_ratio = best_ratio;
  r.rms = best.rms_residual;
  r.wall_s = run.summary["wall_time_s"].get<double>();
  std::printf(
      "sway %s: A/L = %.4f, omega/omega_1 = %.3f; fit over %.2f-%.2f s (%zu samples)\n"
      "  forced amplitude at the gauges %.3f mm, Faltinsen %.3f mm: ratio %.3f (error %+.1f%%)\n"
      "  phase %+.1f deg against the forcing displacement (theory 0)\n"
      "  free first mode %.3f mm at %.4f omega_1(theory); rms residual %.3f mm; wall %.0f s\n",
      name.c_str(), c.amplitude / c.length, w / w1, c.ramp, end, best.samples, 1e3 * r.amplitude,
      1e3 * r.theory, r.amplitude / r.theory, 100.0 * (r.amplitude / r.theory - 1.0), r.phase_deg,
      1e3 * r.free_amplitude, r.free_omega_ratio, 1e3 * r.rms, r.wall_s);
  return r;
}

}  // namespace

// The theory checks run in the default suite only: the long binary is built from this file
// too, and two tests of one name would share their labels in ctest.
#ifndef SLOSH_LONG_RUN
TEST(SwayTheory, FaltinsenSeriesIsTheQuasiStaticTiltAtLowFrequency) {
  // omega -> 0: the surface tilts with the tank's acceleration, eta = (A omega^2 / g) x.
  SwayCase c{0.5, 0.25, 0.005, 1000.0, 0.0, 0.0, 0.0};
  const double w = 2.0 * kPi / c.period;
  for (double x : {0.05, 0.15, 0.2}) {
    EXPECT_NEAR(faltinsen_amplitude(c, x) / (c.amplitude * w * w / kG * x), 1.0, 2e-3) << x;
  }
}

TEST(SwayLinear, CoarseForcedAmplitudeRegression) {
  const auto r = run_and_fit(
      {"modules[fluid].particle_spacing=0.0125", "modules[fluid].scene.relaxation.duration=0.5",
       "simulation.end_time=6.0", "simulation.snapshot_interval=0"},
      "sway_linear_coarse");
  // At 20 particles per depth the wall elevation (6 mm) is half a particle spacing, and the
  // gauge reads the top particle of a 25 mm wide strip: 20% is the regression bound here; the
  // 10% criterion of the issue is the long run's (5 mm).
  EXPECT_NEAR(r.amplitude / r.theory, 1.0, 0.20);
  EXPECT_LT(std::abs(r.phase_deg), 20.0);  // in phase: the sign of the frame's sway term
}
#else
TEST(SwayLinear, ForcedAmplitudeWithinTenPercentOfFaltinsen) {
  const auto r = run_and_fit({}, "sway_linear_long");
  EXPECT_NEAR(r.amplitude / r.theory, 1.0, 0.10);
  EXPECT_LT(std::abs(r.phase_deg), 10.0);
}

TEST(SwayLinear, ShallowTankWithinTenPercentOfFaltinsen) {
  // The SPHERIC 9 tank's shape (L = 0.9 m, h = 92 mm, h / L = 0.10) at the horizontal acceleration
  // of a 0.5 deg tilt (A = 13.55 mm, A / L = 0.015), T = 2.5 s = 0.78 T1: the gentle shallow flow
  // whose response the default preset halves (docs/mps-method.md, section 3). With the case's
  // settled `standard` form it needs 23 rows of particles (l0 = 4 mm): at 15 rows (6 mm) the
  // same run gives 0.81 of theory.
  const auto r = run_and_fit(
      {"modules[fluid].scene.tank.length=0.9", "modules[fluid].scene.tank.height=0.51",
       "modules[fluid].scene.fluid_blocks[0].x=[0,0.9]",
       "modules[fluid].scene.fluid_blocks[0].y=[0,0.092]", "modules[fluid].particle_spacing=0.004",
       R"(modules[fluid].gauges=[{"name":"left","x":0.033},{"name":"right","x":0.867}])",
       "modules[tank].motion.x.sinusoid.period=2.5",
       "modules[tank].motion.x.sinusoid.amplitude=0.01355",
       "modules[tank].motion.x.sinusoid.ramp_duration=5", "simulation.end_time=20",
       "simulation.snapshot_interval=0", "simulation.threads=1"},
      "sway_linear_shallow_long");
  EXPECT_NEAR(r.amplitude / r.theory, 1.0, 0.10);
  // 0.936 and -7.7 deg measured (one run): the lag is the shallow flow's numerical damping at
  // 23 rows; 15 deg bounds it
  EXPECT_LT(std::abs(r.phase_deg), 15.0);
}
#endif
