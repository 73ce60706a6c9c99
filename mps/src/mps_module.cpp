#include "slosh/mps/mps_module.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "slosh/framework/error.hpp"
#include "slosh/framework/registry.hpp"
#include "slosh/mps/frame_force.hpp"

namespace slosh::mps {

using framework::ConfigError;
using framework::Json;
using framework::NumericalError;
using framework::State;

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// A PPE solve that did not converge: caught by step() for a retry with a smaller step.
struct PpeFailure {
  PpeResult result;
};

/// A step whose pressure correction would move a fluid particle farther than
/// time_step.max_displacement l0 (docs/mps-method.md, section 7): advance() has put the
/// particles back where the step started, and step() redoes it as two halves.
struct Leap {
  std::size_t particle;  ///< index in the particle set
  double distance;       ///< in l0
};

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

/// "relative residual R after I iterations (tolerance T, U unknowns)": what every report of a
/// failed solve says.
std::string describe(const PpeResult& r, double tolerance) {
  return "relative residual " + fmt(r.relative_residual) + " after " + std::to_string(r.iterations) +
         " iterations (tolerance " + fmt(tolerance) + ", " + std::to_string(r.unknowns) + " unknowns)";
}
}  // namespace

MpsModule::MpsModule(const framework::ModuleSetup& setup)
    : Module(setup),
      opt_(read_options(setup.config)),
      block_(setup.config),
      lap_(LaplacianModel::standard, LatticeConstants{1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0}, 1.0) {
  const std::string path = "modules[" + name() + "]";
  const auto file = block_.at("scene").at("file").get<std::string>();
  scene_ = build_scene(block_, opt_.l0, opt_.density, opt_.gravity, path,
                       file.empty() ? std::string() : context().input_path(file));
  ps_ = std::move(scene_.particles);  // the scene keeps only its geometry and block fields
  scene_.particles = ParticleSet{};
  const double l0 = opt_.l0;
  c_n_ = lattice_constants(opt_.re_number_density * l0, l0);
  c_g_ = lattice_constants(opt_.re_gradient * l0, l0);
  c_l_ = lattice_constants(opt_.re_laplacian * l0, l0);
  const double lap_scale =
      opt_.normalise_laplacian && opt_.laplacian == LaplacianModel::hl ? c_l_.hl_laplacian_factor : 1.0;
  lap_ = LaplacianCoefficient(opt_.laplacian, c_l_, lap_scale);
  source_scale_ = opt_.normalise_source && opt_.source != SourceModel::standard ? c_n_.source_factor : 1.0;
  // The list serves every radius; the skin keeps it valid at r^{k+1}, where the end-of-step
  // fields are evaluated with the list built at r*.
  cutoff_ = std::max({c_n_.re, c_g_.re, c_l_.re}) + 0.2 * l0;
  for (std::size_t i = 0; i < opt_.sensors.size(); ++i) {
    const auto& s = opt_.sensors[i];
    const auto& b = scene_.has_tank ? scene_.interior : scene_.bounds;
    if (s.x < b.x0 - s.radius || s.x > b.x1 + s.radius || s.y < b.y0 - s.radius || s.y > b.y1 + s.radius)
      throw ConfigError(path + ".sensors[" + std::to_string(i) + "].position",
                        "a point inside the tank or on its walls ([" + fmt(b.x0) + ", " + fmt(b.x1) + "] x [" +
                            fmt(b.y0) + ", " + fmt(b.y1) + "] m)",
                        "[" + fmt(s.x) + ", " + fmt(s.y) + "]");
  }
  sensor_peak_.assign(opt_.sensors.size(), -std::numeric_limits<double>::infinity());
  sensor_peak_time_.assign(opt_.sensors.size(), 0.0);
  max_accel_ = opt_.gravity;
}

void MpsModule::initialize(double t0) {
  time_ = t0;
  // The first step's Courant limit must see the initial velocities (an initial_velocity, a
  // standing wave), not only those of steps taken. The step's own formula, so that a restart,
  // which restored the same value, keeps it bitwise.
  double v2 = 0.0;
  for (std::size_t i = 0; i < ps_.fluid; ++i) v2 = std::max(v2, ps_.u[i] * ps_.u[i] + ps_.v[i] * ps_.v[i]);
  max_speed_ = std::max(max_speed_, std::sqrt(v2));
  {
    const auto& r = scene_.has_tank ? scene_.interior : scene_.bounds;
    const double h = std::max(r.y1 - r.y0, opt_.l0);
    speed_limit_ = opt_.max_speed > 0.0 ? opt_.max_speed : 10.0 * std::sqrt(2.0 * std::max(opt_.gravity, 1.0) * h);
    // the initial velocities are the user's: the limit is never below them
    speed_limit_ = std::max(speed_limit_, 2.0 * std::sqrt(v2));
  }
  auto& log = *context().log;
  for (const auto& w : scene_.warnings) log.warning(name() + ": " + w);
  log.info(name() + ": " + std::to_string(ps_.fluid) + " fluid, " + std::to_string(ps_.wall) + " wall, " +
           std::to_string(ps_.dummy) + " dummy particles; l0 = " + fmt(opt_.l0) + " m; preset " + opt_.preset +
           " (gradient " + to_string(opt_.gradient) + ", Laplacian " + to_string(opt_.laplacian) + ", source " +
           to_string(opt_.source) + ")");
  log.info(name() + ": lattice constants: n0 = " + fmt(c_n_.n0) + " (re " + fmt(opt_.re_number_density) +
           " l0), n0 = " + fmt(c_l_.n0) + ", lambda = " + fmt(c_l_.lambda / (opt_.l0 * opt_.l0)) +
           " l0^2 (re " + fmt(opt_.re_laplacian) + " l0); HL Laplacian factor " + fmt(c_l_.hl_laplacian_factor) +
           (opt_.normalise_laplacian ? " (normalised)" : " (not normalised)") + "; HS source factor " +
           fmt(c_n_.source_factor) + (opt_.normalise_source ? " (normalised)" : " (not normalised)"));
  for (const auto& s : opt_.sensors)
    log.detail(name() + ": sensor " + s.name + " at (" + fmt(s.x) + ", " + fmt(s.y) + ") m: " +
               (s.average == SensorAverage::mean ? "mean" : "maximum") + " of the pressures of " +
               (s.include_wall ? "fluid and wall" : "fluid") + " particles within " + fmt(s.radius) +
               " m, unfiltered, sampled every step");

  search_.build(ps_, ps_.solved(), cutoff_, nl_);
  refresh_end_of_step_fields();
  init_surface_and_reference();
  if (block_.at("scene").at("relaxation").at("duration").get<double>() > 0.0) {
    relax();
    init_surface_and_reference();
  }
  compute_loads(0.0);

  auto& series = *context().series;
  if (!opt_.sensors.empty()) {
    std::vector<framework::Column> c{{"time", "s"}};
    for (const auto& s : opt_.sensors) c.push_back({s.name, "Pa"});
    sensors_csv_ = &series.open("sensors.csv", c);
  }
  if (ps_.wall > 0)
    loads_csv_ = &series.open("loads.csv", {{"time", "s"},
                                            {"force_x_tank", "N"},
                                            {"force_y_tank", "N"},
                                            {"force_x", "N"},
                                            {"force_y", "N"},
                                            {"moment", "N m"}});
  if (!opt_.gauges.empty()) {
    std::vector<framework::Column> c{{"time", "s"}};
    for (const auto& g : opt_.gauges) c.push_back({g.name, "m"});
    gauges_csv_ = &series.open("gauges.csv", c);
  }
  if (opt_.front) front_csv_ = &series.open("front.csv", {{"time", "s"}, {"front_x", "m"}});
}

