// Seepage through the specimen: the inlet face takes i rho_f |g| L above hydrostatic, L
// the specimen's length between its walls as the stage begins, the outlet 0; the rows
// get the flow rate and the permeability k = Q / (A i) [cm/s], A the specimen's
// cross-section (stage key `seepage`).
#include <fmt/format.h>

#include <cmath>

#include "stage_action.hpp"

namespace cfddem {

namespace {

class Seepage final : public StageAction {
 public:
  explicit Seepage(const ActionContext& c) : spec_(*c.stage.seepage) {
    const int a = face_axis(spec_.inlet);
    const double length = c.start.size[a];
    inlet_pressure_ = spec_.hydraulic_gradient * c.c.fluid->density * norm(c.c.dem.gravity) * length;
    c.log.info("  seepage: i = {:g} over L = {:.4g} m: {} at {:.5g} Pa above hydrostatic, {} at 0",
               spec_.hydraulic_gradient, length, face_name(spec_.inlet), inlet_pressure_, face_name(spec_.outlet));
    const double fluid_section = c.c.fluid->domain.volume() / c.c.fluid->domain.size()[a];
    if (std::abs(c.start.cross_section(a) / fluid_section - 1) > 0.01)
      c.log.warn(
          "  seepage: the specimen's cross-section ({:.4g} m2) differs from the fluid domain's ({:.4g} m2): "
          "the fluid does not see the DEM walls, so part of the flow bypasses the specimen",
          c.start.cross_section(a), fluid_section);
  }

  void fluid_pressures(std::map<std::string, double>& pressures) const override {
    pressures[face_name(spec_.inlet)] = inlet_pressure_;
  }

  void record(const RowInputs& in, Observables& row) override {
    const double flow = in.fluid->inflow[static_cast<int>(spec_.inlet)];
    const double area = in.box.cross_section(face_axis(spec_.inlet));
    row["seepage.hydraulic_gradient"] = spec_.hydraulic_gradient;
    row["seepage.flow_rate"] = flow;
    row["seepage.superficial_velocity"] = flow / area;
    row["seepage.permeability_cm_per_s"] = 100 * flow / (area * spec_.hydraulic_gradient);
  }

 private:
  SeepageSpec spec_;
  double inlet_pressure_;  // [Pa] above hydrostatic
};

// The case reader allows seepage only in a stage with fluid.
const StageActionRegistration registration{stage_actions(), "seepage", [](const ActionContext& c) {
                                             return c.stage.seepage ? std::make_unique<Seepage>(c) : nullptr;
                                           }};

}  // namespace

}  // namespace cfddem
