#pragma once
// The MPS fluid module (type `mps`): CMPS-HS-HL-ECS of the seed paper (Khayyer, Gotoh & Ikari
// 2011) with every improvement switchable. One step (formulation.md, section 2):
//   1. explicit part: u* = u^k + dt (nu lap u^k + f_body), r* = r^k + dt u*;
//   2. neighbour search at r*, collision guard, n*, D*, free surface;
//   3. PPE for p^{k+1} (source standard | HS | HS + ECS with n^k, D^k of the previous step);
//   4. correction u^{k+1} = u* - dt/rho grad p, r^{k+1} = r* + dt (u^{k+1} - u*);
//   5. at r^{k+1}: n, D and nu lap(u) for the next step, loads, sensors.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "slosh/framework/module.hpp"
#include "slosh/framework/quantities.hpp"
#include "slosh/mps/neighbours.hpp"
#include "slosh/mps/operators.hpp"
#include "slosh/mps/options.hpp"
#include "slosh/mps/particles.hpp"
#include "slosh/mps/ppe.hpp"
#include "slosh/mps/scene.hpp"
#include "slosh/mps/weight.hpp"

namespace slosh::mps {

/// Accumulated wall-clock time of the parts of a step [s] (for the benchmark's shares).
struct StepTiming {
  double neighbours = 0.0, assembly = 0.0, solve = 0.0, total = 0.0;
};

class MpsModule : public framework::Module {
 public:
  explicit MpsModule(const framework::ModuleSetup& setup);
  static framework::Schema schema() { return mps_schema(); }
  static void complete(framework::Json& block, const std::string& path) { complete_mps_config(block, path); }

  void initialize(double t0) override;
  [[nodiscard]] framework::TimeStepLimit max_time_step() const override;
  void step(double t, double dt) override;
  void save_state(framework::State& s) const override;
  void restore_state(const framework::State& s) override;
  /// save_state() in parts of one particle array each: a checkpoint then holds one array's copy
  /// at a time (it held twelve, 8 MB at 85,000 particles, and was the run's peak memory).
  void write_state(const std::function<void(const framework::State&)>& write) const override;

  [[nodiscard]] std::vector<std::string> provides() const override;
  [[nodiscard]] std::vector<std::string> accepts() const override;
  [[nodiscard]] std::vector<double> get(const std::string& quantity) const override;
  void set(const std::string& quantity, std::span<const double> values) override;

  void record(double t) override;
  [[nodiscard]] bool has_snapshots() const override { return true; }
  void write_snapshot(framework::SnapshotWriter& w, double t, std::int64_t step) const override;
  [[nodiscard]] std::vector<framework::DiagnosticColumn> diagnostic_columns() const override;
  void diagnostics(std::vector<double>& values) const override;
  [[nodiscard]] std::size_t particle_count() const override { return ps_.size(); }
  void summarize(framework::Json& summary) const override;
  void finish(double t) override;

  // Read access for tests and benchmarks.
  [[nodiscard]] const ParticleSet& particles() const noexcept { return ps_; }
  [[nodiscard]] const Options& options() const noexcept { return opt_; }
  [[nodiscard]] const LatticeConstants& constants_number_density() const noexcept { return c_n_; }
  [[nodiscard]] const LatticeConstants& constants_laplacian() const noexcept { return c_l_; }
  [[nodiscard]] const std::vector<std::uint8_t>& free_surface() const noexcept { return surface_; }
  [[nodiscard]] double volume_drift() const;
  [[nodiscard]] const framework::FluidLoad& load() const noexcept { return load_; }
  /// Tank-frame force on the tank [N] (3-D: times the breadth).
  [[nodiscard]] std::array<double, 2> load_tank_frame() const noexcept { return load_tank_; }
  [[nodiscard]] const StepTiming& timing() const noexcept { return timing_; }
  [[nodiscard]] std::int64_t steps() const noexcept { return steps_; }
  [[nodiscard]] double mean_ppe_iterations() const;
  [[nodiscard]] std::uint32_t frame_terms() const noexcept { return frame_terms_; }