void MpsModule::init_surface_and_reference() {
  number_density(ps_, nl_, ps_.solved(), c_n_.re, c_n_.n0, opt_.l0, n_star_, nullptr, &asym_);
  surface_.assign(ps_.solved(), 0);
  nref_.assign(ps_.solved(), c_n_.n0);
  for (std::size_t i = 0; i < ps_.solved(); ++i) {
    const bool cand = ps_.n[i] < opt_.surface_beta * c_n_.n0;
    surface_[i] = cand && (opt_.surface_auxiliary == SurfaceAuxiliary::none ||
                           asym_[i] >= opt_.asymmetry_threshold * c_n_.surface_asymmetry ||
                           ps_.n[i] < opt_.splash_beta * c_n_.n0);
    if (opt_.ecs_reference == EcsReference::per_particle && cand)
      nref_[i] = std::max(opt_.ecs_reference_floor * c_n_.n0, ps_.n[i]);
  }
  for (std::size_t i = ps_.fluid; i < ps_.solved(); ++i)
    if (surface_[i]) ps_.p[i] = 0.0;
}

void MpsModule::relax() {
  // A square lattice is shear-unstable under repulsive pair forces: flow turns it into a
  // disordered arrangement whose number density differs from the lattice's n0 at equal volume,
  // and the released energy pollutes gentle flows (docs/mps-method.md). Settling from a jittered
  // start with damped velocities gives the arrangement the fluid would reach anyway, before t0.
  const auto& r = block_.at("scene").at("relaxation");
  const double duration = r.at("duration").get<double>();
  const double jitter = r.at("jitter").get<double>() * opt_.l0;
  const double tau = r.at("damping_time").get<double>();
  std::mt19937_64 gen(static_cast<std::uint64_t>(r.at("seed").get<long long>()));
  std::uniform_real_distribution<double> shift(-1.0, 1.0);
  const double margin = 0.25 * opt_.l0;
  for (std::size_t i = 0; i < ps_.fluid; ++i) {
    double x = ps_.x[i] + jitter * shift(gen), y = ps_.y[i] + jitter * shift(gen);
    if (scene_.has_tank) {
      const auto& b = scene_.interior;
      x = std::clamp(x, b.x0 + margin, b.x1 - margin);
      y = std::clamp(y, b.y0 + margin, b.y1 - margin);
    }
    ps_.x[i] = x;
    ps_.y[i] = y;
    ps_.u[i] = ps_.v[i] = 0.0;
  }
  search_.build(ps_, ps_.solved(), cutoff_, nl_);
  refresh_end_of_step_fields();
  init_surface_and_reference();
  double t = 0.0;
  std::int64_t n = 0;
  while (t < duration * (1.0 - 1e-12)) {
    const double dt = std::min(max_time_step().dt, duration - t);
    try {
      advance(dt, false);  // the settling: no a posteriori check (its steps are not the run's)
    } catch (const PpeFailure& f) {
      throw NumericalError(name() + ": the pressure solve did not converge while settling the initial arrangement "
                           "(scene.relaxation), settling step " + std::to_string(n + 1) + " at " + fmt(t + dt) +
                           " s of " + fmt(duration) + " s: " + describe(f.result, opt_.ppe_tolerance));
    }
    const double f = std::exp(-dt / tau);
    for (std::size_t i = 0; i < ps_.fluid; ++i) {
      ps_.u[i] *= f;
      ps_.v[i] *= f;
    }
    t += dt;
    ++n;
    check_particles(t);
  }
  double ke = 0.0;
  for (std::size_t i = 0; i < ps_.fluid; ++i) {
    ke += ps_.u[i] * ps_.u[i] + ps_.v[i] * ps_.v[i];
    scene_.initial_velocity(i, ps_.x[i], ps_.y[i], ps_.u[i], ps_.v[i]);
  }
  ke *= 0.5 * opt_.density * opt_.l0 * opt_.l0 * opt_.breadth;
  refresh_end_of_step_fields();
  context().log->info(name() + ": settled the initial arrangement for " + fmt(duration) + " s (" + std::to_string(n) +
                      " steps, jitter " + fmt(jitter / opt_.l0) + " l0): kinetic energy left " + fmt(ke) +
                      " J, volume drift " + fmt(volume_drift()));
  // The run starts here: no statistics of the settling carry over.
  steps_ = since_refresh_ = 0;
  iteration_sum_ = solves_ = retries_ = collisions_ = last_collisions_ = floating_ = capped_ = split_steps_ = 0;
  max_residual_ = 0.0;
  timing_ = StepTiming{};
  max_accel_ = opt_.gravity;
  max_speed_ = 0.0;
  nu_peak_ = nu_largest_;
  for (std::size_t i = 0; i < ps_.fluid; ++i)
    max_speed_ = std::max(max_speed_, std::hypot(ps_.u[i], ps_.v[i]));
}

