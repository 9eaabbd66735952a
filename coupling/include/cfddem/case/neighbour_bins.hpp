// LIGGGHTS's neighbour bins. By default LIGGGHTS bins its whole box at half the neighbour
// cut-off, so that its memory follows the box, not the particles: one 100 um grain in a
// 1 x 1 x 6 cm column (its box 2 x 2 x 12 cm) made 2e8 bins and 880 MB. dem_proc keeps the
// default where it makes at most kBinsPerParticle bins per particle (a bin holds 4 bytes
// of LIGGGHTS's: at most 4 kB per particle, against about 1 kB of its own) and takes
// coarser bins where it would make more: a coarser bin only lengthens the search among
// the few particles of a sparse box. Every specimen and validation scene but the two
// single-grain ones keeps LIGGGHTS's own bins, and with them its results to the digit.
#pragma once

#include "cfddem/case/case.hpp"

namespace cfddem {

inline constexpr double kBinsPerParticle = 1000;

struct NeighbourBins {
  double size;           // edge [m]
  double count;          // bins in the simulation box
  double default_count;  // at LIGGGHTS's own size, half the cut-off
  bool is_default;       // dem_proc leaves LIGGGHTS's own size
  double bytes() const { return 4 * count; }
};

// From dem.bin_size when the case sets one.
NeighbourBins neighbour_bins(const DemSpec& dem);

}  // namespace cfddem
