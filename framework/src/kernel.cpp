#include "slosh/framework/kernel.hpp"

#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include "slosh/framework/build_info.hpp"
#include "slosh/framework/case.hpp"
#include "slosh/framework/registry.hpp"

namespace slosh::framework {

namespace {
std::atomic<int> g_stop_signal{0};

extern "C" void on_stop_signal(int sig) {
  g_stop_signal.store(sig);
  std::signal(sig, SIG_DFL);  // a second signal ends the process at once
}

const char* signal_name(int sig) {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "a signal";
  }
}

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--:--";
  const auto total = static_cast<long long>(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%02lld:%02lld:%02lld", total / 3600, (total / 60) % 60, total % 60);
  return buf;
}

void clear_progress_line(void* arg) {
  auto* live = static_cast<bool*>(arg);
  if (*live) {
    std::cerr << "\r\033[K";
    *live = false;
  }
}
}  // namespace

std::int64_t steps_to_event(double t, double next_event, double limit) {
  const double remaining = next_event - t;
  if (!(remaining > 0.0)) return 1;
  if (!std::isfinite(limit) || limit <= 0.0) return 1;
  // A relative slack of 1e-9 keeps an exact multiple from gaining a step through round-off.
  const double n = std::ceil(remaining / limit * (1.0 - 1e-9));
  // A count beyond 2^62 is no step size but a broken limit, and casting it would be undefined.
  constexpr double kMostSteps = 4611686018427387904.0;  // 2^62
  if (!(n <= kMostSteps))
    throw NumericalError("a step limit of " + format_number(limit) +
                         " s would need more than 2^62 steps to reach t = " +
                         format_number(next_event) + " s from t = " + format_number(t) + " s");
  return n < 1.0 ? 1 : static_cast<std::int64_t>(n);
}

void Simulation::request_stop(int signal_number) { g_stop_signal.store(signal_number); }

Simulation::Simulation(const Json& resolved_case, RunOptions options)
    : config_(resolved_case), options_(std::move(options)) {
  const auto& sim = config_.at("simulation");
  start_time_ = sim.at("start_time").get<double>();
  end_time_ = sim.at("end_time").get<double>();
  if (!(end_time_ > start_time_))
    throw ConfigError("simulation.end_time", "a time after simulation.start_time (" +
                                                  format_number(start_time_) + " s)",
                      format_number(end_time_));
  snapshot_interval_ = sim.at("snapshot_interval").get<double>();
  checkpoint_interval_ = sim.at("checkpoint_interval").get<double>();
  max_steps_ = sim.at("max_steps").get<std::int64_t>();
  time_ = start_time_;

  int threads = sim.at("threads").get<int>();
  if (threads <= 0) threads = omp_get_num_procs();
  omp_set_num_threads(threads);
  context_.threads = threads;

  std::string out = options_.output_dir;
  if (out.empty()) out = config_.at("outputs").at("directory").get<std::string>();
  if (out.empty()) out = (std::filesystem::path("runs") / options_.case_name).string();
  context_.output_dir = out;
  context_.case_dir = options_.case_dir;
  context_.log = &log_;
  context_.config = config_;
  log_.set_echo(!options_.quiet);
  series_ = std::make_unique<SeriesSet>(out);
  context_.series = series_.get();
  build(config_);
}

Simulation::~Simulation() = default;

