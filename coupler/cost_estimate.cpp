#include "cost_estimate.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

namespace cfddem {

namespace fs = std::filesystem;
using json = nlohmann::json;

fs::path default_rates_path() {
  if (const char* file = std::getenv("CFDDEM_RATES")) return file;
  if (const char* data = std::getenv("XDG_DATA_HOME")) return fs::path(data) / "cfddem/rates.json";
  const char* home = std::getenv("HOME");
  return fs::path(home ? home : ".") / ".local/share/cfddem/rates.json";
}

namespace {

// dem_proc sorted on the dense 38,000-grain specimen; its coupled seepage (docs/cost.md).
const DemRates kDenseSpecimen{2.2e6, 1.5e6, "the dense 38,000-grain paper specimen (docs/cost.md; no rate file here)"};

// A kind of stage the rate file's runs did not have takes the dense specimen's rate.
DemRates parse_rates(const json& j, const fs::path& file) {
  if (!j.contains("dry") && !j.contains("with_fluid")) throw std::runtime_error("neither dry nor with_fluid");
  DemRates rates{j.value("dry", kDenseSpecimen.dry), j.value("with_fluid", kDenseSpecimen.with_fluid),
                 fmt::format("{} ({}{})", j.value("measured_on", "unnamed"), file.string(),
                             j.contains("dry") && j.contains("with_fluid")
                                 ? ""
                                 : fmt::format("; {} from the dense paper specimen",
                                               j.contains("dry") ? "with fluid" : "dry"))};
  if (!(rates.dry > 0 && rates.with_fluid > 0)) throw std::runtime_error("rates must be positive");
  const json per_rank = j.value("per_rank", json::object()), lengths = j.value("stage_lengths", json::array());
  for (const auto& [ranks, r] : per_rank.items())
    rates.per_rank[std::stoi(ranks)] = {r.at("dry").get<double>(), r.at("with_fluid").get<double>()};
  for (const auto& s : lengths)
    rates.lengths.push_back({s.at("settings").get<std::string>(), s.at("particles").get<double>(),
                             s.at("length").get<double>(), s.at("ended_by").get<std::string>() != "duration",
                             s.value("run", ""), s.value("ranks", 1), s.value("rate", 0.0)});
  return rates;
}

// Per DEM core at the case's rank count, and what it rests on.
double rate_per_core(const Case& c, const DemRates& rates, bool fluid, std::string& basis) {
  const int ranks = c.dem_process.ranks;
  const auto measured = rates.per_rank.find(ranks);
  if (ranks == 1 || measured == rates.per_rank.end()) {
    if (ranks > 1) basis = fmt::format("; the one-rank rate shared evenly over {} ranks (not measured on {})", ranks, ranks);
    return fluid ? rates.with_fluid : rates.dry;
  }
  basis = fmt::format("; the rate measured on {} ranks", ranks);
  return fluid ? measured->second.second : measured->second.first;
}

struct Expected {
  double seconds;
  double rate;  // per DEM core; 0: the rate file's own
  std::string basis;
};

// The stage's earlier runs at the size nearest this case's (within 10 % of it: measured
// here; else extrapolated, unscaled: docs/convergence.md found an erosion's end does not
// follow the specimen's size); a run whose rule never fired counts as this whole
// duration, and its rate counts where its DEM had this case's ranks. Runs of the same
// settings first, else of any stage of the same name.
Expected expected_from_earlier_runs(const std::vector<StageLength>& lengths, const std::string& settings,
                                    const std::string& name, double particles, double duration, int ranks) {
  std::vector<const StageLength*> pool;
  for (const auto& s : lengths)
    if (s.settings == settings) pool.push_back(&s);
  const bool same_settings = !pool.empty();
  if (!same_settings)
    for (const auto& s : lengths)
      if (s.settings.rfind(name + "|", 0) == 0) pool.push_back(&s);
  if (pool.empty()) return {duration, 0, "its whole duration: no earlier run of it in the rate file"};
  auto distance = [&](const StageLength* s) { return std::abs(std::log(s->particles / particles)); };
  const auto* nearest = *std::min_element(pool.begin(), pool.end(), [&](auto* a, auto* b) { return distance(a) < distance(b); });
  double seconds = 0, rate = 0;
  int count = 0, rated = 0;
  for (const auto* s : pool) {
    if (std::abs(std::log(s->particles / nearest->particles)) >= 0.1) continue;
    seconds += s->ended_by_rule ? std::min(s->length, duration) : duration, ++count;
    if (s->rate > 0 && s->ranks == ranks) rate += s->rate, ++rated;
  }
  const std::string runs = count == 1 ? nearest->run : fmt::format("{} runs", count);
  const std::string of = same_settings ? "" : ", a stage of the same name with other settings";
  const std::string at = distance(nearest) < 0.1
                             ? fmt::format("measured at this size ({}{})", runs, of)
                             : fmt::format("extrapolated: measured at {:.0f} particles ({}{}), not scaled to {:.0f}",
                                           nearest->particles, runs, of, particles);
  return {std::min(duration, seconds / count), rated ? rate / rated : 0,
          at + (rated ? fmt::format(", at its rate there on {} rank{}", ranks, ranks > 1 ? "s" : "") : "")};
}

}  // namespace

DemRates load_rates(const fs::path& path) {
  const fs::path file = path.empty() ? default_rates_path() : path;
  std::ifstream in(file);
  if (!in) {
    if (!path.empty()) throw std::runtime_error(fmt::format("{}: no such rate file", file.string()));
    return kDenseSpecimen;
  }
  try {
    return parse_rates(json::parse(in), file);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: expected {{\"dry\": particle-steps/s, \"with_fluid\": "
                                         "particle-steps/s, \"measured_on\": text, optionally \"per_rank\" and "
                                         "\"stage_lengths\" (scripts/measure_rates.py)}}: {}",
                                         file.string(), e.what()));
  }
}

std::string stage_settings(const Case& c, const PlannedStage& planned) {
  // The case leaves skipped stages out of its list; the resolved tree keeps them.
  YAML::Node stage;
  int index = -1;
  for (const auto& node : YAML::Load(c.resolved_yaml)["stages"])
    if (!node["skip"].as<bool>(false) && ++index == planned.index) stage = YAML::Clone(node);
  for (const char* key : {"name", "duration", "skip", "dem", "coupling_interval", "output_interval", "snapshot_interval"})
    stage.remove(key);
  stage.SetStyle(YAML::EmitterStyle::Flow);
  YAML::Emitter out;
  out << stage;
  const std::string branch = planned.branch_value ? fmt::format("|{:g} Pa", *planned.branch_value) : "";
  return c.stages[planned.index].name + "|" + out.c_str() + branch;
}

int stage_cores(const Case& c, const StageSpec& s) {
  return c.dem_process.ranks + (s.fluid ? c.fluid_process.ranks : 0);
}

std::vector<StageCost> estimate_cost(const Case& c, const DemRates& rates) {
  std::vector<StageCost> out;
  const double particles = static_cast<double>(c.dem.capacity());
  for (const auto& planned : plan(c)) {
    const StageSpec s = planned_spec(c, planned);
    StageCost cost{planned.label, std::round(s.duration / s.dem.timestep), particles};
    cost.particle_steps = cost.steps * particles;
    const auto expected = expected_from_earlier_runs(rates.lengths, stage_settings(c, planned), s.name, particles,
                                                     s.duration, c.dem_process.ranks);
    std::string rate_basis;
    const double rate = expected.rate > 0 ? expected.rate : rate_per_core(c, rates, s.fluid, rate_basis);
    cost.wall_seconds = cost.particle_steps / rate / c.dem_process.ranks;
    cost.core_hours = cost.wall_seconds * stage_cores(c, s) / 3600;
    cost.expected_seconds = expected.seconds;
    cost.expected_wall_seconds = cost.wall_seconds * expected.seconds / s.duration;
    cost.expected_core_hours = cost.core_hours * expected.seconds / s.duration;
    cost.length_basis = expected.basis + rate_basis;
    out.push_back(cost);
  }
  return out;
}

}  // namespace cfddem
