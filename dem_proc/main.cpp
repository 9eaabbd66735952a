// dem_proc: runs LIGGGHTS for the coupler. Started by the coupler, never by hand:
//   dem_proc --case RUN/case.yaml --endpoint ipc://... --segment NAME --workdir RUN/dem
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>
#include <mpi.h>
#include <zmq.hpp>

#include "cfddem/case.hpp"
#include "cfddem/channel.hpp"
#include "cfddem/segment.hpp"
#include "dem_session.hpp"

int main(int argc, char** argv) {
  CLI::App app{"cfddem DEM process (LIGGGHTS)"};
  std::string case_path, endpoint, segment_name, workdir;
  app.add_option("--case", case_path, "resolved case file")->required();
  app.add_option("--endpoint", endpoint, "ZeroMQ endpoint of the coupler")->required();
  app.add_option("--segment", segment_name, "shared-memory segment name")->required();
  app.add_option("--workdir", workdir, "folder for LIGGGHTS input, log and walls")->required();
  CLI11_PARSE(app, argc, argv);

  MPI_Init(&argc, &argv);
  int status = 0;
  try {
    const cfddem::Case c = cfddem::load_case(case_path);
    cfddem::Segment segment = cfddem::Segment::attach(segment_name);
    zmq::context_t ctx;
    cfddem::Server server(ctx, endpoint);
    cfddem::dem::DemSession session(c, segment, workdir);
    server.serve([&](const cfddem::protocol::Request& r) { return session.handle(r); });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem_proc: %s\n", e.what());
    status = 1;
  }
  MPI_Finalize();
  return status;
}
