#include "specimen.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cfddem/case/geometry.hpp"

namespace cfddem {

namespace {

WallReading wall_reading(Face f, const WallBox& box, const observables::DemState& dem) {
  const int i = static_cast<int>(f), a = face_axis(f);
  // The grains push the wall outwards: the compressive force is minus its inward component.
  return {-inward_sign(f) * dem.wall_force[i][a], inward_sign(f) * dem.wall_position[i],
          box.size[(a + 1) % 3] * box.size[(a + 2) % 3]};
}

Box shrunk(const Box& b, double inset) {
  Box s = b;
  for (int a = 0; a < 3; ++a) s.min[a] += inset, s.max[a] -= inset;
  return s;
}

}  // namespace

WallBox wall_box(const observables::DemState& dem) {
  WallBox box{};
  for (int a = 0; a < 3; ++a) {
    box.bounds.min[a] = dem.wall_position[static_cast<int>(kFaces[2 * a])];
    box.bounds.max[a] = dem.wall_position[static_cast<int>(kFaces[2 * a + 1])];
    box.size[a] = box.bounds.max[a] - box.bounds.min[a];
  }
  for (Face f : kFaces) box.walls[static_cast<int>(f)] = wall_reading(f, box, dem);
  return box;
}

void record_particles(const Segment& segment, Observables& row) {
  const auto& s = segment.slots();
  Vec3 force{0, 0, 0}, velocity{0, 0, 0};
  double volume = 0, height = 0, count = 0;
  for (std::uint64_t k = 0; k < segment.capacity(); ++k) {
    if (!s.alive[k]) continue;
    for (int a = 0; a < 3; ++a) {
      force[a] += protocol::fluid_force(s, k, a, s.velocity[3 * k + a]);
      velocity[a] += s.velocity[3 * k + a];
    }
    volume += sphere_volume(s.radius[k]);
    height += s.position[3 * k + 2];
    count += 1;
  }
  for (int a = 0; a < 3; ++a) {
    row[fmt::format("particles.fluid_force.{}", "xyz"[a])] = force[a];
    row[fmt::format("particles.mean_velocity.{}", "xyz"[a])] = count > 0 ? velocity[a] / count : 0.0;
  }
  row["particles.volume"] = volume;
  row["particles.mean_z"] = count > 0 ? height / count : 0.0;
}

void record_specimen(const WallBox& box, const Segment& segment, const DemSpec& dem, Observables& row) {
  const auto& s = segment.slots();
  const Box inner = shrunk(box.bounds, dem.measurement_inset);
  double solid = 0, solid_inner = 0;
  for (std::uint64_t k = 0; k < segment.capacity(); ++k) {
    if (!s.alive[k]) continue;
    const Vec3 c{s.position[3 * k], s.position[3 * k + 1], s.position[3 * k + 2]};
    const double r = s.radius[k], volume = sphere_volume(r);
    solid += volume * sphere_fraction_inside(c, r, box.bounds);
    solid_inner += volume * sphere_fraction_inside(c, r, inner);
  }
  if (solid > 0) row["specimen.void_ratio"] = box.volume() / solid - 1;
  if (solid_inner > 0) row["specimen.void_ratio_measured"] = inner.volume() / solid_inner - 1;
  for (int a = 0; a < 3; ++a) row[fmt::format("specimen.stress.{}", "xyz"[a])] = box.axis_stress(a);
}

double mass_inside(const WallBox& box, const Segment& segment, const DemSpec& dem, const std::vector<bool>& groups) {
  const auto& s = segment.slots();
  double mass = 0;
  for (std::uint64_t k = 0; k < segment.capacity(); ++k) {
    const auto group = static_cast<std::size_t>(s.type[k] - 1);
    if (!s.alive[k] || !groups.at(group)) continue;
    const Vec3 c{s.position[3 * k], s.position[3 * k + 1], s.position[3 * k + 2]};
    mass += dem.particles[group].density * sphere_volume(s.radius[k]) * sphere_fraction_inside(c, s.radius[k], box.bounds);
  }
  return mass;
}

// Across the whole section, so that a layer holds as many grains as it can (with a
// lateral inset too the quick specimen's layers held 64 small grains each, 25 % counting noise), and
// inset along z only, away from the looser packing against the end walls.
LayerGrid layer_grid(const WallBox& box, const DemSpec& dem) {
  const double bottom = box.bounds.min[2] + dem.measurement_inset, top = box.bounds.max[2] - dem.measurement_inset;
  const int n = dem.measurement_layers;
  if (!(top > bottom)) return {};
  return {bottom, (top - bottom) / n, n};
}

Layers measure_layers(const WallBox& box, const Segment& segment, const DemSpec& dem) {
  const auto& s = segment.slots();
  const LayerGrid grid = layer_grid(box, dem);
  if (grid.count == 0) return {};
  Box inner = box.bounds;
  inner.min[2] = grid.bottom;
  inner.max[2] = grid.bottom + grid.count * grid.height;
  const int n = grid.count;
  const double bottom = grid.bottom, height = grid.height;
  Layers layers{inner.volume() / n, std::vector<double>(n, 0),
                std::vector<std::vector<double>>(n, std::vector<double>(dem.particles.size(), 0))};
  for (std::uint64_t k = 0; k < segment.capacity(); ++k) {
    if (!s.alive[k]) continue;
    const Vec3 c{s.position[3 * k], s.position[3 * k + 1], s.position[3 * k + 2]};
    const double r = s.radius[k];
    const auto group = static_cast<std::size_t>(s.type[k] - 1);
    const double volume = sphere_volume(r), density = dem.particles[group].density;
    const int first = std::max(0, static_cast<int>(std::floor((c[2] - r - bottom) / height)));
    const int last = std::min(n - 1, static_cast<int>(std::floor((c[2] + r - bottom) / height)));
    for (int i = first; i <= last; ++i) {
      Box layer = inner;
      layer.min[2] = bottom + i * height;
      layer.max[2] = layer.min[2] + height;
      const double v = volume * sphere_fraction_inside(c, r, layer);
      layers.solid[i] += v;
      layers.group_mass[i][group] += density * v;
    }
  }
  return layers;
}

void record_layers(const Layers& layers, Observables& row) {
  for (std::size_t i = 0; i < layers.solid.size(); ++i)
    if (layers.solid[i] > 0) row[fmt::format("specimen.layer.{}.void_ratio", i)] = layers.volume / layers.solid[i] - 1;
}

}  // namespace cfddem
