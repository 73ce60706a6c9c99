// Exit codes of the slosh program, run as a subprocess: 0 completed, 2 bad input, 3 a missing
// or unreadable file, 4 numerical trouble, 5 interrupted (SIGINT/SIGTERM: a checkpoint and
// summary.json are written), 1 an internal error. A run that stops early still writes
// summary.json with the reason and keeps its earlier snapshots readable.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>

#include "slosh/framework/state.hpp"
#include "test_support.hpp"
#include "xdmf_check.hpp"

namespace fw = slosh::framework;
using slosh::test::Json;
using slosh::test::ProcessResult;
using slosh::test::TempDir;

namespace {

const std::string kUsageStart = "\n\nusage:\n  slosh run CASE.json";

ProcessResult slosh_run(const std::vector<std::string>& args, const std::string& capture,
                        const std::string& binary = SLOSH_TEST_BINARY) {
  std::vector<std::string> argv{binary};
  argv.insert(argv.end(), args.begin(), args.end());
  return slosh::test::run_process(argv, capture);
}

/// A case with a module that fails at t = 0.035 s and a snapshot module, snapshots every 0.01 s.
Json failing_case(const std::string& failure, bool subcycle = false) {
  return {{"description", "a module fails on purpose"},
          {"simulation", {{"end_time", 0.1}, {"snapshot_interval", 0.01}, {"threads", 1}}},
          {"modules",
           {{{"name", "pts"}, {"type", "test_points"}, {"max_dt", 0.01}},
            {{"name", "bad"},
             {"type", "test_faulty"},
             {"failure", failure},
             {"at_time", 0.035},
             {"subcycle", subcycle},
             {"max_dt", 0.005}}}}};
}

/// The run stopped early: summary.json has the reason and the code, no checkpoint of the bad
/// state was written, and the snapshots before the failure are all readable.
void expect_stopped_early(const std::string& out, int code, const std::string& reason,
                          double last_snapshot) {
  const Json s = slosh::test::read_json(out + "/summary.json");
  EXPECT_EQ(s.at("end_reason"), reason);
  EXPECT_EQ(s.at("exit_code"), code);
  EXPECT_FALSE(std::filesystem::exists(out + "/checkpoint.h5"));
  std::vector<slosh::test::XdmfGrid> grids;
  ASSERT_NO_THROW(grids = slosh::test::check_xdmf(out + "/pts.xdmf"));
  ASSERT_FALSE(grids.empty());
  EXPECT_EQ(grids.back().time, last_snapshot);
}

/// Runs failing_case(failure) with the test program, outputs in dir/out.
ProcessResult run_failing(const TempDir& dir, const std::string& failure, bool subcycle = false) {
  slosh::test::write_json(dir / "case.json", failing_case(failure, subcycle));
  return slosh_run({"run", dir / "case.json", "--out", dir / "out"}, dir / "run");
}

}  // namespace

TEST(ExitCodes, CompletedIs0) {
  TempDir dir("exit0");
  const Json c = {
      {"description", "completes"},
      {"simulation", {{"end_time", 0.1}, {"threads", 1}}},
      {"modules", {{{"name", "osc"}, {"type", "harmonic_oscillator"}, {"frequency", 1.0}}}}};
  slosh::test::write_json(dir / "case.json", c);
  const auto r = slosh_run({"run", dir / "case.json", "--out", dir / "out"}, dir / "run");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(slosh::test::read_json(dir / "out/summary.json").at("end_reason"), "completed");
  const auto check = slosh_run({"check", dir / "case.json"}, dir / "check");
  EXPECT_EQ(check.exit_code, 0);
  EXPECT_EQ(check.err, "slosh: " + (dir / "case.json") + " is valid\n");
}

TEST(ExitCodes, BadJsonSyntaxIs2) {
  TempDir dir("exit2-syntax");
  slosh::test::write_text(dir / "case.json", "{\"description\": \"x\", \"modules\": [}");
  const auto r = slosh_run({"run", dir / "case.json", "--out", dir / "out"}, dir / "run");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(
      r.err.rfind("slosh: error: (case root): expected valid JSON, found a syntax error: ", 0), 0u)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));  // nothing that looks like a run
}

