// The adaptive time step (formulation.md, section 8): dt <= courant l0 / max(max|u|, min_speed),
// dt <= viscous l0^2 / nu, dt <= sqrt(acceleration l0 / max|a|), dt <= max, the limiting
// criterion recorded. Each limit is made the smallest in turn and read from the first row of
// diagnostics.csv (dt and dt_limited_by); the values are chosen so that 1 s is a whole number
// of steps, so the kernel does not shorten the step to meet the end time.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "slosh/framework/case.hpp"
#include "slosh/framework/kernel.hpp"
#include "test_support.hpp"

namespace fw = slosh::framework;
using fw::Json;
using slosh::test::TempDir;

namespace {

constexpr double kL0 = 0.01;

struct FirstStep {
  double dt = 0.0;
  std::string limit;
};

/// A block of water 10 x 5 cells in the middle of a 0.5 m x 0.4 m tank (far from every wall),
/// with the module's fields replaced by `fields`; one step.
FirstStep first_step(const std::string& tag, const Json& fields) {
  Json m = {{"name", "fluid"},
            {"type", "mps"},
            {"particle_spacing", kL0},
            {"scene",
             {{"tank", {{"length", 0.5}, {"height", 0.4}}},
              {"fluid_blocks", {{{"x", {0.2, 0.3}}, {"y", {0.0, 0.05}}}}}}}};
  m.update(fields, true);
  const Json raw = {
      {"description", "time step test"},
      {"simulation",
       {{"end_time", 1.0}, {"max_steps", 1}, {"snapshot_interval", 0.0}, {"threads", 1}}},
      {"modules", Json::array({m})}};
  TempDir dir("mps-dt-" + tag);
  fw::RunOptions o;
  o.output_dir = dir.path().string();
  o.quiet = true;
  fw::Simulation sim(fw::resolve_case(raw), o);
  EXPECT_EQ(sim.run(), fw::ExitCode::completed) << tag;
  const auto d = slosh::test::read_csv(dir / "diagnostics.csv");
  FirstStep f;
  f.dt = d.numbers("dt [s]").at(0);
  f.limit = d.text("dt_limited_by").at(0);
  return f;
}

void expect_step(const std::string& tag, const Json& fields, double dt, const std::string& limit) {
  const auto f = first_step(tag, fields);
  EXPECT_NEAR(f.dt, dt, 1e-12 * dt) << tag;
  EXPECT_EQ(f.limit, "fluid:" + limit) << tag;  // the module, then its criterion
}

}  // namespace

TEST(MpsTimeStep, StillWaterIsLimitedByTheSpeedFloor) {
  // courant 0.2, min_speed 1 m/s: 0.2 l0 / 1 = 2 ms (gravity's limit sqrt(0.25 l0 / g) = 16 ms).
  expect_step("still", Json::object(), 0.2 * kL0 / 1.0, "courant");
}

TEST(MpsTimeStep, TheFirstStepSeesTheInitialVelocity) {
  // 2.5 m/s from the start: 0.2 l0 / 2.5 = 0.8 ms, not the 2 ms of the speed floor.
  expect_step("moving", {{"scene", {{"initial_velocity", {2.0, -1.5}}}}}, 0.2 * kL0 / 2.5,
              "courant");
}

TEST(MpsTimeStep, ViscousAccelerationAndMaximumLimits) {
  // nu = 0.05 m^2/s: 0.25 l0^2 / nu = 0.5 ms.
  expect_step("viscous", {{"fluid", {{"kinematic_viscosity", 0.05}}}}, 0.25 * kL0 * kL0 / 0.05,
              "viscous");
  // g = 2500 m/s^2: sqrt(0.25 l0 / g) = 1 ms (the acceleration at the start is gravity's).
  expect_step("acceleration", {{"gravity", 2500.0}}, std::sqrt(0.25 * kL0 / 2500.0),
              "acceleration");
  expect_step("max", {{"time_step", {{"max", 1.25e-3}}}}, 1.25e-3, "max");
  // The numbers of the limits are the case's: courant 0.1 halves the still-water step.
  expect_step("courant", {{"time_step", {{"courant", 0.1}}}}, 0.1 * kL0, "courant");
}