 private:
  /// One projection step; throws PpeFailure, and Leap (with the particles put back) when
  /// may_split and a particle would move farther than time_step.max_displacement.
  void advance(double dt, bool may_split);
  /// advance(dt) from t, redone as two halves (recursively, to time_step.max_halvings) on a Leap.
  /// Each piece of a split step is checked (check_motion) before the next one, as are the
  /// sub-steps of a retried step (step()): a piece kept at the last level may still throw a
  /// particle, which the next piece's neighbour search would otherwise meet first.
  void advance_split(double t, double dt, int level);
  void relax();             ///< scene.relaxation: settle the arrangement before t0
  void init_surface_and_reference();
  void refresh_end_of_step_fields();
  void compute_loads(double dt);  ///< dt of the step just taken; 0 at the start
  /// The step's checks: check_motion, then the wall crossings (stop or count).
  void check_particles(double t) const;
  /// Finite positions, velocities and pressures, and speeds under checks.max_speed: throws
  /// NumericalError naming the particle, the step and the time.
  void check_motion(double t) const;
  [[nodiscard]] std::vector<double> sensor_values() const;

  Options opt_;
  framework::Json block_;
  Scene scene_;
  ParticleSet ps_;
  LatticeConstants c_n_, c_g_, c_l_;
  LaplacianCoefficient lap_;
  double source_scale_ = 1.0;
  double cutoff_ = 0.0;
  double speed_limit_ = 0.0;  ///< m/s, checks.max_speed resolved
  NeighbourSearch search_;
  NeighbourList nl_;
  PressureSolver solver_;

  /// Sets save_state()'s keys in s, calling flush(s) after each particle array.
  void save_state_in_parts(framework::State& s, const std::function<void(framework::State&)>& flush) const;

  // Fields of the step (see the header comment); rate = D, visc = nu lap(u) at r^k.
  std::vector<double> rate_, visc_x_, visc_y_, nref_;
  std::vector<double> nu_sps_;  ///< nu + the SPS eddy viscosity at r^k (sps_smagorinsky > 0)
  double nu_largest_ = 0.0;     ///< the largest viscosity at r^k (the viscous time step limit)
  double nu_peak_ = 0.0;        ///< the largest over the run (summary.json)
  std::vector<double> n_star_, asym_, source_, pmin_, u_old_, v_old_;
  std::vector<double> body_x_, body_y_;  ///< f_body at r^k (momentum-balance loads)
  std::vector<std::uint8_t> surface_;
  std::vector<std::uint16_t> fluid_count_;  ///< fluid neighbours within re of the number density (isolation test)
  GradientOutput grad_;

  // Tank motion (from the coupler; none for a fixed tank).
  bool moving_ = false;
  framework::TankKinematics kin_;
  std::uint32_t frame_terms_ = 0;

  // Bookkeeping (all saved).
  std::int64_t steps_ = 0, since_refresh_ = 0;
  double time_ = 0.0;
  double max_accel_ = 0.0, max_speed_ = 0.0;
  double last_dt_ = 0.0;
  int last_iterations_ = 0;
  double last_residual_ = 0.0;
  std::int64_t iteration_sum_ = 0, solves_ = 0, retries_ = 0;
  double max_residual_ = 0.0;
  std::int64_t collisions_ = 0, last_collisions_ = 0, floating_ = 0, wall_crossings_ = 0, amg_fallbacks_ = 0;
  std::int64_t capped_ = 0;  ///< pressure impulses of isolated particles capped (section 5 of docs/mps-method.md)
  std::int64_t split_steps_ = 0;  ///< steps redone as two halves by the a posteriori Courant check
  static constexpr std::int64_t kSplitsLogged = 20;  ///< the first splits each get a warning
  struct SplitLoad {  ///< the load of a step's pieces, each times its dt
    int pieces = 0;
    std::array<double, 2> tank{0.0, 0.0}, force{0.0, 0.0};
    double moment = 0.0;
  } split_load_;
  framework::FluidLoad load_;
  std::array<double, 2> load_tank_{0.0, 0.0};
  std::vector<double> sensor_peak_, sensor_peak_time_;
  StepTiming timing_;

  framework::Series* sensors_csv_ = nullptr;
  framework::Series* loads_csv_ = nullptr;
  framework::Series* gauges_csv_ = nullptr;
  framework::Series* front_csv_ = nullptr;
};

}  // namespace slosh::mps
