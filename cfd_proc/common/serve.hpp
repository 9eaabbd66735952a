// The command loop shared by every fluid solver executable.
#pragma once

#include <functional>
#include <memory>

#include "fluid_solver.hpp"
#include "cfddem/wire/segment.hpp"

namespace cfddem::cfd {

using SolverFactory = std::function<std::unique_ptr<FluidSolver>(const Case&, Segment&, const std::string& workdir)>;

// Parses the common command line (--case --endpoint --segment --workdir), attaches the
// segment, builds the solver and answers the coupler until it says shutdown.
int serve(int argc, char** argv, const std::string& solver_name, const SolverFactory& make_solver);

}  // namespace cfddem::cfd
