// What a case will cost before it runs (`cfddem check`, and the log of `cfddem run`):
// per stage, the DEM steps, the particle-steps, and the wall time and core-hours at DEM
// rates measured on this kind of specimen. The DEM is nearly all of a run's cost
// (docs/cost.md: the fluid and the exchanges are under 1 % at the paper's interval), so
// the estimate counts particle-steps. Two figures per stage: the upper bound (the stage
// runs its whole duration) and the expected cost (a stage with an end rule runs as long,
// and every stage as fast, as the same stage ran in earlier runs the rate file records).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cfddem/case/case.hpp"
#include "stage_plan.hpp"

namespace cfddem {

// How long one stage ran in an earlier run (scripts/measure_rates.py collects them from
// the runs' summaries).
struct StageLength {
  std::string settings;  // stage_settings() of the stage that ran
  double particles;      // the case's particles (DemSpec::capacity), the size it ran at
  double length;         // simulated seconds it ran [s]
  bool ended_by_rule;    // false: it ran its whole duration (its rule, if any, never fired)
  std::string run;
  int ranks = 1;         // its DEM's ranks
  double rate = 0;       // particle-steps per DEM core-second it ran at (0: not measured)
};

// Particle-steps per second of wall time per DEM core, in stages without and with fluid
// (the latter's wall time holds the fluid's and the exchanges').
struct DemRates {
  double dry;
  double with_fluid;
  std::string measured_on;  // where the numbers come from
  // Per DEM core on runs whose DEM had that many ranks (one rank's rates are dry and
  // with_fluid); a rank count not measured shares the one-rank rates evenly.
  std::map<int, std::pair<double, double>> per_rank = {};
  std::vector<StageLength> lengths = {};
};

// The rate file the benchmarks write (scripts/measure_rates.py): `path`, else
// $CFDDEM_RATES, else ~/.local/share/cfddem/rates.json; without any, the rates measured
// on the dense paper-size specimen (docs/cost.md) and no stage lengths.
DemRates load_rates(const std::filesystem::path& path = {});
std::filesystem::path default_rates_path();

// What decides how long a planned stage runs, as one line: its resolved settings without
// its name, duration, skip, output, coupling interval and DEM settings (a converged step
// does not change how long a rule takes to fire), and its branch's value. Equal for
// the same stage of cases that differ in size or numerics only.
std::string stage_settings(const Case& c, const PlannedStage& planned);

// One stage as the run plans it: a stage run once per branch, once in each.
struct StageCost {
  std::string stage;          // its label, e.g. shear_100kPa
  double steps;               // DEM steps over its whole duration
  double particles;           // at most: every slot the case fills (grains removed beyond a screen leave)
  double particle_steps;
  double wall_seconds;        // its DEM ranks sharing the work, at the stage's own rate where measured
  double core_hours;          // the DEM's ranks and, with fluid, the fluid's for the wall time
  double expected_seconds;    // simulated time it is expected to run [s]
  double expected_wall_seconds;
  double expected_core_hours;
  std::string length_basis;   // where the expected length and rate come from: measured, extrapolated, or assumed
};

std::vector<StageCost> estimate_cost(const Case& c, const DemRates& rates);

// The cores a stage occupies: the DEM's ranks, and the fluid's in a stage with fluid.
int stage_cores(const Case& c, const StageSpec& s);

}  // namespace cfddem
