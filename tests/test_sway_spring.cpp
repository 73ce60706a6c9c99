// Two-way coupling in the linear regime: a tank of water on a sway spring, released from rest at
// x0 = 5 mm (cases/sway_spring.json), against the linear equivalent mechanical model of the
// sloshing (Graham & Rodriguez 1952, J. Appl. Mech. 19; Abramson 1966, NASA SP-106, ch. 6; the
// modal series of Faltinsen 1978 that tests/test_sway_linear.cpp checks the prescribed sway
// against). The fluid of mass m_f = rho L h b in a rectangular tank moved by x(t) acts on it as
// the force -(m_f x'' + sum_n m_n q_n''), each odd mode n a mass m_n = m_f 8 tanh(k_n h) /
// (k_n^3 L^2 h), k_n = (2n + 1) pi / L, with relative displacement q_n'' + w_n^2 q_n = -x'',
// w_n^2 = g k_n tanh(k_n h). With the tank's M x'' + K x = (that force):
//   [M + m_f, m_n; m_n, diag(m_n)] [x, q_n]'' + diag(K, m_n w_n^2) [x, q_n] = 0,
// a generalised symmetric eigenproblem. Its two lowest frequencies (the tank and the first
// sloshing mode, split by their coupling: K is tuned to (M + m_f) w_1^2) and the amplitude of x
// in each of them for x(0) = x0, x'(0) = 0, q_n(0) = q_n'(0) = 0 (the water at rest) are the
// theory. The run's x(t) (rigid.csv) is fitted by two damped modes (tests/harmonic_fit.hpp) and
// compared mode by mode. The fit's decay rates are the particle model's numerical damping
// (water's laminar layers would give about 0.01 1/s here).
//
// The light tank (M = m_f / 4) is the case where serial staggering meets the added-mass problem
// (Causin, Gerbeau & Nobile 2005, CMAME 194): the explicit coupler passes a load computed with
// the previous step's acceleration, and the fluid's reaction to it is about twice the tank's
// inertia, so the tank's acceleration oscillates from step to step. The implicit coupler
// iterates that load to the step's own acceleration.
//
// test_sway_spring (default suite, `physics`): l0 = 10 mm, 4 s after 0.5 s of settling (the light
// tank 3 s).
// test_sway_spring_long (`long`, opt-in): the case as shipped, l0 = 5 mm, 6 s.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "harmonic_fit.hpp"
#include "rigid_test_support.hpp"

using slosh::framework::ExitCode;
using slosh::framework::Json;

namespace {

constexpr double kPi = std::numbers::pi;

struct SpringTank {
  double density, length, depth, breadth, mass, stiffness, x0, gravity;
};

SpringTank read_case(const Json& c) {
  const auto& rigid = c["modules"][0];
  const auto& fluid = c["modules"][1];
  const auto& d = rigid["motion"]["x"]["dynamic"];
  return {fluid["fluid"]["density"].get<double>(),
          fluid["scene"]["tank"]["length"].get<double>(),
          fluid["scene"]["fluid_blocks"][0]["y"][1].get<double>(),
          fluid["breadth"].get<double>(),
          rigid["body"]["mass"].get<double>(),
          d["stiffness"].get<double>(),
          d["initial_position"].get<double>(),
          fluid.value("gravity", 9.81)};
}

struct Mode {
  double omega, amplitude;  // rad/s; x's amplitude in this mode for the release from x0 [m]
};

double fluid_mass(const SpringTank& c) {
  return c.density * c.length * c.depth * c.breadth;
}

double sloshing_mass(const SpringTank& c, int n) {
  const double k = (2 * n + 1) * kPi / c.length;
  return fluid_mass(c) * 8.0 * std::tanh(k * c.depth) / (k * k * k * c.length * c.length * c.depth);
}

double sloshing_omega(const SpringTank& c, int n) {
  const double k = (2 * n + 1) * kPi / c.length;
  return std::sqrt(c.gravity * k * std::tanh(k * c.depth));
}

/// The coupled modes, lowest first, with `modes` odd sloshing modes in the series.
std::vector<Mode> coupled_modes(const SpringTank& c, int modes = 40) {
  const Eigen::Index n = modes + 1;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n), k = Eigen::MatrixXd::Zero(n, n);
  m(0, 0) = c.mass + fluid_mass(c);
  k(0, 0) = c.stiffness;
  for (Eigen::Index i = 1; i < n; ++i) {
    const double mi = sloshing_mass(c, static_cast<int>(i - 1));
    const double wi = sloshing_omega(c, static_cast<int>(i - 1));
    m(0, i) = m(i, 0) = m(i, i) = mi;
    k(i, i) = mi * wi * wi;
  }
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(k, m);
  Eigen::VectorXd u0 = Eigen::VectorXd::Zero(n);
  u0(0) = c.x0;
  std::vector<Mode> out;
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::VectorXd v = es.eigenvectors().col(j);  // m-normalised
    out.push_back({std::sqrt(es.eigenvalues()(j)), std::abs(v(0) * v.dot(m * u0))});
  }
  return out;
}

