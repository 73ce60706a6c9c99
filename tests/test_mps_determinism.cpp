// Determinism (issue 3, item 8): the same run twice with two threads gives bitwise-identical
// snapshots and series. Between one and two threads: every OpenMP loop of the step is a gather
// over rows or an order-free max or integer sum, so with the serial incomplete-Cholesky solve
// the runs are bitwise equal; the Jacobi-PCG (the default) sums its dot products per thread, so
// its last bits depend on the thread count (deterministic for a given count, which is what the
// issue asks) and the runs differ by round-off, measured here. The run: a coarse dam break (200
// fluid particles, 0.1 s, collisions and a moving free surface); the particles compared are
// those of the last snapshot, which holds the module's state bitwise (tests/test_snapshots.cpp).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "slosh/framework/hdf5.hpp"
#include "slosh/mps/neighbours.hpp"
#include "test_support.hpp"
#include "xdmf_check.hpp"

namespace h5 = slosh::framework::h5;
using slosh::test::TempDir;

namespace {

struct Outcome {
  std::string dir;
  slosh::mps::ParticleSet particles;  ///< from the last snapshot
  std::int64_t steps = 0;
};

/// Runs the case as a subprocess (its idle OpenMP threads sleep rather than spin, which on a
/// shared machine made in-process two-thread runs twenty times slower) and reads the particles
/// of its last snapshot back.
Outcome run_dam_break(const TempDir& tmp, const std::string& tag, int threads,
                      const std::vector<std::string>& extra = {}) {
  Outcome o;
  o.dir = tmp / tag;
  std::vector<std::string> argv{
      SLOSH_BINARY, "run", slosh::test::source_path("cases/dam_break.json"),
      "--out",      o.dir, "--quiet"};
  for (const std::string& s : std::vector<std::string>{
           "modules[fluid].particle_spacing=0.0146", "simulation.end_time=0.1",
           "simulation.snapshot_interval=0.05", "simulation.threads=" + std::to_string(threads)}) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  for (const auto& s : extra) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  const auto r = slosh::test::run_process(argv, tmp / tag);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  o.steps = slosh::test::read_json(o.dir + "/summary.json").at("steps").get<std::int64_t>();
  const auto grids = slosh::test::check_xdmf(o.dir + "/fluid.xdmf");
  auto f = h5::open_file_read(o.dir + "/" + grids.back().file);
  const auto pos = h5::read_doubles(f, "position"), vel = h5::read_doubles(f, "velocity");
  const auto p = h5::read_doubles(f, "pressure"), n = h5::read_doubles(f, "number_density");
  const auto kind = h5::read_int32(f, "kind");
  auto& ps = o.particles;
  for (std::size_t i = 0; i < kind.size(); ++i) {
    ps.add(pos[3 * i], pos[3 * i + 1], static_cast<slosh::mps::Kind>(kind[i]), vel[3 * i],
           vel[3 * i + 1], p[i]);
    ps.n[i] = n[i];
  }
  ps.group_by_kind(false);  // already in kind order: this sets the counts
  return o;
}

void expect_same_particles(const slosh::mps::ParticleSet& a, const slosh::mps::ParticleSet& b,
                           const std::string& what) {
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, va, vb] : {std::tuple{"x", &a.x, &b.x},
                                     {"y", &a.y, &b.y},
                                     {"u", &a.u, &b.u},
                                     {"v", &a.v, &b.v},
                                     {"p", &a.p, &b.p},
                                     {"n", &a.n, &b.n}}) {
    std::size_t differ = 0, first = va->size();
    for (std::size_t i = 0; i < va->size(); ++i)
      if (std::memcmp(&(*va)[i], &(*vb)[i], sizeof(double)) != 0) {
        if (differ++ == 0) first = i;
      }
    EXPECT_EQ(differ, 0u) << what << ": " << name << " differs at " << differ
                          << " particles, the first " << first;
  }
}

void expect_same_outputs(const std::string& a, const std::string& b) {
  for (const char* f : {"diagnostics.csv", "sensors.csv", "loads.csv", "front.csv"})
    EXPECT_EQ(slosh::test::read_text(a + "/" + f), slosh::test::read_text(b + "/" + f)) << f;
  const auto ga = slosh::test::check_xdmf(a + "/fluid.xdmf");
  const auto gb = slosh::test::check_xdmf(b + "/fluid.xdmf");
  ASSERT_EQ(ga.size(), gb.size());
  ASSERT_EQ(ga.size(), 3u);  // t = 0, 0.05, 0.1
  for (std::size_t k = 0; k < ga.size(); ++k) {
    ASSERT_EQ(ga[k].attributes, gb[k].attributes);
    auto fa = h5::open_file_read(a + "/" + ga[k].file);
    auto fb = h5::open_file_read(b + "/" + gb[k].file);
    std::vector<std::string> names = ga[k].attributes;
    names.push_back("position");
    for (const auto& name : names) {
      if (name == "kind" || name == "free_surface" || name == "id") {
        EXPECT_EQ(h5::read_int32(fa, name), h5::read_int32(fb, name)) << name;
      } else {
        const auto va = h5::read_doubles(fa, name), vb = h5::read_doubles(fb, name);
        ASSERT_EQ(va.size(), vb.size()) << name;
        EXPECT_EQ(std::memcmp(va.data(), vb.data(), va.size() * sizeof(double)), 0)
            << name << " of snapshot " << k;
      }
    }
  }
}

