// The OpenFOAM case folder of a run (system/, constant/, and the mesh from blockMesh),
// generated from the case file's fluid keys so a user can open it in ParaView or run
// OpenFOAM's own tools on it. Plain C++: no OpenFOAM headers needed here.
#pragma once

#include <string>

#include "cfddem/case/case.hpp"

namespace cfddem::cfd {

// PISO correctors per fluid step, written into system/fvSolution and read back.
inline constexpr int kPisoCorrectors = 2;

// This process's place among the ranks mpirun started, read from the environment
// OpenMPI (or a PMI launcher) sets: known before MPI starts, which OpenFOAM does only
// once the case, mesh and decomposition it reads are there.
struct LaunchRank {
  int rank = 0, count = 1;
};
LaunchRank launch_rank();

// Writes the dictionaries into `folder` (created if missing). The box's six faces are
// patches named after the case's faces (x_min, ..., z_max); with several ranks,
// system/decomposeParDict cuts the mesh into that many slabs along its longest axis.
void write_openfoam_case(const Case& c, const std::string& folder, int ranks);

// Runs OpenFOAM's blockMesh on the folder, and with several ranks decomposePar; their
// output goes to this process's log. Throws with the exit status when one fails.
void make_mesh(const std::string& folder, int ranks);

}  // namespace cfddem::cfd
