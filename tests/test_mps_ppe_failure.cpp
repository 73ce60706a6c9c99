// A pressure solve that cannot converge is never silently accepted (issue 3, item 4): with
// ppe.on_failure = stop the run ends with exit code 4 and a message that names the step, the
// time, the residual and the iterations; with retry the step is retried with 2, 4, ... equal
// sub-steps and, when the retries are exhausted, stops the same way. The case is the hydrostatic
// tank at l0 = 0.02 m (200 fluid particles), Jacobi-PCG, one CG iteration allowed, tolerance
// 1e-12.
#include <gtest/gtest.h>

#include <regex>
#include <string>
#include <vector>

#include "test_support.hpp"

using slosh::test::Json;
using slosh::test::TempDir;

namespace {

struct Run {
  slosh::test::ProcessResult process;
  Json summary;
  std::size_t accepted_steps = 0;  ///< rows of diagnostics.csv
};

Run run(const TempDir& dir, const std::string& tag, const std::vector<std::string>& extra) {
  std::vector<std::string> argv{SLOSH_BINARY,
                                "run",
                                slosh::test::source_path("cases/hydrostatic.json"),
                                "--set",
                                "modules[fluid].particle_spacing=0.02",
                                "--set",
                                "modules[fluid].ppe.max_iterations=1",
                                "--set",
                                "modules[fluid].ppe.tolerance=1e-12",
                                // At 304 unknowns the AMG hierarchy is one direct solve, which
                                // converges in one iteration; Jacobi-PCG cannot.
                                "--set",
                                "modules[fluid].ppe.preconditioner=jacobi",
                                "--set",
                                "simulation.threads=1",
                                "--out",
                                dir / tag,
                                "--quiet"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  Run r;
  r.process = slosh::test::run_process(argv, dir / tag);
  if (std::filesystem::exists(dir / (tag + "/summary.json"))) {
    r.summary = slosh::test::read_json(dir / (tag + "/summary.json"));
    r.accepted_steps = slosh::test::read_csv(dir / (tag + "/diagnostics.csv")).rows.size();
  }
  return r;
}

struct Report {
  long step = 0, iterations = 0, unknowns = 0;
  double time = 0.0, residual = 0.0, tolerance = 0.0;
  std::string division;  ///< "", or the divisor of the last retry
};

/// Parses "...at step N, t = T s[, even with the step divided by K]: relative residual R after I
/// iterations (tolerance X, U unknowns)". Fails the test when the message does not say it.
Report parse(const std::string& message) {
  static const std::regex re(
      R"(the pressure solve did not converge at step (\d+), t = ([0-9.e+-]+) s(, even with the step divided by (\d+))?: relative residual ([0-9.e+-]+) after (\d+) iterations \(tolerance ([0-9.e+-]+), (\d+) unknowns\))");
  std::smatch m;
  Report r;
  if (!std::regex_search(message, m, re)) {
    ADD_FAILURE() << "not a PPE failure report: " << message;
    return r;
  }
  r.step = std::stol(m[1]);
  r.time = std::stod(m[2]);
  r.division = m[4];
  r.residual = std::stod(m[5]);
  r.iterations = std::stol(m[6]);
  r.tolerance = std::stod(m[7]);
  r.unknowns = std::stol(m[8]);
  return r;
}

// The first step: dt = courant l0 / min_speed = 0.2 x 0.02 m / (1 m/s) = 4 ms at most (the
// schema's defaults; the kernel may shorten it to meet an output time, never lengthen it).
constexpr double kFirstStep = 0.004;

}  // namespace

TEST(MpsPpeFailure, StopEndsTheRunWithExitCode4AndSaysWhere) {
  TempDir dir("mps-ppe-stop");
  const auto r = run(dir, "stop", {});
  ASSERT_EQ(r.process.exit_code, 4) << r.process.err;
  const auto end = r.summary.at("end_reason").get<std::string>();
  // The same words in the run's log (--quiet keeps stderr empty).
  EXPECT_NE(slosh::test::read_text(dir / "stop/run.log").find(end), std::string::npos);
  const auto rep = parse(end);
  EXPECT_EQ(rep.step, 1);
  EXPECT_GT(rep.time, 0.0);
  EXPECT_LE(rep.time, kFirstStep * (1.0 + 1e-12));
  EXPECT_EQ(rep.iterations, 1);
  EXPECT_EQ(rep.tolerance, 1e-12);
  EXPECT_GT(rep.residual, 1e-12);  // it did not converge
  EXPECT_GT(rep.unknowns, 0);
  EXPECT_TRUE(rep.division.empty());
  EXPECT_NE(end.find("set ppe.on_failure to \"retry\""), std::string::npos) << end;
  // Not accepted: no step was recorded, the summary says the run stopped there.
  EXPECT_EQ(r.accepted_steps, 0u);
  EXPECT_EQ(r.summary.at("steps"), 0);
  EXPECT_EQ(r.summary.at("exit_code"), 4);
  EXPECT_EQ(r.summary.at("ppe").at("retried_steps"), 0);
  EXPECT_EQ(r.summary.at("ppe").at("solves"), 0);
}

TEST(MpsPpeFailure, RetryHalvesTheStepAndStopsWhenTheRetriesAreExhausted) {
  // One CG iteration cannot reach 1e-12 at any step size: every retry fails, and the message
  // names the last division, 2^max_retries.
  TempDir dir("mps-ppe-retry");
  for (const auto& [retries, divisor] : {std::pair{3, "8"}, {1, "2"}}) {
    const std::string tag = "retry" + std::string(divisor);
    const auto r = run(dir, tag,
                       {"--set", "modules[fluid].ppe.on_failure=retry", "--set",
                        "modules[fluid].ppe.max_retries=" + std::to_string(retries)});
    ASSERT_EQ(r.process.exit_code, 4) << r.process.err;
    const auto end = r.summary.at("end_reason").get<std::string>();
    const auto rep = parse(end);
    EXPECT_EQ(rep.division, divisor) << end;
    EXPECT_EQ(rep.step, 1) << end;
    EXPECT_LE(rep.time, kFirstStep * (1.0 + 1e-12));
    EXPECT_EQ(rep.iterations, 1);
    EXPECT_GT(rep.residual, 1e-12);
    EXPECT_EQ(r.accepted_steps, 0u);
    EXPECT_EQ(r.summary.at("ppe").at("retried_steps"), 0);  // none succeeded
  }
}

TEST(MpsPpeFailure, AFailureWhileSettlingTheInitialArrangementIsReported) {
  // scene.relaxation runs the projection before t0; a solve that fails there is numerical
  // trouble too (it used to escape as an unknown exception and abort the program).
  TempDir dir("mps-ppe-relax");
  const auto r = run(dir, "relax", {"--set", "modules[fluid].scene.relaxation.duration=0.02"});
  EXPECT_EQ(r.process.signal, 0);
  ASSERT_EQ(r.process.exit_code, 4) << r.process.err;
  EXPECT_NE(r.process.err.find("the pressure solve did not converge while settling the initial "
                               "arrangement (scene.relaxation), settling step 1"),
            std::string::npos)
      << r.process.err;
  EXPECT_NE(r.process.err.find("after 1 iterations (tolerance 1e-12"), std::string::npos)
      << r.process.err;
}

// A particle faster than checks.max_speed is numerical trouble (a kick from a pressure spike):
// the run stops with exit code 4, naming the particle, its speed, the step and the time. Here
// the limit is set far below the speeds the settling tank has after its first steps.
TEST(MpsChecks, AParticleFasterThanMaxSpeedStopsTheRunAndIsNamed) {
  TempDir dir("mps-max-speed");
  const std::vector<std::string> argv{SLOSH_BINARY, "run",
                                      slosh::test::source_path("cases/hydrostatic.json"), "--set",
                                      "modules[fluid].particle_spacing=0.02", "--set",
                                      "modules[fluid].checks.max_speed=1e-9", "--set",
                                      "simulation.threads=1", "--out", dir / "run", "--quiet"};
  const auto p = slosh::test::run_process(argv, dir / "run");
  ASSERT_EQ(p.exit_code, 4) << p.err;
  const auto end = slosh::test::read_json(dir / "run/summary.json").at("end_reason").get<std::string>();
  static const std::regex re(
      R"(fluid particle (\d+) at \(([0-9.e+-]+), ([0-9.e+-]+)\) m moves at ([0-9.e+-]+) m/s, faster than checks.max_speed = 1e-09 m/s, at step (\d+), t = ([0-9.e+-]+) s)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(end, m, re)) << end;
  EXPECT_GT(std::stod(m[4]), 1e-9);
  EXPECT_GE(std::stol(m[5]), 1);
  EXPECT_GT(std::stod(m[6]), 0.0);
}