void MpsModule::refresh_end_of_step_fields() {
  nu_largest_ = opt_.viscosity;
  if (opt_.viscosity_enabled && opt_.smagorinsky > 0.0) {
    // SPS (Gotoh, Shibahara & Sakai 2001): the velocity gradient first, then div(nu grad u).
    number_density(ps_, nl_, ps_.solved(), c_n_.re, c_n_.n0, opt_.l0, ps_.n, &rate_, nullptr);
    const double cs_l0 = opt_.smagorinsky * opt_.l0;
    nu_largest_ = eddy_viscosity(ps_, nl_, c_l_, opt_.viscosity, cs_l0 * cs_l0, nu_sps_);
    nu_peak_ = std::max(nu_peak_, nu_largest_);
    variable_viscous_acceleration(ps_, nl_, c_l_, nu_sps_, visc_x_, visc_y_);
  } else if (opt_.viscosity_enabled) {
    density_rate_and_viscosity(ps_, nl_, ps_.solved(), c_n_.re, c_l_, opt_.viscosity, ps_.n, rate_, visc_x_, visc_y_);
  } else {
    number_density(ps_, nl_, ps_.solved(), c_n_.re, c_n_.n0, opt_.l0, ps_.n, &rate_, nullptr);
    visc_x_.assign(ps_.fluid, 0.0);
    visc_y_.assign(ps_.fluid, 0.0);
  }
}

framework::TimeStepLimit MpsModule::max_time_step() const {
  framework::TimeStepLimit l{opt_.dt_max, "max"};
  {
    const double c = opt_.courant * opt_.l0 / std::max(max_speed_, opt_.min_speed);
    if (c < l.dt) l = {c, "courant"};
  }
  if (opt_.viscosity_enabled && nu_largest_ > 0.0) {
    const double v = opt_.viscous_number * opt_.l0 * opt_.l0 / nu_largest_;
    if (v < l.dt) l = {v, "viscous"};
  }
  if (max_accel_ > 0.0) {
    const double a = std::sqrt(opt_.acceleration_number * opt_.l0 / max_accel_);
    if (a < l.dt) l = {a, "acceleration"};
  }
  return l;
}

void MpsModule::step(double t, double dt) {
  const auto t0 = Clock::now();
  split_load_ = {};
  if (opt_.on_failure == OnFailure::stop) {
    try {
      advance_split(t, dt, 0);
    } catch (const PpeFailure& f) {
      throw NumericalError(name() + ": the pressure solve did not converge at step " + std::to_string(steps_ + 1) +
                           ", t = " + fmt(t + dt) + " s: " + describe(f.result, opt_.ppe_tolerance) +
                           "; set ppe.on_failure to \"retry\" to retry with smaller steps");
    }
  } else {
    // Retry: restore the start of the step and take 2^k equal sub-steps.
    State start;
    save_state(start);
    const std::int64_t step_number = steps_ + 1;
    for (int level = 0;; ++level) {
      const int pieces = 1 << level;
      try {
        split_load_ = {};
        for (int k = 0; k < pieces; ++k) {
          advance_split(t + k * (dt / pieces), dt / pieces, 0);
          if (k + 1 < pieces) check_motion(t + (k + 1) * (dt / pieces));  // before the next piece
        }
        if (level > 0) {
          ++retries_;
          context().log->warning(name() + ": step " + std::to_string(steps_) + " at t = " + fmt(t + dt) +
                                 " s needed " + std::to_string(pieces) + " sub-steps for the pressure solve to converge");
        }
        break;
      } catch (const PpeFailure& f) {
        if (level >= opt_.max_retries)
          throw NumericalError(name() + ": the pressure solve did not converge at step " + std::to_string(step_number) +
                               ", t = " + fmt(t + dt) + " s, even with the step divided by " + std::to_string(pieces) +
                               ": " + describe(f.result, opt_.ppe_tolerance));
        const auto keep_retries = retries_;
        restore_state(start);
        retries_ = keep_retries;
      }
    }
  }
  if (split_load_.pieces > 1) {
    // The step's load is the time average of its pieces' (for the momentum balance, the
    // momentum change over the whole step): the last piece's alone would be a fraction of an
    // impact's impulse.
    load_tank_ = {split_load_.tank[0] / dt, split_load_.tank[1] / dt};
    load_.force = {split_load_.force[0] / dt, split_load_.force[1] / dt};
    load_.moment = split_load_.moment / dt;
  }
  time_ = t + dt;
  check_particles(time_);
  timing_.total += since(t0);
}

void MpsModule::advance_split(double t, double dt, int level) {
  try {
    advance(dt, level < opt_.max_halvings);
  } catch (const Leap& leap) {
    ++split_steps_;
    if (split_steps_ <= kSplitsLogged) {
      const std::size_t i = leap.particle;
      context().log->warning(
          name() + ": step " + std::to_string(steps_ + 1) + " (dt = " + fmt(dt) + " s) would have moved fluid particle " +
          std::to_string(ps_.id[i]) + " at (" + fmt(ps_.x[i]) + ", " + fmt(ps_.y[i]) + ") m by " + fmt(leap.distance) +
          " l0, more than time_step.max_displacement = " + fmt(opt_.max_displacement) + ": redone as two halves" +
          (split_steps_ == kSplitsLogged ? " (further splits are counted in summary.json, mps.split_steps)" : ""));
    }
    advance_split(t, 0.5 * dt, level + 1);
    advance_split(t + 0.5 * dt, 0.5 * dt, level + 1);
    return;
  }
  ++split_load_.pieces;
  if (level > 0) check_motion(t + dt);
  split_load_.tank[0] += dt * load_tank_[0];
  split_load_.tank[1] += dt * load_tank_[1];
  split_load_.force[0] += dt * load_.force[0];
  split_load_.force[1] += dt * load_.force[1];
  split_load_.moment += dt * load_.moment;
}

