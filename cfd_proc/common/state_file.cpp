#include "state_file.hpp"

#include <cstdint>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

namespace cfddem::cfd {

namespace {
constexpr std::uint64_t kStateMagic = 0x3130455441544643ULL;  // "CFSTATE01"-ish tag

template <class T>
void put(std::ostream& out, const T& v) { out.write(reinterpret_cast<const char*>(&v), sizeof v); }

template <class T>
T get(std::istream& in, const std::filesystem::path& path) {
  T v{};
  if (!in.read(reinterpret_cast<char*>(&v), sizeof v)) throw std::runtime_error(fmt::format("{} is cut short", path.string()));
  return v;
}
}  // namespace

void write_state(const std::filesystem::path& path, const SolverState& state) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    put(out, kStateMagic);
    put(out, static_cast<std::uint64_t>(state.size()));
    for (const auto& [name, values] : state) {
      put(out, static_cast<std::uint64_t>(name.size()));
      out.write(name.data(), static_cast<std::streamsize>(name.size()));
      put(out, static_cast<std::uint64_t>(values.size()));
      out.write(reinterpret_cast<const char*>(values.data()), static_cast<std::streamsize>(values.size() * sizeof(double)));
    }
    if (!out.flush()) throw std::runtime_error(fmt::format("cannot write {}", tmp.string()));
  }
  std::filesystem::rename(tmp, path);
}

SolverState read_state(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read the fluid state {}", path.string()));
  if (get<std::uint64_t>(in, path) != kStateMagic)
    throw std::runtime_error(fmt::format("{} is not a fluid state file", path.string()));
  SolverState state;
  const auto arrays = get<std::uint64_t>(in, path);
  for (std::uint64_t i = 0; i < arrays; ++i) {
    std::string name(get<std::uint64_t>(in, path), '\0');
    in.read(name.data(), static_cast<std::streamsize>(name.size()));
    std::vector<double> values(get<std::uint64_t>(in, path));
    if (!in.read(reinterpret_cast<char*>(values.data()), static_cast<std::streamsize>(values.size() * sizeof(double))))
      throw std::runtime_error(fmt::format("{} is cut short", path.string()));
    state[name] = std::move(values);
  }
  return state;
}

const std::vector<double>& state_array(const SolverState& state, const std::string& name, std::size_t size) {
  const auto it = state.find(name);
  if (it == state.end()) throw std::runtime_error(fmt::format("the fluid state has no {}", name));
  if (it->second.size() != size)
    throw std::runtime_error(fmt::format("the fluid state's {} has {} values, this grid needs {}", name,
                                         it->second.size(), size));
  return it->second;
}

}  // namespace cfddem::cfd
