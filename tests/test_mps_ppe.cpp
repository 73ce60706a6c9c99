// The pressure Poisson equation (formulation.md, sections 2 and 6) on small systems whose answer
// is known: a manufactured source (the discrete Laplacian of a chosen pressure, zero on the
// Dirichlet particles) has exactly that pressure as its solution. Checks the solve to the
// tolerance asked, the warm start, a fluid cluster with no free-surface particle, and the
// incomplete-Cholesky preconditioner against Jacobi.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "mps_test_support.hpp"
#include "slosh/framework/case.hpp"
#include "slosh/framework/kernel.hpp"
#include "slosh/mps/mps_module.hpp"
#include "slosh/mps/ppe.hpp"
#include "slosh/mps/weight.hpp"
#include "test_support.hpp"

using slosh::mps::Kind;
using slosh::mps::LaplacianCoefficient;
using slosh::mps::LaplacianModel;
using slosh::mps::ParticleSet;
using slosh::mps::Preconditioner;

namespace {

constexpr double kL0 = 0.01;
constexpr double kRe = 3.1 * kL0;

/// A block of nx x ny fluid particles whose top two rows are free surface (Dirichlet p = 0),
/// optionally with a second, separate block (`floating` x `floating`, 1 m to the right) that has
/// no free-surface particle at all.
struct System {
  ParticleSet ps;
  slosh::mps::NeighbourList nl;
  std::vector<std::uint8_t> surface;
  std::vector<double> exact, source;
  std::size_t grounded = 0;  ///< particles [0, grounded) are the block with a free surface
};

/// The Laplacian coefficient as the PPE matrix stores it (mps/amg.hpp: single precision, the
/// diagonal their sum in double): the operator the solver inverts. With the unrounded
/// coefficient the manufactured pressure solves a system 6e-8 away in each coefficient, and the
/// checks below at tolerances down to 1e-12 would measure that rounding, not the solve.
double stored(const LaplacianCoefficient& lap, double r2) {
  return static_cast<double>(static_cast<slosh::mps::MatrixValue>(lap(r2)));
}

System make_system(int nx, int ny, int floating, const LaplacianCoefficient& lap) {
  System s;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) s.ps.add((i + 0.5) * kL0, (j + 0.5) * kL0, Kind::fluid);
  s.grounded = s.ps.size();
  for (int j = 0; j < floating; ++j)
    for (int i = 0; i < floating; ++i)
      s.ps.add(1.0 + (i + 0.5) * kL0, (j + 0.5) * kL0, Kind::fluid);
  s.ps.group_by_kind(true);
  s.nl = slosh::test::neighbours(s.ps, kRe, s.ps.solved());
  const double top = ny * kL0;
  s.surface.assign(s.ps.size(), 0);
  s.exact.assign(s.ps.size(), 0.0);
  for (std::size_t i = 0; i < s.ps.size(); ++i) {
    const double x = s.ps.x[i], y = s.ps.y[i];
    if (i < s.grounded) {
      s.surface[i] = y > top - 2.0 * kL0;
      // Hydrostatic-like with a horizontal ripple; zero on the Dirichlet rows.
      if (!s.surface[i]) s.exact[i] = 998.0 * 9.81 * (top - y) + 40.0 * std::sin(25.0 * x);
    } else {
      s.exact[i] = 300.0 * std::cos(40.0 * (x - 1.0)) * std::cos(30.0 * y);
    }
  }
  // source_i = lap(p)_i = sum_j a_ij (p_j - p_i), the operator the solver inverts.
  s.source.assign(s.ps.size(), 0.0);
  for (std::size_t i = 0; i < s.ps.size(); ++i)
    for (auto k = s.nl.offset[i]; k < s.nl.offset[i + 1]; ++k) {
      const auto j = s.nl.index[k];
      const double dx = s.ps.x[j] - s.ps.x[i], dy = s.ps.y[j] - s.ps.y[i];
      s.source[i] += stored(lap, dx * dx + dy * dy) * (s.exact[j] - s.exact[i]);
    }
  return s;
}

