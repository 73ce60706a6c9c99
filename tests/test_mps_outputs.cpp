// Sensors, free-surface gauges and the dam-break front (formulation.md, section 10; issue 3,
// item 7) on a small water column: at the start against the hydrostatic state the test knows
// (fluid at cell centres, p = rho g (H - y), walls at 0), and after a few steps against the
// averaging rule applied by the test to the module's own particles.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "slosh/framework/case.hpp"
#include "slosh/framework/kernel.hpp"
#include "slosh/mps/frame_force.hpp"
#include "slosh/mps/mps_module.hpp"
#include "test_support.hpp"

namespace fw = slosh::framework;
using fw::Json;
using slosh::test::TempDir;

namespace {

constexpr double kL0 = 0.01, kRho = 998.2, kG = 9.81;
constexpr double kH = 0.1, kA = 0.06;                    // column height and width [m]
constexpr double kBreadth = 0.7, kOx = 0.1, kOy = 0.05;  // [m]

struct SensorDef {
  const char* name;
  double x, y, radius;
  const char* average;
  const char* particles;
};
const SensorDef kSensors[] = {
    {"floor_mean", 0.03, 0.0, 0.02, "mean", "fluid_and_wall"},
    {"floor_fluid", 0.03, 0.0, 0.02, "mean", "fluid"},
    {"floor_max", 0.03, 0.0, 0.02, "max", "fluid_and_wall"},
    {"left_wall", 0.0, 0.045, 0.015, "mean", "fluid"},
    {"dry_right_wall", 0.2, 0.02, 0.015, "mean", "fluid"},  // no fluid within reach
};
struct GaugeDef {
  const char* name;
  double x, half_width;
};
const GaugeDef kGauges[] = {{"in_column", 0.03, 0.0}, {"edge", 0.055, 0.004}, {"dry", 0.15, 0.0}};

Json column_case(int steps) {
  Json sensors = Json::array(), gauges = Json::array();
  for (const auto& s : kSensors)
    sensors.push_back({{"name", s.name},
                       {"position", {s.x, s.y}},
                       {"radius", s.radius},
                       {"average", s.average},
                       {"particles", s.particles}});
  for (const auto& g : kGauges)
    gauges.push_back({{"name", g.name}, {"x", g.x}, {"half_width", g.half_width}});
  return {{"description", "outputs test: a water column in a small tank"},
          {"simulation",
           {{"end_time", 1.0}, {"max_steps", steps}, {"snapshot_interval", 0.0}, {"threads", 1}}},
          {"modules",
           {{{"name", "fluid"},
             {"type", "mps"},
             {"particle_spacing", kL0},
             {"scene",
              {{"tank", {{"length", 0.2}, {"height", 0.15}}},
               {"fluid_blocks", {{{"x", {0.0, kA}}, {"y", {0.0, kH}}}}}}},
             {"sensors", sensors},
             {"gauges", gauges},
             {"front", true},
             {"breadth", kBreadth},
             {"reference_point", {kOx, kOy}}}}}};
}

struct Sample {
  double x, y, p;
  bool fluid;
};

/// The sensor rule of formulation.md, section 10, applied by the test: over the particles within
/// the radius (fluid, or fluid and wall), the mean or the maximum of p; 0 when there are none.
double sensor(const std::vector<Sample>& ps, const SensorDef& s) {
  const bool walls = std::string(s.particles) == "fluid_and_wall";
  const bool mean = std::string(s.average) == "mean";
  double sum = 0.0, mx = -std::numeric_limits<double>::infinity();
  int count = 0;
  for (const auto& q : ps) {
    if (!q.fluid && !walls) continue;
    if (std::hypot(q.x - s.x, q.y - s.y) >= s.radius) continue;
    sum += q.p;
    mx = std::max(mx, q.p);
    ++count;
  }
  if (count == 0) return 0.0;
  return mean ? sum / count : mx;
}

/// Elevation of the free surface at x: the highest fluid particle within the half width, plus
/// l0 / 2 (particles are cell centres); 0 when the gauge is dry.
double gauge(const std::vector<Sample>& ps, const GaugeDef& g) {
  const double hw = g.half_width > 0.0 ? g.half_width : kL0;
  double top = -std::numeric_limits<double>::infinity();
  for (const auto& q : ps)
    if (q.fluid && std::abs(q.x - g.x) < hw) top = std::max(top, q.y);
  return std::isfinite(top) ? top + 0.5 * kL0 : 0.0;
}

double front(const std::vector<Sample>& ps) {
  double f = -std::numeric_limits<double>::infinity();
  for (const auto& q : ps)
    if (q.fluid) f = std::max(f, q.x);
  return f + 0.5 * kL0;
}

/// The initial state by construction: the column's cells, hydrostatic; the tank's two wall
/// layers (p = 0 at the start). Dummy particles are never in a sensor.
std::vector<Sample> initial_state() {
  std::vector<Sample> s;
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 6; ++i) {
      const double y = (j + 0.5) * kL0;
      s.push_back({(i + 0.5) * kL0, y, kRho * kG * (kH - y), true});
    }
  for (int j = -2; j < 17; ++j)
    for (int i = -2; i < 22; ++i) {
      const bool inside = i >= 0 && i < 20 && j >= 0 && j < 15;
      if (!inside) s.push_back({(i + 0.5) * kL0, (j + 0.5) * kL0, 0.0, false});
    }
  return s;
}

