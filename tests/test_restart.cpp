// Checkpoint and restart: the state file round trip and its atomic write; CSV series cut back
// and continued; a run stopped half-way (by max_steps, by a stop request, by a real signal)
// and restarted from its checkpoint ends bitwise equal to the uninterrupted run, field by
// field, with the test modules and with the mps module on a tiny scene.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>

#include "slosh/framework/error.hpp"
#include "slosh/framework/hdf5.hpp"
#include "slosh/framework/series.hpp"
#include "slosh/framework/state.hpp"
#include "test_support.hpp"
#include "xdmf_check.hpp"

namespace fw = slosh::framework;
namespace h5 = slosh::framework::h5;
using fw::State;
using slosh::test::Json;
using slosh::test::TempDir;

namespace {

State every_kind_of_value() {
  State s;
  s.set("zero", 0.0);
  s.set("negative_zero", -0.0);
  s.set("tiny", std::numeric_limits<double>::denorm_min());
  s.set("infinite", -std::numeric_limits<double>::infinity());
  s.set("nan", std::numeric_limits<double>::quiet_NaN());
  s.set("third", 1.0 / 3.0);
  s.set("count", std::int64_t{-9007199254740993});
  s.set("text", std::string("a \"config\"\nwith\0bytes", 22));
  s.set("empty_text", std::string());
  s.set("reals", std::vector<double>{1.5, -2.25, 1e-300});
  s.set("no_reals", std::vector<double>{});
  s.set("ids", std::vector<std::int32_t>{7, -1, 2147483647});
  s.set("wide", std::vector<std::int64_t>{1, std::numeric_limits<std::int64_t>::min()});
  s.set("flags", std::vector<std::uint8_t>{0, 1, 255});
  auto& g = s.group("module");
  g.set("x", std::vector<double>{0.1, 0.2});
  g.group("nested").set("y", 3.0);
  s.group("empty_group");
  return s;
}

}  // namespace

TEST(StateFile, EveryValueRoundTripsBitwise) {
  TempDir dir("state");
  const State s = every_kind_of_value();
  fw::write_state_file(dir / "s.h5", s, {{"config", "{\"a\": 1}"}, {"slosh_version", "x"}});
  std::map<std::string, std::string> attrs;
  const State back = fw::read_state_file(dir / "s.h5", &attrs);
  EXPECT_EQ(back.first_difference(s), "");
  EXPECT_EQ(s.first_difference(back), "");
  EXPECT_EQ(attrs.at("config"), "{\"a\": 1}");
  EXPECT_EQ(attrs.at("slosh_version"), "x");
  EXPECT_TRUE(std::signbit(back.number("negative_zero")));
  EXPECT_TRUE(std::isnan(back.number("nan")));
  EXPECT_EQ(back.get<std::string>("text").size(), 22u);
  EXPECT_FALSE(std::filesystem::exists(dir / "s.h5.tmp"));
}

TEST(StateFile, FirstDifferenceFindsOneBitAnywhere) {
  const State a = every_kind_of_value();
  State b = every_kind_of_value();
  EXPECT_EQ(a.first_difference(b), "");  // NaN equals itself bitwise
  b.group("module").set("x", std::vector<double>{0.1, std::nextafter(0.2, 1.0)});
  EXPECT_EQ(a.first_difference(b), "module/x");
  b = every_kind_of_value();
  b.set("zero", -0.0);
  EXPECT_EQ(a.first_difference(b), "zero");
  b = every_kind_of_value();
  b.set("third", std::int64_t{0});  // same key, another type
  EXPECT_EQ(a.first_difference(b), "third");
  b = every_kind_of_value();
  b.group("module").group("nested").set("extra", 1.0);
  EXPECT_EQ(a.first_difference(b), "module/nested/extra");
  EXPECT_EQ(b.first_difference(a), "module/nested/extra");
  b = every_kind_of_value();
  b.group("another");
  EXPECT_EQ(a.first_difference(b), "another/");
}

