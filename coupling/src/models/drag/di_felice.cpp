// Di Felice (1994) drag, the reference paper's eq. (5):
//   f = 1/8 Cd rho pi d^2 |u_r| u_r n^(1 - chi),  Re = n rho d |u_r| / mu,
//   Cd = (0.63 + 4.8 / sqrt(Re))^2,  chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2),
// with u_r the interstitial slip velocity (so n u_r is the superficial one in Re).
// That f is the *total* fluid force on a particle in a bed (it matches Ergun; see
// tests/integration/packed_bed); the drag part of the model-A split is n f, hence
// K = 1/8 Cd |u_r| rho pi d^2 n^(2 - chi).
#include <cmath>

#include "cfddem/models/drag.hpp"

namespace cfddem {

namespace {

struct DiFeliceDrag final : DragLaw {
  double coefficient(const DragQuery& q) const override;
};

double DiFeliceDrag::coefficient(const DragQuery& q) const {
  const double n = q.porosity;
  const double u = q.slip_speed;
  // Cd |u_r| written so that it stays finite as Re -> 0 (Cd diverges, the force does not).
  const double nu_over = q.viscosity / (n * q.fluid_density * q.diameter);
  const double cd_speed = std::pow(0.63 * std::sqrt(u) + 4.8 * std::sqrt(nu_over), 2);
  const double reynolds = std::max(n * q.fluid_density * q.diameter * u / q.viscosity, 1e-12);
  const double chi = 3.7 - 0.65 * std::exp(-0.5 * std::pow(1.5 - std::log10(reynolds), 2));
  return 0.125 * cd_speed * q.fluid_density * M_PI * q.diameter * q.diameter * std::pow(n, 2.0 - chi);
}

const Registration<DragLaws> registration{drag_laws(), "di_felice",
                                          [](ModelParameters&) { return std::make_unique<DiFeliceDrag>(); }};

}  // namespace

}  // namespace cfddem
