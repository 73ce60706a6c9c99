// The non-inertial frame of the fluid (formulation.md, section 7; issue 4, part 2):
//   f = R^T g - R^T A_O - alpha x (r - r_O) - 2 Omega x u - Omega x (Omega x (r - r_O)).
// 1. FrameForce against that formula written out independently with 3-D cross products, for a
//    tank at rest, a pure sway and a roll with every term non-zero (to round-off, 1e-12 m/s^2).
// 2. Only the terms the motion has are evaluated: none but gravity for a tank at rest, gravity
//    and translation for a pure sway, gravity and the three rotation terms for a roll about a
//    fixed pivot (FrameForce::terms(), and the mps module's frame_terms() after a kernel step).
// 3. A tank at rest has every frame term exactly zero: a short mps run with no rigid module and
//    the same run with a rigid module that declares sway, heave and roll, each with zero motion
//    (so every term is evaluated), end bitwise equal (positions, velocities, pressures, loads).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>

#include "rigid_test_support.hpp"
#include "slosh/framework/kernel.hpp"
#include "slosh/mps/frame_force.hpp"
#include "slosh/mps/mps_module.hpp"

using slosh::framework::ExitCode;
using slosh::framework::Json;
using slosh::framework::TankKinematics;
using slosh::mps::FrameForce;

namespace {

constexpr double kG = 9.81;
constexpr std::uint32_t kRotationTerms =
    FrameForce::euler | FrameForce::coriolis | FrameForce::centrifugal;

using Vec3 = std::array<double, 3>;
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// The formula of formulation.md section 7, evaluated with 3-D vectors (Omega along z).
std::array<double, 2> expected_force(const TankKinematics& k, double x, double y, double u,
                                     double v) {
  const double th = k.rotates ? k.angle : 0.0;
  const double c = std::cos(th), s = std::sin(th);
  // g - A_O in the inertial frame, then R^T (R rotates the tank frame by +theta).
  const double ax = k.translates ? -k.acceleration[0] : 0.0;
  const double ay = -kG - (k.translates ? k.acceleration[1] : 0.0);
  Vec3 f = {c * ax + s * ay, -s * ax + c * ay, 0.0};
  if (k.rotates) {
    const Vec3 r = {x - k.reference_point[0], y - k.reference_point[1], 0.0};
    const Vec3 omega = {0.0, 0.0, k.rate}, alpha = {0.0, 0.0, k.angular_acceleration};
    const Vec3 vel = {u, v, 0.0};
    const Vec3 euler = cross(alpha, r), coriolis = cross(omega, vel);
    const Vec3 centrifugal = cross(omega, cross(omega, r));
    for (int i = 0; i < 3; ++i) f[i] -= euler[i] + 2.0 * coriolis[i] + centrifugal[i];
  }
  return {f[0], f[1]};
}

TankKinematics roll_kinematics() {
  TankKinematics k;
  k.reference_point = {0.45, 0.47};
  k.position = {0.45, 0.47};
  k.angle = 0.3;
  k.rate = -1.2;
  k.angular_acceleration = 4.5;
  k.rotates = true;
  return k;
}

}  // namespace

TEST(FrameForce, TankAtRestEvaluatesGravityAlone) {
  const FrameForce f(kG);
  EXPECT_EQ(f.terms(), static_cast<std::uint32_t>(FrameForce::gravity));
  EXPECT_FALSE(f.rotates());
  double fx = 1.0, fy = 1.0;
  f.at(0.3, 0.2, 0.5, -0.7, fx, fy);
  EXPECT_EQ(fx, 0.0);  // exactly: no term but gravity exists
  EXPECT_EQ(fy, -kG);
}

TEST(FrameForce, PureSwayEvaluatesNoRotationTerm) {
  TankKinematics k;
  k.acceleration = {2.5, 0.0};
  k.translates = true;
  const FrameForce f(kG, k);
  EXPECT_EQ(f.terms(), static_cast<std::uint32_t>(FrameForce::gravity | FrameForce::translation));
  EXPECT_EQ(f.terms() & kRotationTerms, 0u);
  EXPECT_FALSE(f.rotates());
  // Uniform: -A_O added to gravity, whatever the position and relative velocity.
  for (const auto& [x, y, u, v] : {std::array<double, 4>{0.0, 0.0, 0.0, 0.0},
                                   std::array<double, 4>{0.8, 0.3, 1.5, -2.0}}) {
    double fx, fy;
    f.at(x, y, u, v, fx, fy);
    EXPECT_EQ(fx, -2.5);
    EXPECT_EQ(fy, -kG);
  }
}

TEST(FrameForce, RollMatchesTheFormulaWithEveryTerm) {
  auto k = roll_kinematics();
  k.acceleration = {0.7, -1.1};  // a pivot that also accelerates: every term at once
  k.translates = true;
  const FrameForce f(kG, k);
  EXPECT_EQ(f.terms(), static_cast<std::uint32_t>(FrameForce::gravity | FrameForce::translation |
                                                  kRotationTerms));
  for (const auto& [x, y, u, v] :
       {std::array<double, 4>{0.0, 0.0, 0.0, 0.0}, std::array<double, 4>{0.9, 0.1, 0.4, -0.3},
        std::array<double, 4>{0.45, 0.47, 2.0, 1.0}, std::array<double, 4>{0.2, 0.5, -1.0, 0.0}}) {
    double fx, fy;
    f.at(x, y, u, v, fx, fy);
    const auto e = expected_force(k, x, y, u, v);
    EXPECT_NEAR(fx, e[0], 1e-12) << "at (" << x << ", " << y << ")";
    EXPECT_NEAR(fy, e[1], 1e-12) << "at (" << x << ", " << y << ")";
  }
}

