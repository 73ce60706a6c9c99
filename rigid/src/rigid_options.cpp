#include "slosh/rigid/rigid_options.hpp"

#include <numbers>

#include "slosh/framework/error.hpp"
#include "slosh/framework/quantities.hpp"
#include "slosh/framework/series.hpp"

namespace slosh::rigid {

using framework::ConfigError;
using framework::Schema;

namespace {

/// Units of one degree of freedom: a length for sway and heave, an angle for roll.
struct DofUnits {
  std::string position, rate, force, stiffness, damping;
};
DofUnits units_of(bool angular) {
  if (angular) return {"rad", "rad/s", "N m", "N m/rad", "N m s/rad"};
  return {"m", "m/s", "N", "N/m", "N s/m"};
}

Schema table_schema(bool angular) {
  Schema t;
  t.required_string("file",
                    "text table (whitespace, comma or semicolon separated; `#` starts a comment); "
                    "relative paths resolve from the case file's folder");
  auto& unit = t.choice(
      "unit", angular ? "rad" : "m",
      angular ? std::vector<std::string>{"rad", "deg"} : std::vector<std::string>{"m", "mm"},
      "unit of the position column; velocity and acceleration columns in the same unit per s and "
      "per s^2");
  unit.required = true;  // a table's unit is never guessed
  t.integer("header_lines", 0, "lines skipped at the top of the file").range(0, 1000);
  t.integer("time_column", 1, "column of the time [s] (1 = first)").range(1, 1000);
  t.integer("position_column", 2, "column of the position (1 = first)").range(1, 1000);
  t.integer("velocity_column", 0,
            "column of the velocity; 0: the derivative of the position's not-a-knot cubic spline")
      .range(0, 1000);
  t.integer("acceleration_column", 0,
            "column of the acceleration; 0: the derivative of the velocity's spline (or the second "
            "derivative of the position's)")
      .range(0, 1000);
  t.number("scale", 1.0, "-",
           "factor on the position, velocity and acceleration columns after the unit's conversion "
           "(an amplitude study of a measured motion); 1: the table as it is; -1: a table "
           "written in the opposite sign convention (an angle clockwise positive)")
      .not_zero();
  return t;
}

Schema dof_schema(bool angular) {
  const auto u = units_of(angular);
  Schema sine;
  sine.required_number("amplitude", u.position,
                       "amplitude A of q(t) = offset + A r(t) sin(2 pi t / period + phase)");
  sine.required_number("period", "s", "period of the sinusoid").positive();
  sine.number("phase", 0.0, "rad", "phase at t = 0");
  sine.number("offset", 0.0, u.position, "mean position");
  sine.number("ramp_duration", 0.0, "s",
              "duration of the ramp-in r(t) from 0 (t <= 0) to 1; 0: no ramp")
      .at_least(0.0);
  sine.choice("ramp_function", "quintic", {"quintic", "cosine"},
              "r(s), s = t / ramp_duration: quintic 10s^3 - 15s^4 + 6s^5 (acceleration continuous) "
              "or cosine (1 - cos(pi s)) / 2");

  Schema ext;
  ext.number("constant", 0.0, u.force, "constant part of the prescribed external load");
  ext.number(
      "amplitude", 0.0, u.force,
      "amplitude of its sinusoidal part: F = constant + amplitude sin(2 pi t / period + phase)");
  ext.number("period", 1.0, "s", "period of the sinusoidal part").positive();
  ext.number("phase", 0.0, "rad", "phase of the sinusoidal part at t = 0");

  Schema dyn;
  dyn.number("initial_position", 0.0, u.position, "position at the start time");
  dyn.number("initial_rate", 0.0, u.rate, "rate at the start time");
  dyn.number("stiffness", 0.0, u.stiffness, "linear spring: load -stiffness (q - rest_position)")
      .at_least(0.0);
  dyn.number("rest_position", 0.0, u.position, "position at which the spring is unloaded");
  dyn.number("damping", 0.0, u.damping, "linear damper: load -damping q'").at_least(0.0);
  dyn.number(
         "coulomb_friction", 0.0, u.force,
         "dry friction K: load -K tanh(q' / friction_velocity_scale), a regularised -K sign(q')")
      .at_least(0.0);
  dyn.number("friction_velocity_scale", 1e-3, u.rate,
             "rate over which the regularised sign of the dry friction goes from -1 to 1")
      .positive();
  dyn.object("external", ext, "prescribed external load on this degree of freedom");

  Schema dof;
  dof.object("sinusoid", sine, "prescribed analytic motion").optional();
  dof.object("table", table_schema(angular),
             "prescribed motion from a table; missing derivatives from not-a-knot cubic splines")
      .optional();
  dof.object("dynamic", dyn, "motion from the equation of motion, integrated by CVODE").optional();
  return dof;
}

double unit_scale(const std::string& unit) {
  if (unit == "mm") return 1e-3;
  if (unit == "deg") return std::numbers::pi / 180.0;
  return 1.0;  // m, rad
}

/// The table's columns must be distinct (the unit is checked by the schema's choice).
void check_table(const Json& table, const std::string& path) {
  const char* keys[] = {"time_column", "position_column", "velocity_column", "acceleration_column"};
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < a; ++b) {
      const auto ca = table.at(keys[a]).get<int>(), cb = table.at(keys[b]).get<int>();
      if (ca != 0 && ca == cb)
        throw ConfigError(path + "." + keys[a],
                          std::string("a column other than ") + keys[b] + "'s",
                          "column " + std::to_string(ca) + " again");
    }
}

TableSpec read_table(const Json& t, const std::string& path) {
  TableSpec s;
  s.file = t.at("file").get<std::string>();
  s.json_path = path;
  s.unit = t.at("unit").get<std::string>();
  s.unit_scale = unit_scale(s.unit);
  s.amplitude_scale = t.at("scale").get<double>();
  s.header_lines = t.at("header_lines").get<int>();
  s.time_column = t.at("time_column").get<int>();
  s.position_column = t.at("position_column").get<int>();
  s.velocity_column = t.at("velocity_column").get<int>();
  s.acceleration_column = t.at("acceleration_column").get<int>();
  return s;
}

}  // namespace

