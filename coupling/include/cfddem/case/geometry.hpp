// How much of a sphere lies between planes: the spherical-slab integral that maps
// particles onto fluid cells and measures solid volume in a region.
#pragma once

#include <cmath>

#include "cfddem/case/case.hpp"

namespace cfddem {

inline double sphere_volume(double radius) { return 4.0 / 3.0 * M_PI * radius * radius * radius; }

// Fraction of a sphere's volume (centre c, radius r) between the planes lo < hi of one
// axis. Smooth in c, exact for a slab.
double sphere_fraction_between(double c, double r, double lo, double hi);

// Fraction inside a box, the product of the three slab fractions: exact when the
// sphere crosses at most one face, a close estimate at edges and corners.
double sphere_fraction_inside(const Vec3& c, double r, const Box& box);

}  // namespace cfddem