TEST(FrameForce, PositiveRollTiltsGravityTowardsTheLeftWall) {
  // A positive (counter-clockwise) roll lifts the right end: in the tank frame gravity gains a
  // component along -x, so water runs to the left wall (x = 0).
  TankKinematics k;
  k.reference_point = {0.45, 0.0};
  k.angle = 4.0 * std::numbers::pi / 180.0;
  k.rotates = true;
  const FrameForce f(kG, k);
  double fx, fy;
  f.at(0.45, 0.0, 0.0, 0.0, fx, fy);  // at the pivot, at rest: gravity alone
  EXPECT_NEAR(fx, -kG * std::sin(k.angle), 1e-14);
  EXPECT_NEAR(fy, -kG * std::cos(k.angle), 1e-14);
  EXPECT_LT(fx, 0.0);
}

namespace {

/// A small tank with water, coarse (l0 = 10 mm, 20 x 8 fluid particles), 15 steps on one thread.
Json fluid_block() {
  return {{"name", "fluid"},
          {"type", "mps"},
          {"particle_spacing", 0.01},
          {"breadth", 0.1},
          {"reference_point", {0.1, 0.0}},
          {"scene",
           {{"tank", {{"length", 0.2}, {"height", 0.15}}},
            {"fluid_blocks", Json::array({{{"x", {0.0, 0.2}}, {"y", {0.0, 0.08}}}})}}}};
}

Json base_case() {
  return {{"description", "frame-term test"},
          {"simulation",
           {{"end_time", 0.03}, {"snapshot_interval", 0.0}, {"threads", 1}, {"progress", "never"}}},
          {"outputs", {{"snapshots", false}}},
          {"modules", Json::array({fluid_block()})}};
}

Json sinusoid(double amplitude, double period) {
  return {{"sinusoid", {{"amplitude", amplitude}, {"period", period}}}};
}

/// base_case() with a rigid module of the given motion before the fluid, coupled explicitly.
Json moving_case(const Json& motion) {
  Json c = base_case();
  Json rigid = {{"name", "tank"},
                {"type", "rigid_body"},
                {"reference_point", {0.1, 0.0}},
                {"motion", motion}};
  c["modules"] = Json::array({rigid, fluid_block()});
  c["couplers"] = Json::array(
      {{{"quantity", "tank.kinematics"}, {"from", "tank"}, {"to", "fluid"}, {"scheme", "explicit"}}});
  return c;
}

struct Ran {
  ExitCode code;
  std::uint32_t terms;
  slosh::mps::ParticleSet particles;
  slosh::framework::FluidLoad load;
  std::int64_t steps;
};

Ran run(const Json& raw, const std::string& name) {
  slosh::framework::RunOptions o;
  o.case_name = name;
  o.output_dir = slosh::test::output_folder(name);
  o.quiet = true;
  slosh::framework::Simulation sim(slosh::framework::resolve_case(raw), o);
  const auto code = sim.run();
  const auto& fluid = dynamic_cast<const slosh::mps::MpsModule&>(sim.module("fluid"));
  return {code, fluid.frame_terms(), fluid.particles(), fluid.load(), fluid.steps()};
}

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

TEST(FrameTerms, TankAtRestHasEveryFrameTermExactlyZero) {
  const auto rest = run(base_case(), "frame_rest");
  ASSERT_EQ(rest.code, ExitCode::completed);
  ASSERT_GE(rest.steps, 10);
  EXPECT_EQ(rest.terms, static_cast<std::uint32_t>(FrameForce::gravity))
      << "a tank without a rigid module evaluates gravity alone";

  // Sway, heave and roll declared, each identically zero: every term is evaluated ...
  const Json still = {{"x", sinusoid(0.0, 1.0)}, {"y", sinusoid(0.0, 1.0)},
                      {"theta", sinusoid(0.0, 1.0)}};
  const auto zero = run(moving_case(still), "frame_zero_motion");
  ASSERT_EQ(zero.code, ExitCode::completed);
  EXPECT_EQ(zero.terms, static_cast<std::uint32_t>(FrameForce::gravity | FrameForce::translation |
                                                   kRotationTerms));
  ASSERT_EQ(zero.steps, rest.steps);
  // ... and each is exactly zero: the two runs end bit for bit alike.
  EXPECT_TRUE(bitwise_equal(zero.particles.x, rest.particles.x));
  EXPECT_TRUE(bitwise_equal(zero.particles.y, rest.particles.y));
  EXPECT_TRUE(bitwise_equal(zero.particles.u, rest.particles.u));
  EXPECT_TRUE(bitwise_equal(zero.particles.v, rest.particles.v));
  EXPECT_TRUE(bitwise_equal(zero.particles.p, rest.particles.p));
  EXPECT_EQ(zero.load.force, rest.load.force);
  EXPECT_EQ(zero.load.moment, rest.load.moment);
}

TEST(FrameTerms, PureSwayEvaluatesNoRotationTerms) {
  const auto sway = run(moving_case({{"x", sinusoid(0.002, 0.5)}}), "frame_sway");
  ASSERT_EQ(sway.code, ExitCode::completed);
  EXPECT_EQ(sway.terms, static_cast<std::uint32_t>(FrameForce::gravity | FrameForce::translation));
  EXPECT_EQ(sway.terms & kRotationTerms, 0u);
}

TEST(FrameTerms, RollAboutAFixedPivotEvaluatesNoTranslation) {
  const auto roll = run(moving_case({{"theta", sinusoid(0.02, 0.5)}}), "frame_roll");
  ASSERT_EQ(roll.code, ExitCode::completed);
  EXPECT_EQ(roll.terms, static_cast<std::uint32_t>(FrameForce::gravity | kRotationTerms));
}
