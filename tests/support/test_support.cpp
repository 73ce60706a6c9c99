#include "test_support.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "slosh/framework/case.hpp"
#include "slosh/framework/kernel.hpp"

extern char** environ;

namespace slosh::test {

TempDir::TempDir(const std::string& tag) {
  std::string tmpl = (fs::temp_directory_path() / ("slosh-" + tag + "-XXXXXX")).string();
  if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + tmpl);
  path_ = tmpl;
}

TempDir::~TempDir() {
  if (std::getenv("SLOSH_KEEP_TEST_DIRS") != nullptr) return;
  std::error_code ec;
  fs::remove_all(path_, ec);
}

std::string read_text(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const std::string& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + file);
}

Json read_json(const std::string& file) {
  return Json::parse(read_text(file));
}
void write_json(const std::string& file, const Json& j) {
  write_text(file, j.dump(2) + "\n");
}

namespace {
std::vector<std::string> split_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}
}  // namespace

Csv read_csv(const std::string& file) {
  Csv c;
  std::istringstream in(read_text(file));
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(file + ": empty");
  c.header = split_line(line);
  while (std::getline(in, line)) {
    auto cells = split_line(line);
    if (cells.size() != c.header.size())
      throw std::runtime_error(file + ": a row with " + std::to_string(cells.size()) +
                               " cells under " + std::to_string(c.header.size()) +
                               " columns: " + line);
    c.rows.push_back(std::move(cells));
  }
  return c;
}

std::size_t Csv::index(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  throw std::runtime_error("no column \"" + name + "\"");
}

std::vector<double> Csv::numbers(const std::string& name) const {
  const auto k = index(name);
  std::vector<double> out;
  out.reserve(rows.size());
  for (const auto& r : rows) {
    std::size_t used = 0;
    const double v = std::stod(r[k], &used);
    if (used != r[k].size()) throw std::runtime_error("not a number: " + r[k]);
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> Csv::text(const std::string& name) const {
  const auto k = index(name);
  std::vector<std::string> out;
  for (const auto& r : rows) out.push_back(r[k]);
  return out;
}

Process::Process(const std::vector<std::string>& argv, const std::string& capture_prefix)
    : out_file_(capture_prefix + ".stdout"), err_file_(capture_prefix + ".stderr") {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_file_.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_file_.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  // Idle OpenMP threads of the child sleep rather than spin (unless the caller chose): on a
  // loaded machine spinning made a two-thread run twenty times slower. Results do not depend
  // on it.
  setenv("OMP_WAIT_POLICY", "PASSIVE", 0);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int rc = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + argv.at(0));
}

Process::~Process() {
  if (!waited_ && pid_ > 0) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
}

void Process::send(int signal_number) const {
  ::kill(pid_, signal_number);
}

ProcessResult Process::wait(double timeout_s) {
  ProcessResult r;
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    const pid_t w = waitpid(pid_, &status, WNOHANG);
    if (w == pid_) break;
    if (w < 0) throw std::runtime_error("waitpid failed");
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid_, SIGKILL);
      waitpid(pid_, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  waited_ = true;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.out = read_text(out_file_);
  r.err = read_text(err_file_);
  return r;
}

ProcessResult run_process(const std::vector<std::string>& argv, const std::string& capture_prefix,
                          double timeout_s) {
  Process p(argv, capture_prefix);
  return p.wait(timeout_s);
}

bool wait_for(const std::function<bool()>& predicate, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (predicate()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return predicate();
}

RunResult run_case(const Json& raw_case, const std::string& out_dir, const std::string& restart) {
  framework::RunOptions o;
  o.case_name = "test";
  o.output_dir = out_dir;
  o.restart_file = restart;
  o.quiet = true;
  framework::Simulation sim(framework::resolve_case(raw_case), o);
  RunResult r;
  r.code = sim.run();
  r.summary = sim.summary();
  return r;
}

std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const framework::Error& e) {
    return e.what();
  }
  return {};
}

std::string source_path(const std::string& relative) {
  return (fs::path(SLOSH_SOURCE_DIR) / relative).string();
}

Json oscillator_case(double end_time) {
  return {{"description", "the test modules"},
          {"simulation",
           {{"end_time", end_time},
            {"snapshot_interval", 0.05},
            {"checkpoint_interval", 0.08},
            {"threads", 1}}},
          {"modules",
           {{{"name", "osc"},
             {"type", "harmonic_oscillator"},
             {"frequency", 1.3},
             {"initial_position", 0.05},
             {"steps_per_period", 150}},
            {{"name", "pts"}, {"type", "test_points"}, {"max_dt", 1.0}}}}};
}

}  // namespace slosh::test
