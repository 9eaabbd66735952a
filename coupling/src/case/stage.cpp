#include "readers.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cctype>

#include "cfddem/case/stability.hpp"
#include "cfddem/case/stage_sections.hpp"

namespace cfddem {

namespace {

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

}  // namespace

void fail_stiffness_without_branches(const CaseReader& dem) {
  dem.fail("stiffness_number", "a stage run once per confining pressure (servo target_stress: confining)",
           "a stage without");
}

namespace {

// `stiffness_number` in place of youngs_modulus: each branch's modulus from its own value
// (a stress), and with it its step, so neither is one number to write down. (That the
// stage runs once per branch is checked once its sections are read: load_case.)
void read_stiffness_number(CaseReader& r, const DemSpec& dem, StageDemSpec& s, double highest_value) {
  s.stiffness_number = r.positive("stiffness_number", "a positive stiffness number (E/p)^(2/3)");
  if (!(highest_value > 0)) fail_stiffness_without_branches(r);
  for (const char* fixed : {"youngs_modulus", "timestep"})
    if (r.has(fixed))
      r.fail(fixed, "no value beside stiffness_number (each branch takes its own modulus and step)",
             YAML::Dump(r.raw(fixed)));
  s.rayleigh_fraction = r.positive("rayleigh_fraction", "a positive fraction of the Rayleigh step, "
                                   "which a stiffness number needs");
  s = stage_dem_at(s, dem, highest_value);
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
// small grains settle and follow the fluid slower (their drag relaxation time grows with it),
// so with fluid it is taken only when the stage says so. `highest_value` [Pa]: the planned
// list's largest value, 0 without one.
StageDemSpec read_stage_dem(CaseReader r, const DemSpec& dem, bool with_fluid, double highest_value) {
  StageDemSpec s{};
  s.density_scale = r.positive("density_scale", 1.0, "a positive factor on the grains' inertia");
  const bool scaled_with_fluid = r.optional<bool>("density_scale_with_fluid", false, "true or false");
  if (with_fluid && s.density_scale != 1 && !scaled_with_fluid)
    r.fail("density_scale",
           "1 in a stage with fluid (a scaled mass changes how the grains settle and follow the flow; "
           "set density_scale_with_fluid: true to take it anyway)",
           fmt::format("{}", s.density_scale));
  if (r.has("stiffness_number")) {
    read_stiffness_number(r, dem, s, highest_value);
  } else {
    s.youngs_modulus = r.positive("youngs_modulus", dem.contact.youngs_modulus, "a positive modulus [Pa]");
    s.timestep = read_stage_timestep(r, dem, s);
  }
  r.done();
  return s;
}

}  // namespace

StageSpec read_stage(CaseReader& r, const DemSpec& dem, const std::optional<FluidSpec>& fluid, int case_interval,
                     const std::vector<double>& branch_values) {
  StageSpec s{};
  // It names files and HDF5 groups, and goes into paths LIGGGHTS takes.
  const char* name_rule = "a stage name of letters, digits, '_', '-' and '.'";
  s.name = r.required<std::string>("name", name_rule);
  if (s.name.empty() || !std::all_of(s.name.begin(), s.name.end(), [](unsigned char ch) {
        return std::isalnum(ch) || ch == '_' || ch == '-' || ch == '.';
      }))
    r.fail("name", name_rule, fmt::format("'{}'", s.name));
  s.duration = r.positive("duration", "a positive number [s]");
  // A stage of its own interval: e.g. a sweep of one stage's interval on one prepared specimen.
  s.coupling_interval = r.optional<int>("coupling_interval", case_interval, "a positive whole number of DEM steps");
  if (s.coupling_interval <= 0)
    r.fail("coupling_interval", "a positive whole number of DEM steps", fmt::format("{}", s.coupling_interval));
  s.fluid = r.optional<bool>("fluid", fluid.has_value(), "true or false");
  if (s.fluid && !fluid) r.fail("fluid", "false (the case has no fluid section)", "true");
  const double highest_value =
      branch_values.empty() ? 0.0 : *std::max_element(branch_values.begin(), branch_values.end());
  s.dem = read_stage_dem(r.child_or_empty("dem"), dem, s.fluid, highest_value);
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
  // Off while a specimen is packed, so that small grains cannot fall through the large ones.
  s.gravity = r.optional<bool>("gravity", true, "true or false");
  if (r.has("grain_growth")) s.grain_growth = read_grain_growth(r.child("grain_growth"), s.duration);
  s.friction = read_pair_coefficients(r, "friction", dem.contact.friction, dem.particles);
  s.rolling_friction = read_pair_coefficients(r, "rolling_friction", dem.contact.rolling_friction, dem.particles);
  if (s.screen && !dem.screen) r.fail("screen", "false (dem.screen is not defined)", "true");
  return s;
}

namespace {

// Reads the section (after those it must come after, where the stage has them), once.
void read_section(CaseReader& r, const Case& c, StageSpec& s, const std::string& key) {
  if (s.has(key)) return;
  const auto& registered = stage_sections();
  const StageSection* section = registered.find(key);
  if (!section) {
    auto valid = r.known();
    for (const auto& name : registered.names()) valid.push_back(name);
    // A section already read is among the reader's known keys too.
    std::sort(valid.begin(), valid.end());
    valid.erase(std::unique(valid.begin(), valid.end()), valid.end());
    r.unknown(key, valid);
  }
  for (const auto& first : section->after)
    if (r.has(first)) read_section(r, c, s, first);
  CaseReader reader = r.child(key);
  const std::any& value = s.sections[key] = section->read(reader, c, s);
  reader.done();
  if (section->fluid_faces) section->fluid_faces(value, s.boundaries);
  if (section->per_branch && section->per_branch(value)) s.per_branch = true;
}

}  // namespace

// Every stage key the engine did not read belongs to a stage action, which reads it.
void read_action_sections(CaseReader& r, const Case& c, StageSpec& s, ActionSections mode) {
  for (const auto& key : r.unread()) {
    if (mode == ActionSections::Read) {
      read_section(r, c, s, key);
      continue;
    }
    r.raw(key);
    s.sections[key];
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
    if (s.per_branch && i == 0)
      top.fail(where, "a shared stage before the per-pressure stages (they branch from its checkpoint)", "none");
    if (branched && !s.per_branch)
      top.fail(where, "per-pressure stages only at the end, together", "a shared stage after them");
    if (s.per_branch && s.fluid)
      top.fail(where, "fluid: false (the branches restart the DEM only)", "a per-pressure stage with fluid");
    branched = branched || s.per_branch;
  }
}


StageDemSpec stage_dem_at(const StageDemSpec& s, const DemSpec& dem, double branch_value) {
  if (!(s.stiffness_number > 0)) return s;
  StageDemSpec at = s;
  at.youngs_modulus = branch_value * std::pow(s.stiffness_number, 1.5);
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