/// Runs the case with `threads_a` and then `threads_b` threads: the same steps, particles,
/// series and snapshots, bitwise.
void expect_same_run(const std::string& tag, int threads_a, int threads_b,
                     const std::vector<std::string>& extra = {}) {
  TempDir tmp(tag);
  const auto a = run_dam_break(tmp, "a", threads_a, extra);
  const auto b = run_dam_break(tmp, "b", threads_b, extra);
  ASSERT_GT(a.steps, 10);
  EXPECT_EQ(a.steps, b.steps);
  expect_same_particles(
      a.particles, b.particles,
      std::to_string(threads_a) + " against " + std::to_string(threads_b) + " threads");
  expect_same_outputs(a.dir, b.dir);
}

}  // namespace

TEST(MpsDeterminism, TheSameRunTwiceWithTwoThreadsIsBitwiseEqual) {
  expect_same_run("mps-determinism", 2, 2);
}

TEST(MpsDeterminism, OneAndTwoThreadsGiveTheSameRunWithTheSerialPreconditioner) {
  expect_same_run("mps-threads", 1, 2, {"modules[fluid].ppe.preconditioner=incomplete_cholesky"});
}

TEST(MpsDeterminism, OneAndTwoThreadsWithJacobiDifferOnlyByRoundOff) {
  // Not bitwise: the per-thread partial sums of the CG dot products round differently. After
  // one step and after the 0.1 s run the measured differences were 4e-15 and 2e-14 of the
  // largest pressure, 1e-15 and 2e-14 l0 in position; the bounds leave a factor of 1e3 to 1e4
  // and would catch a thread-count dependence that is not round-off (a race, a lost update).
  TempDir tmp("mps-threads-jacobi");
  for (const auto& [steps, bound] : {std::pair{1, 1e-12}, {0, 1e-10}}) {
    const std::string tag = steps == 1 ? "s1" : "s0";
    const std::vector<std::string> extra{"simulation.max_steps=" + std::to_string(steps)};
    const auto one = run_dam_break(tmp, tag + "one", 1, extra);
    const auto two = run_dam_break(tmp, tag + "two", 2, extra);
    ASSERT_EQ(one.steps, two.steps);
    const auto& a = one.particles;
    const auto& b = two.particles;
    ASSERT_EQ(a.size(), b.size());
    double dp = 0.0, pmax = 0.0, dx = 0.0;
    for (std::size_t i = 0; i < a.solved(); ++i) {
      dp = std::max(dp, std::abs(a.p[i] - b.p[i]));
      pmax = std::max(pmax, std::abs(a.p[i]));
      dx = std::max({dx, std::abs(a.x[i] - b.x[i]), std::abs(a.y[i] - b.y[i])});
    }
    std::printf(
        "1 against 2 threads, Jacobi-PCG, %lld steps: max |dp| / max p = %.1e, "
        "max |dx| / l0 = %.1e\n",
        static_cast<long long>(one.steps), dp / pmax, dx / 0.0146);
    EXPECT_LE(dp, bound * pmax) << one.steps << " steps";
    EXPECT_LE(dx, bound * 0.0146) << one.steps << " steps";
  }
}

TEST(MpsDeterminism, OneAndTwoThreadsGiveTheSameRunWithTheOtherSolverAndGuard) {
  // Classic MPS (standard gradient with minima, standard source and Laplacian), incomplete
  // Cholesky, dynamic stabilisation: the other code paths of the step.
  expect_same_run(
      "mps-threads-other", 1, 2,
      {"modules[fluid].preset=mps", "modules[fluid].ppe.preconditioner=incomplete_cholesky",
       "modules[fluid].close_particles.guard=dynamic_stabilisation"});
}

TEST(MpsDeterminism, NeighbourListsOfAModuleStateDoNotDependOnTheThreadCount) {
  // The search on the particles of a run (clustered, with walls), not a uniform cloud.
  TempDir tmp("mps-threads-search");
  const auto run = run_dam_break(tmp, "a", 1);
  slosh::mps::NeighbourSearch search;
  slosh::mps::NeighbourList one, two;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  search.build(run.particles, run.particles.solved(), 0.0146 * 3.3, one);
  omp_set_num_threads(2);
  search.build(run.particles, run.particles.solved(), 0.0146 * 3.3, two);
  omp_set_num_threads(saved);
  EXPECT_EQ(one.offset, two.offset);
  EXPECT_EQ(one.index, two.index);
  EXPECT_GT(one.pairs(), 20 * run.particles.solved());
}
