// The specimen as its six walls and the particles in shared memory see it: size, wall
// stresses, void ratio, the fines still inside.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>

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
// by dem.measurement_inset), the mean stress per axis, and with a screen the fines
// still inside the walls (erosion.fines_in_specimen_mass).
void record_specimen(const WallBox& box, const Segment& segment, const DemSpec& dem, Observables& row);

// The specimen in dem.measurement_layers equal layers along z between its end walls less
// dem.measurement_inset at each (away from the looser packing against them), bottom
// first: specimen.layer.<i>.fines_fraction (the fines' share of the layer's solid mass)
// and .void_ratio; and specimen.fines_deviation, the largest relative deviation of a
// layer's fines mass from the mean layer's, the figure of how mixed the specimen is
// (0: every layer holds as many fines). The fines' mass, not their mass fraction, makes
// the figure: in a specimen a few coarse grains wide one coarse grain more or less in a
// layer moves its mass fraction by a tenth, and says nothing of where the fines went.
void record_layers(const WallBox& box, const Segment& segment, const DemSpec& dem, Observables& row);

// Above this fines deviation a specimen counts as segregated. The quick specimen's five
// layers hold about 140 fines each, whose counting noise is about 8 % (its random
// placement alone gives 0.10-0.13); a layer of fines at the bottom is several times the mean.
inline constexpr double kSegregatedDeviation = 0.25;

}  // namespace cfddem
