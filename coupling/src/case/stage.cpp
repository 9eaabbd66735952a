#include "readers.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cctype>

#include "cfddem/models/servo.hpp"
#include "cfddem/case/stability.hpp"
#include "cfddem/case/stage_sections.hpp"

namespace cfddem {

namespace {

// `target_stress: confining` marks a stage that runs once per confining pressure.
ServoSpec read_servo(CaseReader r, bool& per_confining_pressure, bool branching) {
  ServoSpec s{};
  // A controller is made once to judge its parameters, with placeholder settings (the
  // stage's own are read below).
  const auto controller = read_named_model(r, "controller", "name", "adaptive", servo_names(), [](const NamedModel& m) {
    std::map<std::string, double> used;
    make_servo(m.name, {1, 1, 0.5}, m.parameters, &used);
    return used;
  });
  s.controller = controller.name;
  s.controller_parameters = controller.parameters;
  const auto all = face_names();
  for (const auto& name : r.optional<std::vector<std::string>>("walls", all, "a list of wall names")) {
    const auto face = face_from_name(name);
    if (!face) r.fail("walls", fmt::format("wall names from {}", fmt::join(all, ", ")), name);
    s.walls.push_back(*face);
  }
  const char* expected = branching ? "a positive stress [Pa] or 'confining'"
                                   : "a positive stress [Pa] (or 'confining', with top-level confining_pressures)";
  per_confining_pressure = r.has("target_stress") && r.raw("target_stress").IsScalar() &&
                           r.raw("target_stress").Scalar() == "confining";
  if (per_confining_pressure && !branching)
    r.fail("target_stress", expected, "'confining' without confining_pressures");
  s.target_stress = per_confining_pressure ? NAN : r.positive("target_stress", expected);
  s.max_wall_speed = r.positive("max_wall_speed", "a positive speed [m/s]");
  s.gain = r.optional<double>("gain", 0.5, "a number in (0, 1]");
  if (!(s.gain > 0 && s.gain <= 1)) r.fail("gain", "a number in (0, 1]", fmt::format("{}", s.gain));
  r.done();
  return s;
}

// `timestep` [s] or `rayleigh_fraction` (of the smallest grain's Rayleigh step with this
// stage's modulus and density scale); given both, they must agree. The case's
// dem.timestep otherwise.
double read_stage_timestep(CaseReader& r, const DemSpec& dem, StageDemSpec& s) {
  if (!r.has("rayleigh_fraction")) return r.positive("timestep", dem.timestep, "a positive number [s]");
  s.rayleigh_fraction = r.positive("rayleigh_fraction", "a positive fraction of the Rayleigh step");
  const double step = s.rayleigh_fraction * smallest_rayleigh_step(dem, s.youngs_modulus, s.density_scale);
  // The resolved case holds both, the step it makes written beside the fraction.
  if (r.has("timestep")) {
    const double given = r.positive("timestep", "a positive number [s]");
    if (std::abs(given / step - 1) > 1e-6)
      r.fail("timestep", fmt::format("either timestep or rayleigh_fraction (which makes {:.6g} s)", step),
             fmt::format("{:g} s", given));
  }
  return r.positive("timestep", step, "a positive number [s]");
}

// `stiffness_number` in place of youngs_modulus: each branch's modulus from its own
// confining pressure, and with it its step, so neither is one number to write down.
void read_stiffness_number(CaseReader& r, const DemSpec& dem, StageDemSpec& s, double highest_pressure) {
  s.stiffness_number = r.positive("stiffness_number", "a positive stiffness number (E/p)^(2/3)");
  if (!(highest_pressure > 0))
    r.fail("stiffness_number", "a stage run once per confining pressure (servo target_stress: confining)",
           "a stage without");
  for (const char* fixed : {"youngs_modulus", "timestep"})
    if (r.has(fixed))
      r.fail(fixed, "no value beside stiffness_number (each branch takes its own modulus and step)",
             YAML::Dump(r.raw(fixed)));
  s.rayleigh_fraction = r.positive("rayleigh_fraction", "a positive fraction of the Rayleigh step, "
                                   "which a stiffness number needs");
  s = stage_dem_at(s, dem, highest_pressure);
}

// The stage's duration bounds its growth: the grains must reach full size inside it.
GrainGrowthSpec read_grain_growth(CaseReader r, double stage_duration) {
  GrainGrowthSpec g{};
  const char* scale = "a fraction in (0, 1] of the grains' diameters";
  g.initial_scale = r.positive("initial_scale", scale);
  if (!(g.initial_scale <= 1)) r.fail("initial_scale", scale, fmt::format("{}", g.initial_scale));
  const std::string within = fmt::format("a positive time [s] no longer than the stage ({} s)", stage_duration);
  g.duration = r.positive("duration", within.c_str());
  if (!(g.duration <= stage_duration)) r.fail("duration", within, fmt::format("{} s", g.duration));
  r.done();
  return g;
}

// A stage's own DEM settings, the case's where it sets none. A scaled density makes
// fines settle and follow the fluid slower (their drag relaxation time grows with it),
// so with fluid it is taken only when the stage says so. `highest_pressure` [Pa]: the
// highest confining pressure of a stage run once per pressure, 0 for any other.
StageDemSpec read_stage_dem(CaseReader r, const DemSpec& dem, bool with_fluid, double highest_pressure) {
  StageDemSpec s{};
  s.density_scale = r.positive("density_scale", 1.0, "a positive factor on the grains' inertia");
  const bool scaled_with_fluid = r.optional<bool>("density_scale_with_fluid", false, "true or false");
  if (with_fluid && s.density_scale != 1 && !scaled_with_fluid)
    r.fail("density_scale",
           "1 in a stage with fluid (a scaled mass changes how the fines settle and follow the flow; "
           "set density_scale_with_fluid: true to take it anyway)",
           fmt::format("{}", s.density_scale));
  if (r.has("stiffness_number")) {
    read_stiffness_number(r, dem, s, highest_pressure);
  } else {
    s.youngs_modulus = r.positive("youngs_modulus", dem.contact.youngs_modulus, "a positive modulus [Pa]");
    s.timestep = read_stage_timestep(r, dem, s);
  }
  r.done();
  return s;
}

}  // namespace

// The engine's own keys of a stage. A `skipped` one is checked for its keys, not for
// what only a stage that runs needs (its confining pressures).
StageSpec read_stage(CaseReader& r, const DemSpec& dem, const std::optional<FluidSpec>& fluid, int case_interval,
                     const std::vector<double>& confining_pressures, bool skipped) {
  StageSpec s{};
  // It names files and HDF5 groups, and goes into paths LIGGGHTS takes.
  const char* name_rule = "a stage name of letters, digits, '_', '-' and '.'";
  s.name = r.required<std::string>("name", name_rule);
  if (s.name.empty() || !std::all_of(s.name.begin(), s.name.end(), [](unsigned char ch) {
        return std::isalnum(ch) || ch == '_' || ch == '-' || ch == '.';
      }))
    r.fail("name", name_rule, fmt::format("'{}'", s.name));
  s.duration = r.positive("duration", "a positive number [s]");
  // A stage of its own interval: e.g. a sweep of the seepage's interval on one prepared specimen.
  s.coupling_interval = r.optional<int>("coupling_interval", case_interval, "a positive whole number of DEM steps");
  if (s.coupling_interval <= 0)
    r.fail("coupling_interval", "a positive whole number of DEM steps", fmt::format("{}", s.coupling_interval));
  s.fluid = r.optional<bool>("fluid", fluid.has_value(), "true or false");
  if (s.fluid && !fluid) r.fail("fluid", "false (the case has no fluid section)", "true");
  if (r.has("servo"))
    s.servo = read_servo(r.child("servo"), s.per_confining_pressure, !confining_pressures.empty() || skipped);
  const double highest_pressure = s.per_confining_pressure && !confining_pressures.empty()
                                      ? *std::max_element(confining_pressures.begin(), confining_pressures.end())
                                      : 0.0;
  s.dem = read_stage_dem(r.child_or_empty("dem"), dem, s.fluid, highest_pressure);
  const double exchange_time = s.coupling_interval * s.dem.timestep;
  s.integrate = r.optional<bool>("integrate", true, "true or false");
  s.output_interval = r.positive("output_interval", std::max(exchange_time, s.duration / 200),
                                 "a positive number [s]");
  s.snapshot_interval = r.positive("snapshot_interval", s.duration, "a positive number [s]");
  if (fluid) {
    s.boundaries = fluid->boundaries;
    if (r.has("boundaries")) read_boundaries(r.child("boundaries"), s.boundaries);
  } else if (r.has("boundaries")) {
    r.fail("boundaries", "no fluid boundaries (the case has no fluid section)", "some");
  }
  s.screen = r.optional<bool>("screen", false, "true or false");
  // Off while a specimen is packed, so that the fines cannot fall through the skeleton.
  s.gravity = r.optional<bool>("gravity", true, "true or false");
  if (r.has("grain_growth")) s.grain_growth = read_grain_growth(r.child("grain_growth"), s.duration);
  s.friction = r.optional<double>("friction", dem.contact.friction, "a non-negative friction coefficient");
  if (!(s.friction >= 0)) r.fail("friction", "a non-negative friction coefficient", fmt::format("{}", s.friction));
  if (s.screen && !dem.screen) r.fail("screen", "false (dem.screen is not defined)", "true");
  if (s.screen && s.servo &&
      std::find(s.servo->walls.begin(), s.servo->walls.end(), dem.screen->face) != s.servo->walls.end())
    r.fail("screen", "a screen face that is not a servo wall", face_name(dem.screen->face));
  return s;
}

// Every stage key the engine did not read belongs to a stage action, which reads it.
void read_action_sections(CaseReader& r, const Case& c, StageSpec& s, ActionSections mode) {
  const auto& registered = stage_sections();
  for (const auto& key : r.unread()) {
    const StageSection* registered_section = registered.find(key);
    if (mode == ActionSections::Unread) {
      r.raw(key);
      s.sections[key];
      continue;
    }
    if (!registered_section) {
      auto valid = r.known();
      for (const auto& name : registered.names()) valid.push_back(name);
      std::sort(valid.begin(), valid.end());
      r.unknown(key, valid);
    }
    CaseReader section = r.child(key);
    s.sections[key] = registered_section->read(section, c, s);
    section.done();
    if (registered_section->fluid_faces) registered_section->fluid_faces(s.sections[key], s.boundaries);
  }
  r.done();
}

// The branches' order: the per-pressure stages come last, together, without fluid (their
// branches restart the DEM only), after a shared stage. (An application adds its own
// rules of order: suffusion/programme_rules.cpp.)
void check_stage_order(const Case& c, const CaseReader& top) {
  bool branched = false;
  for (std::size_t i = 0; i < c.stages.size(); ++i) {
    const StageSpec& s = c.stages[i];
    const std::string where = fmt::format("stage '{}'", s.name);
    if (s.per_confining_pressure && i == 0)
      top.fail(where, "a shared stage before the per-pressure stages (they branch from its checkpoint)", "none");
    if (branched && !s.per_confining_pressure)
      top.fail(where, "per-pressure stages (target_stress: confining) only at the end, together",
               "a shared stage after them");
    if (s.per_confining_pressure && s.fluid)
      top.fail(where, "fluid: false (the branches restart the DEM only)", "a per-pressure stage with fluid");
    branched = branched || s.per_confining_pressure;
  }
}


StageDemSpec stage_dem_at(const StageDemSpec& s, const DemSpec& dem, double confining_pressure) {
  if (!(s.stiffness_number > 0)) return s;
  StageDemSpec at = s;
  at.youngs_modulus = confining_pressure * std::pow(s.stiffness_number, 1.5);
  at.timestep = s.rayleigh_fraction * smallest_rayleigh_step(dem, at.youngs_modulus, s.density_scale);
  return at;
}

std::map<std::string, double> dem_settings(const StageDemSpec& s) {
  return {{"youngs_modulus", s.youngs_modulus}, {"timestep", s.timestep}, {"density_scale", s.density_scale}};
}

StageDemSpec from_dem_settings(const std::map<std::string, double>& settings) {
  const auto at = [&](const char* key) {
    const auto it = settings.find(key);
    if (it == settings.end()) throw std::runtime_error(fmt::format("begin_stage without the stage's DEM {}", key));
    return it->second;
  };
  return {at("youngs_modulus"), at("timestep"), at("density_scale"), 0, 0};
}

}  // namespace cfddem