Json shipped_case() {
  return slosh::framework::read_json_file(std::string(SLOSH_SOURCE_DIR) +
                                          "/cases/sway_spring.json");
}

/// The two-mode reading of a pair of coupled frequencies: the tank of known omega_s^2 = K / (M +
/// m_f) coupled to one sloshing mode of frequency w_1 and mass ratio mu = m_1 / (M + m_f) has
/// (1 - mu) w^4 - (omega_s^2 + w_1^2) w^2 + omega_s^2 w_1^2 = 0. Given wa and wb, solve for mu and
/// w_1: what the fluid carries (the coupling's strength) and how fast it sloshes, separately.
struct TwoModeReading {
  double mu, omega_1;
};

TwoModeReading read_two_modes(double omega_s2, double wa, double wb) {
  const double sum = wa * wa + wb * wb, product = wa * wa * wb * wb;
  const double one_minus_mu = omega_s2 / (sum - product / omega_s2);
  return {1.0 - one_minus_mu, std::sqrt(product * one_minus_mu / omega_s2)};
}

struct SpringResult {
  TwoModeReading theory_reading, reading;
  std::vector<Mode> theory;
  slosh::test::DampedModesFit fit;
  double acceleration_jitter;  // rms of x'' minus its 5-step moving mean, after 0.5 s [m/s^2]
  double iterations;           // coupling iterations per step (1 explicit)
  double wall_s;
};