/// |b - A p| / |b| over the unknowns, recomputed here: b = -source, (A p)_i = -lap(p)_i.
double true_residual(const System& s, const std::vector<double>& p,
                     const LaplacianCoefficient& lap) {
  double r2 = 0.0, b2 = 0.0;
  for (std::size_t i = 0; i < s.ps.size(); ++i) {
    if (s.surface[i]) continue;
    double l = 0.0;
    for (auto k = s.nl.offset[i]; k < s.nl.offset[i + 1]; ++k) {
      const auto j = s.nl.index[k];
      const double dx = s.ps.x[j] - s.ps.x[i], dy = s.ps.y[j] - s.ps.y[i];
      l += stored(lap, dx * dx + dy * dy) * ((s.surface[j] ? 0.0 : p[j]) - p[i]);
    }
    r2 += (l - s.source[i]) * (l - s.source[i]);
    b2 += s.source[i] * s.source[i];
  }
  return std::sqrt(r2 / b2);
}

/// max |p - exact| / max |exact| over particles [from, to).
double error(const System& s, const std::vector<double>& p, std::size_t from, std::size_t to) {
  double e = 0.0, m = 0.0;
  for (std::size_t i = from; i < to; ++i) {
    e = std::max(e, std::abs(p[i] - s.exact[i]));
    m = std::max(m, std::abs(s.exact[i]));
  }
  return e / m;
}

slosh::mps::Options options(double tol, Preconditioner pc = Preconditioner::jacobi) {
  slosh::mps::Options o;
  o.ppe_tolerance = tol;
  o.ppe_max_iterations = 5000;
  o.preconditioner = pc;
  o.l0 = kL0;  // the AMG aggregates in cells of a few l0
  return o;
}

const auto kC = slosh::mps::lattice_constants(kRe, kL0);

}  // namespace

TEST(Ppe, ManufacturedSourceIsSolvedToTheToleranceAsked) {
  for (auto model : {LaplacianModel::hl, LaplacianModel::standard}) {
    const LaplacianCoefficient lap(model, kC, 1.0);
    auto s = make_system(16, 14, 0, lap);
    for (double tol : {1e-4, 1e-8, 1e-12}) {
      auto ps = s.ps;  // cold start: p = 0
      slosh::mps::PressureSolver solver;
      const auto r = solver.solve(ps, s.nl, s.surface, s.source, lap, options(tol));
      ASSERT_TRUE(r.converged);
      EXPECT_EQ(r.floating_clusters, 0u);
      EXPECT_EQ(r.unknowns, 16u * 12u);
      EXPECT_GT(r.iterations, 5);
      EXPECT_LE(r.relative_residual, tol);
      // The residual the solver reports is the true one (CG's recurrence drifts from it only by
      // round-off, here below 1e-13).
      const double res = true_residual(s, ps.p, lap);
      EXPECT_LE(res, tol * 1.001 + 1e-13) << tol;
      // Error <= cond(A) x residual; this 192-unknown system has cond(A) of a few hundred, so
      // 1e3 x tol bounds the error (measured values printed).
      const double err = error(s, ps.p, 0, s.grounded);
      EXPECT_LE(err, 1e3 * tol) << tol;
      for (std::size_t i = 0; i < ps.size(); ++i) {
        if (s.surface[i]) {
          ASSERT_EQ(ps.p[i], 0.0);
        }
      }
      std::printf(
          "%s Laplacian, tolerance %.0e: %d iterations, residual %.2e (recomputed %.2e), "
          "error %.2e\n",
          model == LaplacianModel::hl ? "HL" : "standard", tol, r.iterations, r.relative_residual,
          res, err);
    }
  }
}

