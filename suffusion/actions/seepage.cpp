// Seepage through the specimen: the inlet face takes i rho_f |g| L above hydrostatic, L
// the specimen's length between its walls as the stage begins, the outlet 0; the rows
// get the flow rate and the permeability k = Q / (A i) [cm/s], A the specimen's
// cross-section, and beside it what Ergun's law gives for the specimen's void ratio and
// grains at that flow, with the flow's Reynolds number. Its section, `seepage`:
// {hydraulic_gradient, flow_direction: down | up}; the fluid's z faces become its inlet
// and outlet (pressure faces), and a screen open in the stage must be on the outlet.
#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "stage_action.hpp"

namespace cfddem {

namespace {

// The Sauter mean diameter sum(d^3) / sum(d^2) of the grains in the simulation [m]: the
// diameter of Ergun's law for a mix (it keeps the grains' surface per volume).
double sauter_diameter(const DemSpec& dem, const observables::DemState& state) {
  double cubes = 0, squares = 0;
  for (const auto& g : dem.particles) {
    const auto it = state.groups.find(g.name);
    const double count = it == state.groups.end() ? 0.0 : it->second.count;
    cubes += count * std::pow(g.diameter, 3);
    squares += count * g.diameter * g.diameter;
  }
  return squares > 0 ? cubes / squares : 0.0;
}

// Ergun's law at superficial velocity U through a bed of porosity n and grain diameter d:
// the hydraulic gradient's viscous and inertial parts [-].
struct ErgunGradient {
  double viscous, inertial;
};
ErgunGradient ergun_gradient(double velocity, double porosity, double diameter, const FluidSpec& fluid,
                             double gravity) {
  const double n = porosity, weight = fluid.density * gravity;
  return {150 * fluid.viscosity * (1 - n) * (1 - n) * velocity / (n * n * n * diameter * diameter) / weight,
          1.75 * fluid.density * (1 - n) * velocity * velocity / (n * n * n * diameter) / weight};
}

struct SeepageSpec {
  double hydraulic_gradient;  // [-]
  Face inlet, outlet;
};

SeepageSpec read_seepage(CaseReader& r, const Case& c, const StageSpec& stage) {
  if (!stage.fluid) r.fail_here("a stage with fluid (seepage is the fluid's flow)");
  SeepageSpec s{};
  s.hydraulic_gradient = r.positive("hydraulic_gradient", "a positive hydraulic gradient [-]");
  const bool down = r.choice("flow_direction", "down", {"down", "up"}) == "down";
  s.inlet = down ? Face::ZMax : Face::ZMin;
  s.outlet = down ? Face::ZMin : Face::ZMax;
  if (stage.screen && c.dem.screen && c.dem.screen->face != s.outlet)
    r.fail_beside("screen",
                  fmt::format("a screen on the seepage outlet {0} (dem.screen.face: {0}), where the fines leave",
                              face_name(s.outlet)),
                  fmt::format("dem.screen.face {}", face_name(c.dem.screen->face)));
  return s;
}

void pressure_faces(const std::any& value, Boundaries& boundaries) {
  const auto& s = std::any_cast<const SeepageSpec&>(value);
  for (Face f : {s.inlet, s.outlet}) boundaries[static_cast<int>(f)] = {BoundaryKind::Pressure, 0};
}

// The inlet's pressure is set at run time, at most i rho g over the DEM domain's height:
// the speed it could drive through a clear fluid.
double driven_speed(const Case& c, const std::any& value) {
  const auto& s = std::any_cast<const SeepageSpec&>(value);
  return std::sqrt(2 * s.hydraulic_gradient * norm(c.dem.gravity) * c.dem.domain.size()[face_axis(s.inlet)]);
}

class Seepage final : public StageAction {
 public:
  Seepage(const SeepageSpec& spec, const ActionContext& c)
      : spec_(spec), dem_(c.c.dem), fluid_(*c.c.fluid), gravity_(norm(c.c.dem.gravity)) {
    const int a = face_axis(spec_.inlet);
    const double length = c.start.size[a];
    inlet_pressure_ = spec_.hydraulic_gradient * fluid_.density * gravity_ * length;
    c.log.info("  seepage: i = {:g} over L = {:.4g} m: {} at {:.5g} Pa above hydrostatic, {} at 0",
               spec_.hydraulic_gradient, length, face_name(spec_.inlet), inlet_pressure_, face_name(spec_.outlet));
  }

  void fluid_pressures(std::map<std::string, double>& pressures) const override {
    pressures[face_name(spec_.inlet)] = inlet_pressure_;
    pressures[face_name(spec_.outlet)] = 0;
  }

  void record(const RowInputs& in, Observables& row) override {
    const double flow = in.fluid->inflow[static_cast<int>(spec_.inlet)];
    const double area = in.box.cross_section(face_axis(spec_.inlet));
    const double velocity = flow / area;
    row["seepage.hydraulic_gradient"] = spec_.hydraulic_gradient;
    row["seepage.flow_rate"] = flow;
    row["seepage.superficial_velocity"] = velocity;
    const double permeability = 100 * velocity / spec_.hydraulic_gradient;
    row["seepage.permeability_cm_per_s"] = permeability;
    record_ergun(in, velocity, permeability, row);
  }

 private:
  // Ergun's permeability U / i_Ergun(U) at the measured flow, with the wall box's void
  // ratio (record_specimen wrote it into the row first) and the grains' Sauter diameter;
  // the Reynolds number rho U d / mu; and the share of Ergun's gradient that is inertial
  // (Darcy's law holds where it is small).
  void record_ergun(const RowInputs& in, double velocity, double permeability, Observables& row) const {
    const auto void_ratio = row.find("specimen.void_ratio");
    if (void_ratio == row.end()) throw std::logic_error("a seepage row without the specimen's void ratio");
    const double porosity = void_ratio->second / (1 + void_ratio->second);
    const double diameter = sauter_diameter(dem_, in.dem);
    const double speed = std::abs(velocity);
    const ErgunGradient ergun = ergun_gradient(speed, porosity, diameter, fluid_, gravity_);
    const double gradient = ergun.viscous + ergun.inertial;
    row["seepage.sauter_diameter"] = diameter;
    row["seepage.reynolds_number"] = fluid_.density * speed * diameter / fluid_.viscosity;
    // At no flow, Ergun's viscous limit.
    const double ergun_permeability =
        100 * (gradient > 0 ? speed / gradient : 1 / ergun_gradient(1, porosity, diameter, fluid_, gravity_).viscous);
    row["seepage.ergun_permeability_cm_per_s"] = ergun_permeability;
    row["seepage.ergun_inertial_share"] = gradient > 0 ? ergun.inertial / gradient : 0.0;
    row["seepage.permeability_over_ergun"] = std::abs(permeability) / ergun_permeability;
  }

  SeepageSpec spec_;
  const DemSpec& dem_;
  const FluidSpec& fluid_;
  double gravity_;         // [m/s2]
  double inlet_pressure_;  // [Pa] above hydrostatic
};

// The case reader allows seepage only in a stage with fluid.
const SectionActionRegistration<SeepageSpec> registration{
    "seepage", {read_seepage, nullptr, pressure_faces, driven_speed},
    [](const SeepageSpec& spec, const ActionContext& c) { return std::make_unique<Seepage>(spec, c); }};

}  // namespace

}  // namespace cfddem
