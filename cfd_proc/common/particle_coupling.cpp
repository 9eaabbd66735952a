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

namespace {

// The share of [low, high] inside [from, to].
double overlap(double low, double high, double from, double to) {
  return std::clamp((std::min(high, to) - std::max(low, from)) / (high - low), 0.0, 1.0);
}

// A cell mostly beyond the walls holds its fluid still: a drag per volume of this many
// times rho_f / dt_fluid damps its velocity by that factor in every fluid step.
constexpr double kBlockedDrag = 1e3;

}  // namespace

void ParticleCoupling::set_walls(const std::optional<Box>& walls, const Boundaries& boundaries) {
  blocked_.clear();
  if (!walls) return;
  Box open{{-INFINITY, -INFINITY, -INFINITY}, {INFINITY, INFINITY, INFINITY}};
  for (Face f : kFaces) {
    if (boundaries[static_cast<int>(f)].kind != BoundaryKind::Wall) continue;
    const int a = face_axis(f);
    (face_is_max(f) ? open.max : open.min)[a] = (face_is_max(f) ? walls->max : walls->min)[a];
  }
  blocked_.assign(grid_.count(), 0.0);
  bool any = false;
  for (int k = 0; k < grid_.cells[2]; ++k)
    for (int j = 0; j < grid_.cells[1]; ++j)
      for (int i = 0; i < grid_.cells[0]; ++i) {
        const std::array<int, 3> ijk{i, j, k};
        double inside = 1;
        for (int a = 0; a < 3; ++a) {
          const double low = grid_.origin[a] + ijk[a] * grid_.spacing[a];
          inside *= overlap(low, low + grid_.spacing[a], open.min[a], open.max[a]);
        }
        // Walls on the fluid's own faces block nothing (round-off aside).
        const double b = 1 - inside > 1e-9 ? 1 - inside : 0.0;
        blocked_[grid_.index(i, j, k)] = b;
        any = any || b > 0;
      }
  if (!any) blocked_.clear();
}

void ParticleCoupling::map_particles() { map_.build(segment_.slots(), segment_.capacity(), grid_); }

std::vector<double> ParticleCoupling::porosity() {
  std::vector<double> eps = map_.solid_volume(segment_.slots(), grid_.count());
  const double volume = grid_.cell_volume(), most = (1 - spec_.porosity_floor) * volume;
  double solid = 0, clipped = 0;
  for (std::size_t c = 0; c < eps.size(); ++c) {
    double& e = eps[c];
    solid += e;
    clipped += std::max(0.0, e - most);
    e = std::max(1.0 - e / volume - (blocked_.empty() ? 0.0 : blocked_[c]), spec_.porosity_floor);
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
    // Of the cell's open share: the solid beyond the walls is not the particles'.
    const double open = blocked_.empty() ? 1.0 : 1.0 - blocked_[s->cell];
    v.porosity += s->fraction * (open > 0 ? std::min(1.0, fluid.porosity[s->cell] / open) : fluid.porosity[s->cell]);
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
  const double still = kBlockedDrag * spec_.density / spec_.timestep;
  for (std::size_t c = 0; c < blocked_.size(); ++c)
    if (blocked_[c] > 0.5) out.coefficient[c] += still * (blocked_[c] - 0.5) / 0.5;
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
