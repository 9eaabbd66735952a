#include "cfddem/case.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <set>

#include <arpa/inet.h>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include "cfddem/case_reader.hpp"
#include "cfddem/drag.hpp"
#include "cfddem/fluid_solvers.hpp"
#include "cfddem/geometry.hpp"
#include "cfddem/servo.hpp"
#include "cfddem/stability.hpp"
#include "cfddem/stage_sections.hpp"

namespace cfddem {

const char* face_name(Face f) {
  static const char* names[] = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};
  return names[static_cast<int>(f)];
}

std::vector<std::string> face_names() {
  std::vector<std::string> names;
  for (Face f : kFaces) names.push_back(face_name(f));
  return names;
}

std::optional<Face> face_from_name(const std::string& name) {
  for (Face f : kFaces)
    if (name == face_name(f)) return f;
  return std::nullopt;
}

std::uint64_t DemSpec::capacity() const {
  std::uint64_t n = 0;
  for (const auto& g : particles) n += g.positions.size() + static_cast<std::uint64_t>(g.count);
  return n;
}

double DemSpec::smallest_diameter() const {
  double d = INFINITY;
  for (const auto& g : particles) d = std::min(d, g.diameter);
  return d;
}

Box DemSpec::simulation_box() const {
  Box box = domain;
  const auto size = domain.size();
  for (Face f : kFaces) {
    const int a = face_axis(f);
    double margin = kSimulationBoxMargin * size[a];
    // A grain is removed before it could leave the box (LIGGGHTS stops on lost atoms).
    if (screen && screen->face == f) margin = std::max(margin, 2 * screen->removal_distance);
    (face_is_max(f) ? box.max[a] : box.min[a]) += face_is_max(f) ? margin : -margin;
  }
  return box;
}

bool DemSpec::is_fine(std::size_t group) const {
  const auto& g = particles.at(group);
  return screen ? !screen->holds_group(g.name) : g.diameter < largest_diameter();
}

double DemSpec::solid_volume() const {
  double v = 0;
  for (const auto& g : particles) v += (g.count + static_cast<double>(g.positions.size())) * sphere_volume(g.diameter / 2);
  return v;
}

double DemSpec::largest_diameter() const {
  double d = 0;
  for (const auto& g : particles) d = std::max(d, g.diameter);
  return d;
}