TEST(Ppe, ASolverReusedOnSmallerAndLargerSystemsSolvesAsAFreshOne) {
  // The solver keeps its matrix storage and the per-thread regions the assembly fills in one
  // pass, sized from the last count; a larger system overflows them (the counting pass runs), a
  // smaller one fits. Either way the answer must be the fresh solver's, bit for bit.
  const LaplacianCoefficient lap(LaplacianModel::hl, kC, 1.0);
  const auto small = make_system(12, 10, 0, lap), large = make_system(30, 24, 4, lap);
  for (auto pc : {Preconditioner::jacobi, Preconditioner::amg}) {
    slosh::mps::PressureSolver reused;
    for (const System* s : {&small, &large, &large, &small, &large}) {
      auto a = s->ps, b = s->ps;
      slosh::mps::PressureSolver fresh;
      const auto ra = fresh.solve(a, s->nl, s->surface, s->source, lap, options(1e-10, pc));
      const auto rb = reused.solve(b, s->nl, s->surface, s->source, lap, options(1e-10, pc));
      ASSERT_TRUE(ra.converged);
      ASSERT_TRUE(rb.converged);
      EXPECT_EQ(ra.iterations, rb.iterations);
      for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a.p[i], b.p[i]) << "particle " << i;
      EXPECT_LE(error(*s, b.p, 0, s->grounded), 1e-6);
    }
  }
}

TEST(Ppe, WarmStartFromTheAnswerNeedsNoIteration) {
  const LaplacianCoefficient lap(LaplacianModel::hl, kC, 1.0);
  auto s = make_system(16, 14, 0, lap);
  auto ps = s.ps;
  ps.p = s.exact;
  slosh::mps::PressureSolver solver;
  const auto r = solver.solve(ps, s.nl, s.surface, s.source, lap, options(1e-10));
  ASSERT_TRUE(r.converged);
  EXPECT_LE(r.iterations, 1);
  EXPECT_LE(error(s, ps.p, 0, s.grounded), 1e-12);
  // A guess off by a little converges faster than a cold start.
  auto near = s.ps;
  for (std::size_t i = 0; i < near.size(); ++i) near.p[i] = s.exact[i] * (1.0 + 1e-6);
  auto cold = s.ps;
  slosh::mps::PressureSolver a, b;
  const auto rn = a.solve(near, s.nl, s.surface, s.source, lap, options(1e-10));
  const auto rc = b.solve(cold, s.nl, s.surface, s.source, lap, options(1e-10));
  EXPECT_LT(rn.iterations, rc.iterations);
}

