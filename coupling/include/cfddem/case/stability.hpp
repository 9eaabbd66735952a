// Stability figures of a case, computed before a run (`cfddem check`) and logged by `run`.
#pragma once

#include <string>
#include <vector>

#include "cfddem/case/case.hpp"
#include "cfddem/models/drag.hpp"

namespace cfddem {

struct Finding {
  std::string name;         // what is measured
  double value;             // the case's figure
  double limit;             // where trouble starts
  bool ok;
  std::string explanation;  // what it means and what to change
  // A stability limit: past it `cfddem check` exits 1. An accuracy bound only warns
  // (the run is sound, its result may depend on the setting).
  bool stability = true;
};

// What to change, said only where a figure is near its limit or past it (`far_inside`
// false: "; " and the text, else nothing): a line that is always there stops being read.
inline std::string advice(bool far_inside, const std::string& what) { return far_inside ? "" : "; " + what; }
inline constexpr double kNearLimit = 0.8;  // of a limit from below, 1 / of one from above

// Rayleigh time step of a sphere [s]: pi r sqrt(rho/G) / (0.1631 nu + 0.8766).
double rayleigh_step(double radius, double density, double youngs_modulus, double poisson_ratio);
// The smallest over the case's grains at this modulus and density scale.
double smallest_rayleigh_step(const DemSpec& dem, double youngs_modulus, double density_scale);

// Settling speed of a sphere alone in still fluid (n = 1) from the drag law [m/s].
double terminal_velocity(const DragLaw& law, double diameter, double particle_density,
                         double fluid_density, double viscosity, double gravity);

std::vector<Finding> stability_report(const Case& c);

}  // namespace cfddem
