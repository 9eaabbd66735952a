#include "cfddem/case/geometry.hpp"

#include <algorithm>

namespace cfddem {

namespace {

// Fraction of a unit sphere's volume below the plane at height t, t in [-1, 1].
double below(double t) {
  t = std::clamp(t, -1.0, 1.0);
  return 0.25 * (t + 1) * (t + 1) * (2 - t);
}

}  // namespace

double sphere_fraction_between(double c, double r, double lo, double hi) { return below((hi - c) / r) - below((lo - c) / r); }

double sphere_fraction_inside(const Vec3& c, double r, const Box& box) {
  double f = 1;
  for (int a = 0; a < 3; ++a) f *= sphere_fraction_between(c[a], r, box.min[a], box.max[a]);
  return f;
}

}  // namespace cfddem