TEST(Ppe, AClusterWithNoFreeSurfaceIsRegularisedAndCounted) {
  const LaplacianCoefficient lap(LaplacianModel::hl, kC, 1.0);
  auto s = make_system(16, 14, 6, lap);
  auto ps = s.ps;
  slosh::mps::PressureSolver solver;
  const auto r = solver.solve(ps, s.nl, s.surface, s.source, lap, options(1e-10));
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.floating_clusters, 1u);
  for (double p : ps.p) ASSERT_TRUE(std::isfinite(p));
  // The block with a free surface is solved as if alone. The floating one, whose source is
  // consistent (a Laplacian), is solved up to a constant, chosen so that its lowest pressure is
  // 0 (a free surface's); the shift of 1e-6 of the diagonal leaves an error of that order.
  EXPECT_LE(error(s, ps.p, 0, s.grounded), 1e-7);
  double low_p = 1e300, low_e = 1e300;
  for (std::size_t i = s.grounded; i < ps.size(); ++i) {
    low_p = std::min(low_p, ps.p[i]);
    low_e = std::min(low_e, s.exact[i]);
  }
  EXPECT_EQ(low_p, 0.0);
  for (std::size_t i = s.grounded; i < ps.size(); ++i)
    ASSERT_NEAR(ps.p[i], s.exact[i] - low_e, 1e-4 * 300.0) << i;

  // A source that is not consistent (a uniform compression of the drop, which a closed cluster
  // cannot have) is solved for its consistent part: the same answer as the source with its
  // cluster mean removed, not a uniform pressure of order 1/shift.
  auto inconsistent = make_system(16, 14, 6, lap);
  auto consistent = inconsistent;
  for (std::size_t i = inconsistent.grounded; i < inconsistent.ps.size(); ++i)
    inconsistent.source[i] += -1e5;
  slosh::mps::PressureSolver solver2, solver3;
  const auto r2 = solver2.solve(inconsistent.ps, inconsistent.nl, inconsistent.surface,
                                inconsistent.source, lap, options(1e-12));
  const auto r3 = solver3.solve(consistent.ps, consistent.nl, consistent.surface, consistent.source,
                                lap, options(1e-12));
  EXPECT_TRUE(r2.converged);
  EXPECT_EQ(r2.floating_clusters, 1u);
  ASSERT_TRUE(r3.converged);
  for (std::size_t i = 0; i < inconsistent.ps.size(); ++i)
    ASSERT_NEAR(inconsistent.ps.p[i], consistent.ps.p[i], 1e-6 * 300.0) << i;

  // With the source made consistent, the shift is not what makes the system solvable: without
  // it CG converges to the same pressures (the shift keeps A definite for the preconditioner).
  auto bare = make_system(16, 14, 6, lap);
  auto o = options(1e-12);
  o.singular_regularisation = 0.0;
  slosh::mps::PressureSolver solver4;
  const auto r4 = solver4.solve(bare.ps, bare.nl, bare.surface, bare.source, lap, o);
  EXPECT_TRUE(r4.converged);
  for (std::size_t i = 0; i < bare.ps.size(); ++i)
    ASSERT_NEAR(bare.ps.p[i], consistent.ps.p[i], 1e-3 * 300.0) << i;
}

TEST(Ppe, AnIsolatedParticleNotOnTheSurfaceIsAClusterOfOne) {
  // A particle with no neighbour at all has an empty row (A_ii = 0): a shift proportional to the
  // diagonal cannot regularise it. The module flags such a splash as free surface unless
  // free_surface.splash_beta is 0; the solver must not fail either way.
  const LaplacianCoefficient lap(LaplacianModel::hl, kC, 1.0);
  auto s = make_system(16, 14, 6, lap);
  s.ps.add(2.0, 0.005, Kind::fluid);
  s.ps.group_by_kind(false);
  s.surface.push_back(0);
  s.source.push_back(-1e5);
  s.exact.push_back(0.0);
  s.nl = slosh::test::neighbours(s.ps, kRe, s.ps.solved());
  for (auto pc : {Preconditioner::jacobi, Preconditioner::incomplete_cholesky}) {
    auto ps = s.ps;
    slosh::mps::PressureSolver solver;
    const auto r = solver.solve(ps, s.nl, s.surface, s.source, lap, options(1e-10, pc));
    EXPECT_TRUE(r.converged);
    EXPECT_EQ(r.floating_clusters, 2u);
    for (double p : ps.p) ASSERT_TRUE(std::isfinite(p));
    EXPECT_EQ(ps.p.back(), 0.0);  // nothing pushes on it: the pressure of a splash
    EXPECT_LE(error(s, ps.p, 0, s.grounded), 1e-7);
  }
}