SpringResult run_and_fit(Json raw, const std::vector<std::string>& overrides,
                         const std::string& name) {
  for (const auto& o : overrides) slosh::framework::apply_override(raw, o);
  const SpringTank c = read_case(raw);
  SpringResult r;
  r.theory = coupled_modes(c);
  const auto run = slosh::test::run_case(raw, name, std::string(SLOSH_SOURCE_DIR) + "/cases");
  EXPECT_EQ(run.code, ExitCode::completed) << run.summary.dump(2);
  const auto rigid = slosh::test::read_csv(run.folder + "/rigid.csv");
  const auto& t = rigid["time"];
  const auto& a = rigid["x_acceleration"];
  r.fit = slosh::test::fit_damped_modes(t, rigid["x"], {r.theory[0].omega, r.theory[1].omega}, 0.0,
                                        t.back());
  double s = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 2; i + 2 < a.size(); ++i) {
    if (t[i] < 0.5) continue;
    const double mean = (a[i - 2] + a[i - 1] + a[i] + a[i + 1] + a[i + 2]) / 5.0;
    s += (a[i] - mean) * (a[i] - mean);
    ++count;
  }
  r.acceleration_jitter = count > 0 ? std::sqrt(s / static_cast<double>(count)) : 0.0;
  r.iterations = 1.0;
  for (const auto& [label, coupler] : run.summary["coupling"].items())
    if (coupler["scheme"] == "implicit") {
      r.iterations = coupler["iterations"]["mean"].get<double>();
      // Sway alone: the coupler converges the force along x, the one component the tank's
      // equation reads (not the water's weight).
      EXPECT_EQ(coupler["converged_components"], Json::array({"force_x"}));
    }
  r.wall_s = run.summary["wall_time_s"].get<double>();
  const double omega_s2 = c.stiffness / (c.mass + fluid_mass(c));
  r.theory_reading = read_two_modes(omega_s2, r.theory[0].omega, r.theory[1].omega);
  r.reading = read_two_modes(omega_s2, r.fit.modes[0].omega, r.fit.modes[1].omega);
  std::printf(
      "sway spring %s: M = %.2f kg, m_f = %.2f kg, K = %.1f N/m, x0 = %.1f mm; %zu samples\n",
      name.c_str(), c.mass, fluid_mass(c), c.stiffness, 1e3 * c.x0, r.fit.samples);
  for (std::size_t j = 0; j < 2; ++j) {
    const auto& m = r.fit.modes[j];
    std::printf(
        "  mode %zu: omega %.4f rad/s (theory %.4f, %+.2f%%), amplitude %.3f mm (theory %.3f, "
        "%+.1f%%), decay %.3f 1/s (%.2f%% of critical)\n",
        j + 1, m.omega, r.theory[j].omega, 100.0 * (m.omega / r.theory[j].omega - 1.0),
        1e3 * m.amplitude, 1e3 * r.theory[j].amplitude,
        100.0 * (m.amplitude / r.theory[j].amplitude - 1.0), m.decay, 100.0 * m.decay / m.omega);
  }
  std::printf(
      "  two-mode reading: sloshing mass ratio mu %.4f (theory %.4f, %+.1f%%), first sloshing "
      "frequency %.4f rad/s (theory %.4f, %+.2f%%)\n",
      r.reading.mu, r.theory_reading.mu, 100.0 * (r.reading.mu / r.theory_reading.mu - 1.0),
      r.reading.omega_1, r.theory_reading.omega_1,
      100.0 * (r.reading.omega_1 / r.theory_reading.omega_1 - 1.0));
  std::printf(
      "  rms residual of the fit %.3f mm; acceleration jitter %.3f m/s^2; %.2f coupling "
      "iterations per step; wall %.0f s\n",
      1e3 * r.fit.rms_residual, r.acceleration_jitter, r.iterations, r.wall_s);
  return r;
}

double relative_error(double value, double reference) {
  return value / reference - 1.0;
}

}  // namespace

// The theory checks run in the default suite only: the long binary is built from this file
// too, and two tests of one name would share their labels in ctest.
#ifndef SLOSH_LONG_RUN
TEST(SwaySpringTheory, SloshingMassesAreTheWholeFluidInTheShallowLimitAndAFractionWhenDeep) {
  // Shallow: sum_n 8 / ((2n+1)^2 pi^2) = 1, every particle sloshes. Deep (h = L): the first
  // mode takes 8 tanh(pi) / pi^3 = 0.257 of the fluid.
  // h / L = 1e-6 and 20,000 modes: the series' tail, 8 / (4 pi^2 20000) = 1e-5, is left out.
  SpringTank c{1000.0, 1.0, 1e-6, 1.0, 1.0, 1.0, 0.0, 9.81};
  double sum = 0.0;
  for (int n = 0; n < 20000; ++n) sum += sloshing_mass(c, n);
  EXPECT_NEAR(sum / fluid_mass(c), 1.0, 2e-5);
  c.depth = 1.0;
  EXPECT_NEAR(sloshing_mass(c, 0) / fluid_mass(c), 8.0 * std::tanh(kPi) / (kPi * kPi * kPi), 1e-12);
}