std::vector<Sample> module_state(const slosh::mps::MpsModule& m) {
  const auto& ps = m.particles();
  std::vector<Sample> s;
  for (std::size_t i = 0; i < ps.solved(); ++i)
    s.push_back({ps.x[i], ps.y[i], ps.p[i], ps.kind[i] == slosh::mps::Kind::fluid});
  return s;
}

}  // namespace

TEST(MpsOutputs, SensorsGaugesAndFrontAtTheStartAndAfterSteps) {
  TempDir dir("mps-outputs");
  fw::RunOptions o;
  o.output_dir = dir.path().string();
  o.quiet = true;
  fw::Simulation sim(fw::resolve_case(column_case(5)), o);
  ASSERT_EQ(sim.run(), fw::ExitCode::completed);
  const auto& m = dynamic_cast<const slosh::mps::MpsModule&>(sim.module("fluid"));
  EXPECT_EQ(m.steps(), 5);
  // A fixed tank: the frame force of every step was gravity alone.
  EXPECT_EQ(m.frame_terms(), static_cast<std::uint32_t>(slosh::mps::FrameForce::gravity));

  const auto sensors = slosh::test::read_csv(dir / "sensors.csv");
  const auto gauges = slosh::test::read_csv(dir / "gauges.csv");
  const auto fronts = slosh::test::read_csv(dir / "front.csv");
  ASSERT_EQ(sensors.rows.size(), 6u);  // t0 and five steps
  ASSERT_EQ(gauges.rows.size(), 6u);
  ASSERT_EQ(fronts.rows.size(), 6u);

  // At t0: the state the test built. The averages are of a few values: exact to round-off.
  const auto start = initial_state();
  for (const auto& s : kSensors) {
    const double want = sensor(start, s);
    EXPECT_NEAR(sensors.numbers(std::string(s.name) + " [Pa]").front(), want, 1e-12 * kRho * kG)
        << s.name;
  }
  // The floor sensor's mean over fluid only is the hydrostatic pressure at the mean depth of
  // the fluid cells within 2 l0 of the point (two rows: y = l0/2 and 3 l0/2) ...
  EXPECT_GT(sensor(start, kSensors[1]), kRho * kG * (kH - 1.5 * kL0));
  EXPECT_LT(sensor(start, kSensors[1]), kRho * kG * (kH - 0.5 * kL0));
  // ... the maximum is the deepest fluid cell's, and wall particles (p = 0) lower the mean.
  EXPECT_NEAR(sensor(start, kSensors[2]), kRho * kG * (kH - 0.5 * kL0), 1e-9);
  EXPECT_LT(sensor(start, kSensors[0]), sensor(start, kSensors[1]));
  EXPECT_EQ(sensors.numbers("dry_right_wall [Pa]").front(), 0.0);
  EXPECT_NEAR(gauges.numbers("in_column [m]").front(), kH, 1e-15);
  EXPECT_NEAR(gauges.numbers("edge [m]").front(), kH, 1e-15);
  EXPECT_EQ(gauges.numbers("dry [m]").front(), 0.0);
  EXPECT_NEAR(fronts.numbers("front_x [m]").front(), kA, 1e-15);

  // The load at t0, at rest: the walls carry the weight of the water, rho g V b downward, and its
  // moment about O is that of the weight at the column's centroid (formulation.md, section 7).
  const auto loads = slosh::test::read_csv(dir / "loads.csv");
  const double weight = kRho * kG * kA * kH * kBreadth;
  EXPECT_NEAR(loads.numbers("force_y [N]").front(), -weight, 1e-12 * weight);
  EXPECT_NEAR(loads.numbers("force_x [N]").front(), 0.0, 1e-12 * weight);
  EXPECT_NEAR(loads.numbers("force_y_tank [N]").front(), -weight, 1e-12 * weight);
  EXPECT_NEAR(loads.numbers("moment [N m]").front(), -weight * (0.5 * kA - kOx), 1e-12 * weight);

  // After the steps: the same rules on the module's particles as they are now.
  const auto now = module_state(m);
  for (const auto& s : kSensors)
    EXPECT_NEAR(sensors.numbers(std::string(s.name) + " [Pa]").back(), sensor(now, s),
                1e-12 * kRho * kG)
        << s.name;
  for (const auto& g : kGauges)
    EXPECT_EQ(gauges.numbers(std::string(g.name) + " [m]").back(), gauge(now, g)) << g.name;
  EXPECT_EQ(fronts.numbers("front_x [m]").back(), front(now));
  // The column has started to collapse: the front moved right, the pressures are the PPE's.
  EXPECT_GT(front(now), kA);
  EXPECT_NE(sensors.numbers("floor_mean [Pa]").back(), sensors.numbers("floor_mean [Pa]").front());

  // The summary states each sensor's rule and its peak over the rows.
  const auto& summary = sim.summary().at("sensors");
  for (const auto& s : kSensors) {
    const auto v = sensors.numbers(std::string(s.name) + " [Pa]");
    EXPECT_EQ(summary.at(s.name).at("average"), s.average);
    EXPECT_EQ(summary.at(s.name).at("particles"), s.particles);
    EXPECT_EQ(summary.at(s.name).at("radius"), s.radius);
    EXPECT_EQ(summary.at(s.name).at("filter"), "none");
    EXPECT_EQ(summary.at(s.name).at("peak").get<double>(), *std::max_element(v.begin(), v.end()));
  }
}

