// dem_proc: runs LIGGGHTS for the coupler. Started by the coupler, never by hand:
//   dem_proc --case RUN/case.yaml --endpoint ipc://... (--segment NAME | --tcp) --workdir RUN/dem
// Under mpirun every rank runs its part of LIGGGHTS's domain; rank 0 answers the coupler.
#include <cstdio>
#include <exception>

#include <mpi.h>

#include "cfddem/case.hpp"
#include "cfddem/child_options.hpp"
#include "cfddem/segment.hpp"
#include "dem_session.hpp"
#include "cfddem/ranks.hpp"

int main(int argc, char** argv) {
  CLI::App app{"cfddem DEM process (LIGGGHTS)"};
  cfddem::ChildOptions options;
  cfddem::add_child_options(app, options);
  CLI11_PARSE(app, argc, argv);

  MPI_Init(&argc, &argv);
  int status = 0;
  try {
    cfddem::enter_workdir(options);
    const cfddem::Case c = cfddem::load_case(options.case_path, {}, cfddem::ActionSections::Unread);
    if (options.tcp && cfddem::ranks::count() > 1)
      throw std::runtime_error("several ranks share the particle arrays through shared memory: not with --tcp");
    cfddem::Segment segment = cfddem::open_segment(options, c);
    cfddem::dem::DemSession session(c, segment, options.workdir);
    cfddem::ranks::serve_coupler(options, cfddem::protocol::Role::Dem, segment,
                                 [&](const cfddem::protocol::Request& r) { return session.handle(r); });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem_proc: %s\n", e.what());
    status = 1;
  }
  MPI_Finalize();
  return status;
}