void Simulation::build(const Json& cfg) {
  const auto& mods = cfg.at("modules");
  for (std::size_t i = 0; i < mods.size(); ++i) {
    const auto& m = mods[i];
    ModuleSetup setup{m.at("name").get<std::string>(), m.at("type").get<std::string>(), m, &context_};
    const auto& entry = ModuleRegistry::instance().get(setup.type, "modules[" + std::to_string(i) + "].type", "module");
    modules_.push_back(entry.make(setup));
    subcycle_.push_back(m.at("subcycle").get<bool>());
  }
  const auto& cps = cfg.at("couplers");
  for (std::size_t i = 0; i < cps.size(); ++i) {
    const auto& c = cps[i];
    const std::string path = "couplers[" + std::to_string(i) + "]";
    auto find = [&](const std::string& key) -> Module* {
      const auto n = c.at(key).get<std::string>();
      std::vector<std::string> names;
      for (auto& m : modules_) {
        if (m->name() == n) return m.get();
        names.push_back(m->name());
      }
      const auto near = nearest(n, names);
      std::string all;
      for (const auto& x : names) all += (all.empty() ? "" : ", ") + ("\"" + x + "\"");
      throw ConfigError(path + "." + key, "the name of a module in this case (" + all + ")",
                        "\"" + n + "\"", near.empty() ? "" : "did you mean \"" + near + "\"?");
    };
    CouplerSetup setup{c.at("scheme").get<std::string>(), c, find("from"), find("to"),
                       c.at("quantity").get<std::string>(), &context_, i};
    if (setup.from == setup.to)
      throw ConfigError(path + ".to", "a module other than `from`", "\"" + setup.to->name() + "\"");
    auto check_quantity = [&](const std::vector<std::string>& list, Module* m, const char* verb) {
      for (const auto& q : list)
        if (q == setup.quantity) return;
      std::string all;
      for (const auto& q : list) all += (all.empty() ? "" : ", ") + ("\"" + q + "\"");
      throw ConfigError(path + ".quantity",
                        "a quantity module \"" + m->name() + "\" " + verb + " (" +
                            (all.empty() ? "none" : all) + ")",
                        "\"" + setup.quantity + "\"");
    };
    check_quantity(setup.from->provides(), setup.from, "provides");
    check_quantity(setup.to->accepts(), setup.to, "accepts");
    const auto& entry = CouplerRegistry::instance().get(setup.type, path + ".scheme", "coupler");
    couplers_.push_back(entry.make(setup));
    implicit_ = implicit_ || couplers_.back()->implicit();
  }
}

Module& Simulation::module(const std::string& name) const {
  for (const auto& m : modules_)
    if (m->name() == name) return *m;
  throw std::out_of_range("no module named " + name);
}

namespace {
/// The module's step limit; a NumericalError when it is not a positive number of seconds.
TimeStepLimit checked_limit(const Module& m, double time, std::int64_t steps) {
  auto l = m.max_time_step();
  if (!(l.dt > 0.0) || std::isnan(l.dt))
    throw NumericalError("module \"" + m.name() + "\" reports a time step of " +
                         format_number(l.dt) + " s (" + l.criterion +
                         ") at t = " + format_number(time) + " s, step " + std::to_string(steps));
  return l;
}
}  // namespace

TimeStepLimit Simulation::step_limit() const {
  TimeStepLimit best;
  for (std::size_t i = 0; i < modules_.size(); ++i) {
    if (subcycle_[i]) continue;
    const auto l = checked_limit(*modules_[i], time_, steps_);
    if (l.dt < best.dt) best = {l.dt, modules_[i]->name() + ":" + l.criterion};
  }
  return best;
}

double Simulation::next_event() const {
  double e = end_time_;
  if (snapshot_interval_ > 0.0)
    e = std::min(e, start_time_ + static_cast<double>(next_snapshot_) * snapshot_interval_);
  if (checkpoint_interval_ > 0.0)
    e = std::min(e, start_time_ + static_cast<double>(next_checkpoint_) * checkpoint_interval_);
  return e;
}

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
}  // namespace

void Simulation::step_modules(double t, double dt, double t_new, int iteration) {
  module_seconds_.resize(modules_.size(), 0.0);
  for (std::size_t i = 0; i < modules_.size(); ++i) {
    Module& m = *modules_[i];
    const auto tc = Clock::now();
    for (auto& c : couplers_)
      if (&c->to() == &m) c->transfer(t_new, iteration);
    coupler_seconds_ += seconds_since(tc);
    const auto tm = Clock::now();
    if (subcycle_[i]) {
      // Checked like any other limit: a NaN here used to give one step of the whole interval.
      const auto lim = checked_limit(m, t, steps_);
      const auto n = steps_to_event(t, t_new, lim.dt);
      const double h = dt / static_cast<double>(n);
      double ts = t;
      for (std::int64_t k = 0; k < n; ++k) {
        m.step(ts, k + 1 == n ? t_new - ts : h);
        ts = k + 1 == n ? t_new : ts + h;
      }
    } else {
      m.step(t, dt);
    }
    module_seconds_[i] += seconds_since(tm);
  }
}

