// The particle side of every fluid solver: porosity from the particles, their drag
// spread over the cells as momentum sources, and the fluid force written back to each
// particle. A solver hands over its fields on a StructuredGrid (cells in grid order),
// so both solvers apply the same model and differ only in how they solve the fluid.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "cfddem/case/case.hpp"
#include "cfddem/models/drag.hpp"
#include "cfddem/wire/segment.hpp"
#include "particle_map.hpp"

namespace cfddem::cfd {

// The fluid as the particles see it, per cell.
struct CellFields {
  std::vector<Vec3> velocity;           // interstitial [m/s]
  std::vector<Vec3> pressure_gradient;  // of the pressure above hydrostatic [Pa/m]
  std::vector<double> porosity;         // [-]
};

// The particles' drag per unit volume of each cell: the fluid's momentum equation gets
// -coefficient U + coefficient_velocity, i.e. -beta (U - U_p).
struct DragSources {
  std::vector<double> coefficient;         // beta [kg/(m3 s)]
  std::vector<Vec3> coefficient_velocity;  // sum of K v_p per volume [N/m3]
};

class ParticleCoupling {
 public:
  ParticleCoupling(const Case& c, Segment& segment, const StructuredGrid& grid);

  // The DEM's walls (none: no walls): the space beyond those on the faces where the fluid
  // has a wall boundary is solid to the fluid, so that no water passes beside a specimen
  // whose side walls moved in. A cell's share beyond them takes no fluid (its porosity
  // is of the rest), the particles in it see the porosity of its open share, and a cell
  // mostly beyond them holds its fluid still (a drag of `kBlockedDrag` on the part past half).
  void set_walls(const std::optional<Box>& walls, const Boundaries& boundaries);
  // Re-maps the particles onto the cells; call after they moved.
  void map_particles();
  // Porosity of every cell from the mapped particles and the walls, never below the
  // case's floor.
  std::vector<double> porosity();
  // The share of the particles' volume the last porosity() lost to the floor: cells much
  // smaller than the particles fill up and clip it, so the fluid sees less solid than there is.
  double clipped_solid_share() const { return clipped_share_; }
  void drag_sources(const CellFields& fluid, DragSources& out) const;
  // Hands a solve's result over through the segment: the fluid force of every particle
  // and the cell fields at `time` [s] (`pressure` above hydrostatic [Pa], grid order).
  void publish(const CellFields& fluid, const std::vector<double>& pressure, double time) const;

 private:
  // Drag K (u_f - v) and pressure-gradient force -V grad(p) of every particle (with
  // p = P + rho g.x, which is where buoyancy enters); with implicit forces the drag
  // goes to the DEM side as K and u_f instead.
  void write_forces(const CellFields& fluid) const;
  void write_cells(const CellFields& fluid, const std::vector<double>& pressure, double time) const;
  struct ParticleView {
    Vec3 fluid_velocity;
    Vec3 pressure_gradient;
    double porosity;
  };
  ParticleView view(std::size_t i, const CellFields& fluid) const;
  double drag_coefficient(std::uint64_t slot, const ParticleView& pv) const;

  const Case& case_;
  const FluidSpec& spec_;
  Segment& segment_;
  StructuredGrid grid_;
  std::unique_ptr<DragLaw> drag_;
  bool implicit_forces_;
  ParticleMap map_;
  double clipped_share_ = 0;
  std::vector<double> blocked_;  // per cell, its share beyond the walls (empty: none)
};

}  // namespace cfddem::cfd
