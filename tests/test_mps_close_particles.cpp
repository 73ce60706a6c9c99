// The guards against particles that come too close (formulation.md, section 6): the collision
// step (restitution rule, momentum, kinetic energy, reflection at a wall) and dynamic
// stabilisation (a close pair pushed back to the configured distance in one step).
#include <gtest/gtest.h>

#include <cmath>

#include "mps_test_support.hpp"
#include "slosh/mps/operators.hpp"

using slosh::mps::Kind;
using slosh::mps::ParticleSet;

namespace {

constexpr double kL0 = 0.01;
constexpr double kDt = 1e-3;
constexpr double kTight = 1e-12;  // round-off of a few operations on values of order 1

struct Pair {
  ParticleSet ps;
  slosh::mps::NeighbourList nl;
};

/// Two particles: fluid at (x1, y1) and `kind` at (x2, y2), with velocities.
Pair pair(double x1, double y1, double u1, double v1, double x2, double y2, double u2, double v2,
          Kind kind = Kind::fluid) {
  Pair p;
  p.ps.add(x1, y1, Kind::fluid, u1, v1);
  p.ps.add(x2, y2, kind, u2, v2);
  p.ps.group_by_kind(false);
  p.nl = slosh::test::neighbours(p.ps, 3.1 * kL0, p.ps.solved());
  return p;
}

double kinetic(const ParticleSet& ps) {
  double k = 0.0;
  for (std::size_t i = 0; i < ps.fluid; ++i) k += 0.5 * (ps.u[i] * ps.u[i] + ps.v[i] * ps.v[i]);
  return k;
}

}  // namespace

TEST(Collision, HeadOnPairKeepsMomentumAndLosesTheRestitutionEnergy) {
  // Oblique approach: the normal is along (3, 4) / 5, the pair 0.4 l0 apart (< 0.5 l0).
  const double d = 0.4 * kL0, ex = 0.6, ey = 0.8;
  for (double e : {0.0, 0.2, 1.0}) {
    auto p = pair(0.0, 0.0, 0.5, 0.1, d * ex, d * ey, -0.3, 0.2);
    const auto before = p.ps;
    std::vector<double> du, dv;
    const auto hits = slosh::mps::collide(p.ps, p.nl, 0.5 * kL0, e, kDt, du, dv);
    EXPECT_EQ(hits, 2u);  // seen from both fluid rows
    const auto& a = before;
    // Normal and tangential relative velocities, before and after.
    const double vn0 = (a.u[1] - a.u[0]) * ex + (a.v[1] - a.v[0]) * ey;
    const double vt0 = -(a.u[1] - a.u[0]) * ey + (a.v[1] - a.v[0]) * ex;
    const double vn1 = (p.ps.u[1] - p.ps.u[0]) * ex + (p.ps.v[1] - p.ps.v[0]) * ey;
    const double vt1 = -(p.ps.u[1] - p.ps.u[0]) * ey + (p.ps.v[1] - p.ps.v[0]) * ex;
    ASSERT_LT(vn0, 0.0);  // approaching
    EXPECT_NEAR(vn1, -e * vn0, kTight) << e;
    EXPECT_NEAR(vt1, vt0, kTight) << e;
    EXPECT_NEAR(p.ps.u[0] + p.ps.u[1], a.u[0] + a.u[1], kTight);
    EXPECT_NEAR(p.ps.v[0] + p.ps.v[1], a.v[0] + a.v[1], kTight);
    // Equal masses: the loss is (1/2) (m / 2) (1 - e^2) vn^2 per unit mass.
    EXPECT_NEAR(kinetic(a) - kinetic(p.ps), 0.25 * (1.0 - e * e) * vn0 * vn0, kTight) << e;
    // Positions move by dt times the velocity change.
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_NEAR(p.ps.x[i] - a.x[i], kDt * (p.ps.u[i] - a.u[i]), kTight);
      EXPECT_NEAR(p.ps.y[i] - a.y[i], kDt * (p.ps.v[i] - a.v[i]), kTight);
    }
  }
}

