// The body force in the tank frame (formulation.md, section 7):
//   f = R^T g - R^T A_O - alpha x (r - r_O) - 2 Omega x u - Omega x (Omega x (r - r_O)),
// with a positive roll lifting the right end (gravity in the tank frame (-g sin, -g cos)). Only
// the terms the motion has are evaluated: none but gravity at rest, no rotation terms in sway.
#include <gtest/gtest.h>

#include <cmath>

#include "slosh/mps/frame_force.hpp"

using slosh::framework::TankKinematics;
using slosh::mps::FrameForce;

namespace {

constexpr double kG = 9.81;
constexpr double kTight = 1e-14 * kG;  // a few roundings of values of order g
constexpr std::uint32_t kRotationTerms =
    FrameForce::euler | FrameForce::coriolis | FrameForce::centrifugal;

struct Point {
  double x, y, u, v;
};
const Point kPoints[] = {
    {0.0, 0.0, 0.0, 0.0}, {0.4, 0.1, 0.3, -0.2}, {-0.25, 0.6, -1.5, 0.7}, {1.2, -0.3, 0.0, 2.0}};

/// formulation.md, section 7, written out term by term (R maps tank to inertial).
struct Expected {
  double fx = 0.0, fy = 0.0;
};
Expected formula(const TankKinematics& k, double g, const Point& p) {
  const double c = std::cos(k.angle), s = std::sin(k.angle);
  const double gx = 0.0, gy = -g;
  const double ax = k.acceleration[0], ay = k.acceleration[1];
  const double rx = p.x - k.reference_point[0], ry = p.y - k.reference_point[1];
  const double w = k.rate, a = k.angular_acceleration;
  Expected e;
  e.fx = (c * gx + s * gy) - (c * ax + s * ay);  // R^T g - R^T A_O
  e.fy = (-s * gx + c * gy) - (-s * ax + c * ay);
  e.fx -= a * -ry;  // - alpha x r, alpha x r = theta'' (-y, x)
  e.fy -= a * rx;
  e.fx -= 2.0 * w * -p.v;  // - 2 Omega x u, Omega x u = theta' (-v, u)
  e.fy -= 2.0 * w * p.u;
  e.fx -= -w * w * rx;  // - Omega x (Omega x r) = + theta'^2 r
  e.fy -= -w * w * ry;
  return e;
}

void eval(const FrameForce& f, const Point& p, double& fx, double& fy) {
  f.at(p.x, p.y, p.u, p.v, fx, fy);
}

TankKinematics roll(double angle, double rate, double accel) {
  TankKinematics k;
  k.rotates = true;
  k.angle = angle;
  k.rate = rate;
  k.angular_acceleration = accel;
  k.reference_point = {0.3, 0.15};
  return k;
}

}  // namespace

TEST(FrameForce, ATankAtRestFeelsGravityAlone) {
  const FrameForce f(kG);
  EXPECT_EQ(f.terms(), static_cast<std::uint32_t>(FrameForce::gravity));
  EXPECT_FALSE(f.rotates());
  for (const auto& p : kPoints) {
    double fx = 1.0, fy = 1.0;
    eval(f, p, fx, fy);
    EXPECT_EQ(fx, 0.0);
    EXPECT_EQ(fy, -kG);
  }
  // Kinematics that declare no degree of freedom are a tank at rest too.
  TankKinematics still;
  still.angle = 0.7;  // ignored: the motion does not rotate
  const FrameForce g(kG, still);
  EXPECT_EQ(g.terms(), static_cast<std::uint32_t>(FrameForce::gravity));
  double fx, fy;
  eval(g, kPoints[2], fx, fy);
  EXPECT_EQ(fx, 0.0);
  EXPECT_EQ(fy, -kG);
}

TEST(FrameForce, PureSwayHasNoRotationTermsAndIsMinusTheAcceleration) {
  TankKinematics k;
  k.translates = true;
  k.acceleration = {2.5, -0.75};
  k.velocity = {0.4, 0.1};  // a velocity of the frame does not enter
  const FrameForce f(kG, k);
  EXPECT_EQ(f.terms() & kRotationTerms, 0u);
  EXPECT_EQ(f.terms(), static_cast<std::uint32_t>(FrameForce::gravity | FrameForce::translation));
  EXPECT_FALSE(f.rotates());
  for (const auto& p : kPoints) {
    double fx, fy;
    eval(f, p, fx, fy);
    EXPECT_EQ(fx, -2.5);  // g - A, R = I: exact
    EXPECT_EQ(fy, -kG + 0.75);
  }
}