bool RigidOptions::any_dynamic() const {
  for (const auto& d : dofs)
    if (d.source == MotionSource::dynamic) return true;
  return false;
}

Schema rigid_schema() {
  Schema motion;
  motion.object("x", dof_schema(false), "sway: the inertial x displacement of O; unset: no sway")
      .optional();
  motion.object("y", dof_schema(false), "heave: the inertial y displacement of O; unset: no heave")
      .optional();
  motion
      .object("theta", dof_schema(true), "roll about O, counter-clockwise positive; unset: no roll")
      .optional();

  Schema body;
  body.number("mass", 0.0, "kg",
              "mass M of the rigid system, moving mass excluded (needed for dynamic sway or heave)")
      .at_least(0.0);
  body.number("inertia", 0.0, "kg m^2",
              "moment of inertia I_O about O, moving mass excluded (needed for dynamic roll)")
      .at_least(0.0);
  body.number("static_moment", 0.0, "kg m",
              "S_G = M y_G, y_G the height of the centre of gravity above O in the tank frame "
              "(negative below O; Bulian et al. 2010)");

  Schema moving;
  moving.required_number("mass", "kg", "the moving mass m").positive();
  moving
      .object("table", table_schema(false),
              "its position xi(t) along the rail (tank x axis through O, positive to the right)")
      .required = true;

  Schema solver;
  solver.choice("method", "bdf", {"bdf", "adams"},
                "CVODE linear multistep method; BDF suits the stiff regularised friction");
  solver.number("relative_tolerance", 1e-10, "-", "CVODE relative tolerance").range(1e-14, 1e-2);
  solver
      .number("absolute_tolerance", 1e-12, "-",
              "CVODE absolute tolerance (SI units of each state component)")
      .range(1e-16, 1e-2);
  solver.integer("max_internal_steps", 100000, "CVODE steps allowed within one kernel step")
      .range(10, 100000000);

  Schema s;
  s.required_vector("reference_point", 2, "m",
                    "O, the pivot and reference point of moments, in the tank frame (origin at the "
                    "inner bottom-left corner)");
  s.object(
      "motion", motion,
      "the declared degrees of freedom, each with exactly one of `sinusoid`, `table`, `dynamic`");
  s.object("body", body, "inertia of the rigid system (dynamic degrees of freedom only)");
  s.object("moving_mass", moving,
           "an internal mass moving along a rail through O as a table prescribes (SPHERIC test 9)")
      .optional();
  s.number("gravity", 9.81, "m/s^2", "gravitational acceleration along -y of the inertial frame")
      .at_least(0.0);
  s.object("solver", solver, "CVODE settings (dynamic degrees of freedom only)");
  s.choice("fluid_load_timing", "auto", {"auto", "step_start", "step_end"},
           "time the fluid load input belongs to: step_end interpolates linearly from the accepted "
           "load over each step, "
           "step_start holds the input; auto: step_start for an explicit coupler whose source "
           "steps after this module");
  s.number("max_time_step", 0.0, "s",
           "largest kernel step this module accepts (the resolution of rigid.csv without a fluid); "
           "0: no limit")
      .at_least(0.0);
  return s;
}