void MpsModule::advance(double dt, bool may_split) {
  const double l0 = opt_.l0;
  // The side walls' added inertia (fluid.side_wall_inertia): kappa du/dt = -grad p / rho + f +
  // nu lap u - c u. The PPE and the correction see the inertial density kappa rho, so p stays
  // the true pressure; the explicit forces are divided by kappa. The load by momentum balance,
  // m (du/dt - f) with the true mass, then includes the side walls' share, as it should.
  const double kappa = 1.0 + opt_.side_wall_inertia;
  const double rho = opt_.density * kappa;
  const std::size_t nf = ps_.fluid, ns = ps_.solved();
  const FrameForce ff = moving_ ? FrameForce(opt_.gravity, kin_) : FrameForce(opt_.gravity);
  frame_terms_ = ff.terms();

  // 1. Explicit part at r^k.
  u_old_.assign(ps_.u.begin(), ps_.u.begin() + static_cast<long>(nf));
  v_old_.assign(ps_.v.begin(), ps_.v.begin() + static_cast<long>(nf));
  body_x_.resize(nf);
  body_y_.resize(nf);
  // Side-wall drag (fluid.side_wall_drag), implicit in u so that it cannot reverse the velocity;
  // a wall force, so not in body_x_ (it is part of the load on the tank).
  const double keep = 1.0 / (1.0 + dt * opt_.side_wall_drag / kappa);
  const double dt_k = dt / kappa;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    double fx, fy;
    ff.at(ps_.x[i], ps_.y[i], ps_.u[i], ps_.v[i], fx, fy);
    body_x_[i] = fx;
    body_y_[i] = fy;
    ps_.u[i] = (ps_.u[i] + dt_k * (visc_x_[i] + fx)) * keep;
    ps_.v[i] = (ps_.v[i] + dt_k * (visc_y_[i] + fy)) * keep;
    ps_.x[i] += dt * ps_.u[i];
    ps_.y[i] += dt * ps_.v[i];
  }

  // 2. Neighbours, collisions, number density, rate and free surface at r*.
  auto tn = Clock::now();
  search_.build(ps_, ns, cutoff_, nl_);
  timing_.neighbours += since(tn);
  last_collisions_ = 0;
  // The collision step's velocity changes go into the gradient's arrays, free until step 4.
  if (opt_.guard == CloseGuard::collision)
    last_collisions_ = static_cast<std::int64_t>(
        collide(ps_, nl_, opt_.collision_distance * l0, opt_.restitution, dt, grad_.gx, grad_.gy));
  else if (opt_.guard == CloseGuard::dynamic_stabilisation)
    last_collisions_ = static_cast<std::int64_t>(
        dynamic_stabilisation(ps_, nl_, opt_.collision_distance * l0, dt, grad_.gx, grad_.gy));
  collisions_ += last_collisions_;
  const bool aux = opt_.surface_auxiliary == SurfaceAuxiliary::asymmetry;
  const int min_fluid = opt_.min_fluid_neighbours;
  // the rate at r* goes into source_, which step 3 turns into the source in place
  number_density(ps_, nl_, ns, c_n_.re, c_n_.n0, l0, n_star_, &source_, aux ? &asym_ : nullptr,
                 min_fluid > 0 ? &fluid_count_ : nullptr, std::max({c_n_.re, c_g_.re, c_l_.re}));
  surface_.resize(ns);
  const double n0 = c_n_.n0;
  const double beta = opt_.surface_beta * n0, splash = opt_.splash_beta * n0;
  const double asym_min = opt_.asymmetry_threshold * c_n_.surface_asymmetry;
  // Isolation (docs/mps-method.md, section 5): a wall particle with fewer than min_fluid fluid
  // particles within the largest operator radius (a dry wall under a droplet) is Dirichlet
  // p = 0 whatever its number density; a droplet pressed against it would otherwise raise its
  // n* above beta n0 and get the pressure that kicks the droplet off. Isolated fluid particles
  // keep their own pressure (it is what keeps them off the wall), capped in step 4.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < ns; ++i)
    surface_[i] = (n_star_[i] < beta && (!aux || asym_[i] >= asym_min || n_star_[i] < splash)) ||
                  (min_fluid > 0 && i >= nf && fluid_count_[i] < min_fluid);

  // 3. PPE source (formulation.md, section 5) and solve.
  source_.resize(ns);
  const double k_hs = -rho / (n0 * dt) / source_scale_;
  const double k_std = -rho / (dt * dt);
  const bool ecs = opt_.source == SourceModel::hs_ecs;
  const double gamma = opt_.accumulated_error_gain, elimit = opt_.ecs_error_limit;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < ns; ++i) {
    double s = 0.0;
    if (opt_.source == SourceModel::standard) {
      s = k_std * (n_star_[i] - n0) / n0;  // standard source: Koshizuka & Oka 1996 (formulation.md, section 5)
    } else {
      s = k_hs * source_[i];  // the rate at r*; HS: Khayyer & Gotoh 2009 (formulation.md, section 5)
    }
    if (ecs || gamma > 0.0) {
      // accumulated compression at step k, optionally bounded (ecs_error_limit; none by default:
      // with the reference refreshed every step no stale reference reads as a compression)
      const double e = std::clamp((ps_.n[i] - nref_[i]) / nref_[i], -elimit, elimit);
      if (ecs) {
        const double sk = dt / n0 * rate_[i] / source_scale_;  // instantaneous rate at step k
        s += k_std * (std::abs(e) * sk + std::abs(sk) * e);   // seed, eq. 2
      }
      if (gamma > 0.0) s += gamma * k_std * e;
    }
    source_[i] = s;
  }
  const PpeResult pr = solver_.solve(ps_, nl_, surface_, source_, lap_, opt_);
  timing_.assembly += pr.assembly_seconds;
  timing_.solve += pr.solve_seconds;
  last_iterations_ = pr.iterations;
  last_residual_ = pr.relative_residual;
  floating_ += static_cast<std::int64_t>(pr.floating_clusters);
  if (pr.amg_fallback) ++amg_fallbacks_;
  if (!pr.converged) throw PpeFailure{pr};
  iteration_sum_ += pr.iterations;
  ++solves_;
  max_residual_ = std::max(max_residual_, pr.relative_residual);
  if (opt_.clamp_negative_pressure) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < ns; ++i) ps_.p[i] = std::max(0.0, ps_.p[i]);
  }

  // 4. Pressure gradient and correction.
  if (uses_minima(opt_.gradient)) neighbourhood_minimum(ps_, nl_, c_g_.re * c_g_.re, ps_.p, pmin_);
  else pmin_.clear();
  pressure_gradient(ps_, nl_, opt_.gradient, c_g_, ps_.p, pmin_, opt_.reference_x, opt_.reference_y, grad_,
                    !opt_.load_momentum_balance, opt_.gradient_correction);
  const double cap = 1.0 + opt_.restitution;
  std::int64_t capped = 0;
  // The correction du, dv overwrites the gradient it is computed from (grad_.gx, gy: du, dv).
  std::vector<double>& cdu = grad_.gx;
  std::vector<double>& cdv = grad_.gy;
  double reach = 0.0;  // the largest |u* + du|^2 of the step
