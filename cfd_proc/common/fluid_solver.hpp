// What every fluid solver provides to the common protocol loop (serve.hpp).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cfddem/case/case.hpp"
#include "cfddem/wire/observables.hpp"

namespace cfddem::cfd {

class FluidSolver {
 public:
  virtual ~FluidSolver() = default;
  // `dem_walls`: where the DEM's walls are (none: the fluid sees no walls); the space
  // beyond those on the stage's wall faces is solid to the fluid.
  virtual void begin_stage(const StageSpec& stage, const std::optional<Box>& dem_walls) = 0;
  // The particles in the segment are at the end of the interval, and the walls at
  // `dem_walls`: advance the fluid by `duration` [s], then write the fluid force of
  // every particle into the segment.
  virtual void advance(double duration, const std::optional<Box>& dem_walls) = 0;
  // Scalars and short profiles reported to the coupler after each command.
  virtual void observe(observables::FluidState& state, observables::FluidProfiles& profiles) const = 0;
  // The fluid's state for a checkpoint inside a stage, and back: after `load` (in a stage
  // begun with `begin_stage`, the particles as they were at `save`) the next `advance`
  // continues as the saved run would have.
  virtual void save(const std::string& path) const = 0;
  virtual void load(const std::string& path) = 0;
};

}  // namespace cfddem::cfd
