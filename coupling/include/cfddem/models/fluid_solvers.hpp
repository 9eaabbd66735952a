// The fluid solvers by name (`fluid.solver`). Each is an executable cfd_<name> (cfd_proc/)
// and describes itself from its own file under coupling/src/models/fluid/: what it can do and
// the options of its own case section `fluid.<name>`, so that the case reader and the
// coupler judge a case by what the solver says, not by its name.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cfddem/models/registry.hpp"

namespace cfddem {

// An option the solver judges itself (its own error lists what it knows); the case
// takes a bare word, letters and digits, so nothing else reaches the solver's input.
struct SolverWord {
  std::string fallback;
  std::string expected;  // what it names, for the case reader's error
};

struct FluidSolverInfo {
  bool decomposes = false;              // runs on several ranks (processes.fluid.ranks)
  std::map<std::string, SolverWord> words;  // the keys of `fluid.<name>`
  std::string when_missing;             // why its executable may not have been built
};

using FluidSolvers = Registry<FluidSolverInfo>;
FluidSolvers& fluid_solvers();
std::vector<std::string> fluid_solver_names();
// Throws std::invalid_argument listing the valid names.
FluidSolverInfo fluid_solver(const std::string& name);
inline std::string fluid_executable(const std::string& name) { return "cfd_" + name; }

}  // namespace cfddem
