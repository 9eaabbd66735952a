// The OpenFOAM solver (cfd_proc/openfoam): decomposes its mesh over several ranks; its
// section `fluid.openfoam` names OpenFOAM's linear solvers for pressure and velocity.
#include "cfddem/models/fluid_solvers.hpp"

namespace cfddem {

namespace {

FluidSolverInfo openfoam() {
  const std::string linear = "an OpenFOAM linear solver name such as PCG or GAMG (letters and digits)";
  FluidSolverInfo info;
  info.decomposes = true;
  info.words = {{"pressure_solver", {"PCG", linear}}, {"velocity_solver", {"PBiCGStab", linear}}};
  info.when_missing = "it is built only where OpenFOAM's headers were found; the build's configure step printed why they were not";
  return info;
}

const Registration<FluidSolvers> registration{fluid_solvers(), "openfoam",
                                              [] { return std::make_unique<FluidSolverInfo>(openfoam()); }};

}  // namespace

}  // namespace cfddem
