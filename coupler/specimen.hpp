// The specimen as its six walls and the particles in shared memory see it: size, wall
// stresses, void ratio, and layer by layer along z the solid and each group's mass.
#pragma once

#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cfddem/case/case.hpp"
#include "cfddem/wire/observables.hpp"
#include "cfddem/wire/segment.hpp"
#include "cfddem/models/servo.hpp"

namespace cfddem {

using Observables = std::map<std::string, double>;

// +1 when the wall's inward normal points along +axis (the min faces).
inline double inward_sign(Face f) { return face_is_max(f) ? -1.0 : 1.0; }

struct WallBox {
  Box bounds;                        // the walls' planes [m]
  Vec3 size;                         // between opposite walls [m]
  std::array<WallReading, 6> walls;  // indexed by Face
  double volume() const { return size[0] * size[1] * size[2]; }
  double cross_section(int axis) const { return size[(axis + 1) % 3] * size[(axis + 2) % 3]; }
  double stress(Face f) const { return walls[static_cast<int>(f)].force / walls[static_cast<int>(f)].area; }
  double axis_stress(int axis) const { return 0.5 * (stress(kFaces[2 * axis]) + stress(kFaces[2 * axis + 1])); }
};

// The walls as dem_proc reports them: for each, the compressive force, the inward
// travel and the area between the four walls around it.
WallBox wall_box(const observables::DemState& dem);

// What the particles in shared memory say as a whole: the fluid force on them, their
// mean velocity and height, and their volume.
void record_particles(const Segment& segment, Observables& row);

// What the particles in shared memory say about the specimen inside the walls:
// specimen.void_ratio (whole wall box), specimen.void_ratio_measured (the box shrunk
// by dem.measurement_inset) and the mean stress per axis.
void record_specimen(const WallBox& box, const Segment& segment, const DemSpec& dem, Observables& row);

// The specimen in dem.measurement_layers equal layers along z between its end walls less
// dem.measurement_inset at each (away from the looser packing against them), bottom
// first, across the whole section: each layer's solid volume and each group's mass in it
// (none where the walls are closer than twice the inset).
// The layers' planes: `count` layers of `height` from `bottom` along z (none where the
// walls are closer than twice the inset).
struct LayerGrid {
  double bottom = 0, height = 0;
  int count = 0;
  // The layer that holds height z, or -1 outside them all.
  int index(double z) const {
    if (!(height > 0)) return -1;
    const int i = static_cast<int>(std::floor((z - bottom) / height));
    return i >= 0 && i < count ? i : -1;
  }
};
LayerGrid layer_grid(const WallBox& box, const DemSpec& dem);

struct Layers {
  double volume;                               // of a layer [m3]
  std::vector<double> solid;                   // [m3]
  std::vector<std::vector<double>> group_mass; // [layer][group] [kg]
};
Layers measure_layers(const WallBox& box, const Segment& segment, const DemSpec& dem);

// Each layer's void ratio: specimen.layer.<i>.void_ratio.
void record_layers(const Layers& layers, Observables& row);

// The mass of every grain of the given groups (by index) inside the wall box [kg].
double mass_inside(const WallBox& box, const Segment& segment, const DemSpec& dem, const std::vector<bool>& groups);

}  // namespace cfddem