#pragma omp parallel for schedule(static) reduction(max : reach) reduction(+ : capped)
  for (std::size_t i = 0; i < nf; ++i) {
    double du = -dt / rho * grad_.gx[i], dv = -dt / rho * grad_.gy[i];
    if (min_fluid > 0 && fluid_count_[i] < min_fluid) {
      // An isolated particle's pressure is a wall contact: its impulse may stop and reflect the
      // particle as the collision step would (|du| <= (1 + e) |u*|), never throw it harder than
      // it came, which the PPE of a lone particle does (each bounce faster: the kicks).
      const double d2 = du * du + dv * dv, u2 = ps_.u[i] * ps_.u[i] + ps_.v[i] * ps_.v[i];
      if (d2 > cap * cap * u2) {
        const double f = d2 > 0.0 ? cap * std::sqrt(u2 / d2) : 0.0;
        du *= f;
        dv *= f;
        ++capped;
      }
    }
    cdu[i] = du;
    cdv[i] = dv;
    const double un = ps_.u[i] + du, vn = ps_.v[i] + dv;
    reach = std::max(reach, un * un + vn * vn);
  }
  // A posteriori Courant check (docs/mps-method.md, section 7): dt was chosen from the speeds at
  // the start of the step; if the correction makes a particle cover more than
  // max_displacement l0 in it, that particle can land on a neighbour from outside the
  // collision distance, the pressure kick. Undo the step (x^k = x - dt u, exact to round-off;
  // u^k was kept) and let step() redo it as two halves.
  const double reach_limit = opt_.max_displacement * l0 / dt;
  if (may_split && opt_.max_displacement > 0.0 && reach > reach_limit * reach_limit) {
    std::size_t far = 0;
    for (std::size_t i = 0; i < nf; ++i) {
      const double un = ps_.u[i] + cdu[i], vn = ps_.v[i] + cdv[i];
      if (un * un + vn * vn == reach) {
        far = i;
        break;
      }
    }
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < nf; ++i) {
      ps_.x[i] -= dt * ps_.u[i];
      ps_.y[i] -= dt * ps_.v[i];
      ps_.u[i] = u_old_[i];
      ps_.v[i] = v_old_[i];
    }
    throw Leap{far, dt * std::sqrt(reach) / l0};
  }
  double amax = 0.0;
#pragma omp parallel for schedule(static) reduction(max : amax)
  for (std::size_t i = 0; i < nf; ++i) {
    const double du = cdu[i], dv = cdv[i];
    ps_.u[i] += du;
    ps_.v[i] += dv;
    ps_.x[i] += dt * du;
    ps_.y[i] += dt * dv;
    const double ax = (ps_.u[i] - u_old_[i]) / dt, ay = (ps_.v[i] - v_old_[i]) / dt;
    amax = std::max(amax, ax * ax + ay * ay);
  }
  max_accel_ = std::sqrt(amax);
  max_speed_ = std::sqrt(reach);  // |u^{k+1}|^2 = |u* + du|^2, already reduced for the check
  capped_ += capped;
  compute_loads(dt);

  // 5. Fields at r^{k+1} for the next step, and the reference density refresh.
  refresh_end_of_step_fields();
  ++steps_;
  last_dt_ = dt;
  if (opt_.ecs_reference == EcsReference::per_particle && ++since_refresh_ >= opt_.ecs_refresh_interval) {
    since_refresh_ = 0;
    const double floor = opt_.ecs_reference_floor * n0;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < ns; ++i)
      nref_[i] = ps_.n[i] < beta ? std::max(floor, ps_.n[i]) : n0;
  }
}

void MpsModule::compute_loads(double dt) {
  // The load on the tank (formulation.md, section 7), m = rho l0^2 b per particle:
  //  - wall_pairs: minus the wall particles' pair forces on the fluid, m/rho * (wall part of grad p);
  //  - momentum_balance: minus the force of the walls on the fluid, which is the fluid's rate of
  //    change of momentum less its body forces, sum m ((u^{k+1} - u^k)/dt - f_body). Both agree
  //    for an antisymmetric gradient; only the second is complete for the other forms.
  const double m = opt_.density * opt_.l0 * opt_.l0 * opt_.breadth;
  const double ox = opt_.reference_x, oy = opt_.reference_y;
  double fx = 0.0, fy = 0.0, mz = 0.0;
  if (opt_.load_momentum_balance) {
    const bool started = dt > 0.0 && body_x_.size() == ps_.fluid;
    for (std::size_t i = 0; i < ps_.fluid; ++i) {
      double ax, ay;
      if (started) {
        ax = (ps_.u[i] - u_old_[i]) / dt - body_x_[i];
        ay = (ps_.v[i] - v_old_[i]) / dt - body_y_[i];
      } else {  // at rest at the start: the walls carry the body force
        double bx, by;
        const FrameForce ff = moving_ ? FrameForce(opt_.gravity, kin_) : FrameForce(opt_.gravity);
        ff.at(ps_.x[i], ps_.y[i], ps_.u[i], ps_.v[i], bx, by);
        ax = -bx;
        ay = -by;
      }
      fx -= m * ax;  // tank load = minus the walls' force on the fluid
      fy -= m * ay;
      mz -= m * ((ps_.x[i] - ox) * ay - (ps_.y[i] - oy) * ax);
    }
  } else {
    if (grad_.wx.size() != ps_.fluid) {
      if (uses_minima(opt_.gradient)) neighbourhood_minimum(ps_, nl_, c_g_.re * c_g_.re, ps_.p, pmin_);
      pressure_gradient(ps_, nl_, opt_.gradient, c_g_, ps_.p, pmin_, ox, oy, grad_, true, opt_.gradient_correction);
    }
    const double k = m / opt_.density;
    for (std::size_t i = 0; i < ps_.fluid; ++i) {
      fx += k * grad_.wx[i];
      fy += k * grad_.wy[i];
      mz += k * grad_.wm[i];
    }
  }
  load_tank_ = {fx, fy};
  const double c = moving_ && kin_.rotates ? std::cos(kin_.angle) : 1.0;
  const double s = moving_ && kin_.rotates ? std::sin(kin_.angle) : 0.0;
  load_.force = {c * fx - s * fy, s * fx + c * fy};
  load_.moment = mz;
}