TEST(SwaySpringTheory, AHeavyTankKeepsItsOwnFrequencyAndTheWaterItsModes) {
  // M = 1e6 m_f: the first coupled mode is sqrt(K / (M + m_f)) and carries x0; the next is the
  // first sloshing mode, which x hardly shows.
  auto c = read_case(shipped_case());
  c.mass = 1e6 * fluid_mass(c);
  c.stiffness = 0.5 * (c.mass + fluid_mass(c)) * std::pow(sloshing_omega(c, 0), 2);
  const auto m = coupled_modes(c);
  EXPECT_NEAR(m[0].omega / std::sqrt(c.stiffness / (c.mass + fluid_mass(c))), 1.0, 1e-6);
  EXPECT_NEAR(m[0].amplitude / c.x0, 1.0, 1e-5);
  EXPECT_NEAR(m[1].omega / sloshing_omega(c, 0), 1.0, 1e-6);
  EXPECT_LT(m[1].amplitude / c.x0, 1e-5);
}

TEST(SwaySpringTheory, TheShippedTankSplitsIntoTwoModesOfNearlyEqualShare) {
  // K tuned to (M + m_f) w_1^2: the two lowest modes straddle w_1 and share x0 about equally.
  const auto c = read_case(shipped_case());
  const auto m = coupled_modes(c);
  const double w1 = sloshing_omega(c, 0);
  EXPECT_LT(m[0].omega, w1);
  EXPECT_GT(m[1].omega, w1);
  EXPECT_NEAR((m[0].amplitude + m[1].amplitude) / c.x0, 1.0, 0.03);  // the rest in higher modes
  EXPECT_NEAR(m[0].amplitude / m[1].amplitude, 1.0, 0.1);
}

TEST(SwaySpringTheory, TheTwoModeReadingInvertsTheTwoDegreeOfFreedomSystem) {
  // One sloshing mode only: the reading gives back m_1 / (M + m_f) and w_1 to round-off.
  const auto c = read_case(shipped_case());
  const auto m = coupled_modes(c, 1);
  const auto r = read_two_modes(c.stiffness / (c.mass + fluid_mass(c)), m[0].omega, m[1].omega);
  EXPECT_NEAR(r.mu / (sloshing_mass(c, 0) / (c.mass + fluid_mass(c))), 1.0, 1e-10);
  EXPECT_NEAR(r.omega_1 / sloshing_omega(c, 0), 1.0, 1e-10);
}

TEST(DampedModesFit, RecoversTwoDampedModesFromNoisySamples) {
  std::vector<double> t, y;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1e-5);
  for (int i = 0; i <= 4000; ++i) {
    const double s = 1e-3 * i;
    t.push_back(s);
    y.push_back(2e-4 + 2.5e-3 * std::exp(-0.15 * s) * std::cos(6.3 * s + 0.2) +
                2.4e-3 * std::exp(-0.4 * s) * std::cos(9.9 * s - 0.5) + noise(rng));
  }
  const auto f = slosh::test::fit_damped_modes(t, y, {6.0, 10.3}, 0.0, 4.0);
  ASSERT_EQ(f.modes.size(), 2u);
  EXPECT_NEAR(f.modes[0].omega, 6.3, 1e-3);
  EXPECT_NEAR(f.modes[1].omega, 9.9, 1e-3);
  EXPECT_NEAR(f.modes[0].decay, 0.15, 1e-3);
  EXPECT_NEAR(f.modes[1].decay, 0.4, 1e-3);
  EXPECT_NEAR(f.modes[0].amplitude, 2.5e-3, 1e-5);
  EXPECT_NEAR(f.modes[1].amplitude, 2.4e-3, 1e-5);
  EXPECT_NEAR(f.constant, 2e-4, 1e-5);
  EXPECT_NEAR(f.rms_residual, 1e-5, 2e-6);
}

const std::vector<std::string> kCoarse = {
    "modules[fluid].particle_spacing=0.01", "modules[fluid].scene.relaxation.duration=0.5",
    "simulation.end_time=4", "simulation.snapshot_interval=0"};