TEST(StateFile, AFailedWriteLeavesTheLastGoodCheckpoint) {
  TempDir dir("state-atomic");
  const auto file = dir / "checkpoint.h5";
  State good;
  good.set("time", 1.0);
  fw::write_state_file(file, good);
  State bad;
  bad.set("time", 2.0);
  bad.set("no/such/group", 3.0);  // HDF5 refuses the dataset half-way through the write
  EXPECT_THROW(fw::write_state_file(file, bad), fw::FileError);
  EXPECT_EQ(fw::read_state_file(file).first_difference(good), "");
}

TEST(StateFile, TheFinishedFileIsRenamedIntoPlaceNotWrittenThere) {
  // A second name for the old checkpoint keeps its content only if the writer replaced the
  // name (rename of the finished .tmp) rather than writing into the file.
  TempDir dir("state-rename");
  const auto file = dir / "checkpoint.h5", witness = dir / "witness.h5";
  State one, two;
  one.set("time", 1.0);
  two.set("time", 2.0);
  fw::write_state_file(file, one);
  std::filesystem::create_hard_link(file, witness);
  fw::write_state_file(file, two);
  EXPECT_EQ(fw::read_state_file(file).number("time"), 2.0);
  EXPECT_EQ(fw::read_state_file(witness).number("time"), 1.0);
  EXPECT_FALSE(std::filesystem::exists(file + ".tmp"));
}

TEST(StateFile, AnHdf5FileThatIsNotACheckpointIsAFileErrorNotACrash) {
  // A snapshot given as --restart: reading it failed inside an HDF5 iteration callback, the
  // exception crossed the C library and the program died with SIGSEGV.
  TempDir dir("state-not-checkpoint");
  const Json c = {{"description", "a snapshot to misuse"},
                  {"simulation", {{"end_time", 0.01}, {"threads", 1}}},
                  {"modules", {{{"name", "pts"}, {"type", "test_points"}}}}};
  ASSERT_EQ(slosh::test::run_case(c, dir / "out").code, fw::ExitCode::completed);
  const auto snapshot = dir / "out/snapshots/pts_000000.h5";
  EXPECT_EQ(
      slosh::test::error_of([&] { (void)fw::read_state_file(snapshot); }),
      snapshot + ": not a slosh checkpoint (dataset \"free_surface\" has no slosh_kind attribute)");
  // Through the program: exit code 3 and the same message, not a crash.
  slosh::test::write_json(dir / "case.json", c);
  const auto r = slosh::test::run_process(
      {SLOSH_TEST_BINARY, "run", dir / "case.json", "--out", dir / "out", "--restart", snapshot},
      dir / "restart");
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.err, "slosh: error: " + snapshot +
                       ": not a slosh checkpoint (dataset \"free_surface\" has no slosh_kind "
                       "attribute)\n");
}

TEST(Series, RestartCutsTheFileBackToTheCheckpointAndContinues) {
  TempDir dir("series");
  const auto file = dir / "s.csv";
  const std::vector<fw::Column> cols{{"time", "s"}, {"p", "Pa"}};
  std::int64_t offset = 0;
  {
    fw::Series s(file, cols, 0);
    for (int k = 0; k < 3; ++k) {
      const double row[2] = {0.1 * k, 10.0 * k};
      s.row(row);
    }
    offset = s.offset();  // the checkpoint
    const double later[2] = {0.3, 30.0};
    s.row(later);  // written after the checkpoint, then the run dies
    s.flush();
  }
  EXPECT_EQ(slosh::test::read_text(file), "time [s],p [Pa]\n0,0\n0.1,10\n0.2,20\n0.3,30\n");
  {
    fw::Series s(file, cols, offset);
    const double again[2] = {0.3, 31.0};
    s.row(again);
    s.flush();
  }
  EXPECT_EQ(slosh::test::read_text(file), "time [s],p [Pa]\n0,0\n0.1,10\n0.2,20\n0.3,31\n");
}