TEST(ExitCodes, InvalidConfigIs2) {
  TempDir dir("exit2-config");
  const Json c = {
      {"description", "x"},
      {"simulation", {{"end_time", 1.0}}},
      {"modules", {{{"name", "osc"}, {"type", "harmonic_oscillator"}, {"frequency", -1.0}}}}};
  slosh::test::write_json(dir / "case.json", c);
  const auto r = slosh_run({"run", dir / "case.json", "--out", dir / "out"}, dir / "run");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(
      r.err,
      "slosh: error: modules[0].frequency: expected a number > 0 (Hz), found the number -1.0 (in " +
          (dir / "case.json") + ")\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(ExitCodes, BadCommandLineIs2WithUsage) {
  TempDir dir("exit2-cli");
  const auto c = slosh::test::source_path("cases/hydrostatic.json");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{}, "slosh: missing command"},
      {{"runn", c}, "slosh: unknown command \"runn\""},
      {{"run"}, "slosh: run needs a case file"},
      {{"run", c, "--outt", "x"}, "slosh: unknown option --outt"},
      {{"run", c, "other.json"}, "slosh: unexpected argument other.json"},
      {{"run", c, "--out"}, "slosh: --out needs a value"},
      {{"run", c, "--restart"}, "slosh: --restart needs a value"},
      {{"run", c, "--set"}, "slosh: --set needs a value"},
  };
  int k = 0;
  for (const auto& [args, message] : cases) {
    const auto r = slosh_run(args, dir / ("cli" + std::to_string(k++)));
    EXPECT_EQ(r.exit_code, 2) << message;
    EXPECT_EQ(r.err.substr(0, message.size() + kUsageStart.size()), message + kUsageStart) << r.err;
  }
  const auto help = slosh_run({"--help"}, dir / "help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_EQ(help.out.rfind("usage:", 0), 0u);
}

TEST(ExitCodes, MissingOrUnreadableFileIs3) {
  TempDir dir("exit3");
  const auto nope = dir / "nope.json";
  auto r = slosh_run({"run", nope}, dir / "missing");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.err, "slosh: error: " + nope + ": no such file\n");

  // A folder where the case file should be cannot be read as one.
  std::filesystem::create_directory(dir / "folder.json");
  r = slosh_run({"check", dir / "folder.json"}, dir / "folder");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.err,
            "slosh: error: " + (dir / "folder.json") + ": is a directory, not a case file\n");

  // A restart file that does not exist, or is not a checkpoint.
  const Json c = {
      {"description", "x"},
      {"simulation", {{"end_time", 0.1}, {"threads", 1}}},
      {"modules", {{{"name", "osc"}, {"type", "harmonic_oscillator"}, {"frequency", 1.0}}}}};
  slosh::test::write_json(dir / "case.json", c);
  r = slosh_run({"run", dir / "case.json", "--out", dir / "out", "--restart", dir / "none.h5"},
                dir / "restart");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.err, "slosh: error: " + (dir / "none.h5") + ": no such file\n");
  slosh::test::write_text(dir / "text.h5", "not HDF5\n");
  r = slosh_run({"run", dir / "case.json", "--out", dir / "out2", "--restart", dir / "text.h5"},
                dir / "restart2");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.err, "slosh: error: " + (dir / "text.h5") + ": HDF5 could not open or create it\n");

  // An output folder that cannot be made (a file is in the way).
  slosh::test::write_text(dir / "blocker", "");
  r = slosh_run({"run", dir / "case.json", "--out", dir / "blocker/out"}, dir / "blocked");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(
      r.err.rfind("slosh: error: " + (dir / "blocker/out") + ": cannot create the output folder: ",
                  0),
      0u)
      << r.err;
}

TEST(ExitCodes, NaNTimeStepIs4AndTheRunKeepsItsSnapshots) {
  TempDir dir("exit4-nan-dt");
  const auto r = run_failing(dir, "nan_time_step");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  // The faulty module's limit (5 ms) sets the step: t = 0.035 s is step 7.
  const std::string reason =
      "module \"bad\" reports a time step of nan s (broken) at t = 0.035 s, step 7";
  EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
  expect_stopped_early(dir / "out", 4, reason, 0.03);
}

TEST(ExitCodes, NaNTimeStepOfASubcycledModuleIs4) {
  // A sub-cycled module's limit does not set the kernel's step, but it must still be a step.
  TempDir dir("exit4-nan-subcycle");
  const auto r = run_failing(dir, "nan_time_step", true);
  EXPECT_EQ(r.exit_code, 4) << r.err;
  // Sub-cycled, it no longer sets the step (10 ms, from pts): it fails in the step after t = 0.04
  // s.
  const std::string reason =
      "module \"bad\" reports a time step of nan s (broken) at t = 0.04 s, step 4";
  expect_stopped_early(dir / "out", 4, reason, 0.04);
}

