// A process on several MPI ranks (dem_proc: LIGGGHTS's domain decomposition; cfd_openfoam:
// OpenFOAM's decomposed mesh): rank 0 talks to the coupler, every rank owns its part of
// the particles or cells, and these make the ranks' parts one answer. MPI must be running
// (MPI_Init by the process, or OpenFOAM's Pstream).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "cfddem/processes/child.hpp"
#include "cfddem/wire/protocol.hpp"
#include "cfddem/wire/segment.hpp"

namespace cfddem::ranks {

// More than one rank running (false before MPI starts, e.g. in a solver on one process).
bool several();
int rank();
int count();
inline bool root() { return rank() == 0; }
void barrier();
double sum(double local);
double max(double local);
void sum(std::vector<double>& local);  // element-wise, in place, on every rank
// Rank 0's text on every rank (the others wait for it without holding a core).
std::string broadcast(const std::string& text);
// Every rank's values, one after another, on rank 0 (empty elsewhere).
std::vector<double> gather(const std::vector<double>& local);
// Rank 0 hands each of the coupler's requests on and carries it out with `together`;
// every other rank carries them out as they come with `follow`, until shutdown. After
// each request the ranks compare outcomes: rank 0 throws the first rank's error, so a
// failure on any rank reaches the coupler (named "rank K: ..." when not rank 0's own).
void hand_on(const protocol::Request& request);
// Runs a part that does no MPI (files, parsing); throws the first rank's error on every
// rank, so that no rank goes on into a collective step the others will not reach.
void all_or_none(const std::function<void()>& local_part);
protocol::Reply together(const std::function<protocol::Reply()>& carry_out);
void follow(const std::function<protocol::Reply(const protocol::Request&)>& carry_out);

// A child process's whole command loop: answers the coupler at its endpoint until it says
// shutdown, carrying out each request on every rank when there are several (rank 0
// answers and hands it on) and directly on one. With the TCP transport `segment` is the
// process's own copy, which the messages keep up to date, and its key file proves it.
void serve_coupler(const ChildOptions& options, protocol::Role role, Segment& segment,
                   const std::function<protocol::Reply(const protocol::Request&)>& carry_out);

}  // namespace cfddem::ranks