namespace {

Json modules_case(double end_time) {
  // the oscillator and the points, with a probe between them that the oscillator's motion drives
  Json c = slosh::test::oscillator_case(end_time);
  c["description"] = "restart with the test modules";
  auto& m = c["modules"];
  m.insert(m.begin() + 1,
           Json{{"name", "probe"}, {"type", "test_probe"}, {"max_dt", 3e-3}, {"signal", {{"phase", 0.3}}}});
  c["couplers"] = {{{"quantity", "tank.kinematics"}, {"from", "osc"}, {"to", "probe"}, {"scheme", "test_relay"}}};
  return c;
}

/// The two final checkpoints hold the same run: every module and coupler field bitwise, and
/// the kernel's clock, counters and series offsets.
void expect_same_final_state(const std::string& a_dir, const std::string& b_dir) {
  const State a = fw::read_state_file(a_dir + "/checkpoint.h5");
  const State b = fw::read_state_file(b_dir + "/checkpoint.h5");
  EXPECT_EQ(a.group("modules").first_difference(b.group("modules")), "");
  EXPECT_EQ(a.group("couplers").first_difference(b.group("couplers")), "");
  const auto &ka = a.group("kernel"), &kb = b.group("kernel");
  for (const char* k : {"time", "min_dt", "max_dt", "last_dt"})
    EXPECT_EQ(ka.number(k), kb.number(k)) << k;
  for (const char* k : {"steps", "next_snapshot", "next_checkpoint", "coupling_iterations"})
    EXPECT_EQ(ka.integer(k), kb.integer(k)) << k;
  EXPECT_EQ(ka.group("series").first_difference(kb.group("series")), "");
  EXPECT_GT(ka.integer("steps"), 0);
}

/// The series files are byte for byte the same; a difference is reported by its first line.
void expect_same_series(const std::string& a_dir, const std::string& b_dir,
                        const std::vector<std::string>& files) {
  for (const auto& f : files) {
    const auto a = slosh::test::read_text(a_dir + "/" + f),
               b = slosh::test::read_text(b_dir + "/" + f);
    EXPECT_GT(a.size(), 100u) << f;
    if (a == b) continue;
    std::istringstream la(a), lb(b);
    std::string x, y;
    for (int line = 1;; ++line) {
      const bool more_a = static_cast<bool>(std::getline(la, x)),
                 more_b = static_cast<bool>(std::getline(lb, y));
      if (!more_a && !more_b) break;
      if (x != y || more_a != more_b) {
        ADD_FAILURE() << f << " differs at line " << line
                      << ":\n  uninterrupted: " << (more_a ? x : "(end)")
                      << "\n  restarted:     " << (more_b ? y : "(end)");
        break;
      }
    }
  }
}

/// Times in the time column strictly increase: no row was written twice.
void expect_no_duplicate_rows(const std::string& csv) {
  const auto t = slosh::test::read_csv(csv).numbers("time [s]");
  for (std::size_t k = 1; k < t.size(); ++k) ASSERT_LT(t[k - 1], t[k]) << csv << " row " << k;
}

}  // namespace

