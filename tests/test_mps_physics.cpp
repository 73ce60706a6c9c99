// Short physics regressions of the shipped MPS cases (issue 3, Verification): each runs a case
// file as a user would and checks it against theory or measurement with a stated tolerance.
#include <gtest/gtest.h>

#include "mps_runs.hpp"

using namespace slosh::test;  // NOLINT(google-build-using-namespace): test helpers
namespace fw = slosh::framework;

// cases/hydrostatic.json (H = 50 l0), default preset: floor pressure within 3% of rho g H over
// the last quarter, vertical load within 2% of rho g V b, no wall crossing, |drift| <= 1%.
TEST(HydrostaticTank, FloorPressureLoadAndVolume) {
  TempDir dir("hydrostatic");
  const auto s = run_shipped_case("hydrostatic", dir.path().string());
  const double H = 0.2, V = 0.4 * 0.2, b = 1.0;
  const auto sensors = read_csv(dir / "sensors.csv");
  const auto t = sensors.numbers("time [s]");
  const double T = t.back();
  const double floor = mean_of(sensors.numbers("floor_middle [Pa]"), t, 0.75 * T, T);
  EXPECT_NEAR(floor / (kRho * kG * H), 1.0, 0.03) << "floor " << floor << " Pa";
  const auto loads = read_csv(dir / "loads.csv");
  const double fy = mean_of(loads.numbers("force_y [N]"), loads.numbers("time [s]"), 0.75 * T, T);
  EXPECT_LT(fy, 0.0) << "the water's weight pushes the tank down";
  EXPECT_NEAR(-fy / (kRho * kG * V * b), 1.0, 0.02) << "vertical load " << fy << " N";
  EXPECT_EQ(s.at("end_reason"), "completed");
  EXPECT_EQ(s.at("mps").at("wall_crossings").get<int>(), 0);
  EXPECT_LE(std::abs(s.at("volume_drift").get<double>()), 0.01);
  // The left-wall sensor at mid-depth reads rho g H/2 within 3% as well.
  const double mid = mean_of(sensors.numbers("left_wall_mid_depth [Pa]"), t, 0.75 * T, T);
  EXPECT_NEAR(mid / (kRho * kG * 0.1), 1.0, 0.03) << "mid-depth " << mid << " Pa";
}

// cases/standing_wave.json: the first-mode period, fitted to (left - right)/2, within 3% of
// linear theory T1 = 2 pi / sqrt(g k tanh(k h)).
TEST(StandingWave, FirstModePeriodMatchesLinearTheory) {
  TempDir dir("standing-wave");
  run_shipped_case("standing_wave", dir.path().string(), {"simulation.snapshot_interval=0"});
  const double L = 0.5, h = 0.25, k = M_PI / L;
  const double w = std::sqrt(kG * k * std::tanh(k * h));
  const auto g = read_csv(dir / "gauges.csv");
  const auto t = g.numbers("time [s]");
  const auto left = g.numbers("left [m]"), right = g.numbers("right [m]");
  std::vector<double> e(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) e[i] = 0.5 * (left[i] - right[i]);
  const double wf = fitted_frequency(t, e, 0.7 * w, 1.4 * w);
  const double period = 2.0 * M_PI / wf, theory = 2.0 * M_PI / w;
  EXPECT_NEAR(period / theory, 1.0, 0.03) << "fitted T = " << period << " s, linear theory " << theory << " s";
}

// cases/dam_break.json against Koshizuka & Oka (1996), in t sqrt(g/H), (x - a)/H.
// Tolerance 0.35 H: the computed front leads the measured one by up to 0.33 H from t* = 0.4
// on (docs/mps-method.md: the experiment's gate delays the early motion, and the particle
// layer on the floor slides freely), so this bounds the lead; the computed front must never
// lag the measurement by more than 0.05 H, and its late slope must lie in 1.2-1.7 (measured
// 1.5; shallow-water theory 2; validation-cases.md A3 expects 1.3-1.6).
TEST(DamBreak, FrontAgainstKoshizukaOka) {
  TempDir dir("dam-break");
  run_shipped_case("dam_break", dir.path().string(), {"simulation.snapshot_interval=0"});
  const double a = 0.146, H = 0.292;
  const auto f = read_csv(dir / "front.csv");
  const auto t = f.numbers("time [s]");
  const auto x = f.numbers("front_x [m]");
  std::vector<double> ts(t.size()), xs(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    ts[i] = t[i] * std::sqrt(kG / H);
    xs[i] = (x[i] - a) / H;
  }
  auto at = [&](double tq) {
    auto it = std::lower_bound(ts.begin(), ts.end(), tq);
    const std::size_t j = static_cast<std::size_t>(it - ts.begin());
    if (j == 0) return xs.front();
    const double u = (tq - ts[j - 1]) / (ts[j] - ts[j - 1]);
    return xs[j - 1] + u * (xs[j] - xs[j - 1]);
  };
  const auto ref = read_pairs(slosh::test::source_path("cases/data/dam_break/koshizuka_oka_1996_H0.292.dat"));
  std::size_t checked = 0;
  for (const auto& [tr, xr] : ref) {
    if (tr <= 0.0 || tr > 1.4) continue;
    const double d = at(tr) - xr;
    EXPECT_LT(d, 0.35) << "t* = " << tr << ": computed " << at(tr) << ", measured " << xr;
    EXPECT_GT(d, -0.05) << "t* = " << tr << ": computed " << at(tr) << ", measured " << xr;
    ++checked;
  }
  EXPECT_GE(checked, 6u);
  const double slope = (at(1.4) - at(1.0)) / 0.4;
  EXPECT_GT(slope, 1.2);
  EXPECT_LT(slope, 1.7);
}

// The published CMPS gradient returns zero for a linear pressure on a lattice (formulation.md,
// section 3), so it cannot hold a hydrostatic column by the pressure gradient: it holds it, if at
// all, by compressing the arrangement. Measured: at l0 = 4 mm particles cross the floor within
// 1 s; at l0 = 10 mm the floor reads 2.6 rho g H. Either outcome fails a 50% band. Since
// checks.max_speed exists, the collapse is usually caught earlier, as a particle kicked to a
// speed no fall in the tank allows (24 m/s at step 71 at l0 = 4 mm); both are the same failure.
TEST(GradientForms, PublishedCmpsDoesNotHoldAHydrostaticColumn) {
  TempDir dir("published");
  const auto file = slosh::test::source_path("cases/hydrostatic.json");
  auto cfg = fw::load_case(file, {"simulation.end_time=1.0", "simulation.snapshot_interval=0",
                                  "modules[0].operators.gradient=cmps_published"});
  fw::RunOptions o;
  o.case_name = "published";
  o.output_dir = dir.path().string();
  o.quiet = true;
  fw::Simulation sim(cfg, o);
  const auto code = sim.run();
  const auto reason = sim.summary().at("end_reason").get<std::string>();
  if (code == fw::ExitCode::numerical) {
    const bool crossed = reason.find("crossed a wall") != std::string::npos;
    const bool kicked = reason.find("faster than checks.max_speed") != std::string::npos;
    EXPECT_TRUE(crossed || kicked) << reason;
  } else {
    ASSERT_EQ(code, fw::ExitCode::completed) << reason;
    const auto sensors = read_csv(dir / "sensors.csv");
    const auto t = sensors.numbers("time [s]");
    const double floor = mean_of(sensors.numbers("floor_middle [Pa]"), t, 0.75, 1.0);
    EXPECT_GT(std::abs(floor / (kRho * kG * 0.2) - 1.0), 0.5) << "floor " << floor << " Pa";
  }
}
