#include "specimen.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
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

// DemSpec::is_fine for every particle group, once per row rather than per grain.
std::vector<bool> fines_groups(const DemSpec& dem) {
  std::vector<bool> fine;
  for (std::size_t g = 0; g < dem.particles.size(); ++g) fine.push_back(dem.is_fine(g));
  return fine;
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
  const auto fine = fines_groups(dem);
  double solid = 0, solid_inner = 0, fines_mass = 0;
  for (std::uint64_t k = 0; k < segment.capacity(); ++k) {
    if (!s.alive[k]) continue;
    const Vec3 c{s.position[3 * k], s.position[3 * k + 1], s.position[3 * k + 2]};
    const double r = s.radius[k], volume = sphere_volume(r);
    const double inside = sphere_fraction_inside(c, r, box.bounds);
    solid += volume * inside;
    solid_inner += volume * sphere_fraction_inside(c, r, inner);
    const auto group = static_cast<std::size_t>(s.type[k] - 1);
    if (fine.at(group)) fines_mass += dem.particles[group].density * volume * inside;
  }
  if (solid > 0) row["specimen.void_ratio"] = box.volume() / solid - 1;
  if (solid_inner > 0) row["specimen.void_ratio_measured"] = inner.volume() / solid_inner - 1;
  if (dem.screen) row["erosion.fines_in_specimen_mass"] = fines_mass;
  for (int a = 0; a < 3; ++a) row[fmt::format("specimen.stress.{}", "xyz"[a])] = box.axis_stress(a);
}

void record_layers(const WallBox& box, const Segment& segment, const DemSpec& dem, Observables& row) {
  const auto& s = segment.slots();
  // Across the whole section, so that a layer holds as many fines as it can (with a
  // lateral inset too the quick specimen's layers held 64, 25 % counting noise), and
  // inset along z only, away from the looser packing against the end walls.
  Box inner = box.bounds;
  inner.min[2] += dem.measurement_inset;
  inner.max[2] -= dem.measurement_inset;
  const int n = dem.measurement_layers;
  const double bottom = inner.min[2], height = (inner.max[2] - inner.min[2]) / n;
  if (!(height > 0)) return;
  const auto fine = fines_groups(dem);
  std::vector<double> solid(n, 0), mass(n, 0), fines_mass(n, 0);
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
      solid[i] += v;
      mass[i] += density * v;
      if (fine[group]) fines_mass[i] += density * v;
    }
  }
  const double layer_volume = inner.volume() / n;
  const double mean_fines = std::accumulate(fines_mass.begin(), fines_mass.end(), 0.0) / n;
  double deviation = 0;
  for (int i = 0; i < n; ++i) {
    const std::string layer = fmt::format("specimen.layer.{}.", i);
    row[layer + "fines_fraction"] = mass[i] > 0 ? fines_mass[i] / mass[i] : 0.0;
    if (solid[i] > 0) row[layer + "void_ratio"] = layer_volume / solid[i] - 1;
    if (mean_fines > 0) deviation = std::max(deviation, std::abs(fines_mass[i] / mean_fines - 1));
  }
  if (mean_fines > 0) row["specimen.fines_deviation"] = deviation;
}

}  // namespace cfddem