TEST(ExitCodes, NaNInAModulesStateIs4) {
  // The module's diagnostics turn NaN while it goes on reporting a good step: the run must not
  // complete as if nothing happened.
  TempDir dir("exit4-nan-state");
  const auto r = run_failing(dir, "nan_state");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  const std::string reason = "module \"bad\" reports bad.value = nan at t = 0.035 s, step 7";
  EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
  expect_stopped_early(dir / "out", 4, reason, 0.03);
  // The row that showed it is in diagnostics.csv, the last one.
  const auto diag = slosh::test::read_csv(dir / "out/diagnostics.csv");
  EXPECT_EQ(diag.rows.back()[diag.index("bad.value [s]")], "nan");
}

TEST(ExitCodes, NumericalErrorOfAModuleIs4) {
  TempDir dir("exit4-error");
  const auto r = run_failing(dir, "numerical_error");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  expect_stopped_early(dir / "out", 4, "bad: diverged on purpose at t = 0.035 s", 0.03);
}

TEST(ExitCodes, AFailingMpsRunIs4) {
  // A pressure solve allowed one Jacobi-preconditioned CG iteration cannot converge: the module
  // stops the run. (The AMG's V-cycle, whose coarsest level is solved exactly, can converge this
  // 300-unknown system in one iteration for many steps.)
  TempDir dir("exit4-mps");
  const auto r = slosh_run(
      {"run", slosh::test::source_path("cases/hydrostatic.json"), "--set",
       "modules[fluid].particle_spacing=0.02", "--set", "modules[fluid].ppe.max_iterations=1",
       "--set", "modules[fluid].ppe.preconditioner=jacobi", "--set", "simulation.threads=1",
       "--out", dir / "out"},
      dir / "run", SLOSH_BINARY);
  EXPECT_EQ(r.exit_code, 4) << r.err;
  const Json s = slosh::test::read_json(dir / "out/summary.json");
  EXPECT_EQ(s.at("exit_code"), 4);
  EXPECT_NE(
      s.at("end_reason").get<std::string>().find("the pressure solve did not converge at step 1"),
      std::string::npos)
      << s.at("end_reason");
  EXPECT_NO_THROW((void)slosh::test::check_xdmf(dir / "out/fluid.xdmf"));  // the initial snapshot
}

TEST(ExitCodes, AParticleThrownWithinASplitStepIs4AndNamed) {
  // The plain MPS preset with the published gradient in the quick-start SPHERIC 10 case blows up
  // within its first steps (docs/validation.md, claim (b)). Its step 8 is split to the last level
  // of time_step.max_halvings, and the last pieces, kept whatever they move, throw a particle
  // (49 m/s here, against checks.max_speed = 31.6 m/s). Each piece is checked before the next: the
  // run stops as numerical trouble naming the particle, the step and the time, where the next
  // piece's neighbour search used to meet the particle first and stop the run with an internal
  // error (exit code 1, "particles spread over too large a region").
  TempDir dir("exit4-split");
  const auto r = slosh_run(
      {"run", slosh::test::source_path("cases/spheric10_lateral_water_coarse.json"), "--set",
       "modules[fluid].preset=mps", "--set", "modules[fluid].operators.gradient=cmps_published",
       "--set", "simulation.end_time=0.02", "--set", "simulation.snapshot_interval=0", "--set",
       "simulation.threads=1", "--out", dir / "out"},
      dir / "run", SLOSH_BINARY);
  EXPECT_EQ(r.exit_code, 4) << r.err;
  const Json s = slosh::test::read_json(dir / "out/summary.json");
  const auto reason = s.at("end_reason").get<std::string>();
  EXPECT_NE(reason.find("fluid: fluid particle "), std::string::npos) << reason;
  EXPECT_NE(reason.find("faster than checks.max_speed"), std::string::npos) << reason;
  EXPECT_GE(s.at("mps").at("split_steps").get<int>(), 1) << "the case no longer splits a step";
}

TEST(ExitCodes, AFailureBeforeTheFirstStepIs4AndStillWritesTheSummary) {
  // Classic MPS in the standing wave: a particle is kicked past checks.max_speed while the
  // scene's relaxation settles the fluid, before t0. No step of the run exists, but the
  // summary says why, with the module's figures left null.
  TempDir dir("exit4-start");
  const auto r = slosh_run({"run", slosh::test::source_path("cases/standing_wave.json"), "--set",
                            "modules[0].preset=mps", "--set", "simulation.threads=1", "--out",
                            dir / "out"},
                           dir / "run", SLOSH_BINARY);
  EXPECT_EQ(r.exit_code, 4) << r.err;
  const Json s = slosh::test::read_json(dir / "out/summary.json");
  EXPECT_EQ(s.at("exit_code"), 4);
  EXPECT_EQ(s.at("steps"), 0);
  EXPECT_TRUE(s.at("ppe").is_null());
  EXPECT_NE(s.at("end_reason").get<std::string>().find("faster than checks.max_speed"),
            std::string::npos)
      << s.at("end_reason");
}

