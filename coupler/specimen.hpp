// The specimen as its six walls see it: size, wall stresses, and the triaxial measures.
#pragma once

#include <array>
#include <map>
#include <string>

#include "cfddem/case.hpp"
#include "cfddem/servo.hpp"

namespace cfddem {

using Observables = std::map<std::string, double>;

// +1 when the wall's inward normal points along +axis (the min faces).
inline double inward_sign(Face f) { return face_is_max(f) ? -1.0 : 1.0; }

struct WallBox {
  Vec3 size;                          // between opposite walls [m]
  std::array<WallReading, 6> walls;   // indexed by Face
  double volume() const { return size[0] * size[1] * size[2]; }
  double stress(Face f) const { return walls[static_cast<int>(f)].force / walls[static_cast<int>(f)].area; }
  double axis_stress(int axis) const { return 0.5 * (stress(kFaces[2 * axis]) + stress(kFaces[2 * axis + 1])); }
};

// The walls from dem_proc's `wall_force.*` and `wall_position.*`: for each, the
// compressive force, the inward travel and the area between the four walls around it.
WallBox wall_box(const Observables& dem);

// Specimen measures for the time series: wall-box void ratio and mean stress per axis.
void record_specimen(const WallBox& box, double solid_volume, Observables& row);

}  // namespace cfddem
