#include "watchdog.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cfddem/models/drag.hpp"
#include "cfddem/case/stability.hpp"

namespace cfddem {

namespace {

double largest_settling_speed(const Case& c) {
  if (!c.fluid) return 0;
  const auto law = make_drag_law(c.fluid->drag);
  double u = 0;
  for (const auto& g : c.dem.particles)
    u = std::max(
        u, terminal_velocity(*law, g.diameter, g.density, c.fluid->density, c.fluid->viscosity, norm(c.dem.gravity)));
  return u;
}

}  // namespace

Watchdog::Watchdog(const Case& c) : case_(c), settling_speed_(largest_settling_speed(c)) {}

double largest_slip(const Segment& segment) {
  const auto& s = segment.slots();
  double largest = 0;
  for (std::uint64_t k = 0; k < segment.capacity(); ++k) {
    if (!s.alive[k]) continue;
    const double* v = s.velocity + 3 * k;
    const double* u = s.fluid_velocity + 3 * k;
    largest = std::max(largest, std::hypot(v[0] - u[0], v[1] - u[1], v[2] - u[2]));
  }
  return largest;
}

// A grain that moves more than a tenth of the smallest radius in one DEM step; then the
// fluid's own limits.
void Watchdog::check_interval(const StageSpec& stage, double wall_speed, const observables::DemState& dem,
                              const observables::FluidState* fluid, const Segment& segment) const {
  const double speed = dem.max_particle_speed;
  const double limit = 0.1 * 0.5 * case_.dem.smallest_diameter() / stage.dem.timestep;
  if (!std::isfinite(speed) || speed > limit)
    unstable(stage, dem.time,
             fmt::format("a grain moves at {:.3g} m/s, more than a tenth of the smallest radius "
                         "per DEM step ({:.3g} m/s)",
                         speed, limit));
  if (fluid) check_fluid(stage, speed, wall_speed, *fluid, segment);
}

// A porosity field that lost more than 5 % of the solid to its floor, (a solver whose
// convection is explicit) a fluid Courant number above 1, or a grain far faster than
// anything in the fluid could drive it or slipping past the fluid far faster than it
// settles.
void Watchdog::check_fluid(const StageSpec& stage, double speed, double wall_speed,
                           const observables::FluidState& fluid, const Segment& segment) const {
  const double time = segment.header().dem_time;
  // Cells much smaller than the grains: the porosity floor clips whole cells inside them,
  // and the drag and buoyancy the fluid applies no longer match the particles' volume.
  if (fluid.clipped_solid_share > kMostClippedSolid)
    unstable(stage, time,
             fmt::format("the porosity field holds {:.1f} % less solid than the particles (the cells are "
                         "so small that the porosity floor clips them; at most {:.0f} % is allowed)",
                         100 * fluid.clipped_solid_share, 100 * kMostClippedSolid));
  if (fluid.explicit_convection && (!std::isfinite(fluid.courant) || fluid.courant > 1))
    unstable(stage, time,
             fmt::format("the fluid's Courant number is {:.3g}, above 1 (its convection is explicit)", fluid.courant));
  // In a fluid no grain outruns, by far, its settling speed plus the fluid and the walls;
  // nor slips past the fluid around it much faster than it settles (explicit forces
  // past their interval drag grain and fluid into a growing oscillation together).
  const double reach = settling_speed_ + fluid.max_fluid_speed + wall_speed;
  if (speed > 10 * reach)
    unstable(stage, time,
             fmt::format("a grain moves at {:.3g} m/s, more than ten times its settling speed plus the "
                         "fluid's and the walls' ({:.3g} m/s)",
                         speed, reach));
  const double slip = largest_slip(segment);
  if (slip > 10 * settling_speed_)
    unstable(stage, time,
             fmt::format("a grain slips past the fluid at {:.3g} m/s, more than ten times the fastest "
                         "settling speed ({:.3g} m/s)",
                         slip, settling_speed_));
}

void Watchdog::check_row(const std::map<std::string, double>& row, const StageSpec& stage, double time) const {
  for (const auto& [k, v] : row)
    if (!std::isfinite(v)) unstable(stage, time, fmt::format("{} is no longer finite", k));
}

// Names the limits of `cfddem check` this case crosses, with what to change.
void Watchdog::unstable(const StageSpec& stage, double time, const std::string& what) const {
  std::string crossed;
  for (const auto& f : stability_report(case_))
    if (!f.ok) crossed += fmt::format("\n  {}: {:.3g} (limit {:.3g}): {}", f.name, f.value, f.limit, f.explanation);
  throw std::runtime_error(
      fmt::format("stage {}: the run became unstable at t = {:.6g} s: {}.{}", stage.name, time, what,
                  crossed.empty() ? " None of the limits `cfddem check` knows is crossed; lower dem.timestep and "
                                    "coupling.interval"
                                  : " Limits this case crosses:" + crossed));
}

}  // namespace cfddem
