// The run's child processes (dem_proc, and the fluid process when a stage has fluid):
// where their executables are, how they are started, each request's round trip under
// supervision (its time limit, the children's health, a second stop signal) and their end.
#pragma once

#include <spdlog/logger.h>

#include <filesystem>
#include <memory>
#include <string>
#include <zmq.hpp>

#include "cfddem/case/case.hpp"
#include "cfddem/wire/channel.hpp"
#include "cfddem/wire/curve.hpp"
#include "cfddem/wire/observables.hpp"
#include "cfddem/wire/segment.hpp"
#include "child_process.hpp"
#include "run_folder.hpp"

namespace cfddem {

// An executable installed beside cfddem (throws CaseError naming it, and `when_missing`,
// when it is not there).
std::filesystem::path find_executable(const std::string& name, const std::string& when_missing = "");
// The child executables the case needs and their launchers (throws naming a missing one).
void find_children(const Case& c);
bool any_fluid_stage(const Case& c);

// One coupled process: its process, its channel and its last reply.
struct Peer {
  std::unique_ptr<ChildProcess> process;
  std::unique_ptr<Client> client;
  protocol::Reply last;
  double busy_seconds = 0;  // wall time spent waiting for this peer in the current stage
};

class Peers {
  zmq::context_t context_;  // first: the channels' sockets close before it ends
  // With TCP: the run's CURVE pair and the check of the children's keys on the context.
  curve::KeyPair keys_;
  std::unique_ptr<curve::Gatekeeper> gatekeeper_;

 public:
  Peers(const Case& c, const RunFolder& folder, Segment& segment);
  // Starts dem_proc, and the fluid process when a stage has fluid.
  void start();
  protocol::Reply call(Peer& peer, const protocol::Request& request);
  // The last replies, typed.
  observables::DemState dem_state() const;
  observables::FluidState fluid_state() const;
  // Asks each child to shut down and waits for it.
  void shutdown(spdlog::logger& log);

  Peer dem, fluid;

 private:
  bool tcp() const { return case_.transport.kind == "tcp"; }
  void start_peer(Peer& peer, const std::string& executable, const std::string& work, protocol::Role role,
                  const ProcessSpec& how);
  void alive();

  const Case& case_;
  const RunFolder& folder_;
  Segment& segment_;
};

}  // namespace cfddem
