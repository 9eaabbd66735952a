#include "specimen.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "cfddem/geometry.hpp"

namespace cfddem {

namespace {

double value(const Observables& v, const std::string& key) {
  const auto it = v.find(key);
  if (it == v.end()) throw std::runtime_error(fmt::format("a peer did not report {}", key));
  return it->second;
}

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
  std::vector<bool> passes_screen;  // per particle group
  for (const auto& g : dem.particles) passes_screen.push_back(dem.screen && !dem.screen->holds_group(g.name));
  double solid = 0, solid_inner = 0, fines_mass = 0;
  for (std::uint64_t k = 0; k < segment.capacity(); ++k) {
    if (!s.alive[k]) continue;
    const Vec3 c{s.position[3 * k], s.position[3 * k + 1], s.position[3 * k + 2]};
    const double r = s.radius[k], volume = sphere_volume(r);
    const double inside = sphere_fraction_inside(c, r, box.bounds);
    solid += volume * inside;
    solid_inner += volume * sphere_fraction_inside(c, r, inner);
    const auto group = static_cast<std::size_t>(s.type[k] - 1);
    if (passes_screen.at(group)) fines_mass += dem.particles[group].density * volume * inside;
  }
  if (solid > 0) row["specimen.void_ratio"] = box.volume() / solid - 1;
  if (solid_inner > 0) row["specimen.void_ratio_measured"] = inner.volume() / solid_inner - 1;
  if (dem.screen) row["erosion.fines_in_specimen_mass"] = fines_mass;
  for (int a = 0; a < 3; ++a) row[fmt::format("specimen.stress.{}", "xyz"[a])] = box.axis_stress(a);
}

ErosionRecord::ErosionRecord(const DemSpec& dem) {
  if (!dem.screen) return;
  for (const auto& g : dem.particles)
    if (!dem.screen->holds_group(g.name)) fines_.push_back(g.name);
}

void ErosionRecord::record(const observables::DemState& dem, Observables& row) {
  if (fines_.empty()) return;
  double count = 0, mass = 0, remaining = 0;
  for (const auto& g : fines_) {
    const auto& tally = dem.groups.at(g);
    count += tally.removed_count;
    mass += tally.removed_mass;
    remaining += tally.mass;
  }
  const double ratio = mass + remaining > 0 ? mass / (mass + remaining) : 0.0;
  const double time = value(row, "time");
  row["erosion.eroded_count"] = count;
  row["erosion.eroded_mass"] = mass;
  row["erosion.initial_fines_mass"] = mass + remaining;
  row["erosion.ratio"] = ratio;
  // The first row, and the first after a branch went back in time, have no rate yet.
  const bool later = previous_ && time > previous_->first;
  row["erosion.rate"] = later ? (ratio - previous_->second) / (time - previous_->first) : 0.0;
  previous_ = {time, ratio};
}

void ErosionRecord::resume_after(const Observables& row) {
  if (fines_.empty()) return;
  previous_ = {value(row, "time"), value(row, "erosion.ratio")};
}

void record_seepage(const SeepageSpec& seepage, const WallBox& box, const observables::FluidState& fluid,
                    Observables& row) {
  const double flow = fluid.inflow[static_cast<int>(seepage.inlet)];
  const double area = box.cross_section(face_axis(seepage.inlet));
  row["seepage.hydraulic_gradient"] = seepage.hydraulic_gradient;
  row["seepage.flow_rate"] = flow;
  row["seepage.superficial_velocity"] = flow / area;
  row["seepage.permeability_cm_per_s"] = 100 * flow / (area * seepage.hydraulic_gradient);
}

double seepage_inlet_pressure(const SeepageSpec& seepage, const Case& c, const WallBox& start) {
  return seepage.hydraulic_gradient * c.fluid->density * norm(c.dem.gravity) * start.size[face_axis(seepage.inlet)];
}

}  // namespace cfddem
