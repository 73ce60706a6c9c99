#pragma once
// The kernel: builds the modules and couplers a case names, schedules their steps, meets output
// and checkpoint times without a sliver of a step, iterates implicit couplers, writes the run's
// outputs and its summary.
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "slosh/framework/coupler.hpp"
#include "slosh/framework/error.hpp"
#include "slosh/framework/log.hpp"
#include "slosh/framework/module.hpp"
#include "slosh/framework/series.hpp"
#include "slosh/framework/snapshot.hpp"

namespace slosh::framework {

struct RunOptions {
  std::string case_name = "case";  ///< stem of the case file: default output folder
  std::string case_dir;            ///< relative input paths resolve from here
  std::string output_dir;          ///< --out; empty: outputs.directory or runs/<case_name>
  std::string restart_file;        ///< --restart
  bool quiet = false;              ///< no messages on stderr (tests)
  bool dry = false;                ///< build only (slosh check): no files, no run
};

/// Picks the kernel step (formulation.md, section 8): at most `limit`, and an equal division of
/// the interval up to `next_event`, so that the event is met without a sliver of a step.
/// Returns the number of equal steps that remain (>= 1); the step is (next_event - t) / n.
std::int64_t steps_to_event(double t, double next_event, double limit);

class Simulation {
 public:
  Simulation(const Json& resolved_case, RunOptions options);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Runs to the end time (or until stopped). Writes summary.json in every case; returns the
  /// process exit code. Errors a user can act on are caught and reported here.
  ExitCode run();

  [[nodiscard]] const std::string& output_dir() const noexcept { return context_.output_dir; }
  [[nodiscard]] double time() const noexcept { return time_; }
  [[nodiscard]] std::int64_t steps() const noexcept { return steps_; }
  [[nodiscard]] Module& module(const std::string& name) const;
  [[nodiscard]] const std::vector<std::unique_ptr<Module>>& modules() const { return modules_; }
  /// The whole state of the run (kernel, modules, couplers), as a checkpoint holds it.
  [[nodiscard]] State save_all() const;
  /// The kernel's own part of the state (clock, counters, series offsets, snapshot lists).
  [[nodiscard]] State save_kernel() const;
  [[nodiscard]] const Json& summary() const noexcept { return summary_; }
  /// Ask the run to stop at the end of the current step (as SIGINT does).
  static void request_stop(int signal_number);

 private:
  void build(const Json& cfg);
  void start();
  void advance_one(double dt, double t_new);
  void step_modules(double t, double dt, double t_new, int iteration);
  void after_step();
  void write_snapshots();
  void write_checkpoint(const std::string& why);
  void restore_from(const std::string& file);
  void write_summary(const std::string& end_reason, ExitCode code);
  void progress(bool force);
  [[nodiscard]] double next_event() const;
  [[nodiscard]] TimeStepLimit step_limit() const;

  Json config_;
  RunOptions options_;
  RunContext context_;
  Logger log_;
  std::unique_ptr<SeriesSet> series_;
  std::vector<std::unique_ptr<Module>> modules_;
  std::vector<std::unique_ptr<Coupler>> couplers_;
  std::vector<bool> subcycle_;
  std::vector<std::unique_ptr<SnapshotWriter>> snapshot_writers_;  // one per snapshotting module
  Series* diagnostics_ = nullptr;
  std::vector<double> diag_values_;
  /// (module, column) of each module value in diagnostics.csv
  std::vector<std::pair<std::string, std::string>> diag_columns_;
  bool implicit_ = false;

  double start_time_ = 0.0, end_time_ = 0.0, time_ = 0.0;
  double snapshot_interval_ = 0.0, checkpoint_interval_ = 0.0;
  std::int64_t steps_ = 0, steps_at_start_ = 0, max_steps_ = 0;
  std::int64_t next_snapshot_ = 1, next_checkpoint_ = 1;
  double last_dt_ = 0.0, min_dt_ = 0.0, max_dt_ = 0.0;
  std::string last_limit_;
  double last_snapshot_time_ = -1.0;
  std::int64_t coupling_iterations_ = 0;
  /// Wall time of this segment's parts of the time loop [s], for summary.json `timing_s`: each
  /// module's steps (every coupling iteration), the couplers' transfers and convergence checks,
  /// the save/restore of an implicit step, and the per-step outputs (series, snapshots).
  std::vector<double> module_seconds_;
  double coupler_seconds_ = 0.0, state_seconds_ = 0.0, output_seconds_ = 0.0, loop_seconds_ = 0.0;
  std::chrono::steady_clock::time_point wall_start_, last_progress_;
  double wall_before_ = 0.0;  ///< wall time of earlier segments of a restarted run
  double segment_start_ = 0.0;  ///< simulated time at which this segment's time loop began [s]
  /// Wall time to the end at this segment's pace so far [s]: the time loop's own, without the
  /// set-up before it (an MPS scene's relaxation can take longer than the first steps) and
  /// without a restarted run's earlier segments; NaN before the first step.
  [[nodiscard]] double seconds_left() const;
  bool show_progress_ = false;
  bool progress_line_live_ = false;
  bool started_ = false;  ///< start() completed: every module initialised
  Json summary_;
};

}  // namespace slosh::framework
