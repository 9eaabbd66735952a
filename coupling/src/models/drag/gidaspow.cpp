// Gidaspow's drag (Gidaspow 1994, Multiphase Flow and Fluidization): Ergun's packed-bed
// law below a switch porosity, Wen and Yu's dilute law above it. Both are written for
// the exchange coefficient beta [kg/(m3 s)] of the two-fluid equations with the
// pressure gradient kept apart, which is model A's split, so one particle's K is
// beta V_p / (1 - n). Parameters: Ergun's viscous and inertial constants (150 and 1.75;
// Macdonald's 180 and 1.8 for rougher grains) and the switch porosity (0.8). The law
// jumps at the switch; Di Felice's (di_felice) is smooth.
#include <algorithm>
#include <cmath>

#include "cfddem/models/drag.hpp"
#include "cfddem/case/geometry.hpp"

namespace cfddem {

namespace {

class GidaspowDrag final : public DragLaw {
 public:
  explicit GidaspowDrag(ModelParameters& p)
      : viscous_(p.number("viscous_coefficient", 150.0)),
        inertial_(p.number("inertial_coefficient", 1.75)),
        switch_porosity_(p.number("switch_porosity", 0.8)) {
    if (!(viscous_ > 0 && inertial_ >= 0 && switch_porosity_ > 0 && switch_porosity_ <= 1))
      throw std::invalid_argument(
          "drag law gidaspow needs viscous_coefficient > 0, inertial_coefficient >= 0, switch_porosity in (0, 1]");
  }
  double coefficient(const DragQuery& q) const override;

 private:
  double viscous_, inertial_, switch_porosity_;
};

// beta / (1 - n), so that a lone grain (n -> 1) keeps a finite coefficient.
double exchange_per_solid(const DragQuery& q, double viscous, double inertial, double switch_porosity) {
  const double n = q.porosity, d = q.diameter;
  if (n < switch_porosity)
    return viscous * (1 - n) * q.viscosity / (n * d * d) + inertial * q.fluid_density * q.slip_speed / d;
  const double reynolds = std::max(n * q.fluid_density * d * q.slip_speed / q.viscosity, 1e-12);
  // Cd |u_r| with Cd = 24 / Re (1 + 0.15 Re^0.687), 0.44 past Re = 1000; finite as Re -> 0.
  const double cd_speed = reynolds < 1000
                              ? 24 * q.viscosity / (n * q.fluid_density * d) * (1 + 0.15 * std::pow(reynolds, 0.687))
                              : 0.44 * q.slip_speed;
  return 0.75 * cd_speed * n * q.fluid_density / d * std::pow(n, -2.65);
}

double GidaspowDrag::coefficient(const DragQuery& q) const {
  return exchange_per_solid(q, viscous_, inertial_, switch_porosity_) * sphere_volume(q.diameter / 2);
}

const Registration<DragLaws> registration{drag_laws(), "gidaspow",
                                          [](ModelParameters& p) { return std::make_unique<GidaspowDrag>(p); }};

}  // namespace

}  // namespace cfddem
