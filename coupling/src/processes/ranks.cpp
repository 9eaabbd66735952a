#include "cfddem/processes/ranks.hpp"

#include <mpi.h>

#include <chrono>
#include <climits>
#include <optional>
#include <stdexcept>
#include <thread>
#include <zmq.hpp>

#include "cfddem/wire/channel.hpp"

namespace cfddem::ranks {

bool several() {
  int running = 0;
  MPI_Initialized(&running);
  return running && count() > 1;
}

int rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int count() {
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

void barrier() { MPI_Barrier(MPI_COMM_WORLD); }

double sum(double local) {
  double out = 0;
  MPI_Allreduce(&local, &out, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return out;
}

double max(double local) {
  double out = 0;
  MPI_Allreduce(&local, &out, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return out;
}

void sum(std::vector<double>& local) {
  MPI_Allreduce(MPI_IN_PLACE, local.data(), static_cast<int>(local.size()), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
}

// The other ranks wait for rank 0's next command asleep, not spinning in MPI: while
// the fluid solves, a spinning rank would take a core from it.
std::string broadcast(const std::string& text) {
  int size = static_cast<int>(text.size());
  MPI_Request request;
  MPI_Ibcast(&size, 1, MPI_INT, 0, MPI_COMM_WORLD, &request);
  for (int done = 0, polls = 0; !done; ++polls) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (!done && polls > 1000) std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  std::string out = root() ? text : std::string(static_cast<std::size_t>(size), '\0');
  MPI_Bcast(out.data(), size, MPI_CHAR, 0, MPI_COMM_WORLD);
  return out;
}

std::vector<double> gather(const std::vector<double>& local) {
  const int n = static_cast<int>(local.size());
  std::vector<int> sizes(root() ? count() : 0), offsets;
  MPI_Gather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  int total = 0;
  for (int s : sizes) offsets.push_back(total), total += s;
  std::vector<double> out(static_cast<std::size_t>(total));
  MPI_Gatherv(local.data(), n, MPI_DOUBLE, out.data(), sizes.data(), offsets.data(), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return out;
}

void hand_on(const protocol::Request& request) { broadcast(nlohmann::json(request).dump()); }

namespace {

// The error of the lowest rank that has one ("" if none), on every rank.
std::string first_error(const std::string& local) {
  const int mine = local.empty() ? INT_MAX : rank();
  int first = INT_MAX;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (first == INT_MAX) return "";
  int size = static_cast<int>(local.size());
  MPI_Bcast(&size, 1, MPI_INT, first, MPI_COMM_WORLD);
  std::string text = rank() == first ? local : std::string(static_cast<std::size_t>(size), '\0');
  MPI_Bcast(text.data(), size, MPI_CHAR, first, MPI_COMM_WORLD);
  return first == 0 ? text : "rank " + std::to_string(first) + ": " + text;
}

std::string error_of(const std::function<void()>& body) {
  try {
    body();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

void all_or_none(const std::function<void()>& local_part) {
  const std::string error = first_error(error_of(local_part));
  if (!error.empty()) throw std::runtime_error(error);
}

protocol::Reply together(const std::function<protocol::Reply()>& carry_out) {
  protocol::Reply reply;
  all_or_none([&] { reply = carry_out(); });
  return reply;
}

void follow(const std::function<protocol::Reply(const protocol::Request&)>& carry_out) {
  for (bool running = true; running;) {
    const auto request = nlohmann::json::parse(broadcast("")).get<protocol::Request>();
    first_error(error_of([&] { carry_out(request); }));
    running = request.command != protocol::Command::Shutdown;
  }
}

void serve_coupler(const ChildOptions& options, protocol::Role role, Segment& segment,
                   const std::function<protocol::Reply(const protocol::Request&)>& carry_out) {
  const bool several_ranks = several();
  if (several_ranks && !root()) return follow(carry_out);
  const std::optional<curve::ChildKeys> keys =
      options.keys.empty() ? std::nullopt : std::optional(curve::read_child_keys(options.keys));
  zmq::context_t ctx;
  Server server(ctx, options.endpoint, role, options.tcp ? &segment : nullptr, keys ? &*keys : nullptr);
  server.serve([&](const protocol::Request& r) {
    if (!several_ranks) return carry_out(r);
    hand_on(r);
    return together([&] { return carry_out(r); });
  });
}

}  // namespace cfddem::ranks