TEST(SwaySpring, CoarseTankOnASpringHasTheCoupledModesOfLinearTheory) {
  const auto r = run_and_fit(shipped_case(), kCoarse, "sway_spring_coarse");
  // At 25 rows of particles the elevation at the gauges (11 mm at most) is about one l0, and the
  // load is noisy (its step-to-step change has an rms of 87 N against a 30 N signal): runs that
  // differ only in the coupling tolerance (1e-4 to 1e-6) and the snapshot output gave the two
  // frequencies at -0.2% to +3.2% of theory and the two-mode reading mu at -9% to +5%, w_1 at +0.9%
  // to +5.5% (five runs). The bounds hold that spread; the long run (l0 = 5 mm) has the tight ones.
  // They do not catch a fluid load 20% too small (checked by mutation: mu -9.6%, omega_a +3.4%,
  // inside the spread); the light tank below does (omega_a +8.5%), and so does
  // tests/test_roll_spring.cpp for the moment.
  for (std::size_t j = 0; j < 2; ++j)
    EXPECT_NEAR(relative_error(r.fit.modes[j].omega, r.theory[j].omega), 0.0, 0.04) << j;
  EXPECT_NEAR(relative_error(r.reading.mu, r.theory_reading.mu), 0.0, 0.15);
  EXPECT_NEAR(relative_error(r.reading.omega_1, r.theory_reading.omega_1), 0.0, 0.08);
  // Numerical damping: 1.3-4.2% of critical measured; bounded, and not negative (no energy
  // gain).
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_GT(r.fit.modes[j].decay, 0.0) << j;
    EXPECT_LT(r.fit.modes[j].decay / r.fit.modes[j].omega, 0.08) << j;
  }
}

TEST(SwaySpring, LightTankImplicitKeepsTheModesWhereExplicitShakesTheTank) {
  // M = m_f / 4 and K retuned to (M + m_f) w_1^2.
  auto raw = shipped_case();
  const auto c = read_case(raw);
  const double light = fluid_mass(c) / 4.0;
  const double k = (light + fluid_mass(c)) * std::pow(sloshing_omega(c, 0), 2);
  auto overrides = kCoarse;
  overrides.push_back("simulation.end_time=3");  // 2.8 and 5.6 periods of the two modes
  overrides.push_back("modules[tank].body.mass=" + std::to_string(light));
  overrides.push_back("modules[tank].motion.x.dynamic.stiffness=" + std::to_string(k));
  const auto implicit = run_and_fit(raw, overrides, "sway_spring_light_implicit");
  overrides.push_back(
      R"(couplers[1]={"quantity":"tank.fluid_load","from":"fluid","to":"tank","scheme":"explicit"})");
  const auto explicit_ = run_and_fit(raw, overrides, "sway_spring_light_explicit");
  // +1.0 to +1.9% and +0.8 to +3.8% measured (three runs), +0.2% and -2.4% since the coupler
  // converges the force along x on its own (commit 55c8355): the coarse spread of the heavy tank
  // above, and more load noise on a lighter tank.
  for (std::size_t j = 0; j < 2; ++j)
    EXPECT_NEAR(relative_error(implicit.fit.modes[j].omega, implicit.theory[j].omega), 0.0, 0.05)
        << j;
  // The explicit tank's acceleration jitters from step to step: 5.9-6.2 against 0.86-0.87 m/s^2
  // rms (theory's own x'' is about 0.2 m/s^2 rms), two runs each.
  EXPECT_GT(explicit_.acceleration_jitter, 3.0 * implicit.acceleration_jitter);
}
#else
TEST(SwaySpring, TankOnASpringHasTheCoupledModesOfLinearTheory) {
  const auto r = run_and_fit(shipped_case(), {"simulation.threads=1"}, "sway_spring_long");
  for (std::size_t j = 0; j < 2; ++j)
    EXPECT_NEAR(relative_error(r.fit.modes[j].omega, r.theory[j].omega), 0.0, 0.02) << j;
  EXPECT_NEAR(relative_error(r.reading.mu, r.theory_reading.mu), 0.0, 0.08);
}
#endif
