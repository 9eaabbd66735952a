#include "particle_coupling.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "cfddem/case/geometry.hpp"

namespace cfddem::cfd {

ParticleCoupling::ParticleCoupling(const Case& c, Segment& segment, const StructuredGrid& grid)
    : case_(c),
      spec_(*c.fluid),
      segment_(segment),
      grid_(grid),
      drag_(make_drag_law(c.fluid->drag)),
      implicit_forces_(c.fluid->force_treatment == "implicit") {
  if (segment.header().cell_count != static_cast<std::uint64_t>(grid.count()))
    throw std::runtime_error(fmt::format("the segment has room for {} cells, the fluid grid has {}",
                                         segment.header().cell_count, grid.count()));
}

void ParticleCoupling::map_particles() { map_.build(segment_.slots(), segment_.capacity(), grid_); }

std::vector<double> ParticleCoupling::porosity() {
  std::vector<double> eps = map_.solid_volume(segment_.slots(), grid_.count());
  const double volume = grid_.cell_volume(), most = (1 - spec_.porosity_floor) * volume;
  double solid = 0, clipped = 0;
  for (double& e : eps) {
    solid += e;
    clipped += std::max(0.0, e - most);
    e = std::max(1.0 - e / volume, spec_.porosity_floor);
  }
  clipped_share_ = solid > 0 ? clipped / solid : 0.0;
  return eps;
}

// Share-weighted means over the particle's cells.
ParticleCoupling::ParticleView ParticleCoupling::view(std::size_t i, const CellFields& fluid) const {
  ParticleView v{{0, 0, 0}, {0, 0, 0}, 0};
  double weight = 0;
  for (auto* s = map_.begin(i); s != map_.end(i); ++s) {
    for (int a = 0; a < 3; ++a) {
      v.fluid_velocity[a] += s->fraction * fluid.velocity[s->cell][a];
      v.pressure_gradient[a] += s->fraction * fluid.pressure_gradient[s->cell][a];
    }
    v.porosity += s->fraction * fluid.porosity[s->cell];
    weight += s->fraction;
  }
  if (weight <= 0) return {{0, 0, 0}, {0, 0, 0}, 1.0};
  for (int a = 0; a < 3; ++a) {
    v.fluid_velocity[a] /= weight;
    v.pressure_gradient[a] /= weight;
  }
  v.porosity /= weight;
  return v;
}

double ParticleCoupling::drag_coefficient(std::uint64_t slot, const ParticleView& pv) const {
  const auto& s = segment_.slots();
  const double* vp = &s.velocity[3 * slot];
  const double slip =
      std::hypot(pv.fluid_velocity[0] - vp[0], pv.fluid_velocity[1] - vp[1], pv.fluid_velocity[2] - vp[2]);
  return drag_->coefficient({2 * s.radius[slot], pv.porosity, slip, spec_.density, spec_.viscosity});
}

void ParticleCoupling::drag_sources(const CellFields& fluid, DragSources& out) const {
  const auto& s = segment_.slots();
  out.coefficient.assign(grid_.count(), 0.0);
  out.coefficient_velocity.assign(grid_.count(), Vec3{0, 0, 0});
  const double volume = grid_.cell_volume();
  for (std::size_t i = 0; i < map_.particles().size(); ++i) {
    const auto k = map_.particles()[i];
    const double K = drag_coefficient(k, view(i, fluid));
    const double* vp = &s.velocity[3 * k];
    for (auto* sh = map_.begin(i); sh != map_.end(i); ++sh) {
      const double share = K * sh->fraction / volume;
      out.coefficient[sh->cell] += share;
      for (int a = 0; a < 3; ++a) out.coefficient_velocity[sh->cell][a] += share * vp[a];
    }
  }
}

void ParticleCoupling::publish(const CellFields& fluid, const std::vector<double>& pressure, double time) const {
  write_forces(fluid);
  write_cells(fluid, pressure, time);
}

void ParticleCoupling::write_forces(const CellFields& fluid) const {
  const auto& s = segment_.slots();
  const Vec3& g = case_.dem.gravity;
  for (std::size_t i = 0; i < map_.particles().size(); ++i) {
    const auto k = map_.particles()[i];
    const ParticleView pv = view(i, fluid);
    const double* vp = &s.velocity[3 * k];
    const double K = drag_coefficient(k, pv);
    const double volume = sphere_volume(s.radius[k]);
    for (int a = 0; a < 3; ++a) {
      const double pressure_force = -volume * (pv.pressure_gradient[a] + spec_.density * g[a]);
      s.force_explicit[3 * k + a] = pressure_force + (implicit_forces_ ? 0.0 : K * (pv.fluid_velocity[a] - vp[a]));
      s.fluid_velocity[3 * k + a] = pv.fluid_velocity[a];
    }
    s.drag_coefficient[k] = implicit_forces_ ? K : 0.0;
  }
  segment_.header().force_step = segment_.header().dem_step;
}

void ParticleCoupling::write_cells(const CellFields& fluid, const std::vector<double>& pressure, double time) const {
  const auto& cells = segment_.cells();
  for (int c = 0; c < grid_.count(); ++c) {
    cells.porosity[c] = fluid.porosity[c];
    cells.pressure[c] = pressure[c];
    for (int a = 0; a < 3; ++a) cells.velocity[3 * c + a] = fluid.velocity[c][a];
  }
  segment_.header().fluid_time = time;
}

}  // namespace cfddem::cfd