TEST(Collision, SeparatingOrDistantPairsAreLeftAlone) {
  std::vector<double> du, dv;
  auto apart = pair(0.0, 0.0, -0.5, 0.0, 0.4 * kL0, 0.0, 0.5, 0.0);  // close, separating
  EXPECT_EQ(slosh::mps::collide(apart.ps, apart.nl, 0.5 * kL0, 0.2, kDt, du, dv), 0u);
  EXPECT_EQ(apart.ps.u[0], -0.5);
  EXPECT_EQ(apart.ps.u[1], 0.5);
  auto far = pair(0.0, 0.0, 0.5, 0.0, 0.6 * kL0, 0.0, -0.5, 0.0);  // approaching, beyond 0.5 l0
  EXPECT_EQ(slosh::mps::collide(far.ps, far.nl, 0.5 * kL0, 0.2, kDt, du, dv), 0u);
  EXPECT_EQ(far.ps.u[0], 0.5);
}

TEST(Collision, AFluidParticleIsReflectedByAWallParticle) {
  // A fluid particle 0.3 l0 above a wall particle, falling and sliding: the wall does not move,
  // the normal velocity is reversed times e, the tangential one kept.
  for (double e : {0.2, 1.0}) {
    auto p = pair(0.0, 0.3 * kL0, 0.4, -0.9, 0.0, 0.0, 0.0, 0.0, Kind::wall);
    const auto before = p.ps;
    std::vector<double> du, dv;
    EXPECT_EQ(slosh::mps::collide(p.ps, p.nl, 0.5 * kL0, e, kDt, du, dv), 1u);
    EXPECT_NEAR(p.ps.v[0], 0.9 * e, kTight) << e;
    EXPECT_NEAR(p.ps.u[0], 0.4, kTight) << e;
    EXPECT_EQ(p.ps.x[1], before.x[1]);
    EXPECT_EQ(p.ps.y[1], before.y[1]);
  }
}

TEST(DynamicStabilisation, ACloseFluidPairIsBackAtTheDistanceAfterOneStep) {
  const double target = 0.5 * kL0;
  // 0.3 l0 apart along (-0.8, 0.6), with some velocity: only the separation is corrected.
  auto p = pair(0.02, 0.03, 0.1, -0.2, 0.02 - 0.8 * 0.3 * kL0, 0.03 + 0.6 * 0.3 * kL0, 0.3, 0.4);
  const auto before = p.ps;
  std::vector<double> du, dv;
  EXPECT_EQ(slosh::mps::dynamic_stabilisation(p.ps, p.nl, target, kDt, du, dv), 2u);
  const double r = std::hypot(p.ps.x[1] - p.ps.x[0], p.ps.y[1] - p.ps.y[0]);
  EXPECT_NEAR(r, target, 1e-12 * target);
  // Equal and opposite corrections, along the line of centres; the velocity change is the
  // displacement over dt.
  EXPECT_NEAR(p.ps.u[0] + p.ps.u[1], before.u[0] + before.u[1], kTight);
  EXPECT_NEAR(p.ps.v[0] + p.ps.v[1], before.v[0] + before.v[1], kTight);
  const double cx = (p.ps.x[0] - before.x[0]), cy = (p.ps.y[0] - before.y[0]);
  EXPECT_NEAR(cx * 0.6 + cy * 0.8, 0.0, 1e-15);  // no tangential displacement
  EXPECT_NEAR(std::hypot(cx, cy), 0.5 * (target - 0.3 * kL0), 1e-15);
  EXPECT_NEAR(p.ps.u[0] - before.u[0], cx / kDt, 1e-9);
  // A second pass finds nothing left to correct (the pair sits at the distance, to round-off).
  auto again = p;
  again.nl = slosh::test::neighbours(again.ps, 3.1 * kL0, again.ps.solved());
  EXPECT_EQ(
      slosh::mps::dynamic_stabilisation(again.ps, again.nl, target * (1.0 - 1e-9), kDt, du, dv),
      0u);
}

TEST(DynamicStabilisation, AgainstAWallTheFluidParticleMovesTheWholeWay) {
  const double target = 0.5 * kL0;
  auto p = pair(0.01, 0.2 * kL0, 0.0, -1.0, 0.01, 0.0, 0.0, 0.0, Kind::wall);
  const auto before = p.ps;
  std::vector<double> du, dv;
  EXPECT_EQ(slosh::mps::dynamic_stabilisation(p.ps, p.nl, target, kDt, du, dv), 1u);
  EXPECT_NEAR(p.ps.y[0] - p.ps.y[1], target, 1e-12 * target);
  EXPECT_EQ(p.ps.y[1], before.y[1]);
  EXPECT_NEAR(p.ps.x[0], before.x[0], 1e-15);
}