void MpsModule::check_motion(double t) const {
  for (std::size_t i = 0; i < ps_.fluid; ++i) {
    const double x = ps_.x[i], y = ps_.y[i];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(ps_.u[i]) || !std::isfinite(ps_.v[i]) ||
        !std::isfinite(ps_.p[i]))
      throw NumericalError(name() + ": fluid particle " + std::to_string(ps_.id[i]) +
                           " has a non-finite position, velocity or pressure at step " + std::to_string(steps_) +
                           ", t = " + fmt(t) + " s");
  }
  // A particle much faster than the fastest free fall the tank allows has been kicked by the
  // solver (a pressure spike near a wall or the surface); continuing would hide it.
  {
    const double limit2 = speed_limit_ * speed_limit_;
    for (std::size_t i = 0; i < ps_.fluid; ++i) {
      const double s2 = ps_.u[i] * ps_.u[i] + ps_.v[i] * ps_.v[i];
      if (s2 > limit2)
        throw NumericalError(name() + ": fluid particle " + std::to_string(ps_.id[i]) + " at (" + fmt(ps_.x[i]) +
                             ", " + fmt(ps_.y[i]) + ") m moves at " + fmt(std::sqrt(s2)) +
                             " m/s, faster than checks.max_speed = " + fmt(speed_limit_) + " m/s, at step " +
                             std::to_string(steps_) + ", t = " + fmt(t) +
                             " s (a pressure spike kicked it; a smaller time_step.courant or a finer "
                             "ppe.tolerance may avoid it)");
    }
  }
}

void MpsModule::check_particles(double t) const {
  check_motion(t);
  const double l0 = opt_.l0;
  std::int64_t crossed = 0;
  std::string first;
  for (std::size_t i = 0; i < ps_.fluid; ++i) {
    const double x = ps_.x[i], y = ps_.y[i];
    bool out = false;
    if (scene_.has_tank) {
      const auto& r = scene_.interior;
      out = x < r.x0 - 0.5 * l0 || x > r.x1 + 0.5 * l0 || y < r.y0 - 0.5 * l0 || y > r.y1 + 0.5 * l0;
    } else {
      const auto& r = scene_.bounds;
      out = x < r.x0 || x > r.x1 || y < r.y0 || y > r.y1;
    }
    for (const auto& r : scene_.obstacles) out = out || r.contains(x, y, 0.5 * l0);
    if (out) {
      if (crossed == 0)
        first = "fluid particle " + std::to_string(ps_.id[i]) + " at (" + fmt(x) + ", " + fmt(y) + ") m";
      ++crossed;
    }
  }
  if (crossed > 0) {
    const std::string msg = name() + ": " + first + " crossed a wall at step " + std::to_string(steps_) +
                            ", t = " + fmt(t) + " s (" + std::to_string(crossed) + " particle(s) behind walls)";
    if (opt_.stop_on_wall_crossing) throw NumericalError(msg);
    auto& self = const_cast<MpsModule&>(*this);
    if (self.wall_crossings_ == 0) context().log->warning(msg);
    self.wall_crossings_ += crossed;
  }
}

std::vector<std::string> MpsModule::provides() const { return {std::string(framework::FluidLoad::name)}; }
std::vector<std::string> MpsModule::accepts() const { return {std::string(framework::TankKinematics::name)}; }

std::vector<double> MpsModule::get(const std::string& q) const {
  if (q == framework::FluidLoad::name) return load_.pack();
  return Module::get(q);
}

void MpsModule::set(const std::string& q, std::span<const double> v) {
  if (q != framework::TankKinematics::name) return Module::set(q, v);
  kin_ = framework::TankKinematics::unpack(v);
  if (!moving_) {
    const double tol = 1e-9 * std::max(1.0, std::abs(opt_.reference_x) + std::abs(opt_.reference_y));
    if (std::abs(kin_.reference_point[0] - opt_.reference_x) > tol ||
        std::abs(kin_.reference_point[1] - opt_.reference_y) > tol)
      throw ConfigError("modules[" + name() + "].reference_point",
                        "the reference point of the tank motion, [" + fmt(kin_.reference_point[0]) + ", " +
                            fmt(kin_.reference_point[1]) + "] m",
                        "[" + fmt(opt_.reference_x) + ", " + fmt(opt_.reference_y) + "]");
  }
  moving_ = kin_.translates || kin_.rotates;
}

std::vector<double> MpsModule::sensor_values() const {
  std::vector<double> out(opt_.sensors.size(), 0.0);
  const std::size_t ns = ps_.solved();
  for (std::size_t k = 0; k < opt_.sensors.size(); ++k) {
    const auto& s = opt_.sensors[k];
    const double r2 = s.radius * s.radius;
    const std::size_t end = s.include_wall ? ns : ps_.fluid;
    double sum = 0.0, mx = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < end; ++i) {
      const double dx = ps_.x[i] - s.x, dy = ps_.y[i] - s.y;
      if (dx * dx + dy * dy >= r2) continue;
      sum += ps_.p[i];
      mx = count == 0 ? ps_.p[i] : std::max(mx, ps_.p[i]);
      ++count;
    }
    out[k] = count == 0 ? 0.0 : (s.average == SensorAverage::mean ? sum / static_cast<double>(count) : mx);
  }
  return out;
}

void MpsModule::record(double t) {
  if (!opt_.sensors.empty()) {
    const auto v = sensor_values();
    for (std::size_t k = 0; k < v.size(); ++k)
      if (v[k] > sensor_peak_[k]) {
        sensor_peak_[k] = v[k];
        sensor_peak_time_[k] = t;
      }
    if (sensors_csv_) {
      std::vector<double> row{t};
      row.insert(row.end(), v.begin(), v.end());
      sensors_csv_->row(row);
    }
  }
  if (loads_csv_) {
    const double row[6] = {t, load_tank_[0], load_tank_[1], load_.force[0], load_.force[1], load_.moment};
    loads_csv_->row(row);
  }
  if (gauges_csv_) {
    std::vector<double> row{t};
    for (const auto& g : opt_.gauges) {
      // A scene from a file may lie below y = 0: no sentinel elevation, dry is "no particle".
      double top = -std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < ps_.fluid; ++i)
        if (std::abs(ps_.x[i] - g.x) < g.half_width) top = std::max(top, ps_.y[i]);
      row.push_back(std::isfinite(top) ? top + 0.5 * opt_.l0 : 0.0);
    }
    gauges_csv_->row(row);
  }
  if (front_csv_) {
    double front = -1e300;
    for (std::size_t i = 0; i < ps_.fluid; ++i) front = std::max(front, ps_.x[i]);
    const double row[2] = {t, front + 0.5 * opt_.l0};
    front_csv_->row(row);
  }
}

