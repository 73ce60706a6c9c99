// Opt-in long MPS validation runs (ctest -L long): minutes each on 2 cores.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "mps_runs.hpp"

using namespace slosh::test;  // NOLINT(google-build-using-namespace): test helpers
namespace fw = slosh::framework;

// Long version (opt-in): 20 s; over the second half the drift changes by less than 0.1% of the
// volume per simulated second, and the floor sensor's noise does not grow.
TEST(HydrostaticTankLong, DriftStopsGrowingAndNoiseDoesNotGrow) {
  TempDir dir("hydrostatic-long");
  run_shipped_case("hydrostatic", dir.path().string(), {"simulation.end_time=20", "simulation.snapshot_interval=5"});
  const auto d = read_csv(dir / "diagnostics.csv");
  const auto t = d.numbers("time [s]");
  const auto drift = d.numbers("fluid.volume_drift [-]");
  // least-squares slope of the drift over [10, 20] s
  double st = 0, sd = 0, stt = 0, std_ = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= 10.0) { st += t[i]; sd += drift[i]; stt += t[i] * t[i]; std_ += t[i] * drift[i]; ++n; }
  const double slope = (n * std_ - st * sd) / (n * stt - st * st);
  std::printf("hydrostatic 20 s: drift %+.5f at 10 s, %+.5f at 20 s, rate over 10-20 s %+.2e per s\n",
              drift[std::lower_bound(t.begin(), t.end(), 10.0) - t.begin()], drift.back(), slope);
  EXPECT_LT(std::abs(slope), 1e-3) << "drift rate " << slope << " per second";
  const auto s = read_csv(dir / "sensors.csv");
  const auto ts = s.numbers("time [s]");
  const auto p = s.numbers("floor_middle [Pa]");
  const double early = noise_of(p, ts, 0.1, 5.0, 10.0), late = noise_of(p, ts, 0.1, 15.0, 20.0);
  std::printf("hydrostatic 20 s: floor noise %.2f Pa at 5-10 s, %.2f Pa at 15-20 s\n", early, late);
  // 1.5: the noise is a few Pa and fluctuates by tens of per cent between windows.
  EXPECT_LT(late, 1.5 * early + 1.0) << "noise " << early << " Pa at 5-10 s, " << late << " Pa at 15-20 s";
}