void Simulation::advance_one(double dt, double t_new) {
  std::vector<State> saved;
  if (implicit_) {
    const auto ts = Clock::now();
    saved.resize(modules_.size());
    for (std::size_t i = 0; i < modules_.size(); ++i) modules_[i]->save_state(saved[i]);
    state_seconds_ += seconds_since(ts);
  }
  for (int iteration = 0;; ++iteration) {
    if (!implicit_) {
      step_modules(time_, dt, t_new, iteration);
      ++coupling_iterations_;
      break;
    }
    // The modules' messages of an iteration are kept back until the couplers accept it: a
    // redone iteration's are dropped with its state. The couplers' own reports are written as
    // they come. A failure writes what was kept back before it propagates.
    bool all = true;
    try {
      log_.hold(true);
      step_modules(time_, dt, t_new, iteration);
      log_.hold(false);
      ++coupling_iterations_;
      const auto tc = Clock::now();
      for (auto& c : couplers_)
        if (c->implicit()) all = c->converged(iteration) && all;
      coupler_seconds_ += seconds_since(tc);
    } catch (...) {
      log_.hold(false);
      log_.release(true);
      throw;
    }
    log_.release(all);
    if (all) break;
    const auto ts = Clock::now();
    for (std::size_t i = 0; i < modules_.size(); ++i) modules_[i]->restore_state(saved[i]);
    state_seconds_ += seconds_since(ts);
  }
  const auto tc = Clock::now();
  for (auto& c : couplers_) c->accept(t_new);
  coupler_seconds_ += seconds_since(tc);
}

