// cfd_openfoam_solver: the OpenFOAM fluid solver as a coupled process, started by the
// coupler through cfd_openfoam (launcher.cpp), which sets OpenFOAM's environment first.
#include "openfoam_solver.hpp"
#include "serve.hpp"

int main(int argc, char** argv) {
  return cfddem::cfd::serve(argc, argv, "openfoam", [](const cfddem::Case& c, cfddem::Segment& segment,
                                                      const std::string& workdir) {
    return std::make_unique<cfddem::cfd::OpenFoamSolver>(c, segment, workdir);
  });
}