void MpsModule::write_snapshot(framework::SnapshotWriter& w, double, std::int64_t) const {
  // Array by array through one buffer, in the order a Snapshot would hold them: the file is the
  // same, and the step's peak memory is not raised by eight arrays at once.
  const std::size_t n = ps_.size();
  auto f = w.begin(time_, steps_, n);
  std::vector<double> buf(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    buf[3 * i] = ps_.x[i];
    buf[3 * i + 1] = ps_.y[i];
    buf[3 * i + 2] = 0.0;
  }
  f.geometry("tank", buf.data());
  if (moving_ && context().config.at("outputs").at("inertial_positions").get<bool>()) {
    const double c = std::cos(kin_.angle), sn = std::sin(kin_.angle);
    for (std::size_t i = 0; i < n; ++i) {
      const double rx = ps_.x[i] - kin_.reference_point[0], ry = ps_.y[i] - kin_.reference_point[1];
      buf[3 * i] = kin_.position[0] + c * rx - sn * ry;
      buf[3 * i + 1] = kin_.position[1] + sn * rx + c * ry;
      buf[3 * i + 2] = 0.0;
    }
    f.geometry("inertial", buf.data());
  }
  for (std::size_t i = 0; i < n; ++i) {
    buf[3 * i] = ps_.u[i] * (i < ps_.fluid);
    buf[3 * i + 1] = ps_.v[i] * (i < ps_.fluid);
    buf[3 * i + 2] = 0.0;
  }
  f.vector3("velocity", buf.data());
  for (std::size_t i = 0; i < n; ++i) buf[i] = i < ps_.solved() ? ps_.p[i] : 0.0;
  f.scalar("pressure", buf.data());
  for (std::size_t i = 0; i < n; ++i) buf[i] = i < ps_.solved() && i < ps_.n.size() ? ps_.n[i] : 0.0;
  f.scalar("number_density", buf.data());
  buf = {};
  std::vector<std::int32_t> ints(n);
  for (std::size_t i = 0; i < n; ++i) ints[i] = static_cast<std::int32_t>(ps_.kind[i]);
  f.integer("kind", ints.data());
  for (std::size_t i = 0; i < n; ++i) ints[i] = i < surface_.size() ? surface_[i] : 0;
  f.integer("free_surface", ints.data());
  f.integer("id", ps_.id.data());
  f.finish();
}

double MpsModule::volume_drift() const {
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < ps_.fluid; ++i) {
    if (i < surface_.size() && surface_[i]) continue;
    sum += ps_.n[i];
    ++count;
  }
  return count == 0 ? 0.0 : c_n_.n0 / (sum / static_cast<double>(count)) - 1.0;
}

double MpsModule::mean_ppe_iterations() const {
  return solves_ == 0 ? 0.0 : static_cast<double>(iteration_sum_) / static_cast<double>(solves_);
}

std::vector<framework::DiagnosticColumn> MpsModule::diagnostic_columns() const {
  return {{"volume_drift", "-"},     {"kinetic_energy", "J"}, {"max_speed", "m/s"},
          {"ppe_iterations", "-"},   {"ppe_residual", "-"},   {"surface_particles", "-"},
          {"collisions", "-"}};
}

void MpsModule::diagnostics(std::vector<double>& v) const {
  double ke = 0.0;
  for (std::size_t i = 0; i < ps_.fluid; ++i) ke += ps_.u[i] * ps_.u[i] + ps_.v[i] * ps_.v[i];
  ke *= 0.5 * opt_.density * opt_.l0 * opt_.l0 * opt_.breadth;
  double surf = 0.0;
  for (std::size_t i = 0; i < ps_.fluid && i < surface_.size(); ++i) surf += surface_[i];
  v.push_back(volume_drift());
  v.push_back(ke);
  v.push_back(max_speed_);
  v.push_back(last_iterations_);
  v.push_back(last_residual_);
  v.push_back(surf);
  v.push_back(static_cast<double>(last_collisions_));
}

void MpsModule::summarize(Json& s) const {
  s["particles"] = {{"fluid", ps_.fluid}, {"wall", ps_.wall}, {"dummy", ps_.dummy}};
  s["ppe"] = {{"mean_iterations", mean_ppe_iterations()},
              {"max_relative_residual", max_residual_},
              {"solves", solves_},
              {"retried_steps", retries_},
              {"floating_cluster_solves", floating_},
              {"amg_fallbacks", amg_fallbacks_},
              {"tolerance", opt_.ppe_tolerance}};
  s["volume_drift"] = volume_drift();
  Json sensors = Json::object();
  for (std::size_t k = 0; k < opt_.sensors.size(); ++k) {
    const auto& sp = opt_.sensors[k];
    sensors[sp.name] = {{"peak", sensor_peak_[k]},
                        {"peak_time", sensor_peak_time_[k]},
                        {"position", {sp.x, sp.y}},
                        {"radius", sp.radius},
                        {"average", sp.average == SensorAverage::mean ? "mean" : "max"},
                        {"particles", sp.include_wall ? "fluid_and_wall" : "fluid"},
                        {"filter", "none"}};
  }
  s["sensors"] = sensors;
  Json m = {{"preset", opt_.preset},
            {"gradient", to_string(opt_.gradient)},
            {"laplacian", to_string(opt_.laplacian)},
            {"source", to_string(opt_.source)},
            {"n0", c_n_.n0},
            {"hl_laplacian_factor", c_l_.hl_laplacian_factor},
            {"source_factor", c_n_.source_factor},
            {"collisions", collisions_},
            {"isolated_impulses_capped", capped_},
            {"split_steps", split_steps_},
            {"wall_crossings", wall_crossings_},
            {"timing_s", {{"neighbour_search", timing_.neighbours},
                          {"ppe_assembly", timing_.assembly},
                          {"ppe_solve", timing_.solve},
                          {"step_total", timing_.total}}}};
  if (opt_.smagorinsky > 0.0)
    m["sps"] = {{"smagorinsky", opt_.smagorinsky},
                {"largest_viscosity", nu_peak_}};  // m^2/s, nu + eddy
  s["mps"] = m;
}