TEST(FrameForce, RollGravityIsMinusGSinAndMinusGCos) {
  for (double theta : {0.1, -0.35, 1.0}) {
    const FrameForce f(kG, roll(theta, 0.0, 0.0));
    EXPECT_EQ(f.terms(), static_cast<std::uint32_t>(FrameForce::gravity) | kRotationTerms);
    EXPECT_NEAR(f.uniform_x(), -kG * std::sin(theta), kTight);
    EXPECT_NEAR(f.uniform_y(), -kG * std::cos(theta), kTight);
    // A positive roll lifts the right end: the water is pushed to the left (low) end.
    EXPECT_EQ(f.uniform_x() < 0.0, theta > 0.0);
    for (const auto& p : kPoints) {  // at rest in a still-tilted tank: no other term
      double fx, fy;
      const Point still{p.x, p.y, 0.0, 0.0};
      eval(f, still, fx, fy);
      EXPECT_NEAR(fx, -kG * std::sin(theta), kTight);
      EXPECT_NEAR(fy, -kG * std::cos(theta), kTight);
    }
  }
}

TEST(FrameForce, EachRotationTermAgainstTheFormula) {
  const double theta = 0.2;
  // Euler: theta'' only; at r - r_O = (rx, ry) the term is theta'' (ry, -rx).
  {
    const auto k = roll(theta, 0.0, 1.5);
    const FrameForce f(kG, k);
    for (const auto& p : kPoints) {
      double fx, fy;
      eval(f, p, fx, fy);
      const double rx = p.x - 0.3, ry = p.y - 0.15;
      EXPECT_NEAR(fx - f.uniform_x(), 1.5 * ry, kTight);
      EXPECT_NEAR(fy - f.uniform_y(), -1.5 * rx, kTight);
    }
    // The right end (rx > 0) of a tank spun up counter-clockwise lags: pushed down.
    double fx, fy;
    eval(f, {1.3, 0.15, 0.0, 0.0}, fx, fy);
    EXPECT_LT(fy - f.uniform_y(), 0.0);
  }
  // Coriolis: theta' only, the part that depends on u: 2 theta' (v, -u), to the right of the
  // relative velocity for a counter-clockwise rotation.
  {
    const FrameForce f(kG, roll(theta, 0.8, 0.0));
    for (const auto& p : kPoints) {
      double fx, fy, gx, gy;
      eval(f, p, fx, fy);
      eval(f, {p.x, p.y, 0.0, 0.0}, gx, gy);
      EXPECT_NEAR(fx - gx, 2.0 * 0.8 * p.v, kTight);
      EXPECT_NEAR(fy - gy, -2.0 * 0.8 * p.u, kTight);
    }
  }
  // Centrifugal: theta' only, the part that depends on r: theta'^2 (r - r_O), outwards.
  {
    const FrameForce f(kG, roll(theta, 0.8, 0.0));
    for (const auto& p : kPoints) {
      double fx, fy;
      eval(f, {p.x, p.y, 0.0, 0.0}, fx, fy);
      EXPECT_NEAR(fx - f.uniform_x(), 0.64 * (p.x - 0.3), kTight);
      EXPECT_NEAR(fy - f.uniform_y(), 0.64 * (p.y - 0.15), kTight);
    }
  }
}

TEST(FrameForce, RollWithTranslationIsTheWholeFormula) {
  auto k = roll(-0.4, 1.3, -2.2);
  k.translates = true;
  k.acceleration = {0.9, -1.7};
  const FrameForce f(kG, k);
  EXPECT_EQ(f.terms(), static_cast<std::uint32_t>(FrameForce::gravity | FrameForce::translation) |
                           kRotationTerms);
  for (const auto& p : kPoints) {
    double fx, fy;
    eval(f, p, fx, fy);
    const auto e = formula(k, kG, p);
    EXPECT_NEAR(fx, e.fx, 4.0 * kTight) << p.x << ", " << p.y;
    EXPECT_NEAR(fy, e.fy, 4.0 * kTight) << p.x << ", " << p.y;
  }
}
