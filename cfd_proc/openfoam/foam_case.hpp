// The OpenFOAM case folder of a run (system/, constant/, and the mesh from blockMesh),
// generated from the case file's fluid keys so a user can open it in ParaView or run
// OpenFOAM's own tools on it. Plain C++: no OpenFOAM headers needed here.
#pragma once

#include <string>

#include "cfddem/case.hpp"

namespace cfddem::cfd {

// PISO correctors per fluid step, written into system/fvSolution and read back.
inline constexpr int kPisoCorrectors = 2;

// Writes the dictionaries into `folder` (created if missing). The box's six faces are
// patches named after the case's faces (x_min, ..., z_max).
void write_openfoam_case(const Case& c, const std::string& folder);

// Runs OpenFOAM's blockMesh on the folder; its output goes to this process's log.
// Throws with the exit status when it fails.
void run_block_mesh(const std::string& folder);

}  // namespace cfddem::cfd