TEST(Ppe, IncompleteCholeskyGivesTheSameAnswerInFewerIterations) {
  const LaplacianCoefficient lap(LaplacianModel::hl, kC, 1.0);
  auto s = make_system(30, 30, 0, lap);
  const double tol = 1e-10;
  auto pj = s.ps, pi = s.ps;
  slosh::mps::PressureSolver a, b;
  const auto rj = a.solve(pj, s.nl, s.surface, s.source, lap, options(tol, Preconditioner::jacobi));
  const auto ri = b.solve(pi, s.nl, s.surface, s.source, lap,
                          options(tol, Preconditioner::incomplete_cholesky));
  ASSERT_TRUE(rj.converged);
  ASSERT_TRUE(ri.converged);
  EXPECT_LE(ri.relative_residual, tol);
  EXPECT_LE(true_residual(s, pi.p, lap), tol * 1.001 + 1e-13);
  // Both within cond(A) x tol of the answer (cond ~ 1e3 for 840 unknowns), hence of each other.
  EXPECT_LE(error(s, pi.p, 0, s.grounded), 1e4 * tol);
  EXPECT_LE(error(s, pj.p, 0, s.grounded), 1e4 * tol);
  EXPECT_LT(ri.iterations, rj.iterations);
  std::printf("30 x 30 block: Jacobi %d iterations, incomplete Cholesky %d\n", rj.iterations,
              ri.iterations);
}

TEST(Ppe, AClosedTankFullOfWaterRunsWithItsFloatingClusterCounted) {
  // A tank filled to the lid has no free surface: at the start the whole system is one cluster
  // without a Dirichlet particle. Every such solve is regularised and counted, and the level of
  // the pressure is that of a surface at the lid (it used to grow by ~15 kPa a step, 15 rho g H,
  // and push the particles through the walls within three steps).
  namespace fw = slosh::framework;
  const double height = 0.1;
  const fw::Json raw = {
      {"description", "a closed tank full of water"},
      {"simulation",
       {{"end_time", 1.0}, {"max_steps", 5}, {"snapshot_interval", 0.0}, {"threads", 1}}},
      {"modules",
       {{{"name", "fluid"},
         {"type", "mps"},
         {"particle_spacing", kL0},
         {"scene",
          {{"tank", {{"length", 0.1}, {"height", height}}},
           {"fluid_blocks", {{{"x", {0.0, 0.1}}, {"y", {0.0, height}}}}}}}}}}};
  slosh::test::TempDir dir("mps-full-tank");
  fw::RunOptions o;
  o.output_dir = dir.path().string();
  o.quiet = true;
  fw::Simulation sim(fw::resolve_case(raw), o);
  ASSERT_EQ(sim.run(), fw::ExitCode::completed) << sim.summary().at("end_reason");
  const auto& ppe = sim.summary().at("ppe");
  EXPECT_EQ(ppe.at("solves"), 5);
  EXPECT_EQ(ppe.at("floating_cluster_solves"), 5);
  EXPECT_LE(ppe.at("max_relative_residual").get<double>(), ppe.at("tolerance").get<double>());
  const auto& m = dynamic_cast<const slosh::mps::MpsModule&>(sim.module("fluid"));
  const auto& ps = m.particles();
  double low = 1e300, bottom = 0.0;
  int bottom_count = 0;
  for (std::size_t i = 0; i < ps.solved(); ++i) low = std::min(low, ps.p[i]);
  for (std::size_t i = 0; i < ps.fluid; ++i)
    if (ps.y[i] < kL0) {
      bottom += ps.p[i];
      ++bottom_count;
    }
  bottom /= bottom_count;
  EXPECT_EQ(low, 0.0);  // the cluster's lowest pressure
  // The floor row carries about rho g H: a loose band, because the HS source and the HL
  // Laplacian are off by their lattice factors and five steps are no settled state (measured
  // 1.01 rho g H); the level error this guards against was 15 times rho g H and growing.
  const double rgh = 998.2 * 9.81 * height;
  EXPECT_GT(bottom, 0.4 * rgh);
  EXPECT_LT(bottom, 1.5 * rgh);
  std::printf("full closed tank after 5 steps: floor row %.0f Pa = %.2f rho g H\n", bottom,
              bottom / rgh);
}

