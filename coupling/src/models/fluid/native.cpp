// The native solver (cfd_proc/native): one process, no options of its own.
#include "cfddem/models/fluid_solvers.hpp"

namespace cfddem {

namespace {

const Registration<FluidSolvers> registration{fluid_solvers(), "native",
                                              [] { return std::make_unique<FluidSolverInfo>(); }};

}  // namespace

}  // namespace cfddem