TEST(ExitCodes, AnUnexpectedExceptionIs1AndStillWritesTheSummary) {
  TempDir dir("exit1");
  const auto r = run_failing(dir, "exception");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  expect_stopped_early(dir / "out", 1, "internal error: bad: an unexpected failure", 0.03);
}

namespace {
/// Starts a run, waits until the snapshot file `ready` exists, sends `sig`, and returns how the
/// run ended. `ready` must be a snapshot after the first: those are written inside the time
/// loop, so the run is stepping and its signal handlers are installed.
ProcessResult interrupt(const std::vector<std::string>& argv, const std::string& ready,
                        const std::string& capture, int sig) {
  slosh::test::Process p(argv, capture);
  EXPECT_TRUE(slosh::test::wait_for([&] { return std::filesystem::exists(ready); }, 60.0)) << ready;
  p.send(sig);
  return p.wait(60.0);
}
}  // namespace

TEST(ExitCodes, SigintIs5WithACheckpointAndTheSummary) {
  TempDir dir("exit5-sigint");
  const std::string out = dir / "out";
  const auto r = interrupt(
      {SLOSH_BINARY, "run", slosh::test::source_path("cases/hydrostatic.json"), "--set",
       "modules[fluid].particle_spacing=0.02", "--set", "simulation.end_time=1000", "--set",
       "simulation.snapshot_interval=0.002", "--set", "simulation.threads=1", "--out", out},
      out + "/snapshots/fluid_000002.h5", dir / "run", SIGINT);
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.exit_code, 5) << r.err;
  EXPECT_NE(
      r.err.find("slosh: interrupted by SIGINT: checkpoint written to " + out + "/checkpoint.h5"),
      std::string::npos)
      << r.err;
  const Json s = slosh::test::read_json(out + "/summary.json");
  EXPECT_EQ(s.at("end_reason"), "interrupted by SIGINT");
  EXPECT_EQ(s.at("exit_code"), 5);
  const auto state = fw::read_state_file(out + "/checkpoint.h5");
  const auto& kernel = state.group("kernel");
  EXPECT_GT(kernel.integer("steps"), 0);
  EXPECT_EQ(kernel.integer("steps"), s.at("steps").get<std::int64_t>());
  EXPECT_EQ(kernel.number("time"), s.at("end_time").get<double>());
  EXPECT_TRUE(state.group("modules").has_group("fluid"));
  // The last snapshot is the state at the interruption, and readable.
  std::vector<slosh::test::XdmfGrid> grids;
  ASSERT_NO_THROW(grids = slosh::test::check_xdmf(out + "/fluid.xdmf"));
  EXPECT_NEAR(grids.back().time, kernel.number("time"), 1e-12);
  EXPECT_FALSE(std::filesystem::exists(out + "/checkpoint.h5.tmp"));
}

TEST(ExitCodes, SigtermIs5Too) {
  TempDir dir("exit5-sigterm");
  const std::string out = dir / "out";
  const Json c = {
      {"description", "a long run to interrupt"},
      {"simulation", {{"end_time", 1000.0}, {"snapshot_interval", 0.01}, {"threads", 1}}},
      {"modules",
       {{{"name", "p"}, {"type", "test_probe"}, {"max_dt", 0.01}, {"sleep_per_step", 0.002}},
        {{"name", "pts"}, {"type", "test_points"}, {"max_dt", 1.0}}}}};
  slosh::test::write_json(dir / "case.json", c);
  const auto r = interrupt({SLOSH_TEST_BINARY, "run", dir / "case.json", "--out", out},
                           out + "/snapshots/pts_000003.h5", dir / "run", SIGTERM);
  EXPECT_EQ(r.exit_code, 5) << r.err;
  EXPECT_EQ(slosh::test::read_json(out + "/summary.json").at("end_reason"),
            "interrupted by SIGTERM");
  EXPECT_GT(fw::read_state_file(out + "/checkpoint.h5").group("kernel").integer("steps"), 0);
}
