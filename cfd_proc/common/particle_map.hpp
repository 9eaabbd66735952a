// Which fluid cells each particle overlaps, and by how much of its volume.
// A particle's share in a cell is the product of three one-dimensional shares: the
// fraction of the sphere's volume between the cell's faces along each axis (a
// spherical-slab integral). The shares sum to one, vary smoothly as the particle
// moves (so dn/dt stays physical, with no jumps as a grain crosses a face), and spread
// a particle larger than a cell over all the cells it overlaps. The same weights map
// porosity, drag sources and the fluid velocity seen by the particle, which keeps the
// exchange conservative. The part of a sphere outside the fluid domain is dropped.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cfddem/case/case.hpp"
#include "cfddem/wire/protocol.hpp"

namespace cfddem::cfd {

struct StructuredGrid {
  Vec3 origin;
  Vec3 spacing;
  std::array<int, 3> cells;
  int index(int i, int j, int k) const { return i + cells[0] * (j + cells[1] * k); }
  int count() const { return cells[0] * cells[1] * cells[2]; }
  double cell_volume() const { return spacing[0] * spacing[1] * spacing[2]; }
};

// The case's fluid box divided into its uniform cells.
StructuredGrid grid_of(const FluidSpec& spec);

struct CellShare {
  int cell;
  double fraction;  // of the particle's volume
};

class ParticleMap {
 public:
  // Rebuilds the shares of every live slot.
  void build(const protocol::SlotArrays& slots, std::uint64_t capacity, const StructuredGrid& grid);

  const std::vector<std::uint64_t>& particles() const { return particles_; }  // live slots
  // Shares of the i-th live particle: [begin(i), end(i)).
  const CellShare* begin(std::size_t i) const { return shares_.data() + offsets_[i]; }
  const CellShare* end(std::size_t i) const { return shares_.data() + offsets_[i + 1]; }

  // Solid volume per cell [m3].
  std::vector<double> solid_volume(const protocol::SlotArrays& slots, std::size_t cells) const;

 private:
  std::vector<std::uint64_t> particles_;
  std::vector<std::size_t> offsets_;
  std::vector<CellShare> shares_;
  std::array<std::vector<std::pair<int, double>>, 3> axis_shares_;  // scratch
};

}  // namespace cfddem::cfd
