#pragma once
// Helpers shared by the kernel tests: temporary folders, files, CSV, subprocesses, and running a
// case in-process. Nothing here knows a result of the code under test.
#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "slosh/framework/error.hpp"
#include "slosh/framework/schema.hpp"

namespace slosh::test {

using framework::Json;
namespace fs = std::filesystem;

/// A fresh folder under the system's temporary directory, removed at the end of the test
/// (kept when SLOSH_KEEP_TEST_DIRS is set, to look at a failure).
class TempDir {
 public:
  explicit TempDir(const std::string& tag);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const fs::path& path() const noexcept { return path_; }
  [[nodiscard]] std::string operator/(const std::string& name) const {
    return (path_ / name).string();
  }

 private:
  fs::path path_;
};

std::string read_text(const std::string& file);
void write_text(const std::string& file, const std::string& text);
Json read_json(const std::string& file);
void write_json(const std::string& file, const Json& j);

/// A CSV file of the series writer: header cells (with units) and rows of text cells.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  /// Index of the column whose header is `name` (e.g. "time [s]"); throws when absent.
  [[nodiscard]] std::size_t index(const std::string& name) const;
  [[nodiscard]] std::vector<double> numbers(const std::string& name) const;
  [[nodiscard]] std::vector<std::string> text(const std::string& name) const;
};
Csv read_csv(const std::string& file);

/// Exit status of a finished child: `exit_code` when it exited, `signal` when a signal ended it.
struct ProcessResult {
  int exit_code = -1;
  int signal = 0;
  std::string out, err;
};

/// A child process with stdout and stderr captured in files.
class Process {
 public:
  Process(const std::vector<std::string>& argv, const std::string& capture_prefix);
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  void send(int signal_number) const;
  /// Waits at most `timeout_s`; a child still running then is killed (SIGKILL) and the test
  /// sees signal 9.
  ProcessResult wait(double timeout_s);
  [[nodiscard]] pid_t pid() const noexcept { return pid_; }

 private:
  pid_t pid_ = -1;
  std::string out_file_, err_file_;
  bool waited_ = false;
};

/// Runs a program to its end and returns its status and output.
ProcessResult run_process(const std::vector<std::string>& argv, const std::string& capture_prefix,
                          double timeout_s = 120.0);

/// Polls `predicate` every 10 ms for at most `timeout_s`; true when it became true.
bool wait_for(const std::function<bool()>& predicate, double timeout_s);

/// Result of running a case in this process.
struct RunResult {
  framework::ExitCode code = framework::ExitCode::internal_error;
  Json summary;
};
/// Validates `raw_case` and runs it with outputs in `out_dir` (quiet), optionally from a
/// checkpoint.
RunResult run_case(const Json& raw_case, const std::string& out_dir,
                   const std::string& restart = {});

/// The message of the ConfigError/UsageError (any slosh Error) that `fn` throws; "" if none.
std::string error_of(const std::function<void()>& fn);

/// Path of a file in the source tree (cases, ...).
std::string source_path(const std::string& relative);

/// A small case of the test modules (tests/modules): a harmonic oscillator "osc" (1.3 Hz, 150
/// steps a period, from 0.05) and a point set "pts" whose snapshots make HDF5 files; one thread,
/// snapshots every 0.05 s, checkpoints every 0.08 s, up to `end_time` s.
Json oscillator_case(double end_time);

}  // namespace slosh::test