void Simulation::start() {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(context_.output_dir, ec);
  if (ec) throw FileError(context_.output_dir, "cannot create the output folder: " + ec.message());
  const bool restarting = !options_.restart_file.empty();
  log_.open((fs::path(context_.output_dir) / "run.log").string(), restarting);
  log_.set_before_echo(clear_progress_line, &progress_line_live_);
  log_.detail(build_info_line());
  {
    std::ofstream cfg((fs::path(context_.output_dir) / "config.json").string());
    cfg << config_.dump(2) << '\n';
    if (!cfg) throw FileError(context_.output_dir + "/config.json", "cannot write");
  }
  State checkpoint;
  if (restarting) {
    std::map<std::string, std::string> attrs;
    checkpoint = read_state_file(options_.restart_file, &attrs);
    // A restart continues a run bitwise only with the build that wrote the checkpoint.
    {
      const auto& b = build_info();
      std::string theirs = "a build that did not record its commit";
      bool same = false;
      if (const auto it = attrs.find(kBuildAttribute); it != attrs.end()) {
        const auto j = Json::parse(it->second, nullptr, false);
        if (j.is_object() && j.contains("commit") && j.contains("dirty")) {
          BuildInfo c;
          c.commit = j.value("commit", std::string("unknown"));
          c.dirty = j.value("dirty", false);
          theirs = "commit " + build_commit_label(c);
          same = c.commit == b.commit && b.commit != "unknown" && !c.dirty && !b.dirty;
        }
      }
      if (!same)
        log_.warning("restart: the checkpoint was written by " + theirs + ", this is commit " +
                     build_commit_label(b) + ": the run goes on, but bitwise continuation is assured only "
                     "with the build that wrote it");
    }
    const auto old = Json::parse(attrs.count("config") ? attrs.at("config") : "{}");
    if (!old.contains("modules") || old.at("modules").size() != config_.at("modules").size())
      throw FileError(options_.restart_file, "the checkpoint was written by a case with other modules");
    for (std::size_t i = 0; i < old.at("modules").size(); ++i) {
      const auto& a = old["modules"][i];
      const auto& b = config_["modules"][i];
      if (a.at("name") != b.at("name") || a.at("type") != b.at("type"))
        throw FileError(options_.restart_file, "module " + std::to_string(i) + " of the checkpoint is \"" +
                                                   a.at("name").get<std::string>() + "\" (" +
                                                   a.at("type").get<std::string>() + "), the case has \"" +
                                                   b.at("name").get<std::string>() + "\"");
      if (a != b) log_.warning("restart: module \"" + b.at("name").get<std::string>() +
                               "\" has parameters that differ from the checkpoint's case");
    }
    std::map<std::string, std::int64_t> offsets;
    const auto& so = checkpoint.group("kernel").group("series");
    for (const auto& [k, v] : so.values()) offsets[k] = std::get<std::int64_t>(v);
    series_->set_restart_offsets(offsets);
  }

  std::vector<Column> cols{{"time", "s"}, {"dt", "s"}};
  for (auto& m : modules_)
    for (const auto& c : m->diagnostic_columns()) {
      cols.push_back({m->name() + "." + c.name, c.unit});
      diag_columns_.emplace_back(m->name(), cols.back().name);
    }
  cols.push_back({"dt_limited_by", ""});
  diagnostics_ = &series_->open("diagnostics.csv", cols);
  diag_values_.reserve(cols.size());

  for (auto& m : modules_) m->initialize(start_time_);
  if (config_.at("outputs").at("snapshots").get<bool>())
    for (auto& m : modules_)
      if (m->has_snapshots())
        snapshot_writers_.push_back(std::make_unique<SnapshotWriter>(context_.output_dir, m->name()));

  if (restarting) {
    restore_from(options_.restart_file);
    const auto& k = checkpoint.group("kernel");
    time_ = k.number("time");
    steps_ = k.integer("steps");
    next_snapshot_ = k.integer("next_snapshot");
    next_checkpoint_ = k.integer("next_checkpoint");
    // The resumed case may change the output intervals (finer snapshots around an event): the
    // next output is the first multiple of the new interval after the restart time.
    const auto next_after = [&](double interval, std::int64_t saved) {
      if (interval <= 0.0) return saved;
      const double eps = 1e-12 * std::max(1.0, std::abs(end_time_));
      auto n = static_cast<std::int64_t>(std::floor((time_ - start_time_) / interval));
      while (start_time_ + static_cast<double>(n) * interval <= time_ + eps) ++n;
      while (n > 1 && start_time_ + static_cast<double>(n - 1) * interval > time_ + eps) --n;
      return n;
    };
    next_snapshot_ = next_after(snapshot_interval_, next_snapshot_);
    next_checkpoint_ = next_after(checkpoint_interval_, next_checkpoint_);
    wall_before_ = k.number("wall_time");
    min_dt_ = k.number("min_dt");
    max_dt_ = k.number("max_dt");
    last_dt_ = k.number("last_dt");
    last_snapshot_time_ = k.number("last_snapshot_time");
    coupling_iterations_ = k.integer("coupling_iterations");
    for (std::size_t i = 0; i < snapshot_writers_.size(); ++i) {
      const auto g = "snapshots_" + snapshot_writers_[i]->grid();
      if (!k.has_group(g)) continue;
      if (const auto dropped = snapshot_writers_[i]->restore_state(k.group(g)); dropped > 0)
        log_.warning("restart: " + std::to_string(dropped) +
                     " snapshot(s) of the checkpoint are not in " + context_.output_dir + "; " +
                     snapshot_writers_[i]->grid() + ".xdmf lists only the snapshots that are");
    }
    log_.info("restarted from " + options_.restart_file + " at t = " + format_number(time_) +
              " s, step " + std::to_string(steps_));
  } else {
    for (auto& c : couplers_) c->initialize(start_time_);
    for (auto& m : modules_) m->record(time_);
    for (auto& c : couplers_) c->record(time_);
    write_snapshots();
  }
  steps_at_start_ = steps_;
  started_ = true;
}

void Simulation::restore_from(const std::string& file) {
  const State s = read_state_file(file);
  for (auto& m : modules_) m->restore_state(s.group("modules").group(m->name()));
  for (auto& c : couplers_) c->restore_state(s.group("couplers").group(std::to_string(c->index())));
}

State Simulation::save_all() const {
  State s = save_kernel();
  auto& mg = s.group("modules");
  for (const auto& m : modules_) m->save_state(mg.group(m->name()));
  auto& cg = s.group("couplers");
  for (const auto& c : couplers_) c->save_state(cg.group(std::to_string(c->index())));
  return s;
}

State Simulation::save_kernel() const {
  State s;
  auto& k = s.group("kernel");
  k.set("time", time_);
  k.set("steps", steps_);
  k.set("next_snapshot", next_snapshot_);
  k.set("next_checkpoint", next_checkpoint_);
  const double wall =
      wall_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  k.set("wall_time", wall);
  k.set("min_dt", min_dt_);
  k.set("max_dt", max_dt_);
  k.set("last_dt", last_dt_);
  k.set("last_snapshot_time", last_snapshot_time_);
  k.set("coupling_iterations", coupling_iterations_);
  auto& so = k.group("series");
  for (const auto& [f, off] : series_->offsets()) so.set(f, off);
  for (const auto& w : snapshot_writers_) w->save_state(k.group("snapshots_" + w->grid()));
  return s;
}

