#include "cfddem/case/neighbour_bins.hpp"

#include <algorithm>
#include <cmath>

namespace cfddem {

namespace {

double bins_of(const Box& box, double size) {
  double count = 1;
  for (double side : box.size()) count *= std::max(1.0, std::ceil(side / size));
  return count;
}

}  // namespace

NeighbourBins neighbour_bins(const DemSpec& dem) {
  const Box box = dem.simulation_box();
  // LIGGGHTS's: half of the largest contact distance (two largest radii) plus the skin.
  const double default_size = 0.5 * (dem.largest_diameter() + dem.skin);
  const Vec3 side = box.size();
  const double particles = std::max<double>(1, dem.capacity());
  double size = dem.bin_size;
  if (size == 0) size = std::max(default_size, std::cbrt(side[0] * side[1] * side[2] / (kBinsPerParticle * particles)));
  return {size, bins_of(box, size), bins_of(box, default_size), size == default_size};
}

}  // namespace cfddem