namespace {

// One step of a tank with a water block on its right and a single droplet at rest pressed
// against the dry floor on its left (0.05 l0 above the inner floor): the largest pressure
// of the wall particles within 2 l0 of the droplet, and the droplet's vertical velocity after
// the step.
struct DropletOnFloor {
  double wall_pressure = -1.0;
  double v_after = 0.0;
  bool ran = false;
};

DropletOnFloor droplet_on_floor(int min_fluid_neighbours) {
  namespace fw = slosh::framework;
  slosh::test::TempDir dir("mps-droplet");
  const double x = 0.02, y = 0.05 * kL0;
  const auto file = (dir.path() / "droplet.csv").string();
  slosh::test::write_text(file, "x,y,kind,u,v,p\n" + std::to_string(x) + "," + std::to_string(y) + ",fluid,0,0,0\n");
  const fw::Json raw = {
      {"description", "a droplet on a dry floor"},
      {"simulation", {{"end_time", 1.0}, {"max_steps", 1}, {"snapshot_interval", 0.0}, {"threads", 1}}},
      {"modules",
       {{{"name", "fluid"},
         {"type", "mps"},
         {"particle_spacing", kL0},
         {"free_surface", {{"min_fluid_neighbours", min_fluid_neighbours}}},
         {"time_step", {{"max", 1e-3}}},
         {"scene",
          {{"tank", {{"length", 0.1}, {"height", 0.06}}},
           {"file", file},
           {"fluid_blocks", {{{"x", {0.05, 0.1}}, {"y", {0.0, 0.03}}}}}}}}}}};
  fw::RunOptions o;
  o.output_dir = (dir.path() / "out").string();
  o.quiet = true;
  fw::Simulation sim(fw::resolve_case(raw), o);
  DropletOnFloor r;
  if (sim.run() != fw::ExitCode::completed) return r;
  const auto& m = dynamic_cast<const slosh::mps::MpsModule&>(sim.module("fluid"));
  const auto& ps = m.particles();
  std::size_t d = ps.fluid;
  for (std::size_t i = 0; i < ps.fluid; ++i)
    if (ps.x[i] < 0.04) d = i;
  if (d == ps.fluid) return r;
  r.ran = true;
  r.v_after = ps.v[d];
  r.wall_pressure = 0.0;
  for (std::size_t i = ps.fluid; i < ps.solved(); ++i)
    if (std::hypot(ps.x[i] - ps.x[d], ps.y[i] - ps.y[d]) < 2.0 * kL0) r.wall_pressure = std::max(r.wall_pressure, ps.p[i]);
  return r;
}

}  // namespace

// docs/mps-method.md, section 5: a droplet pressed against a dry wall raises its own number
// density and that of the wall particles under it above beta n0, and the PPE of the lone
// particle throws it off faster than it came (the kicks that stopped long violent runs). With
// the isolation test (default, 3 fluid neighbours) the dry wall particles are Dirichlet p = 0
// and the droplet's pressure impulse is at most (1 + e) times its speed (e = 0.2, the collision
// step's restitution): it is stopped and reflected at most as a collision would.
TEST(Ppe, AnIsolatedDropletAtADryWallIsStoppedNotKicked) {
  const auto off = droplet_on_floor(0);
  const auto on = droplet_on_floor(3);
  std::printf("droplet at rest on a dry floor, after one step: v = %.4f m/s and wall pressure %.1f Pa "
              "without the isolation test, v = %.3f m/s and %.1f Pa with\n",
              off.v_after, off.wall_pressure, on.v_after, on.wall_pressure);
  ASSERT_TRUE(off.ran);
  ASSERT_TRUE(on.ran);
  EXPECT_GT(off.wall_pressure, 10.0);  // the configuration this guards against
  EXPECT_EQ(on.wall_pressure, 0.0);
  // The speed before the pressure step is g dt (dt = 1e-3 s); the pressure may stop it and
  // reflect at most e times it.
  const double before = 9.81e-3;
  EXPECT_LE(on.v_after, 0.2 * before + 1e-12);
  EXPECT_GE(on.v_after, -before - 1e-12);
}