void Simulation::write_checkpoint(const std::string& why) {
  const auto file = (std::filesystem::path(context_.output_dir) / "checkpoint.h5").string();
  // Group by group: one module's state in memory at a time (the same tree as save_all()).
  StateFileWriter w(file, {{"config", config_.dump()},
                           {"slosh_version", build_info().version},
                           {kBuildAttribute, build_info_text()}});
  {
    State kernel_only = save_kernel();
    w.write("kernel", kernel_only.group("kernel"));
    w.write("modules", State{});  // present even when empty, as in save_all()
    w.write("couplers", State{});
  }
  for (const auto& m : modules_) {
    const std::string path = "modules/" + m->name();
    m->write_state([&](const State& part) { w.write(path, part); });
  }
  for (const auto& c : couplers_) {
    State cs;
    c->save_state(cs);
    w.write("couplers/" + std::to_string(c->index()), cs);
  }
  w.commit();
  log_.detail("checkpoint (" + why + ") at t = " + format_number(time_) + " s, step " +
              std::to_string(steps_) + ": " + file);
}

void Simulation::write_snapshots() {
  if (snapshot_writers_.empty() || last_snapshot_time_ == time_) return;
  std::size_t w = 0;
  for (auto& m : modules_)
    if (m->has_snapshots()) m->write_snapshot(*snapshot_writers_[w++], time_, steps_);
  last_snapshot_time_ = time_;
}

void Simulation::after_step() {
  for (auto& m : modules_) m->record(time_);
  for (auto& c : couplers_) c->record(time_);
  diag_values_.clear();
  diag_values_.push_back(time_);
  diag_values_.push_back(last_dt_);
  for (auto& m : modules_) m->diagnostics(diag_values_);
  diagnostics_->row(diag_values_, last_limit_);
  // A module whose diagnostics turn NaN or infinite is in numerical trouble even while it
  // reports a good step; the run stops before the state is snapshot (the row above shows it).
  for (std::size_t k = 0; k < diag_columns_.size() && k + 2 < diag_values_.size(); ++k)
    if (!std::isfinite(diag_values_[k + 2]))
      throw NumericalError("module \"" + diag_columns_[k].first + "\" reports " +
                           diag_columns_[k].second + " = " + format_number(diag_values_[k + 2]) +
                           " at t = " + format_number(time_) + " s, step " +
                           std::to_string(steps_));

  const double eps = 1e-12 * std::max(1.0, std::abs(end_time_));
  if (snapshot_interval_ > 0.0) {
    bool due = false;
    while (start_time_ + static_cast<double>(next_snapshot_) * snapshot_interval_ <= time_ + eps) {
      ++next_snapshot_;
      due = true;
    }
    if (due) write_snapshots();
  }
  if (checkpoint_interval_ > 0.0) {
    bool due = false;
    while (start_time_ + static_cast<double>(next_checkpoint_) * checkpoint_interval_ <= time_ + eps) {
      ++next_checkpoint_;
      due = true;
    }
    if (due) write_checkpoint("interval");
  }
}

double Simulation::seconds_left() const {
  return time_ > segment_start_ && loop_seconds_ > 0 ? (end_time_ - time_) * loop_seconds_ / (time_ - segment_start_)
                                                     : NAN;
}

void Simulation::progress(bool force) {
  if (!show_progress_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_progress_ < std::chrono::milliseconds(500)) return;
  last_progress_ = now;
  const double done = time_ - start_time_;
  const auto seg_steps = static_cast<double>(steps_ - steps_at_start_);
  const double rate = loop_seconds_ > 0 ? seg_steps / loop_seconds_ : 0.0;
  const double left = seconds_left();
  char line[256];
  std::snprintf(line, sizeof(line), "\r\033[Kt = %.4f / %.4f s (%.1f%%) | step %lld | %.1f steps/s | dt %.3g s | left %s",
                time_, end_time_, 100.0 * done / (end_time_ - start_time_),
                static_cast<long long>(steps_), rate, last_dt_, format_duration(left).c_str());
  std::cerr << line << std::flush;
  progress_line_live_ = true;
}

