#include "ranks.hpp"

#include <mpi.h>

#include <chrono>
#include <thread>

namespace cfddem::dem::ranks {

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

}  // namespace cfddem::dem::ranks
