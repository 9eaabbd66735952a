#include "specimen.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace cfddem {

namespace {

double value(const Observables& v, const std::string& key) {
  const auto it = v.find(key);
  if (it == v.end()) throw std::runtime_error(fmt::format("dem_proc did not report {}", key));
  return it->second;
}

double position(Face f, const Observables& v) { return value(v, fmt::format("wall_position.{}", face_name(f))); }

double extent(int axis, const Observables& v) { return position(kFaces[2 * axis + 1], v) - position(kFaces[2 * axis], v); }

WallReading wall_reading(Face f, const Observables& dem) {
  const double force = value(dem, fmt::format("wall_force.{}.{}", face_name(f), "xyz"[face_axis(f)]));
  const int a = face_axis(f);
  // The grains push the wall outwards: the compressive force is minus its inward component.
  return {-inward_sign(f) * force, inward_sign(f) * position(f, dem), extent((a + 1) % 3, dem) * extent((a + 2) % 3, dem)};
}

}  // namespace

WallBox wall_box(const Observables& dem) {
  WallBox box{};
  for (int a = 0; a < 3; ++a) box.size[a] = extent(a, dem);
  for (Face f : kFaces) box.walls[static_cast<int>(f)] = wall_reading(f, dem);
  return box;
}

void record_specimen(const WallBox& box, double solid_volume, Observables& row) {
  if (solid_volume > 0) row["specimen.void_ratio"] = box.volume() / solid_volume - 1;
  for (int a = 0; a < 3; ++a) row[fmt::format("specimen.stress.{}", "xyz"[a])] = box.axis_stress(a);
}

}  // namespace cfddem