TEST(MpsOutputs, AGaugeBelowTheOriginOfAFileScene) {
  // A scene from a particle file has no tank and its own coordinates: a cup of water whose
  // surface is at y = -0.16 m. The gauge reads that elevation (not "dry"), the front x_max + l0/2.
  TempDir dir("mps-outputs-file");
  std::string text = "x,y,kind\n";
  const double x0 = -0.5, y0 = -0.2;  // the cup's inner bottom-left corner
  for (int j = -4; j < 8; ++j)
    for (int i = -4; i < 10; ++i) {
      const bool solid = i < 0 || i > 5 || j < 0;
      if (!solid && j > 3) continue;
      const char* kind = !solid ? "fluid" : (i < -2 || i > 7 || j < -2) ? "dummy" : "wall";
      text += std::to_string(x0 + (i + 0.5) * kL0) + "," + std::to_string(y0 + (j + 0.5) * kL0) +
              "," + kind + "\n";
    }
  slosh::test::write_text(dir / "cup.csv", text);
  const Json raw = {
      {"description", "outputs test: a cup from a file"},
      {"simulation",
       {{"end_time", 1.0}, {"max_steps", 1}, {"snapshot_interval", 0.0}, {"threads", 1}}},
      {"modules",
       {{{"name", "fluid"},
         {"type", "mps"},
         {"particle_spacing", kL0},
         {"scene", {{"file", dir / "cup.csv"}}},
         {"gauges", {{{"name", "middle"}, {"x", x0 + 0.03}}}},
         {"front", true}}}}};
  fw::RunOptions o;
  o.output_dir = dir / "out";
  o.quiet = true;
  fw::Simulation sim(fw::resolve_case(raw), o);
  ASSERT_EQ(sim.run(), fw::ExitCode::completed);
  const auto gauges = slosh::test::read_csv(dir / "out/gauges.csv");
  const auto fronts = slosh::test::read_csv(dir / "out/front.csv");
  // The file's coordinates are printed with 6 decimals: exact to 1e-6 m.
  EXPECT_NEAR(gauges.numbers("middle [m]").front(), y0 + 4 * kL0, 1e-6);
  EXPECT_NEAR(fronts.numbers("front_x [m]").front(), x0 + 6 * kL0, 1e-6);
}