TEST(Restart, StoppedHalfWayAndRestartedEndsBitwiseEqual) {
  TempDir a("restart-a"), b("restart-b");
  ASSERT_EQ(slosh::test::run_case(modules_case(0.2), a.path().string()).code,
            fw::ExitCode::completed);

  Json first = modules_case(0.2);
  first["simulation"]["max_steps"] = 37;  // t = 0.111 s: between snapshot and checkpoint times
  const auto stopped = slosh::test::run_case(first, b.path().string());
  ASSERT_EQ(stopped.summary.at("end_reason"), "max_steps");
  const double stop_time = stopped.summary.at("end_time").get<double>();
  ASSERT_GT(stop_time, 0.1);
  ASSERT_LT(stop_time, 0.15);
  const auto resumed =
      slosh::test::run_case(modules_case(0.2), b.path().string(), b / "checkpoint.h5");
  ASSERT_EQ(resumed.code, fw::ExitCode::completed);
  EXPECT_EQ(resumed.summary.at("steps"), slosh::test::read_json(a / "summary.json").at("steps"));

  expect_same_final_state(a.path().string(), b.path().string());
  expect_same_series(a.path().string(), b.path().string(), {"diagnostics.csv", "osc.csv"});
  expect_no_duplicate_rows(b / "diagnostics.csv");

  // The snapshots: the uninterrupted run's, plus the one the stopped run left at its end.
  const auto ga = slosh::test::check_xdmf(a / "pts.xdmf");
  const auto gb = slosh::test::check_xdmf(b / "pts.xdmf");
  std::vector<double> ta, tb;
  for (const auto& g : ga) ta.push_back(g.time);
  for (const auto& g : gb) tb.push_back(g.time);
  ta.insert(std::upper_bound(ta.begin(), ta.end(), stop_time), stop_time);
  EXPECT_EQ(tb, ta);
  EXPECT_TRUE(slosh::test::read_text(b / "run.log")
                  .find("restarted from " + (b / "checkpoint.h5") + " at t = ") !=
              std::string::npos);
  // Progress is logged once per tenth of the run, the restarted segment going on from the
  // checkpoint's tenth: the same lines as the uninterrupted run's, in increasing order.
  const auto percents = [](const std::string& log) {
    std::vector<int> p;
    const std::string key = "progress ";
    for (auto at = log.find(key); at != std::string::npos; at = log.find(key, at + 1))
      p.push_back(std::stoi(log.substr(at + key.size())));
    return p;
  };
  const auto pa = percents(slosh::test::read_text(a / "run.log"));
  const auto pb = percents(slosh::test::read_text(b / "run.log"));
  ASSERT_EQ(pa.size(), 10u);  // 10 %, 20 %, ..., 100 %
  // each line gives the time left at the loop's pace, none at the end
  const auto log_a = slosh::test::read_text(a / "run.log");
  EXPECT_NE(log_a.find("progress 100%: t = 0.2 s, step "), std::string::npos);
  EXPECT_NE(log_a.find(" s, left 00:00:00\n"), std::string::npos);
  EXPECT_EQ(log_a.find("left --:--:--"), std::string::npos);
  EXPECT_EQ(pb.size(), pa.size());
  EXPECT_TRUE(std::is_sorted(pb.begin(), pb.end()) && std::adjacent_find(pb.begin(), pb.end()) == pb.end())
      << "progress lines of the restarted run are not one per tenth";
}

TEST(Restart, RestartedTwiceFromTheSameCheckpointWritesNoDuplicateRows) {
  TempDir a("restart2-a"), b("restart2-b");
  ASSERT_EQ(slosh::test::run_case(modules_case(0.2), a.path().string()).code,
            fw::ExitCode::completed);
  ASSERT_EQ(slosh::test::run_case(modules_case(0.1), b.path().string()).code,
            fw::ExitCode::completed);
  std::filesystem::copy_file(b / "checkpoint.h5", b / "mid.h5");
  // The first restart runs to the end; the second, from the same checkpoint, must cut every
  // series back to t = 0.1 s before continuing.
  ASSERT_EQ(slosh::test::run_case(modules_case(0.2), b.path().string(), b / "mid.h5").code,
            fw::ExitCode::completed);
  ASSERT_EQ(slosh::test::run_case(modules_case(0.2), b.path().string(), b / "mid.h5").code,
            fw::ExitCode::completed);
  expect_same_final_state(a.path().string(), b.path().string());
  expect_same_series(a.path().string(), b.path().string(), {"diagnostics.csv", "osc.csv"});
  expect_no_duplicate_rows(b / "osc.csv");
  EXPECT_EQ(slosh::test::check_xdmf(a / "pts.xdmf").size(),
            slosh::test::check_xdmf(b / "pts.xdmf").size());
}

