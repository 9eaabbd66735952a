// dem_proc on several MPI ranks (LIGGGHTS's domain decomposition): rank 0 talks to the
// coupler and every rank owns its atoms; these make the ranks' parts one answer.
#pragma once

#include <string>
#include <vector>

namespace cfddem::dem::ranks {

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

}  // namespace cfddem::dem::ranks
