// The AMG preconditioner (mps/amg.hpp) keeps its levels' storage from one setup to the next, so
// that a setup every step allocates nothing new once the hierarchy has its size (fresh pages
// were 16 % of the step at 85,000 particles: docs/mps-method.md, section 6). Reuse must not
// change a single bit: a preconditioner set up on other matrices first applies exactly as a
// fresh one does, on a smaller and on a larger matrix than the one before.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "slosh/mps/amg.hpp"

namespace {

/// The 5-point Laplacian of an nx x ny grid of spacing h with Dirichlet boundaries, in compressed
/// rows (both triangles), its unknowns at the grid points.
struct Grid {
  std::vector<int> ptr{0}, idx;
  std::vector<slosh::mps::MatrixValue> val;
  std::vector<double> x, y;
  int n = 0;
  Grid(int nx, int ny, double h) {
    n = nx * ny;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int r = j * nx + i;
        auto add = [&](int c, double v) {
          idx.push_back(c);
          val.push_back(static_cast<slosh::mps::MatrixValue>(v));
        };
        if (j > 0) add(r - nx, -1.0);
        if (i > 0) add(r - 1, -1.0);
        add(r, 4.0 + 0.01 * ((i * 7 + j * 3) % 5));  // a little variety on the diagonal
        if (i + 1 < nx) add(r + 1, -1.0);
        if (j + 1 < ny) add(r + nx, -1.0);
        ptr.push_back(static_cast<int>(idx.size()));
        x.push_back(i * h);
        y.push_back(j * h);
      }
  }
};

std::vector<double> apply_once(slosh::mps::AmgPreconditioner& amg, const Grid& g) {
  amg.setup(g.ptr.data(), g.idx.data(), g.val.data(), g.n, g.x.data(), g.y.data(), 2.0);
  std::vector<double> r(static_cast<std::size_t>(g.n)), z(static_cast<std::size_t>(g.n));
  for (int i = 0; i < g.n; ++i) r[static_cast<std::size_t>(i)] = std::sin(0.37 * i) + 0.5;
  amg.apply(r.data(), z.data());
  return z;
}

TEST(Amg, ASetupThatReusesTheLastOnesStorageAppliesBitwiseAsAFreshOne) {
  const Grid small(40, 30, 1.0), large(90, 70, 1.0), mid(60, 50, 1.0);
  slosh::mps::AmgPreconditioner reused;
  apply_once(reused, large);  // storage sized for the large grid, then used for smaller ones
  for (const Grid* g : {&small, &mid, &large, &small}) {
    slosh::mps::AmgPreconditioner fresh;
    const auto a = apply_once(fresh, *g);
    const auto b = apply_once(reused, *g);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
      ASSERT_EQ(a[i], b[i]) << "grid of " << g->n << ", entry " << i;
    EXPECT_EQ(fresh.levels(), reused.levels());
    EXPECT_GT(fresh.levels(), 1) << "the grid must be large enough to coarsen";
  }
}

TEST(Amg, OneVCycleReducesTheErrorOfAGridLaplacian) {
  // M^-1 must approximate A^-1: for r = A e, the V-cycle's z is closer to e than zero is.
  const Grid g(80, 60, 1.0);
  std::vector<double> e(static_cast<std::size_t>(g.n)), r(e.size(), 0.0), z(e.size());
  for (int i = 0; i < g.n; ++i)
    e[static_cast<std::size_t>(i)] = std::cos(0.05 * i) + 0.2 * std::sin(1.3 * i);
  for (int i = 0; i < g.n; ++i)
    for (int k = g.ptr[static_cast<std::size_t>(i)]; k < g.ptr[static_cast<std::size_t>(i) + 1];
         ++k)
      r[static_cast<std::size_t>(i)] +=
          static_cast<double>(g.val[static_cast<std::size_t>(k)]) *
          e[static_cast<std::size_t>(g.idx[static_cast<std::size_t>(k)])];
  slosh::mps::AmgPreconditioner amg;
  amg.setup(g.ptr.data(), g.idx.data(), g.val.data(), g.n, g.x.data(), g.y.data(), 2.0);
  amg.apply(r.data(), z.data());
  double err = 0.0, ref = 0.0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    err += (z[i] - e[i]) * (z[i] - e[i]);
    ref += e[i] * e[i];
  }
  // one V-cycle of smoothed aggregation typically removes most of the error; half is a loose bound
  EXPECT_LT(std::sqrt(err / ref), 0.5);
}

TEST(Amg, ACellThatIsNotPositiveOrPositionsThatAreNotFiniteAreRefusedNotUndefined) {
  // A zero cell, or a NaN position, once made the aggregation grid's size a cast of an infinity
  // (undefined behaviour, caught by UBSan): now a caller's mistake is an invalid_argument, and
  // positions that cannot be aggregated are a runtime_error, on which the PPE solve falls back
  // to Jacobi.
  const Grid g(80, 60, 1.0);  // large enough to be coarsened
  slosh::mps::AmgPreconditioner amg;
  for (double cell : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::nan("")})
    EXPECT_THROW(amg.setup(g.ptr.data(), g.idx.data(), g.val.data(), g.n, g.x.data(), g.y.data(), cell),
                 std::invalid_argument)
        << cell;
  auto x = g.x;
  x[7] = std::nan("");
  EXPECT_THROW(amg.setup(g.ptr.data(), g.idx.data(), g.val.data(), g.n, x.data(), g.y.data(), 2.0),
               std::runtime_error);
  x[7] = 1e300;
  EXPECT_THROW(amg.setup(g.ptr.data(), g.idx.data(), g.val.data(), g.n, x.data(), g.y.data(), 2.0),
               std::runtime_error);
  // and the solver is still usable afterwards
  EXPECT_NO_THROW(amg.setup(g.ptr.data(), g.idx.data(), g.val.data(), g.n, g.x.data(), g.y.data(), 2.0));
}

}  // namespace