TEST(Restart, InterruptedByAStopRequestAndRestartedEndsBitwiseEqual) {
  // The probe asks the run to stop after 20 steps, as the SIGINT handler does.
  TempDir a("restart-stop-a"), b("restart-stop-b");
  ASSERT_EQ(slosh::test::run_case(modules_case(0.2), a.path().string()).code,
            fw::ExitCode::completed);
  Json first = modules_case(0.2);
  first["modules"][1]["stop_after_steps"] = 20;
  const auto stopped = slosh::test::run_case(first, b.path().string());
  ASSERT_EQ(stopped.code, fw::ExitCode::interrupted);
  EXPECT_EQ(stopped.summary.at("end_reason"), "interrupted by SIGINT");
  EXPECT_EQ(stopped.summary.at("steps"), 20);
  // The probe's configuration differs (stop_after_steps): the restart warns and goes on.
  ASSERT_EQ(slosh::test::run_case(modules_case(0.2), b.path().string(), b / "checkpoint.h5").code,
            fw::ExitCode::completed);
  expect_same_final_state(a.path().string(), b.path().string());
  expect_same_series(a.path().string(), b.path().string(), {"diagnostics.csv", "osc.csv"});
  EXPECT_NE(
      slosh::test::read_text(b / "run.log")
          .find("restart: module \"probe\" has parameters that differ from the checkpoint's case"),
      std::string::npos);
}

TEST(Restart, ACheckpointOfAnotherCaseIsRefused) {
  TempDir a("restart-other");
  ASSERT_EQ(slosh::test::run_case(modules_case(0.1), a.path().string()).code,
            fw::ExitCode::completed);
  Json fewer = modules_case(0.2);
  fewer["modules"].erase(2);
  EXPECT_EQ(slosh::test::error_of(
                [&] { (void)slosh::test::run_case(fewer, a / "x", a / "checkpoint.h5"); }),
            a / "checkpoint.h5" + ": the checkpoint was written by a case with other modules");
  Json renamed = modules_case(0.2);
  renamed["modules"][2]["name"] = "points";
  EXPECT_EQ(slosh::test::error_of(
                [&] { (void)slosh::test::run_case(renamed, a / "y", a / "checkpoint.h5"); }),
            a / "checkpoint.h5" +
                ": module 2 of the checkpoint is \"pts\" (test_points), the case has \"points\"");
}

