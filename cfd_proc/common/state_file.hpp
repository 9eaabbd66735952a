// A fluid solver's state for a checkpoint inside a stage: named arrays of doubles in
// one binary file, written under a temporary name and renamed, so a file that exists is whole.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace cfddem::cfd {

using SolverState = std::map<std::string, std::vector<double>>;

void write_state(const std::filesystem::path& path, const SolverState& state);
// Throws naming the file when it is not a state file or an array is missing.
SolverState read_state(const std::filesystem::path& path);
// The array `name` of `state`, which must hold `size` values.
const std::vector<double>& state_array(const SolverState& state, const std::string& name, std::size_t size);

}  // namespace cfddem::cfd
