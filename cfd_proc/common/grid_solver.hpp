// What every fluid solver on the shared structured grid does the same way in a coupling
// interval: re-map the particles, take their drag sources from the fluid as they saw it
// at the interval's start, split the interval evenly into sub-steps no longer than the
// case's fluid step with the porosity blended linearly from the interval's start to what
// the particles make it now, and hand the result back to the particles. A solver fills
// in the sub-step and how it holds the porosity, the drag and its fields.
#pragma once

#include <functional>
#include <vector>

#include "cfddem/wire/segment.hpp"
#include "fluid_solver.hpp"
#include "particle_coupling.hpp"

namespace cfddem::cfd {

class GridSolver : public FluidSolver {
 public:
  void advance(double duration, const std::optional<Box>& dem_walls) final;

 protected:
  GridSolver(const Case& c, Segment& segment);

  // The porosity the fluid holds now, per grid cell.
  virtual std::vector<double> porosity_now() const = 0;
  // drag_ holds the interval's sources; a solver that keeps them elsewhere copies them.
  virtual void take_drag_sources() {}
  virtual void substep(double dt, const std::vector<double>& porosity_before,
                       const std::vector<double>& porosity_after) = 0;
  // After the last sub-step, `porosity` the interval's end's.
  virtual void end_interval(const std::vector<double>& /*porosity*/, double /*duration*/) {}
  // Throws when the fields are no longer finite.
  virtual void check_finite() const = 0;
  // fluid_ from the fields, and both to the particles.
  virtual void publish() = 0;
  // Runs the interval's part so that the solver's own errors arrive as std::exception.
  virtual void guarded(const std::function<void()>& part) const { part(); }

  const FluidSpec& spec_;
  StructuredGrid grid_;
  // A stage's boundaries and the DEM's walls as it begins (both solvers' begin_stage).
  void take_stage(const StageSpec& stage, const std::optional<Box>& dem_walls) {
    bc_ = stage.boundaries;
    particles_.set_walls(dem_walls, bc_);
  }

  Boundaries bc_;
  ParticleCoupling particles_;
  DragSources drag_;
  CellFields fluid_;  // as the particles see it, since the last solve or stage start
  double last_step_ = 0;  // the last interval's sub-step [s]
};

}  // namespace cfddem::cfd