void complete_rigid_config(Json& b, const std::string& path) {
  const auto& motion = b.at("motion");
  bool any = false, dynamic_linear = false, dynamic_roll = false;
  for (std::size_t d = 0; d < kDofCount; ++d) {
    const auto& dof = motion.at(kDofNames[d]);
    if (dof.is_null()) continue;
    any = true;
    const std::string dp = path + ".motion." + kDofNames[d];
    std::string given;
    int count = 0;
    for (const char* src : {"sinusoid", "table", "dynamic"})
      if (!dof.at(src).is_null()) {
        given += (given.empty() ? "\"" : " and \"") + std::string(src) + "\"";
        ++count;
      }
    if (count != 1)
      throw ConfigError(dp, "exactly one motion source: \"sinusoid\", \"table\" or \"dynamic\"",
                        count == 0 ? "none" : given);
    if (!dof.at("table").is_null()) check_table(dof.at("table"), dp + ".table");
    if (!dof.at("dynamic").is_null()) (d == 2 ? dynamic_roll : dynamic_linear) = true;
  }
  if (!any)
    throw ConfigError(path + ".motion", "at least one degree of freedom (x, y or theta)",
                      "none (a tank at rest needs no rigid_body module)");
  const auto& body = b.at("body");
  if (dynamic_linear && !(body.at("mass").get<double>() > 0.0))
    throw ConfigError(path + ".body.mass", "a positive mass (kg) for the dynamic sway or heave",
                      framework::describe_json(body.at("mass")));
  if (dynamic_roll && !(body.at("inertia").get<double>() > 0.0))
    throw ConfigError(path + ".body.inertia",
                      "a positive moment of inertia about O (kg m^2) for the dynamic roll",
                      framework::describe_json(body.at("inertia")));
  if (dynamic_linear && dynamic_roll) {
    // I_O = I_G + M y_G^2 >= S_G^2 / M; at equality the coupled mass matrix is singular.
    const double M = body.at("mass").get<double>(), S = body.at("static_moment").get<double>();
    const double I = body.at("inertia").get<double>();
    if (!(I > S * S / M))
      throw ConfigError(
          path + ".body.inertia",
          "an inertia about O above static_moment^2 / mass = " +
              framework::format_number(S * S / M) +
              " kg m^2 (the inertia of the mass concentrated at its centre of gravity)",
          framework::describe_json(body.at("inertia")));
  }
  const auto& mm = b.at("moving_mass");
  if (!mm.is_null()) {
    if (!dynamic_linear && !dynamic_roll)
      throw ConfigError(
          path + ".moving_mass",
          "a moving mass only with a dynamic degree of freedom (it moves nothing else)",
          "a moving mass with prescribed motion only");
    check_table(mm.at("table"), path + ".moving_mass.table");
  }
}

