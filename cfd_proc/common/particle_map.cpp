#include "particle_map.hpp"

#include "cfddem/case/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace cfddem::cfd {

StructuredGrid grid_of(const FluidSpec& spec) {
  const Vec3 size = spec.domain.size();
  Vec3 h;
  for (int a = 0; a < 3; ++a) h[a] = size[a] / spec.cells[a];
  return {spec.domain.min, h, spec.cells};
}

void ParticleMap::build(const protocol::SlotArrays& s, std::uint64_t capacity, const StructuredGrid& g) {
  particles_.clear();
  offsets_.assign(1, 0);
  shares_.clear();
  for (std::uint64_t k = 0; k < capacity; ++k) {
    if (!s.alive[k]) continue;
    const double r = s.radius[k];
    for (int a = 0; a < 3; ++a) {
      auto& out = axis_shares_[a];
      out.clear();
      const double c = s.position[3 * k + a];
      const int first = std::max(0, static_cast<int>(std::floor((c - r - g.origin[a]) / g.spacing[a])));
      const int last = std::min(g.cells[a] - 1, static_cast<int>(std::floor((c + r - g.origin[a]) / g.spacing[a])));
      for (int i = first; i <= last; ++i) {
        const double lo = g.origin[a] + i * g.spacing[a];
        const double share = sphere_fraction_between(c, r, lo, lo + g.spacing[a]);
        if (share > 0) out.emplace_back(i, share);
      }
    }
    particles_.push_back(k);
    for (const auto& [i, fx] : axis_shares_[0])
      for (const auto& [j, fy] : axis_shares_[1])
        for (const auto& [l, fz] : axis_shares_[2]) shares_.push_back({g.index(i, j, l), fx * fy * fz});
    offsets_.push_back(shares_.size());
  }
}

std::vector<double> ParticleMap::solid_volume(const protocol::SlotArrays& s, std::size_t cells) const {
  std::vector<double> solid(cells, 0.0);
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const double r = s.radius[particles_[i]];
    const double volume = sphere_volume(r);
    for (auto* sh = begin(i); sh != end(i); ++sh) solid[sh->cell] += volume * sh->fraction;
  }
  return solid;
}

}  // namespace cfddem::cfd