void Simulation::write_summary(const std::string& end_reason, ExitCode code) {
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  std::size_t particles = 0;
  for (const auto& m : modules_) particles += m->particle_count();
  const auto seg_steps = static_cast<double>(steps_ - steps_at_start_);
  Json s = Json::object();
  s["case"] = options_.case_name;
  s["build"] = build_info_json();
  s["particles"] = nullptr;
  s["steps"] = steps_;
  s["simulated_time"] = time_ - start_time_;
  s["end_time"] = time_;
  s["wall_time_s"] = wall_before_ + wall;
  s["wall_time_this_segment_s"] = wall;
  s["particle_steps_per_second"] =
      particles > 0 && wall > 0 ? Json(static_cast<double>(particles) * seg_steps / wall) : Json(nullptr);
  s["steps_per_second"] = wall > 0 ? Json(seg_steps / wall) : Json(nullptr);
  s["threads"] = context_.threads;
  {
    // Peak resident memory of the process (Linux reports ru_maxrss in KiB).
    struct rusage ru {};
    getrusage(RUSAGE_SELF, &ru);
    const double bytes = static_cast<double>(ru.ru_maxrss) * 1024.0;
    s["memory"] = {{"peak_rss_bytes", bytes},
                   {"bytes_per_particle", particles > 0 ? Json(bytes / static_cast<double>(particles)) : Json(nullptr)}};
  }
  s["time_step"] = {{"min", steps_ > 0 ? Json(min_dt_) : Json(nullptr)},
                    {"max", steps_ > 0 ? Json(max_dt_) : Json(nullptr)},
                    {"mean", steps_ > 0 ? Json((time_ - start_time_) / static_cast<double>(steps_)) : Json(nullptr)}};
  s["ppe"] = nullptr;
  s["volume_drift"] = nullptr;
  s["sensors"] = nullptr;
  s["rigid"] = nullptr;
  s["coupling"] = nullptr;
  if (started_) {  // a module that failed to start has nothing reliable to report
    for (const auto& m : modules_) m->summarize(s);
    for (const auto& c : couplers_) c->summarize(s);
  }
  {
    // Where the wall time of the time loop went, this segment (each module's steps include
    // every coupling iteration). Shares are of `loop`, the whole loop.
    Json mods = Json::object();
    for (std::size_t i = 0; i < modules_.size(); ++i)
      mods[modules_[i]->name()] = i < module_seconds_.size() ? module_seconds_[i] : 0.0;
    s["timing_s"] = {{"loop", loop_seconds_},
                     {"modules", mods},
                     {"couplers", coupler_seconds_},
                     {"save_restore", state_seconds_},
                     {"outputs", output_seconds_}};
  }
  if (!couplers_.empty() && steps_ > 0)
    s["coupling_iterations_per_step"] = static_cast<double>(coupling_iterations_) / static_cast<double>(steps_);
  s["end_reason"] = end_reason;
  s["exit_code"] = static_cast<int>(code);
  summary_ = s;
  const auto file = (std::filesystem::path(context_.output_dir) / "summary.json").string();
  std::ofstream out(file + ".tmp");
  out << s.dump(2) << '\n';
  out.close();
  std::filesystem::rename(file + ".tmp", file);
}

