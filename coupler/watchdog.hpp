// The limits a run is checked against while it runs: after every interval the run stops
// where it has left the range in which its methods hold, naming what it saw and the
// limits of `cfddem check` the case crosses.
#pragma once

#include <map>
#include <string>

#include "cfddem/case/case.hpp"
#include "cfddem/wire/observables.hpp"
#include "cfddem/wire/segment.hpp"

namespace cfddem {

// The share of the particles' volume the porosity field may lose to its floor.
inline constexpr double kMostClippedSolid = 0.05;

class Watchdog {
 public:
  explicit Watchdog(const Case& c);
  // `wall_speed`: the fastest the stage moves a wall [m/s]; `fluid`: the fluid's state
  // after the interval, nullptr in a stage without fluid.
  void check_interval(const StageSpec& stage, double wall_speed, const observables::DemState& dem,
                      const observables::FluidState* fluid, const Segment& segment) const;
  // Every value of a row must be finite.
  void check_row(const std::map<std::string, double>& row, const StageSpec& stage, double time) const;

 private:
  void check_fluid(const StageSpec& stage, double speed, double wall_speed, const observables::FluidState& fluid,
                   const Segment& segment) const;
  [[noreturn]] void unstable(const StageSpec& stage, double time, const std::string& what) const;

  const Case& case_;
  double settling_speed_;  // the fastest terminal velocity of any group alone in the fluid [m/s], 0 without one
};

// The fastest grain relative to the fluid at it [m/s], from the last exchange.
double largest_slip(const Segment& segment);

}  // namespace cfddem
