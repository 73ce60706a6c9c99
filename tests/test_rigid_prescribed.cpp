// Prescribed motion: the sinusoid's exact derivatives and ramp-in, the table's not-a-knot
// splines (exact on a cubic, accurate on sampled data, columns used as given), the table's
// validation errors with their messages, the configuration errors of the rigid_body block, and
// the kinematics flags (a pure sway does not rotate, a pure roll does not translate).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "rigid_test_support.hpp"
#include "slosh/framework/error.hpp"
#include "slosh/framework/quantities.hpp"
#include "slosh/rigid/motion_table.hpp"
#include "slosh/rigid/rigid_body_module.hpp"
#include "slosh/rigid/sinusoid_motion.hpp"

using slosh::framework::ConfigError;
using slosh::framework::FileError;
using slosh::framework::Json;
using slosh::framework::TankKinematics;
using slosh::rigid::MotionTable;
using slosh::rigid::RampFunction;
using slosh::rigid::RigidBodyModule;
using slosh::rigid::SinusoidMotion;
using slosh::rigid::SinusoidSpec;
using slosh::rigid::TableSpec;

namespace {
constexpr double kPi = std::numbers::pi;

Json rigid_case(const Json& fields, double end_time = 1.0) {
  Json m = {{"name", "tank"}, {"type", "rigid_body"}, {"reference_point", {0.45, 0.47}}};
  m.update(fields);
  return {{"description", "prescribed-motion check"},
          {"simulation", {{"end_time", end_time}, {"snapshot_interval", 0.0}}},
          {"modules", Json::array({m})}};
}

/// The ConfigError message of resolving `raw`, or "" when it resolves.
std::string config_error(const Json& raw) {
  try {
    (void)slosh::framework::resolve_case(raw);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string table_folder() {
  return slosh::test::output_folder("rigid_tables");
}

TableSpec spec_for(const std::string& file, const std::string& unit = "m") {
  TableSpec s;
  s.file = file;
  s.json_path = "modules[tank].motion.x.table";
  s.unit = unit;
  s.unit_scale = unit == "mm" ? 1e-3 : unit == "deg" ? kPi / 180.0 : 1.0;
  return s;
}

/// The FileError message of reading `text` as a table covering [0, end], or "".
std::string table_error(const std::string& name, const std::string& text, double end = 0.3) {
  const auto file = table_folder() + "/" + name;
  slosh::test::write_file(file, text);
  try {
    MotionTable t(spec_for(file), 0.0, end);
  } catch (const FileError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Sinusoid, ExactDerivativesWithoutRamp) {
  SinusoidSpec s;
  s.amplitude = 0.05;
  s.period = 1.3;
  s.phase = 0.4;
  s.offset = 0.01;
  const SinusoidMotion m(s);
  const double w = 2.0 * kPi / s.period;
  for (double t = 0.0; t < 3.0; t += 0.137) {
    const auto q = m.at(t);
    EXPECT_NEAR(q.position, 0.01 + 0.05 * std::sin(w * t + 0.4), 1e-15);
    EXPECT_NEAR(q.rate, 0.05 * w * std::cos(w * t + 0.4), 1e-14);
    EXPECT_NEAR(q.acceleration, -0.05 * w * w * std::sin(w * t + 0.4), 1e-13);
  }
}

TEST(Sinusoid, RampedDerivativesMatchFiniteDifferences) {
  for (const auto ramp : {RampFunction::quintic, RampFunction::cosine}) {
    SinusoidSpec s;
    s.amplitude = 0.07;
    s.period = 1.1;
    s.phase = -0.3;
    s.ramp_duration = 2.0;
    s.ramp = ramp;
    const SinusoidMotion m(s);
    const double h = 1e-5;
    for (double t = 0.05; t < 3.0; t += 0.0937) {
      const auto a = m.at(t - h), b = m.at(t), c = m.at(t + h);
      // Central differences: truncation error h^2 q''' / 6 ~ 1e-11, round-off 1e-16 / h ~ 1e-11.
      EXPECT_NEAR(b.rate, (c.position - a.position) / (2 * h), 1e-8) << "t = " << t;
      EXPECT_NEAR(b.acceleration, (c.rate - a.rate) / (2 * h), 1e-7) << "t = " << t;
    }
  }
}

TEST(Sinusoid, QuinticRampStartsAndEndsSmoothly) {
  SinusoidSpec s;
  s.amplitude = 1.0;
  s.period = 1.0;
  s.ramp_duration = 0.8;
  const SinusoidMotion m(s);
  const double e = 1e-9;
  for (const double at : {0.0, 0.8}) {
    const auto before = m.ramp(at - e), after = m.ramp(at + e);
    EXPECT_NEAR(before.position, after.position, 1e-8) << at;
    EXPECT_NEAR(before.rate, after.rate, 1e-7) << at;
    EXPECT_NEAR(before.acceleration, after.acceleration, 1e-6) << at;  // quintic: r'' continuous
  }
  EXPECT_EQ(m.ramp(-1.0).position, 0.0);
  EXPECT_EQ(m.ramp(0.8).position, 1.0);
  EXPECT_NEAR(m.ramp(0.4).position, 0.5, 1e-15);  // symmetric about the middle
  // The motion starts at rest: no jump in position, rate or acceleration at t = 0.
  const auto q0 = m.at(0.0);
  EXPECT_EQ(q0.position, 0.0);
  EXPECT_EQ(q0.rate, 0.0);
  EXPECT_EQ(q0.acceleration, 0.0);
}

TEST(Sinusoid, CosineRampHasContinuousRateButNotAcceleration) {
  SinusoidSpec s;
  s.amplitude = 1.0;
  s.period = 1.0;
  s.ramp_duration = 0.5;
  s.ramp = RampFunction::cosine;
  const SinusoidMotion m(s);
  const double k = kPi / 0.5;
  EXPECT_NEAR(m.ramp(1e-12).rate, 0.0, 1e-9);
  EXPECT_NEAR(m.ramp(1e-12).acceleration, 0.5 * k * k, 1e-6);  // the documented jump of r''
  EXPECT_NEAR(m.ramp(0.25).position, 0.5, 1e-15);
}

TEST(MotionTableSpline, ReproducesACubicExactly) {
  // Not-a-knot splines reproduce cubics: position, rate and acceleration exact to round-off,
  // at and between unevenly spaced knots, in mm converted to m.
  auto p = [](double t) { return 1.0 + 2.0 * t - 3.0 * t * t + 0.5 * t * t * t; };
  std::string text = "# t [s], x [mm]\n";
  std::vector<double> knots{0.0, 0.1, 0.25, 0.3, 0.52, 0.7, 0.71, 1.0};
  for (double t : knots) {
    char line[80];
    std::snprintf(line, sizeof(line), "%.17g, %.17g\n", t, p(t));
    text += line;
  }
  const auto file = table_folder() + "/cubic.csv";
  slosh::test::write_file(file, text);
  auto spec = spec_for(file, "mm");
  const MotionTable table(spec, 0.0, 1.0);
  EXPECT_EQ(table.rows(), knots.size());
  for (double t = 0.0; t <= 1.0; t += 0.01) {
    const auto s = table.at(t);
    // Round-off only: the slopes come from one tridiagonal solve over knots 0.01 s apart at worst.
    EXPECT_NEAR(s.position, 1e-3 * p(t), 1e-15) << t;
    EXPECT_NEAR(s.rate, 1e-3 * (2.0 - 6.0 * t + 1.5 * t * t), 1e-13) << t;
    EXPECT_NEAR(s.acceleration, 1e-3 * (-6.0 + 3.0 * t), 1e-11) << t;
  }
}

TEST(MotionTableSpline, DerivativesOfSampledSineAndGivenColumns) {
  // x = sin(2 pi t) sampled at 100 Hz, degrees. The spline's errors scale as h^4, h^3 and h^2
  // times the derivatives (de Boor): with h = 0.01 s and omega = 2 pi the bounds below hold
  // with a margin. Given velocity and acceleration columns are used as they are.
  const double w = 2.0 * kPi;
  std::string text = "time position velocity acceleration\n";
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.01 * i;
    char line[160];
    std::snprintf(line, sizeof(line), "%.17g %.17g %.17g %.17g\n", t, std::sin(w * t), 7.0, -3.0);
    text += line;
  }
  const auto file = table_folder() + "/sine.txt";
  slosh::test::write_file(file, text);
  auto spec = spec_for(file, "deg");
  spec.header_lines = 1;
  const double deg = kPi / 180.0;
  {
    const MotionTable table(spec, 0.0, 2.0);
    double ep = 0, ev = 0, ea = 0;
    for (double t = 0.003; t < 2.0; t += 0.0071) {
      const auto s = table.at(t);
      ep = std::max(ep, std::abs(s.position / deg - std::sin(w * t)));
      ev = std::max(ev, std::abs(s.rate / deg - w * std::cos(w * t)));
      ea = std::max(ea, std::abs(s.acceleration / deg + w * w * std::sin(w * t)));
    }
    EXPECT_LT(ep, 1e-6);
    EXPECT_LT(ev, 2e-4 * w);
    EXPECT_LT(ea, 2e-2 * w * w);
  }
  spec.velocity_column = 3;
  spec.acceleration_column = 4;
  const MotionTable given(spec, 0.0, 2.0);
  EXPECT_NEAR(given.at(0.5).rate, 7.0 * deg, 1e-15);
  EXPECT_NEAR(given.at(0.5).acceleration, -3.0 * deg, 1e-15);
}

TEST(MotionTableValidation, ErrorsNameTheFileTheLineAndTheProblem) {
  std::string m = table_error("decreasing.txt", "0 0\n0.1 1\n0.1 2\n0.2 3\n0.3 4\n");
  EXPECT_CONTAINS(m, "decreasing.txt");
  EXPECT_CONTAINS(m, "line 3");
  EXPECT_CONTAINS(m, "strictly increasing");
  EXPECT_CONTAINS(m, "line 2");  // the row it is compared with
  EXPECT_CONTAINS(m, "modules[tank].motion.x.table");

  m = table_error("text.txt", "# comment line\n0 0\n0.1 abc\n0.2 3\n0.3 4\n");
  EXPECT_CONTAINS(m, "text.txt: line 3: column 2 (position) is \"abc\", not a number");

  m = table_error("nan.txt", "0 0\n0.1 1\n0.2 nan\n0.3 4\n");
  EXPECT_CONTAINS(m, "line 3: column 2 (position) is \"nan\", not a finite number");

  m = table_error("short_rows.txt", "0 0\n0.1\n0.2 3\n0.3 4\n");
  EXPECT_CONTAINS(m, "line 2: has 1 column(s); column 2 is needed");

  m = table_error("few.txt", "0 0\n0.1 1\n0.3 2\n");
  EXPECT_CONTAINS(m, "has 3 data row(s); the cubic spline needs at least 4");

  m = table_error("span.txt", "0 0\n0.1 1\n0.2 2\n0.3 3\n", 0.5);
  EXPECT_CONTAINS(m, "covers t = 0 to 0.3 s, but the run needs 0 to 0.5 s");
  EXPECT_CONTAINS(m, "simulation.end_time");

  EXPECT_EQ(table_error("good.txt", "0 0\n0.1 1\n\n0.2 2 # a comment\n0.3 3\n"), "");

  try {
    MotionTable t(spec_for(table_folder() + "/missing.txt"), 0.0, 1.0);
    FAIL() << "a missing file was accepted";
  } catch (const FileError& e) {
    EXPECT_CONTAINS(std::string(e.what()),
                    "missing.txt: cannot be opened (modules[tank].motion.x.table)");
  }
}

TEST(RigidConfig, RejectsMistakesWithTheirJsonPath) {
  const Json sine = {{"amplitude", 0.01}, {"period", 1.0}};
  // Two sources for one degree of freedom.
  EXPECT_CONTAINS(
      config_error(
          rigid_case({{"motion", {{"theta", {{"sinusoid", sine}, {"dynamic", Json::object()}}}}},
                      {"body", {{"inertia", 1.0}}}})),
      "modules[0].motion.theta: expected exactly one motion source: \"sinusoid\", \"table\" or "
      "\"dynamic\", found \"sinusoid\" and \"dynamic\"");
  // None declared at all.
  EXPECT_CONTAINS(config_error(rigid_case({{"motion", Json::object()}})),
                  "modules[0].motion: expected at least one degree of freedom");
  // A table of lengths for the roll.
  EXPECT_CONTAINS(config_error(rigid_case(
                      {{"motion", {{"theta", {{"table", {{"file", "a.txt"}, {"unit", "mm"}}}}}}}})),
                  "modules[0].motion.theta.table.unit: expected one of \"rad\", \"deg\", found the "
                  "string \"mm\"");
  // Two roles for one column.
  EXPECT_CONTAINS(
      config_error(rigid_case(
          {{"motion",
            {{"x", {{"table", {{"file", "a.txt"}, {"unit", "m"}, {"velocity_column", 2}}}}}}}})),
      "modules[0].motion.x.table.velocity_column: expected a column other than position_column's, "
      "found column 2 again");
  // Dynamic sway without a mass.
  EXPECT_CONTAINS(config_error(rigid_case({{"motion", {{"x", {{"dynamic", Json::object()}}}}}})),
                  "modules[0].body.mass: expected a positive mass");
  // A moving mass with nothing dynamic.
  EXPECT_CONTAINS(
      config_error(rigid_case(
          {{"motion", {{"x", {{"sinusoid", sine}}}}},
           {"moving_mass", {{"mass", 1.0}, {"table", {{"file", "a.txt"}, {"unit", "mm"}}}}}})),
      "modules[0].moving_mass: expected a moving mass only with a dynamic degree of freedom");
  // Coupled sway and roll with an inertia below S^2 / M.
  EXPECT_CONTAINS(
      config_error(rigid_case(
          {{"motion",
            {{"x", {{"dynamic", Json::object()}}}, {"theta", {{"dynamic", Json::object()}}}}},
           {"body", {{"mass", 1.0}, {"inertia", 0.2}, {"static_moment", -0.5}}}})),
      "modules[0].body.inertia: expected an inertia about O above static_moment^2 / mass = 0.25");
  // Schema errors: a negative period, a misspelt key.
  EXPECT_CONTAINS(
      config_error(rigid_case(
          {{"motion", {{"x", {{"sinusoid", {{"amplitude", 0.01}, {"period", -1.0}}}}}}}})),
      "modules[0].motion.x.sinusoid.period: expected a number");
  EXPECT_CONTAINS(
      config_error(rigid_case(
          {{"motion", {{"x", {{"sinusoid", {{"amplitude", 0.01}, {"periode", 1.0}}}}}}}})),
      "did you mean \"period\"?");
  EXPECT_CONTAINS(config_error(rigid_case({{"motion", {{"roll", {{"sinusoid", sine}}}}}})),
                  "modules[0].motion.roll");
  // The reference point is required.
  Json no_pivot = rigid_case({{"motion", {{"x", {{"sinusoid", sine}}}}}});
  no_pivot["modules"][0].erase("reference_point");
  EXPECT_CONTAINS(config_error(no_pivot), "modules[0].reference_point: expected a value");
}

TEST(RigidConfig, TableFileErrorsSurfaceWhenTheModuleIsBuilt) {
  // The case resolves; building the module reads the table and names the file and the config path.
  const auto dir = table_folder();
  slosh::test::write_file(dir + "/roll.txt", "0 0\n0.5 1\n1.0 0\n1.5 -1\n");
  const Json raw = rigid_case(
      {{"motion", {{"theta", {{"table", {{"file", "roll.txt"}, {"unit", "deg"}}}}}}}}, 2.0);
  try {
    slosh::test::ModuleHarness<RigidBodyModule> h(raw, "rigid_table_span", dir);
    FAIL() << "a table shorter than the run was accepted";
  } catch (const FileError& e) {
    EXPECT_CONTAINS(std::string(e.what()),
                    "roll.txt: covers t = 0 to 1.5 s, but the run needs 0 to 2 s");
    EXPECT_CONTAINS(std::string(e.what()), "modules[tank].motion.theta.table");
  }
}

TEST(RigidConfig, TableScaleMultipliesEveryColumnAfterTheUnit) {
  // A roll table in degrees with given rate and acceleration columns, read at scale 1, 0.25 and
  // -1 through the module's config: every value a quarter, or of the other sign, to round-off;
  // the time is not scaled.
  const auto dir = table_folder();
  slosh::test::write_file(dir + "/roll_columns.txt",
                          "0 0 4 -8\n0.5 2 4 -8\n1.0 4 4 -8\n1.5 6 4 -8\n2.0 8 4 -8\n");
  auto kinematics = [&](double scale, const std::string& name) {
    Json table = {{"file", "roll_columns.txt"},
                  {"unit", "deg"},
                  {"velocity_column", 3},
                  {"acceleration_column", 4}};
    if (scale != 1.0) table["scale"] = scale;
    slosh::test::ModuleHarness<RigidBodyModule> h(
        rigid_case({{"motion", {{"theta", {{"table", table}}}}}}, 2.0), name, dir);
    h->initialize(0.0);
    h->step(0.0, 0.75);
    return TankKinematics::unpack(h->get(std::string(TankKinematics::name)));
  };
  const auto full = kinematics(1.0, "rigid_table_scale_1");
  const auto quarter = kinematics(0.25, "rigid_table_scale_quarter");
  const double deg = kPi / 180.0;
  EXPECT_NEAR(full.angle, 3.0 * deg, 1e-14);  // the spline is exact on a straight line
  EXPECT_NEAR(full.rate, 4.0 * deg, 1e-14);
  EXPECT_NEAR(full.angular_acceleration, -8.0 * deg, 1e-14);
  EXPECT_NEAR(quarter.angle, 0.25 * full.angle, 1e-15);
  EXPECT_NEAR(quarter.rate, 0.25 * full.rate, 1e-15);
  EXPECT_NEAR(quarter.angular_acceleration, 0.25 * full.angular_acceleration, 1e-15);
  EXPECT_EQ(quarter.time, 0.75);
  // -1: a table written clockwise positive, read counter-clockwise positive.
  const auto reversed = kinematics(-1.0, "rigid_table_scale_reversed");
  EXPECT_EQ(reversed.angle, -full.angle);
  EXPECT_EQ(reversed.rate, -full.rate);
  EXPECT_EQ(reversed.angular_acceleration, -full.angular_acceleration);
  // A scale of 0 would erase the motion: refused, and the error names it.
  EXPECT_CONTAINS(
      config_error(rigid_case(
          {{"motion",
            {{"theta", {{"table", {{"file", "a.txt"}, {"unit", "deg"}, {"scale", 0.0}}}}}}}})),
      "modules[0].motion.theta.table.scale: expected a number other than 0, found the number 0.0");
}

TEST(RigidKinematics, PureSwayDoesNotRotateAndPureRollDoesNotTranslate) {
  const Json sine = {{"amplitude", 0.02}, {"period", 1.2}};
  slosh::test::ModuleHarness<RigidBodyModule> sway(
      rigid_case({{"motion", {{"x", {{"sinusoid", sine}}}}}}), "rigid_flags_sway");
  sway->initialize(0.0);
  sway->step(0.0, 0.3);
  auto k = TankKinematics::unpack(sway->get(std::string(TankKinematics::name)));
  EXPECT_TRUE(k.translates);
  EXPECT_FALSE(k.rotates);
  EXPECT_EQ(k.angle, 0.0);
  EXPECT_EQ(k.rate, 0.0);
  EXPECT_EQ(k.angular_acceleration, 0.0);
  const double w = 2.0 * kPi / 1.2;
  EXPECT_NEAR(k.position[0], 0.45 + 0.02 * std::sin(w * 0.3), 1e-15);  // O moved by x
  EXPECT_EQ(k.position[1], 0.47);
  EXPECT_NEAR(k.acceleration[0], -0.02 * w * w * std::sin(w * 0.3), 1e-13);
  EXPECT_EQ(k.reference_point[0], 0.45);
  EXPECT_EQ(k.time, 0.3);
  EXPECT_EQ(sway->provides(), std::vector<std::string>{"tank.kinematics"});
  EXPECT_EQ(sway->accepts(), std::vector<std::string>{"tank.fluid_load"});

  slosh::test::ModuleHarness<RigidBodyModule> roll(
      rigid_case({{"motion", {{"theta", {{"sinusoid", sine}}}}}}), "rigid_flags_roll");
  roll->initialize(0.0);
  roll->step(0.0, 0.3);
  k = TankKinematics::unpack(roll->get(std::string(TankKinematics::name)));
  EXPECT_FALSE(k.translates);
  EXPECT_TRUE(k.rotates);
  EXPECT_NEAR(k.angle, 0.02 * std::sin(w * 0.3), 1e-15);
  EXPECT_EQ(k.position[0], 0.45);
  EXPECT_EQ(k.acceleration[0], 0.0);
}

TEST(RigidKinematics, PrescribedMotionRunsNoSolver) {
  const auto r = slosh::test::run_case(
      rigid_case(
          {{"motion",
            {{"x",
              {{"sinusoid", {{"amplitude", 0.02}, {"period", 1.2}, {"ramp_duration", 0.5}}}}}}},
           {"max_time_step", 0.01}},
          2.0),
      "rigid_prescribed_run");
  ASSERT_EQ(r.code, slosh::framework::ExitCode::completed);
  const auto& me = r.summary["rigid"]["tank"];
  EXPECT_TRUE(me["integrator"].is_null());
  EXPECT_NEAR(me["degrees_of_freedom"]["x"]["max_abs"].get<double>(), 0.02, 1e-6);
  const auto csv = slosh::test::read_csv(r.folder + "/rigid.csv");
  EXPECT_EQ(csv.names,
            (std::vector<std::string>{"time", "x", "x_rate", "x_acceleration", "fluid_force_x",
                                      "fluid_force_y", "fluid_moment"}));
  EXPECT_EQ(csv.rows(), 201u);
}
