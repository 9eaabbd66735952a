// Force-chain statistics of the particle-particle contacts.
#pragma once

#include <map>
#include <string>

#include "cfddem/case/case.hpp"
#include "cfddem/wire/observables.hpp"
#include "cfddem/wire/segment.hpp"

namespace LAMMPS_NS { class LAMMPS; }

namespace cfddem::dem {

// The LIGGGHTS compute (defined at set-up) that lists every contact with the tags of
// its two particles and its normal force.
inline constexpr const char* kContactCompute = "contacts";
inline constexpr const char* kContactComputeCommand = "compute contacts all pair/gran/local id force_normal";

// Writes every contact (the two tags, the normal force) into the segment and returns
// their statistics (on rank 0; empty on the others).
observables::ContactStatistics read_contacts(LAMMPS_NS::LAMMPS* lmp, const DemSpec& dem, Segment& segment);

}  // namespace cfddem::dem