TEST(Restart, InterruptedByARealSignalAtARandomStepAndRestartedEndsBitwiseEqual) {
  // The program is stopped by SIGINT wherever it happens to be; the restart (without the
  // sleep, a configuration difference that changes no state) must still end equal.
  TempDir dir("restart-signal");
  Json c = modules_case(0.6);
  c["modules"][1]["sleep_per_step"] = 0.002;
  slosh::test::write_json(dir / "slow.json", c);
  c["modules"][1]["sleep_per_step"] = 0.0;
  slosh::test::write_json(dir / "fast.json", c);
  const std::string a = dir / "a", b = dir / "b";
  const auto full = slosh::test::run_process(
      {SLOSH_TEST_BINARY, "run", dir / "fast.json", "--out", a, "-q"}, dir / "full");
  ASSERT_EQ(full.exit_code, 0) << full.err;

  slosh::test::Process p({SLOSH_TEST_BINARY, "run", dir / "slow.json", "--out", b, "-q"},
                         dir / "slow");
  // The second snapshot (t = 0.05 s) is written inside the time loop: the run is stepping.
  ASSERT_TRUE(slosh::test::wait_for(
      [&] { return std::filesystem::exists(b + "/snapshots/pts_000001.h5"); }, 60.0));
  p.send(SIGINT);
  const auto stopped = p.wait(60.0);
  ASSERT_EQ(stopped.exit_code, 5) << stopped.err;
  const auto steps = fw::read_state_file(b + "/checkpoint.h5").group("kernel").integer("steps");
  EXPECT_GT(steps, 0);
  EXPECT_LT(steps, 200);  // the run was stopped before its end (200 steps)

  const auto resumed =
      slosh::test::run_process({SLOSH_TEST_BINARY, "run", dir / "fast.json", "--out", b,
                                "--restart", b + "/checkpoint.h5", "-q"},
                               dir / "resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  expect_same_final_state(a, b);
  expect_same_series(a, b, {"diagnostics.csv", "osc.csv"});
}

namespace {
std::vector<std::string> mps_args(const std::string& out, const std::vector<std::string>& extra) {
  std::vector<std::string> v{SLOSH_BINARY,
                             "run",
                             slosh::test::source_path("cases/hydrostatic.json"),
                             "--set",
                             "modules[fluid].particle_spacing=0.02",
                             "--set",
                             "simulation.end_time=0.06",
                             "--set",
                             "simulation.snapshot_interval=0.02",
                             "--set",
                             "simulation.threads=2",
                             "--out",
                             out,
                             "--quiet"};
  v.insert(v.end(), extra.begin(), extra.end());
  return v;
}
}  // namespace

namespace {
// Runs the hydrostatic case (with `extra` settings) once through and once stopped half-way and
// restarted, and expects the same final state, series and last snapshot, bit for bit. Two
// threads in both runs: the module's OpenMP loops are deterministic for a given thread count,
// and the restart must keep that.
void expect_mps_restart_bitwise(const std::string& tag, const std::vector<std::string>& extra) {
  TempDir dir(tag);
  const std::string a = dir / "a", b = dir / "b";
  auto with = [&](std::vector<std::string> more) {
    more.insert(more.begin(), extra.begin(), extra.end());
    return more;
  };
  auto r = slosh::test::run_process(mps_args(a, extra), dir / "a");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Stop half-way, whatever the step the module's limits choose.
  const auto steps = slosh::test::read_json(a + "/summary.json").at("steps").get<long long>();
  ASSERT_GE(steps, 4);
  r = slosh::test::run_process(
      mps_args(b, with({"--set", "simulation.max_steps=" + std::to_string(steps / 2)})),
      dir / "b1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(slosh::test::read_json(b + "/summary.json").at("end_reason"), "max_steps");
  r = slosh::test::run_process(
      mps_args(b, with({"--set", "simulation.max_steps=0", "--restart", b + "/checkpoint.h5"})),
      dir / "b2");
  ASSERT_EQ(r.exit_code, 0) << r.err;

  expect_same_final_state(a, b);
  expect_same_series(a, b, {"diagnostics.csv", "sensors.csv", "loads.csv"});
  expect_no_duplicate_rows(b + "/sensors.csv");

  // The last snapshots hold the same particles, dataset by dataset.
  const auto ga = slosh::test::check_xdmf(a + "/fluid.xdmf");
  const auto gb = slosh::test::check_xdmf(b + "/fluid.xdmf");
  ASSERT_EQ(ga.back().time, gb.back().time);
  auto fa = h5::open_file_read(a + "/" + ga.back().file);
  auto fb = h5::open_file_read(b + "/" + gb.back().file);
  ASSERT_EQ(ga.back().attributes, gb.back().attributes);
  for (const auto& name : ga.back().attributes) {
    if (name == "kind" || name == "free_surface" || name == "id") {
      EXPECT_EQ(h5::read_int32(fa, name), h5::read_int32(fb, name)) << name;
    } else {
      const auto va = h5::read_doubles(fa, name), vb = h5::read_doubles(fb, name);
      ASSERT_EQ(va.size(), vb.size()) << name;
      EXPECT_EQ(std::memcmp(va.data(), vb.data(), va.size() * sizeof(double)), 0) << name;
    }
  }
  EXPECT_EQ(h5::read_doubles(fa, "position"), h5::read_doubles(fb, "position"));
}
}  // namespace

TEST(Restart, MpsStoppedHalfWayAndRestartedEndsBitwiseEqual) {
  expect_mps_restart_bitwise("restart-mps", {});
}

TEST(Restart, MpsWithTheSpsModelStoppedHalfWayAndRestartedEndsBitwiseEqual) {
  // The SPS eddy viscosity (fluid.sps_smagorinsky) of water set moving at 0.5 m/s against the
  // walls, with the viscous limit made to bind: the time step then depends on the largest
  // viscosity of the step before, which the checkpoint must carry.
  const std::vector<std::string> sps{"--set", "modules[fluid].fluid.sps_smagorinsky=1.0",
                                     "--set", "modules[fluid].scene.initial_velocity=[0.5,0]",
                                     "--set", "modules[fluid].time_step.viscous=0.05"};
  expect_mps_restart_bitwise("restart-mps-sps", sps);
  // the same settings bind the viscous limit (otherwise the test would not test it)
  TempDir dir("restart-mps-sps-limit");
  const auto r = slosh::test::run_process(mps_args(dir / "out", sps), dir / "run");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto diag = slosh::test::read_text(dir / "out/diagnostics.csv");
  EXPECT_NE(diag.find("fluid:viscous"), std::string::npos);
  const auto s = slosh::test::read_json(dir / "out/summary.json");
  EXPECT_GT(s.at("mps").at("sps").at("largest_viscosity").get<double>(), 1e3 * 1e-6);
}

TEST(Restart, IntoAnotherFolderTheXdmfNamesOnlySnapshotsThatAreThere) {
  // The checkpoint remembers the snapshots of the first folder; restarted with --out elsewhere,
  // the new folder's XDMF must not list files that are not in it (ParaView would fail on them).
  TempDir a("restart-folder-a"), b("restart-folder-b");
  ASSERT_EQ(slosh::test::run_case(modules_case(0.1), a.path().string()).code,
            fw::ExitCode::completed);
  ASSERT_EQ(slosh::test::run_case(modules_case(0.2), b.path().string(), a / "checkpoint.h5").code,
            fw::ExitCode::completed);
  std::vector<slosh::test::XdmfGrid> grids;
  ASSERT_NO_THROW(grids = slosh::test::check_xdmf(b / "pts.xdmf"));
  std::vector<double> times;
  for (const auto& g : grids) times.push_back(g.time);
  EXPECT_EQ(times, (std::vector<double>{0.15000000000000002, 0.2}));
  // The series start at the restart with their header.
  const auto diag = slosh::test::read_csv(b / "diagnostics.csv");
  EXPECT_GT(diag.numbers("time [s]").front(), 0.1);
  EXPECT_NE(slosh::test::read_text(b / "run.log")
                .find("restart: 3 snapshot(s) of the checkpoint are not in "),
            std::string::npos);
}

TEST(Restart, ResumedWithFinerOutputIntervalsWritesOnTheNewGrid) {
  // A restart may refine the snapshot and checkpoint intervals (finer snapshots around an
  // event): the next outputs are the multiples of the new intervals after the restart time.
  // (The saved counters of the old intervals once gave a next output time before the restart
  // time, hence a negative step.)
  TempDir b("restart-finer");
  ASSERT_EQ(slosh::test::run_case(modules_case(0.1), b.path().string()).code,
            fw::ExitCode::completed);
  Json finer = modules_case(0.16);
  finer["simulation"]["snapshot_interval"] = 0.02;
  finer["simulation"]["checkpoint_interval"] = 0.03;
  const auto resumed = slosh::test::run_case(finer, b.path().string(), b / "checkpoint.h5");
  ASSERT_EQ(resumed.code, fw::ExitCode::completed) << resumed.summary.dump();
  EXPECT_NEAR(resumed.summary.at("end_time").get<double>(), 0.16, 1e-12);
  std::vector<double> after;
  for (const auto& g : slosh::test::check_xdmf(b / "pts.xdmf"))
    if (g.time > 0.1 + 1e-9) after.push_back(g.time);
  ASSERT_EQ(after.size(), 3u);  // 0.12, 0.14, 0.16
  for (std::size_t k = 0; k < after.size(); ++k)
    EXPECT_NEAR(after[k], 0.12 + 0.02 * static_cast<double>(k), 1e-12);
  expect_no_duplicate_rows(b / "diagnostics.csv");
}
