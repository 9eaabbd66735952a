#include "cfddem/models/fluid_solvers.hpp"

namespace cfddem {

FluidSolvers& fluid_solvers() {
  static FluidSolvers solvers{"fluid solver"};
  return solvers;
}

std::vector<std::string> fluid_solver_names() { return fluid_solvers().names(); }

FluidSolverInfo fluid_solver(const std::string& name) { return *fluid_solvers().make(name); }

}  // namespace cfddem