RigidOptions read_rigid_options(const Json& b, const std::string& path) {
  RigidOptions o;
  o.reference_point = {b.at("reference_point")[0].get<double>(),
                       b.at("reference_point")[1].get<double>()};
  const auto& motion = b.at("motion");
  for (std::size_t d = 0; d < kDofCount; ++d) {
    const auto& j = motion.at(kDofNames[d]);
    auto& spec = o.dofs[d];
    if (j.is_null()) continue;
    const std::string dp = path + ".motion." + kDofNames[d];
    if (const auto& s = j.at("sinusoid"); !s.is_null()) {
      spec.source = MotionSource::sinusoid;
      spec.sinusoid.amplitude = s.at("amplitude").get<double>();
      spec.sinusoid.period = s.at("period").get<double>();
      spec.sinusoid.phase = s.at("phase").get<double>();
      spec.sinusoid.offset = s.at("offset").get<double>();
      spec.sinusoid.ramp_duration = s.at("ramp_duration").get<double>();
      spec.sinusoid.ramp =
          s.at("ramp_function") == "cosine" ? RampFunction::cosine : RampFunction::quintic;
    } else if (const auto& t = j.at("table"); !t.is_null()) {
      spec.source = MotionSource::table;
      spec.table = read_table(t, dp + ".table");
    } else {
      const auto& y = j.at("dynamic");
      spec.source = MotionSource::dynamic;
      auto& dy = spec.dynamic;
      dy.initial_position = y.at("initial_position").get<double>();
      dy.initial_rate = y.at("initial_rate").get<double>();
      dy.stiffness = y.at("stiffness").get<double>();
      dy.rest_position = y.at("rest_position").get<double>();
      dy.damping = y.at("damping").get<double>();
      dy.coulomb_friction = y.at("coulomb_friction").get<double>();
      dy.friction_velocity_scale = y.at("friction_velocity_scale").get<double>();
      const auto& e = y.at("external");
      dy.external = {e.at("constant").get<double>(), e.at("amplitude").get<double>(),
                     e.at("period").get<double>(), e.at("phase").get<double>()};
    }
  }
  const auto& body = b.at("body");
  o.body = {body.at("mass").get<double>(), body.at("inertia").get<double>(),
            body.at("static_moment").get<double>()};
  if (const auto& mm = b.at("moving_mass"); !mm.is_null()) {
    o.moving_mass.present = true;
    o.moving_mass.mass = mm.at("mass").get<double>();
    o.moving_mass.table = read_table(mm.at("table"), path + ".moving_mass.table");
  }
  o.gravity = b.at("gravity").get<double>();
  const auto& sv = b.at("solver");
  o.solver.method = sv.at("method") == "adams" ? IntegrationMethod::adams : IntegrationMethod::bdf;
  o.solver.relative_tolerance = sv.at("relative_tolerance").get<double>();
  o.solver.absolute_tolerance = sv.at("absolute_tolerance").get<double>();
  o.solver.max_internal_steps = sv.at("max_internal_steps").get<long>();
  o.max_time_step = b.at("max_time_step").get<double>();
  o.fluid_load_timing = b.at("fluid_load_timing").get<std::string>();
  return o;
}

LoadTiming resolve_load_timing(const Json& c, const std::string& module_name,
                               const std::string& choice, std::string& reason) {
  if (choice == "step_start" || choice == "step_end") {
    reason = "as configured";
    return choice == "step_start" ? LoadTiming::step_start : LoadTiming::step_end;
  }
  const auto position = [&](const std::string& name) {
    const auto& mods = c.at("modules");
    for (std::size_t i = 0; i < mods.size(); ++i)
      if (mods[i].at("name") == name) return static_cast<long>(i);
    return -1L;
  };
  for (const auto& cp : c.at("couplers")) {
    if (cp.at("to") != module_name || cp.at("quantity") != framework::FluidLoad::name) continue;
    const auto from = cp.at("from").get<std::string>();
    if (cp.at("scheme") == "explicit" && position(from) > position(module_name)) {
      reason = "explicit coupler from \"" + from + "\", which steps after \"" + module_name +
               "\": its load belongs to the step's start";
      return LoadTiming::step_start;
    }
    reason =
        std::string(cp.at("scheme") == "explicit"
                        ? "explicit coupler from \"" + from + "\", which steps first"
                        : cp.at("scheme").get<std::string>() + " coupler from \"" + from + "\"") +
        ": its load belongs to the step's end";
    return LoadTiming::step_end;
  }
  reason = "no coupler delivers a fluid load";
  return LoadTiming::step_end;
}

const char* to_string(LoadTiming t) {
  return t == LoadTiming::step_start ? "step_start" : "step_end";
}

const char* to_string(MotionSource s) {
  switch (s) {
    case MotionSource::none:
      return "none";
    case MotionSource::sinusoid:
      return "sinusoid";
    case MotionSource::table:
      return "table";
    case MotionSource::dynamic:
      return "dynamic";
  }
  return "?";
}

}  // namespace slosh::rigid