void MpsModule::finish(double) {}

void MpsModule::save_state(State& s) const {
  save_state_in_parts(s, [](State&) {});
}

void MpsModule::write_state(const std::function<void(const State&)>& write) const {
  State s;
  save_state_in_parts(s, [&](State& part) {
    write(part);
    part.clear();
  });
  write(s);
}

void MpsModule::save_state_in_parts(State& s, const std::function<void(State&)>& flush) const {
  // a particle array, then the flush that lets a checkpoint write it before the next is copied
  auto array = [&](const char* key, const auto& values) {
    s.set(key, values);
    flush(s);
  };
  array("x", ps_.x);
  array("y", ps_.y);
  array("u", ps_.u);
  array("v", ps_.v);
  array("p", ps_.p);
  array("n", ps_.n);
  array("id", ps_.id);
  array("rate", rate_);
  array("visc_x", visc_x_);
  array("visc_y", visc_y_);
  array("nref", nref_);
  array("surface", surface_);
  s.set("steps", steps_);
  s.set("since_refresh", since_refresh_);
  s.set("time", time_);
  s.set("max_accel", max_accel_);
  s.set("max_speed", max_speed_);
  s.set("nu_largest", nu_largest_);
  s.set("nu_peak", nu_peak_);
  s.set("last_dt", last_dt_);
  s.set("last_iterations", static_cast<std::int64_t>(last_iterations_));
  s.set("last_residual", last_residual_);
  s.set("iteration_sum", iteration_sum_);
  s.set("solves", solves_);
  s.set("retries", retries_);
  s.set("max_residual", max_residual_);
  s.set("collisions", collisions_);
  s.set("capped", capped_);
  s.set("split_steps", split_steps_);
  s.set("last_collisions", last_collisions_);
  s.set("floating", floating_);
  s.set("amg_fallbacks", amg_fallbacks_);
  s.set("wall_crossings", wall_crossings_);
  s.set("load", load_.pack());
  s.set("load_tank", std::vector<double>{load_tank_[0], load_tank_[1]});
  s.set("kinematics", kin_.pack());
  s.set("moving", static_cast<std::int64_t>(moving_));
  s.set("sensor_peak", sensor_peak_);
  s.set("sensor_peak_time", sensor_peak_time_);
  array("grad_wx", grad_.wx);
  array("grad_wy", grad_.wy);
  array("grad_wm", grad_.wm);
}

void MpsModule::restore_state(const State& s) {
  const auto& x = s.get<std::vector<double>>("x");
  if (x.size() != ps_.size())
    throw framework::FileError("checkpoint", "module " + name() + " has " + std::to_string(x.size()) +
                                                 " particles in the checkpoint, the case builds " +
                                                 std::to_string(ps_.size()));
  ps_.x = x;
  ps_.y = s.get<std::vector<double>>("y");
  ps_.u = s.get<std::vector<double>>("u");
  ps_.v = s.get<std::vector<double>>("v");
  ps_.p = s.get<std::vector<double>>("p");
  ps_.n = s.get<std::vector<double>>("n");
  ps_.id = s.get<std::vector<std::int32_t>>("id");
  rate_ = s.get<std::vector<double>>("rate");
  visc_x_ = s.get<std::vector<double>>("visc_x");
  visc_y_ = s.get<std::vector<double>>("visc_y");
  nref_ = s.get<std::vector<double>>("nref");
  surface_ = s.get<std::vector<std::uint8_t>>("surface");
  steps_ = s.integer("steps");
  since_refresh_ = s.integer("since_refresh");
  time_ = s.number("time");
  max_accel_ = s.number("max_accel");
  max_speed_ = s.number("max_speed");
  // checkpoints before the SPS model existed: the constant viscosity
  nu_largest_ = s.has("nu_largest") ? s.number("nu_largest") : opt_.viscosity;
  nu_peak_ = s.has("nu_peak") ? s.number("nu_peak") : opt_.viscosity;
  last_dt_ = s.number("last_dt");
  last_iterations_ = static_cast<int>(s.integer("last_iterations"));
  last_residual_ = s.number("last_residual");
  iteration_sum_ = s.integer("iteration_sum");
  solves_ = s.integer("solves");
  retries_ = s.integer("retries");
  max_residual_ = s.number("max_residual");
  collisions_ = s.integer("collisions");
  capped_ = s.integer("capped");
  split_steps_ = s.has("split_steps") ? s.integer("split_steps") : 0;  // checkpoints before it existed
  last_collisions_ = s.integer("last_collisions");
  floating_ = s.integer("floating");
  amg_fallbacks_ = s.integer("amg_fallbacks");
  wall_crossings_ = s.integer("wall_crossings");
  load_ = framework::FluidLoad::unpack(s.get<std::vector<double>>("load"));
  const auto& lt = s.get<std::vector<double>>("load_tank");
  load_tank_ = {lt.at(0), lt.at(1)};
  kin_ = framework::TankKinematics::unpack(s.get<std::vector<double>>("kinematics"));
  moving_ = s.integer("moving") != 0;
  sensor_peak_ = s.get<std::vector<double>>("sensor_peak");
  sensor_peak_time_ = s.get<std::vector<double>>("sensor_peak_time");
  grad_.wx = s.get<std::vector<double>>("grad_wx");
  grad_.wy = s.get<std::vector<double>>("grad_wy");
  grad_.wm = s.get<std::vector<double>>("grad_wm");
}

}  // namespace slosh::mps

SLOSH_REGISTER_MODULE(slosh::mps::MpsModule, "mps",
                      "Enhanced MPS fluid in the tank frame: CMPS-HS-HL-ECS (Khayyer, Gotoh & Ikari 2011) "
                      "with every improvement switchable; presets `mps`, `cmps_hs`, `cmps_hs_hl`, `cmps_hs_hl_ecs`.")
