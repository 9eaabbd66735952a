#include "cost_estimate.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "stage_plan.hpp"

namespace cfddem {

namespace fs = std::filesystem;

fs::path default_rates_path() {
  if (const char* file = std::getenv("CFDDEM_RATES")) return file;
  if (const char* data = std::getenv("XDG_DATA_HOME")) return fs::path(data) / "cfddem/rates.json";
  const char* home = std::getenv("HOME");
  return fs::path(home ? home : ".") / ".local/share/cfddem/rates.json";
}

DemRates load_rates(const fs::path& path) {
  const fs::path file = path.empty() ? default_rates_path() : path;
  std::ifstream in(file);
  if (!in) {
    if (!path.empty()) throw std::runtime_error(fmt::format("{}: no such rate file", file.string()));
    // dem_proc sorted on the dense 38,000-grain specimen; its coupled seepage (docs/cost.md).
    return {2.2e6, 1.5e6, "the dense 38,000-grain paper specimen (docs/cost.md; no rate file here)"};
  }
  try {
    const auto j = nlohmann::json::parse(in);
    const DemRates rates{j.at("dry").get<double>(), j.at("with_fluid").get<double>(),
                         fmt::format("{} ({})", j.value("measured_on", "unnamed"), file.string())};
    if (!(rates.dry > 0 && rates.with_fluid > 0)) throw std::runtime_error("rates must be positive");
    return rates;
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: expected {{\"dry\": particle-steps/s, \"with_fluid\": "
                                         "particle-steps/s, \"measured_on\": text}}: {}",
                                         file.string(), e.what()));
  }
}

std::vector<StageCost> estimate_cost(const Case& c, const DemRates& rates) {
  std::vector<StageCost> out;
  const double particles = static_cast<double>(c.dem.capacity());
  for (const auto& planned : plan(c)) {
    const StageSpec s = planned_spec(c, planned);
    StageCost cost{planned.label, std::round(s.duration / s.dem.timestep), particles};
    cost.particle_steps = cost.steps * particles;
    const double core_seconds = cost.particle_steps / (s.fluid ? rates.with_fluid : rates.dry);
    cost.wall_seconds = core_seconds / c.dem_process.ranks;
    const int cores = c.dem_process.ranks + (s.fluid ? c.fluid_process.ranks : 0);
    cost.core_hours = cost.wall_seconds * cores / 3600;
    out.push_back(cost);
  }
  return out;
}

}  // namespace cfddem
