#include "readers.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include "cfddem/models/drag.hpp"
#include "cfddem/models/fluid_solvers.hpp"

namespace cfddem {

namespace {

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

}  // namespace

void read_boundaries(CaseReader r, Boundaries& b) {
  for (Face f : kFaces)
    if (r.has(face_name(f))) b[static_cast<int>(f)] = read_boundary(r.child(face_name(f)));
  r.done();
}

namespace {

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

DragSpec read_drag(CaseReader& r) {
  auto m = read_named_model(r, "drag", "law", "di_felice", drag_law_names(), [](const NamedModel& m) {
    std::map<std::string, double> used;
    make_drag_law(DragSpec{m.name, m.parameters}, &used);
    return used;
  });
  return {m.name, m.parameters};
}

}  // namespace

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

}  // namespace cfddem
