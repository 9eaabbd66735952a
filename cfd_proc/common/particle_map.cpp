#include "particle_map.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace cfddem::cfd {

namespace {
constexpr int kLatticePerAxis = 6;  // about 110 points inside the sphere
}

ParticleMap::ParticleMap() {
  for (int i = 0; i < kLatticePerAxis; ++i)
    for (int j = 0; j < kLatticePerAxis; ++j)
      for (int k = 0; k < kLatticePerAxis; ++k) {
        Vec3 p{(i + 0.5) * 2.0 / kLatticePerAxis - 1, (j + 0.5) * 2.0 / kLatticePerAxis - 1,
               (k + 0.5) * 2.0 / kLatticePerAxis - 1};
        if (p[0] * p[0] + p[1] * p[1] + p[2] * p[2] <= 1.0) unit_points_.push_back(p);
      }
}

void ParticleMap::build(const protocol::SlotArrays& s, std::uint64_t capacity, const Locate& locate) {
  particles_.clear();
  offsets_.assign(1, 0);
  shares_.clear();
  std::map<int, int> hits;
  for (std::uint64_t k = 0; k < capacity; ++k) {
    if (!s.alive[k]) continue;
    const Vec3 c{s.position[3 * k], s.position[3 * k + 1], s.position[3 * k + 2]};
    const double r = s.radius[k];
    // A sphere inside one cell: all eight corners of its bounding box in that cell.
    const int centre_cell = locate(c);
    bool one_cell = centre_cell >= 0;
    for (int corner = 0; corner < 8 && one_cell; ++corner) {
      const Vec3 p{c[0] + ((corner & 1) ? r : -r), c[1] + ((corner & 2) ? r : -r), c[2] + ((corner & 4) ? r : -r)};
      one_cell = locate(p) == centre_cell;
    }
    particles_.push_back(k);
    if (one_cell) {
      shares_.push_back({centre_cell, 1.0});
    } else {
      hits.clear();
      for (const auto& u : unit_points_) {
        const int cell = locate({c[0] + r * u[0], c[1] + r * u[1], c[2] + r * u[2]});
        if (cell >= 0) ++hits[cell];
      }
      // Points outside the fluid domain (behind a wall) are dropped: that part of the
      // sphere displaces no fluid.
      for (const auto& [cell, n] : hits)
        shares_.push_back({cell, static_cast<double>(n) / unit_points_.size()});
    }
    offsets_.push_back(shares_.size());
  }
}

std::vector<double> ParticleMap::solid_volume(const protocol::SlotArrays& s, std::size_t cells) const {
  std::vector<double> solid(cells, 0.0);
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const double r = s.radius[particles_[i]];
    const double volume = 4.0 / 3.0 * M_PI * r * r * r;
    for (auto* sh = begin(i); sh != end(i); ++sh) solid[sh->cell] += volume * sh->fraction;
  }
  return solid;
}

}  // namespace cfddem::cfd