namespace {

ContactSpec read_contact(CaseReader r) {
  ContactSpec c{};
  c.youngs_modulus = r.positive("youngs_modulus", "a positive number [Pa]");
  c.poisson_ratio = r.required<double>("poisson_ratio", "a number in (0, 0.5)");
  if (!(c.poisson_ratio > 0 && c.poisson_ratio < 0.5))
    r.fail("poisson_ratio", "a number in (0, 0.5)", fmt::format("{}", c.poisson_ratio));
  // LIGGGHTS's own range: it aborts at or below 0.05.
  c.restitution = r.required<double>("restitution", "a number in (0.05, 1]");
  if (!(c.restitution > 0.05 && c.restitution <= 1))
    r.fail("restitution", "a number in (0.05, 1]", fmt::format("{}", c.restitution));
  c.friction = r.optional<double>("friction", 0.5, "a non-negative number");
  c.rolling_friction = r.optional<double>("rolling_friction", 0.0, "a non-negative number");
  if (c.friction < 0) r.fail("friction", "a non-negative number", fmt::format("{}", c.friction));
  if (c.rolling_friction < 0)
    r.fail("rolling_friction", "a non-negative number", fmt::format("{}", c.rolling_friction));
  r.done();
  return c;
}

bool inside(const Box& b, const Vec3& p, double margin) {
  for (int a = 0; a < 3; ++a)
    if (!(p[a] >= b.min[a] + margin && p[a] <= b.max[a] - margin)) return false;  // NaN is outside
  return true;
}

// Particles of a group poured as a fines content: a mass fraction of the fines in the
// fines plus the group `of` (listed before it), n_f = FC / (1 - FC) m_of / m_grain.
int fines_count(CaseReader r, const ParticleGroup& fines, const std::vector<ParticleGroup>& earlier) {
  const auto of = r.required<std::string>("of", "the name of a particle group listed before this one");
  const auto it = std::find_if(earlier.begin(), earlier.end(), [&](const ParticleGroup& g) { return g.name == of; });
  if (it == earlier.end()) r.fail("of", "the name of a particle group listed before this one", of);
  const double fc = r.required<double>("mass_fraction", "a fines mass fraction in (0, 1)");
  if (!(fc > 0 && fc < 1)) r.fail("mass_fraction", "a fines mass fraction in (0, 1)", fmt::format("{}", fc));
  r.done();
  const double coarse_mass = (it->count + static_cast<double>(it->positions.size())) * it->density * std::pow(it->diameter, 3);
  return static_cast<int>(std::lround(fc / (1 - fc) * coarse_mass / (fines.density * std::pow(fines.diameter, 3))));
}

// Random close packing of equal spheres (solid fraction 0.64): no packing of one size
// reaches a lower void ratio.
constexpr double kLoosestReachableLimit = 1 / 0.64 - 1;

// The grains that alone fill a specimen of the given size at the given void ratio.
int skeleton_count(CaseReader r, const ParticleGroup& g, const Box& domain) {
  const Vec3 size = r.vec3("specimen_size", "three positive lengths [m]");
  const auto room = domain.size();
  for (int a = 0; a < 3; ++a)
    if (!(size[a] > 0 && size[a] <= room[a]))
      r.fail("specimen_size", "three positive lengths no larger than the DEM domain",
             fmt::format("[{}]", fmt::join(size, ", ")));
  const double e = r.required<double>("void_ratio", "a void ratio [-]");
  if (!(e >= kLoosestReachableLimit))
    r.fail("void_ratio", fmt::format("a void ratio that a packing of equal spheres can reach (at least {:.3f}, "
                                     "random close packing)", kLoosestReachableLimit), fmt::format("{}", e));
  r.done();
  const double grain = sphere_volume(g.diameter / 2);
  return static_cast<int>(std::lround(size[0] * size[1] * size[2] / (1 + e) / grain));
}

ParticleGroup read_group(CaseReader r, const Box& domain, const std::vector<ParticleGroup>& earlier) {
  ParticleGroup g;
  g.name = r.required<std::string>("name", "a name");
  g.diameter = r.positive("diameter", "a positive number [m]");
  g.density = r.positive("density", "a positive number [kg/m3]");
  const auto size = domain.size();
  if (g.diameter >= *std::min_element(size.begin(), size.end()))
    r.fail("diameter", "a diameter smaller than the DEM domain", fmt::format("{} m", g.diameter));
  if (r.has("positions")) {
    for (auto& p : r.required<std::vector<std::vector<double>>>("positions", "a list of [x, y, z]")) {
      if (p.size() != 3) r.fail("positions", "a list of [x, y, z]", fmt::format("{} numbers", p.size()));
      Vec3 v{p[0], p[1], p[2]};
      if (!inside(domain, v, g.diameter / 2))
        r.fail("positions", "positions inside the DEM domain", fmt::format("[{}]", fmt::join(p, ", ")));
      g.positions.push_back(v);
    }
  } else {
    const int ways = r.has("fines_content") + r.has("count") + r.has("fills");
    if (ways > 1) r.fail("count", "one of count, fills or fines_content", "more than one");
    g.count = r.has("fines_content") ? fines_count(r.child("fines_content"), g, earlier)
              : r.has("fills")       ? skeleton_count(r.child("fills"), g, domain)
                                     : r.required<int>("count", "a positive whole number");
    if (g.count <= 0 || g.count > 50'000'000)
      r.fail("count", "a whole number from 1 to 50,000,000", fmt::format("{}", g.count));
    g.region = r.box("region");
    if (!inside(domain, g.region.min, 0) || !inside(domain, g.region.max, 0))
      r.fail("region", "a region inside the DEM domain", "one outside it");
    const auto room = g.region.size();
    if (*std::min_element(room.begin(), room.end()) < g.diameter)
      r.fail("region", "a region at least one grain diameter wide on every side", "a narrower one");
    g.seed = r.optional<std::uint64_t>("seed", 15485863, "a non-negative whole number (random seed)");
  }
  r.done();
  return g;
}

Face read_face(CaseReader& r, const std::string& key) { return *face_from_name(r.choice(key, "z_min", face_names())); }

ScreenSpec read_screen(CaseReader r, const std::vector<ParticleGroup>& groups) {
  ScreenSpec s{};
  s.face = read_face(r, "face");
  for (const auto& name : r.required<std::vector<std::string>>("holds", "a list of particle group names")) {
    if (std::none_of(groups.begin(), groups.end(), [&](const ParticleGroup& g) { return g.name == name; }))
      r.fail("holds", "names of dem.particles groups", name);
    s.holds.push_back(name);
  }
  s.removal_distance = r.positive("removal_distance", "a positive distance beyond the screen [m]");
  r.done();
  return s;
}

DemSpec read_dem(CaseReader r) {
  DemSpec d{};
  d.timestep = r.positive("timestep", "a positive number [s]");
  d.domain = r.box("domain");
  d.gravity = r.vec3("gravity", Vec3{0, 0, -9.81}, "three numbers [m/s2]");
  d.contact = read_contact(r.child("contact"));
  for (auto& g : r.list("particles")) {
    d.particles.push_back(read_group(g, d.domain, d.particles));
    for (std::size_t i = 0; i + 1 < d.particles.size(); ++i)
      if (d.particles[i].name == d.particles.back().name)
        g.fail("name", "a particle group name used once", d.particles.back().name);
  }
  d.skin = r.positive("skin", 0.25 * d.smallest_diameter(), "a positive number [m]");
  // Measured on the dense 38,000-grain specimen: 1.7-1.9 times faster sorted; below
  // 10,000 grains the default keeps the order the particles were made in.
  d.sort_interval = r.optional<int>("sort_interval", d.capacity() > 10000 ? 1000 : 0,
                                    "a whole number of DEM steps, 0 for never");
  if (d.sort_interval < 0)
    r.fail("sort_interval", "a whole number of DEM steps, 0 for never", fmt::format("{}", d.sort_interval));
  if (r.has("screen")) d.screen = read_screen(r.child("screen"), d.particles);
  d.bin_size = r.optional<double>("bin_size", 0.0, "a non-negative length [m], 0 for dem_proc's choice");
  if (!(d.bin_size >= 0))
    r.fail("bin_size", "a non-negative length [m], 0 for dem_proc's choice", fmt::format("{}", d.bin_size));
  d.measurement_inset = r.optional<double>("measurement_inset", d.largest_diameter(), "a non-negative length [m]");
  const auto size = d.domain.size();
  if (!(d.measurement_inset >= 0 && 2 * d.measurement_inset < *std::min_element(size.begin(), size.end())))
    r.fail("measurement_inset", "a non-negative length below half the DEM domain's smallest side",
           fmt::format("{}", d.measurement_inset));
  d.measurement_layers = r.optional<int>("measurement_layers", 5, "a whole number of layers from 1 to 100");
  if (d.measurement_layers < 1 || d.measurement_layers > 100)
    r.fail("measurement_layers", "a whole number of layers from 1 to 100", fmt::format("{}", d.measurement_layers));
  r.done();
  return d;
}

Boundary read_boundary(CaseReader r) {
  Boundary b;
  const auto kind = r.choice("type", "wall", {"wall", "velocity", "pressure"});
  b.kind = kind == "wall" ? BoundaryKind::Wall
         : kind == "velocity" ? BoundaryKind::Velocity : BoundaryKind::Pressure;
  if (b.kind != BoundaryKind::Wall)
    b.value = r.required<double>("value", kind == "velocity"
                                              ? "the superficial inflow velocity [m/s]"
                                              : "the pressure above hydrostatic [Pa]");
  r.done();
  return b;
}

void read_boundaries(CaseReader r, Boundaries& b) {
  for (Face f : kFaces)
    if (r.has(face_name(f))) b[static_cast<int>(f)] = read_boundary(r.child(face_name(f)));
  r.done();
}

// A fluid solver's own section: words it judges itself, so only bare words pass.
std::map<std::string, std::string> read_solver_words(CaseReader r, const FluidSolverInfo& solver) {
  std::map<std::string, std::string> out;
  for (const auto& [key, word] : solver.words) {
    const auto value = r.optional<std::string>(key, word.fallback, word.expected.c_str());
    if (value.empty() || !std::all_of(value.begin(), value.end(), [](unsigned char c) { return std::isalnum(c); }))
      r.fail(key, word.expected, fmt::format("'{}'", value));
    out[key] = value;
  }
  r.done();
  return out;
}

// A model chosen by name with parameters of its own (a drag law, a servo controller).
struct NamedModel {
  std::string name;
  std::map<std::string, double> parameters;
};
// Makes the model from its name and given parameters and gives every parameter it used;
// throws std::invalid_argument on one it does not have.
using ModelCheck = std::function<std::map<std::string, double>(const NamedModel&)>;

// `KEY: NAME`, or `KEY: {NAME_KEY: NAME, PARAMETER: number, ...}`; the resolved case holds
// every parameter the model used, defaults included.
NamedModel read_named_model(CaseReader& r, const std::string& key, const std::string& name_key,
                            const std::string& fallback, const std::vector<std::string>& names,
                            const ModelCheck& used_by) {
  NamedModel m;
  const bool bare = !r.has(key) || r.raw(key).IsScalar();
  std::optional<CaseReader> section;
  if (bare) {
    m.name = r.choice(key, fallback, names);
  } else {
    section.emplace(r.child(key));
    m.name = section->choice(name_key, fallback, names);
    m.parameters = section->numbers(name_key);
  }
  std::map<std::string, double> used;
  try {
    used = used_by(m);
  } catch (const std::invalid_argument& e) {
    r.fail(key, "the model's own parameters", e.what());
  }
  if (used.empty()) return m;
  if (!section) {
    r.raw(key) = YAML::Node(YAML::NodeType::Map);
    r.raw(key)[name_key] = m.name;
    section.emplace(r.child(key));
    section->choice(name_key, m.name, names);
  }
  section->set(used);
  m.parameters = used;
  return m;
}

DragSpec read_drag(CaseReader& r) {
  auto m = read_named_model(r, "drag", "law", "di_felice", drag_law_names(), [](const NamedModel& m) {
    std::map<std::string, double> used;
    make_drag_law(DragSpec{m.name, m.parameters}, &used);
    return used;
  });
  return {m.name, m.parameters};
}

std::vector<std::string> decomposing_solvers() {
  std::vector<std::string> out;
  for (const auto& name : fluid_solver_names())
    if (fluid_solver(name).decomposes) out.push_back(name);
  return out;
}

FluidSpec read_fluid(CaseReader r, const DemSpec& dem) {
  FluidSpec f{};
  f.solver = r.choice("solver", "native", fluid_solver_names());
  f.density = r.positive("density", 1000.0, "a positive number [kg/m3]");
  f.viscosity = r.positive("viscosity", 1.0e-3, "a positive number [Pa s]");
  f.domain = r.box("domain", dem.domain);
  const auto cells = r.required<std::vector<int>>("cells", "three positive whole numbers");
  if (cells.size() != 3 || *std::min_element(cells.begin(), cells.end()) <= 0)
    r.fail("cells", "three positive whole numbers", fmt::format("[{}]", fmt::join(cells, ", ")));
  if (static_cast<long>(cells[0]) * cells[1] * cells[2] > 20'000'000)
    r.fail("cells", "at most 20,000,000 cells", fmt::format("[{}]", fmt::join(cells, ", ")));
  f.cells = {cells[0], cells[1], cells[2]};
  f.timestep = r.positive("timestep", "a positive number [s]");
  f.drag = read_drag(r);
  f.force_treatment = r.choice("force_treatment", "implicit", {"explicit", "implicit"});
  f.porosity_floor = r.optional<double>("porosity_floor", 0.1, "a number in (0, 1)");
  if (!(f.porosity_floor > 0 && f.porosity_floor < 1))
    r.fail("porosity_floor", "a number in (0, 1)", fmt::format("{}", f.porosity_floor));
  f.no_slip_walls = r.choice("walls", "no_slip", {"no_slip", "slip"}) == "no_slip";
  read_boundaries(r.child_or_empty("boundaries"), f.boundaries);
  // Every solver's section is judged (a case may switch solvers with --set); the
  // chosen one's options are kept.
  for (const auto& name : fluid_solver_names()) {
    const auto solver = fluid_solver(name);
    if (solver.words.empty() && !r.has(name)) continue;
    auto words = read_solver_words(r.child_or_empty(name), solver);
    if (name == f.solver) f.options = std::move(words);
  }
  r.done();
  return f;
}

void check_fluid_boundaries(const Boundaries& b, const std::string& file, const std::string& where) {
  if (std::none_of(b.begin(), b.end(), [](const Boundary& x) { return x.kind == BoundaryKind::Pressure; }))
    throw CaseError(fmt::format("{}: {}: expected at least one face of type pressure (it fixes the "
                                "pressure level of the incompressible fluid), got none", file, where));
}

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

SeepageSpec read_seepage(CaseReader r) {
  SeepageSpec s{};
  s.hydraulic_gradient = r.positive("hydraulic_gradient", "a positive hydraulic gradient [-]");
  const bool down = r.choice("flow_direction", "down", {"down", "up"}) == "down";
  s.inlet = down ? Face::ZMax : Face::ZMin;
  s.outlet = down ? Face::ZMin : Face::ZMax;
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
  if (r.has("seepage")) {
    if (!s.fluid) r.fail("seepage", "a stage with fluid", "a stage without");
    s.seepage = read_seepage(r.child("seepage"));
    for (Face f : {s.seepage->inlet, s.seepage->outlet}) s.boundaries[static_cast<int>(f)] = {BoundaryKind::Pressure, 0};
  }
  s.screen = r.optional<bool>("screen", false, "true or false");
  // Off while a specimen is packed, so that the fines cannot fall through the skeleton.
  s.gravity = r.optional<bool>("gravity", true, "true or false");
  if (r.has("grain_growth")) s.grain_growth = read_grain_growth(r.child("grain_growth"), s.duration);
  s.friction = r.optional<double>("friction", dem.contact.friction, "a non-negative friction coefficient");
  if (!(s.friction >= 0)) r.fail("friction", "a non-negative friction coefficient", fmt::format("{}", s.friction));
  if (s.screen && s.seepage && dem.screen && dem.screen->face != s.seepage->outlet)
    r.fail("screen",
           fmt::format("a screen on the seepage outlet {0} (dem.screen.face: {0}), where the fines leave",
                       face_name(s.seepage->outlet)),
           fmt::format("dem.screen.face {}", face_name(dem.screen->face)));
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

// `a.b[2].c=value` or `a.b.2.c=value`: walks or creates the path, the value parsed as YAML.
void apply_override(YAML::Node root, const std::string& text, const std::string& file) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw CaseError(fmt::format("--set {}: expected key=value", text));
  std::string path = text.substr(0, eq);
  std::replace(path.begin(), path.end(), '[', '.');
  path.erase(std::remove(path.begin(), path.end(), ']'), path.end());
  std::vector<std::string> keys;
  for (std::size_t start = 0;;) {
    const auto dot = path.find('.', start);
    keys.push_back(path.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    YAML::Node cur = chain.back();
    if (cur.IsSequence()) {
      std::size_t idx = 0;
      try { idx = std::stoul(keys[i]); } catch (...) { idx = cur.size(); }
      if (idx >= cur.size())
        throw CaseError(fmt::format("{}: --set {}: '{}' is not an index of that list", file, text, keys[i]));
      chain.push_back(cur[idx]);
    } else {
      chain.push_back(cur[keys[i]]);
    }
  }
  YAML::Node value;
  try {
    value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw CaseError(fmt::format("--set {}: the value is not valid YAML ({})", text, e.msg));
  }
  YAML::Node parent = chain.back();
  if (parent.IsSequence()) {
    std::size_t idx = 0;
    try { idx = std::stoul(keys.back()); } catch (...) { idx = parent.size(); }
    if (idx >= parent.size())
      throw CaseError(fmt::format("{}: --set {}: '{}' is not an index of that list", file, text, keys.back()));
    parent[idx] = value;
  } else {
    parent[keys.back()] = value;
  }
}

}  // namespace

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

std::size_t Case::branch_point() const {
  const auto it = std::find_if(stages.begin(), stages.end(), [](const StageSpec& s) { return s.per_confining_pressure; });
  return static_cast<std::size_t>(it - stages.begin());
}

TransportSpec read_transport(CaseReader r) {
  TransportSpec t;
  t.kind = r.choice("kind", "shared_memory", {"shared_memory", "tcp"});
  // Loopback unless the case names an interface: nothing else can reach a run by default.
  t.interface = r.optional<std::string>("interface", "127.0.0.1", "an IPv4 address, e.g. 10.0.0.1");
  in_addr address{};
  if (::inet_pton(AF_INET, t.interface.c_str(), &address) != 1)
    r.fail("interface", "an IPv4 address, e.g. 10.0.0.1", t.interface);
  r.done();
  return t;
}

ProcessSpec read_process(CaseReader r) {
  ProcessSpec p;
  p.ranks = r.optional<int>("ranks", 1, "a whole number of MPI ranks, at least 1");
  if (p.ranks < 1) r.fail("ranks", "a whole number of MPI ranks, at least 1", fmt::format("{}", p.ranks));
  if (!r.has("launcher")) {  // written as [] in the resolved case, which reads back the same
    YAML::Node none(YAML::NodeType::Sequence);
    none.SetStyle(YAML::EmitterStyle::Flow);
    r.raw("launcher") = none;
  }
  p.launcher = r.optional<std::vector<std::string>>("launcher", {}, "a list of words, e.g. [ip, netns, exec, b]");
  if (std::any_of(p.launcher.begin(), p.launcher.end(), [](const std::string& w) { return w.empty(); }))
    r.fail("launcher", "a list of non-empty words", fmt::format("[{}]", fmt::join(p.launcher, ", ")));
  r.done();
  return p;
}

std::uint64_t Case::segment_slots() const { return std::max<std::uint64_t>(1, dem.capacity()); }
std::uint64_t Case::segment_cells() const { return fluid ? fluid->cell_count() : 0; }

namespace {

// The case file's YAML with the overrides applied.
YAML::Node read_root(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  const std::string file = path.string();
  if (!std::filesystem::is_regular_file(path)) throw CaseError(fmt::format("{}: no such case file", file));
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw CaseError(fmt::format("{}: not valid YAML: {}", file, e.what()));
  }
  if (!root.IsMap()) throw CaseError(fmt::format("{}: expected a mapping of keys at the top level", file));
  for (const auto& o : overrides) apply_override(root, o, file);
  return root;
}

}  // namespace

