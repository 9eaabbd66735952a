#include "grid_solver.hpp"

#include <algorithm>
#include <cmath>

namespace cfddem::cfd {

GridSolver::GridSolver(const Case& c, Segment& segment)
    : spec_(*c.fluid), grid_(grid_of(*c.fluid)), bc_(c.fluid->boundaries), particles_(c, segment, grid_) {}

void GridSolver::advance(double duration, const std::optional<Box>& dem_walls) {
  guarded([&] {
    particles_.set_walls(dem_walls, bc_);
    particles_.map_particles();
    const std::vector<double> start = porosity_now();
    const std::vector<double> end = particles_.porosity();
    particles_.drag_sources(fluid_, drag_);
    take_drag_sources();
    const int steps = std::max(1, static_cast<int>(std::ceil(duration / spec_.timestep - 1e-9)));
    last_step_ = duration / steps;
    std::vector<double> before = start, after(start.size());
    for (int s = 1; s <= steps; ++s) {
      const double w = static_cast<double>(s) / steps;
      for (std::size_t c = 0; c < after.size(); ++c) after[c] = (1 - w) * start[c] + w * end[c];
      substep(last_step_, before, after);
      before = after;
    }
    end_interval(end, duration);
    check_finite();
    publish();
  });
}

}  // namespace cfddem::cfd