ExitCode Simulation::run() {
  if (options_.dry) return ExitCode::completed;
  wall_start_ = std::chrono::steady_clock::now();
  try {
    start();
  } catch (const std::exception& e) {
    // A module can fail while it prepares its state (the MPS relaxation takes steps before t0,
    // and a kicked particle stops it there): no step of the run was taken, but the output folder
    // exists, so the summary still says why. The error then goes on to the caller.
    const auto* known = dynamic_cast<const Error*>(&e);
    const std::string reason = std::string(known ? "" : "internal error: ") + e.what();
    log_.detail("run stopped before its first step: " + reason);
    try {
      write_summary(reason, known ? known->exit_code() : ExitCode::internal_error);
    } catch (...) {
    }
    throw;
  }
  const auto mode = config_.at("simulation").at("progress").get<std::string>();
  show_progress_ = !options_.quiet && (mode == "always" || (mode == "auto" && isatty(STDERR_FILENO)));
  g_stop_signal.store(0);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  {
    std::size_t particles = 0;
    for (const auto& m : modules_) particles += m->particle_count();
    log_.info("case " + options_.case_name + ": " + std::to_string(modules_.size()) + " module(s), " +
              std::to_string(couplers_.size()) + " coupler(s), " + std::to_string(particles) +
              " particles, " + std::to_string(context_.threads) + " thread(s), t = " +
              format_number(time_) + " -> " + format_number(end_time_) + " s; output in " +
              context_.output_dir);
  }

  std::string end_reason = "completed";
  ExitCode code = ExitCode::completed;
  // The next tenth of the run's span to log progress at: after a restart, the first one past the
  // checkpoint's time (not 10 %, which would log every step until the count caught up).
  const double span = end_time_ - start_time_;
  segment_start_ = time_;
  double next_log = span > 0 ? (std::floor(10.0 * (time_ - start_time_) / span + 1e-9) + 1.0) / 10.0 : 0.1;
  try {
    const double eps = 1e-12 * std::max(1.0, std::abs(end_time_));
    while (time_ < end_time_ - eps) {
      if (const int sig = g_stop_signal.load()) {
        end_reason = std::string("interrupted by ") + signal_name(sig);
        code = ExitCode::interrupted;
        break;
      }
      if (max_steps_ > 0 && steps_ - steps_at_start_ >= max_steps_) {
        end_reason = "max_steps";
        break;
      }
      const auto limit = step_limit();
      const double event = next_event();
      if (!(event > time_))
        throw std::logic_error("the next event time " + format_number(event) + " s is not after the time " +
                               format_number(time_) + " s (step " + std::to_string(steps_) + ")");
      std::int64_t n = 1;
      try {
        n = steps_to_event(time_, event, limit.dt);
      } catch (const NumericalError& e) {
        throw NumericalError(limit.criterion + ": " + e.what());
      }
      const double dt = (event - time_) / static_cast<double>(n);
      const double t_new = n == 1 ? event : time_ + dt;
      // Every one of the equal steps before an event is shortened by it, not only the last.
      last_limit_ = dt < limit.dt * (1 - 1e-9) ? limit.criterion + "+event" : limit.criterion;
      const auto tl = Clock::now();
      advance_one(t_new - time_, t_new);
      last_dt_ = t_new - time_;
      min_dt_ = steps_ == 0 ? last_dt_ : std::min(min_dt_, last_dt_);
      max_dt_ = std::max(max_dt_, last_dt_);
      time_ = t_new;
      ++steps_;
      const auto to = Clock::now();
      after_step();
      output_seconds_ += seconds_since(to);
      loop_seconds_ += seconds_since(tl);
      progress(false);
      const double frac = (time_ - start_time_) / (end_time_ - start_time_);
      if (frac >= next_log) {
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
        char line[160];
        std::snprintf(line, sizeof(line), "progress %.0f%%: t = %.6g s, step %lld, wall %.1f s, left %s",
                      std::round(frac * 100), time_, static_cast<long long>(steps_), wall,
                      format_duration(seconds_left()).c_str());
        log_.detail(line);
        next_log += 0.1;
      }
    }
    progress(true);
    clear_progress_line(&progress_line_live_);
    write_snapshots();
    series_->flush_all();
    write_checkpoint(end_reason);
  } catch (const std::exception& e) {
    // A user-facing Error carries its exit code; anything else (a bug, bad_alloc, a library's
    // exception) is an internal error, and the run still leaves its summary.
    const auto* known = dynamic_cast<const Error*>(&e);
    clear_progress_line(&progress_line_live_);
    end_reason = known ? std::string(e.what()) : std::string("internal error: ") + e.what();
    code = known ? known->exit_code() : ExitCode::internal_error;
    log_.error(std::string("run stopped at t = ") + format_number(time_) + " s, step " +
               std::to_string(steps_) + ": " + end_reason);
    try {
      series_->flush_all();
    } catch (...) {
    }
  }
  for (auto& m : modules_) m->finish(time_);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  write_summary(end_reason, code);
  if (code == ExitCode::completed)
    log_.info("done: " + end_reason + " at t = " + format_number(time_) + " s after " +
              std::to_string(steps_) + " steps; summary in " + context_.output_dir + "/summary.json");
  else if (code == ExitCode::interrupted)
    log_.info(end_reason + ": checkpoint written to " + context_.output_dir + "/checkpoint.h5");
  return code;
}

}  // namespace slosh::framework
