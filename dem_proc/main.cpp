// dem_proc: runs LIGGGHTS for the coupler. Started by the coupler, never by hand:
//   dem_proc --case RUN/case.yaml --endpoint ipc://... (--segment NAME | --tcp) --workdir RUN/dem
// Under mpirun every rank runs its part of LIGGGHTS's domain; rank 0 answers the coupler.
#include <mpi.h>

#include <memory>
#include <stdexcept>

#include "cfddem/processes/child.hpp"
#include "cfddem/processes/ranks.hpp"
#include "dem_session.hpp"

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  const int status = cfddem::run_child(
      argc, argv, "dem_proc", cfddem::protocol::Role::Dem,
      [](const cfddem::Case& c, cfddem::Segment& segment, const cfddem::ChildOptions& options) {
        if (options.tcp && cfddem::ranks::count() > 1)
          throw std::runtime_error("several ranks share the particle arrays through shared memory: not with --tcp");
        auto session = std::make_shared<cfddem::dem::DemSession>(c, segment, options.workdir);
        return [session](const cfddem::protocol::Request& r) { return session->handle(r); };
      });
  MPI_Finalize();
  return status;
}
