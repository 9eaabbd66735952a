#include "stage_plan.hpp"

#include <fmt/format.h>

namespace cfddem {

std::vector<PlannedStage> plan(const Case& c) {
  std::vector<PlannedStage> out;
  const auto branch = static_cast<int>(c.branch_point()), count = static_cast<int>(c.stages.size());
  for (int i = 0; i < branch; ++i) out.push_back({i, c.stages[i].name, std::nullopt});
  for (double p : c.branch_values)
    for (int i = branch; i < count; ++i) out.push_back({i, branch_label(c.stages[i].name, p), p, i == branch});
  return out;
}

StageSpec planned_spec(const Case& c, const PlannedStage& planned) {
  StageSpec stage = c.stages[planned.index];
  if (planned.branch_value) {
    stage.branch_value = planned.branch_value;
    stage.dem = stage_dem_at(stage.dem, c.dem, *planned.branch_value);
  }
  return stage;
}

std::size_t first_to_run(const std::vector<PlannedStage>& stages, const nlohmann::json& done,
                         const std::function<bool(const std::string& label)>& has_checkpoint) {
  std::size_t first = 0;
  while (first < stages.size() && done.contains(stages[first].label) && has_checkpoint(stages[first].label)) ++first;
  return first;
}

std::optional<std::string> starts_from(const Case& c, const std::vector<PlannedStage>& stages, std::size_t i,
                                       std::size_t first) {
  // The case reader makes sure a shared stage comes before the branches.
  if (stages[i].starts_branch) return c.stages[c.branch_point() - 1].name;
  if (i == first && first > 0) return stages[i - 1].label;
  return std::nullopt;
}

std::string branch_label(const std::string& stage, double branch_value) {
  return fmt::format("{}_{:g}kPa", stage, branch_value / 1000);
}

}  // namespace cfddem
