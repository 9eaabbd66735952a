// Force-chain statistics of the particle-particle contacts.
#pragma once

#include <map>
#include <string>

#include "cfddem/case.hpp"
#include "cfddem/segment.hpp"

namespace LAMMPS_NS { class LAMMPS; }

namespace cfddem::dem {

// The LIGGGHTS compute (defined at set-up) that lists every contact with the tags of
// its two particles and its normal force.
inline constexpr const char* kContactCompute = "contacts";
inline constexpr const char* kContactComputeCommand = "compute contacts all pair/gran/local id force_normal";

// Writes every contact (the two tags, the normal force) into the segment and returns
// contacts.count, contacts.coordination_number (2 contacts / particles),
// contacts.mean_normal_force [N], and per class of the two groups' names (in case
// order, e.g. coarse-fine) contacts.<class>.strong / .weak: strong contacts carry a
// normal force above the mean over all contacts, the backbone of the force chains.
std::map<std::string, double> read_contacts(LAMMPS_NS::LAMMPS* lmp, const DemSpec& dem, Segment& segment);

}  // namespace cfddem::dem
