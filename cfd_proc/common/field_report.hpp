// Observables every fluid solver reports to the coupler, from cell values in grid order:
// the mean pressure of the cell layer next to each face, and layer means along z (the
// flow axis of every scene) of pressure, porosity and superficial velocity.
#pragma once

#include <vector>

#include "cfddem/wire/observables.hpp"
#include "particle_coupling.hpp"

namespace cfddem::cfd {

// `pressure` is above hydrostatic [Pa], per cell.
void report_cells(observables::FluidState& state, observables::FluidProfiles& profiles, const StructuredGrid& grid,
                  const std::vector<double>& pressure, const CellFields& fluid);

}  // namespace cfddem::cfd