std::vector<std::string> skips_after(const std::filesystem::path& path, const std::vector<std::string>& overrides,
                                     const std::string& last) {
  const YAML::Node stages = read_root(path, overrides)["stages"];
  std::vector<std::string> names;
  for (std::size_t i = 0; stages.IsSequence() && i < stages.size(); ++i)
    names.push_back(stages[i]["name"] && stages[i]["name"].IsScalar() ? stages[i]["name"].Scalar() : "");
  const auto it = std::find(names.begin(), names.end(), last);
  if (it == names.end())
    throw CaseError(fmt::format("--until {}: {} has no stage of that name (its stages: {})", last, path.string(),
                                fmt::join(names, ", ")));
  std::vector<std::string> skips;
  for (auto i = static_cast<std::size_t>(it - names.begin()) + 1; i < names.size(); ++i)
    skips.push_back(fmt::format("stages[{}].skip=true", i));
  return skips;
}

Case load_case(const std::filesystem::path& path, const std::vector<std::string>& overrides,
               ActionSections sections) {
  const std::string file = path.string();
  YAML::Node root = read_root(path, overrides);
  CaseReader top(root, "", file);
  Case c;
  c.source = path;
  c.name = top.optional<std::string>("name", path.stem().string(), "a run name");
  c.dem = read_dem(top.child("dem"));
  if (top.has("fluid")) c.fluid = read_fluid(top.child("fluid"), c.dem);
  CaseReader coupling = top.child_or_empty("coupling");
  c.coupling_interval = coupling.optional<int>("interval", 100, "a positive whole number of DEM steps");
  if (c.coupling_interval <= 0)
    coupling.fail("interval", "a positive whole number of DEM steps", fmt::format("{}", c.coupling_interval));
  coupling.done();
  CaseReader sup = top.child_or_empty("supervision");
  c.supervision.reply_timeout = sup.positive("reply_timeout", 600.0, "a positive number [s]");
  c.supervision.checkpoint_interval = sup.positive("checkpoint_interval", 600.0, "a positive wall time [s]");
  sup.done();
  c.transport = read_transport(top.child_or_empty("transport"));
  CaseReader processes = top.child_or_empty("processes");
  c.dem_process = read_process(processes.child_or_empty("dem"));
  c.fluid_process = read_process(processes.child_or_empty("fluid"));
  for (const auto& [name, process] : {std::pair{"dem", &c.dem_process}, {"fluid", &c.fluid_process}})
    if (process->ranks > 1 && c.transport.kind == "tcp")
      processes.fail(name, "ranks: 1 with transport kind tcp (the ranks share the arrays through shared memory)",
                     fmt::format("ranks: {}", process->ranks));
  if (c.fluid_process.ranks > 1 && (!c.fluid || !fluid_solver(c.fluid->solver).decomposes))
    processes.fail("fluid", fmt::format("ranks: 1 unless fluid.solver is {} (a solver that decomposes its mesh)",
                                        fmt::join(decomposing_solvers(), " or ")),
                   fmt::format("ranks: {}", c.fluid_process.ranks));
  processes.done();
  if (top.has("confining_pressures")) {
    c.confining_pressures = top.required<std::vector<double>>("confining_pressures", "a list of positive stresses [Pa]");
    if (std::any_of(c.confining_pressures.begin(), c.confining_pressures.end(), [](double p) { return !(p > 0); }))
      top.fail("confining_pressures", "a list of positive stresses [Pa]",
               fmt::format("[{}]", fmt::join(c.confining_pressures, ", ")));
  }
  std::set<std::string> names;
  bool branches = false;  // a stage per confining pressure, skipped or not
  for (auto& s : top.list("stages")) {
    // `skip: true` leaves a stage out (e.g. seepage, for the specimen before erosion).
    const bool skip = s.optional<bool>("skip", false, "true or false");
    StageSpec stage = read_stage(s, c.dem, c.fluid, c.coupling_interval, c.confining_pressures, skip);
    branches = branches || stage.per_confining_pressure;
    read_action_sections(s, c, stage, sections);
    if (!names.insert(stage.name).second) s.fail("name", "a stage name used once", stage.name);
    if (stage.fluid && !skip) check_fluid_boundaries(stage.boundaries, file, s.path() + ".boundaries");
    if (!skip) c.stages.push_back(stage);
  }
  if (c.stages.empty()) top.fail("stages", "at least one stage without skip: true", "none");
  if (!c.confining_pressures.empty() && !branches)
    top.fail("confining_pressures", "a stage with servo target_stress: confining to use them", "none");
  for (std::size_t i = 1; i < c.stages.size(); ++i)
    if (c.stages[i].grain_growth)
      top.fail(fmt::format("stage '{}'", c.stages[i].name),
               "grain_growth in the first stage only (the grains are placed at its initial_scale)",
               fmt::format("stage {} of the run", i + 1));
  check_stage_order(c, top);
  top.done();

  YAML::Emitter out;
  out << root;
  c.resolved_yaml = out.c_str();
  return c;
}

}  // namespace cfddem
