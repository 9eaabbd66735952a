// What a case will cost before it runs (`cfddem check`): per stage, the DEM steps, the
// particle-steps, and the wall time and core-hours at DEM rates measured on this kind of
// specimen. The DEM is nearly all of a run's cost (docs/cost.md: the fluid and the
// exchanges are under 1 % at the paper's interval), so the estimate counts particle-steps.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "cfddem/case.hpp"

namespace cfddem {

// Particle-steps per second of wall time for one DEM process on one core, in stages
// without and with fluid (the latter's wall time holds the fluid's and the exchanges').
struct DemRates {
  double dry;
  double with_fluid;
  std::string measured_on;  // where the numbers come from
};

// The rate file the benchmarks write (scripts/measure_rates.py): `path`, else
// $CFDDEM_RATES, else ~/.local/share/cfddem/rates.json; without any, the rates measured
// on the dense paper-size specimen (docs/cost.md).
DemRates load_rates(const std::filesystem::path& path = {});
std::filesystem::path default_rates_path();

// One stage as the run plans it: a stage run once per confining pressure, once per branch.
struct StageCost {
  std::string stage;          // its label, e.g. shear_100kPa
  double steps;               // DEM steps
  double particles;           // at most: every slot the case fills (eroded grains leave)
  double particle_steps;
  double wall_seconds;        // its DEM ranks sharing the work evenly
  double core_hours;          // the DEM's ranks and, with fluid, the fluid's for the wall time
};

std::vector<StageCost> estimate_cost(const Case& c, const DemRates& rates);

}  // namespace cfddem
