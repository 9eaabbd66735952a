// Which fluid cells each particle overlaps, and by how much of its volume.
// Each sphere is sampled by a fixed lattice of points; a point's share of the volume
// goes to the cell that holds it, so a particle larger than a cell spreads over all
// the cells it overlaps. The same weights map porosity, drag sources and the fluid
// velocity seen by the particle, which keeps the exchange conservative.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "cfddem/case.hpp"
#include "cfddem/protocol.hpp"

namespace cfddem::cfd {

struct CellShare {
  int cell;
  double fraction;  // of the particle's volume
};

class ParticleMap {
 public:
  using Locate = std::function<int(const Vec3&)>;  // cell holding a point, -1 outside
  ParticleMap();

  // Rebuilds the shares of every live slot. A particle whose bounding box lies in one
  // cell (all eight corners) skips the sampling.
  void build(const protocol::SlotArrays& slots, std::uint64_t capacity, const Locate& locate);

  const std::vector<std::uint64_t>& particles() const { return particles_; }  // live slots
  // Shares of the i-th live particle: [begin(i), end(i)).
  const CellShare* begin(std::size_t i) const { return shares_.data() + offsets_[i]; }
  const CellShare* end(std::size_t i) const { return shares_.data() + offsets_[i + 1]; }

  // Solid volume per cell [m3] (cells: the number of cells).
  std::vector<double> solid_volume(const protocol::SlotArrays& slots, std::size_t cells) const;

 private:
  std::vector<Vec3> unit_points_;  // sample points inside the unit sphere
  std::vector<std::uint64_t> particles_;
  std::vector<std::size_t> offsets_;
  std::vector<CellShare> shares_;
};

}  // namespace cfddem::cfd
