#include "stage_action.hpp"

#include <algorithm>
#include <limits>

namespace cfddem {

StageActions& stage_actions() {
  static StageActions registry{"stage action"};
  return registry;
}

StageActionRegistration::StageActionRegistration(const std::string& name, StageActions::Factory make,
                                                 std::optional<StageSection> section) {
  stage_actions().add(name, std::move(make));
  if (section) stage_sections().add(name, std::move(*section));
}

double kinetic_energy_ratio(const RowInputs& now) {
  const WallBox& box = now.box;
  const double stress = (box.axis_stress(0) + box.axis_stress(1) + box.axis_stress(2)) / 3;
  return stress > 0 ? now.dem.kinetic_energy / (stress * now.dem.solid_volume) : std::numeric_limits<double>::infinity();
}

bool SettledSpell::update(bool calm) {
  ++intervals_;
  calm_intervals_ = calm ? calm_intervals_ + 1 : 0;
  return calm_intervals_ >= std::max<long>(10, intervals_ / 10);
}

void SettledSpell::restore(const nlohmann::json& state) {
  intervals_ = state.at("intervals");
  calm_intervals_ = state.at("calm_intervals");
}

StageActionList::StageActionList(const ActionContext& context) : actions_(stage_actions().make_all(context)) {}

std::map<std::string, double> StageActionList::fluid_pressures() const {
  std::map<std::string, double> pressures;
  for (const auto& [name, a] : actions_) a->fluid_pressures(pressures);
  return pressures;
}

bool StageActionList::moves_walls() const {
  return std::any_of(actions_.begin(), actions_.end(), [](const auto& a) { return a.second->moves_walls(); });
}

double StageActionList::wall_speed() const {
  double speed = 0;
  for (const auto& [name, a] : actions_) speed += a->wall_speed();
  return speed;
}

nlohmann::json StageActionList::move_walls(const WallBox& box, double interval) {
  nlohmann::json walls = nlohmann::json::object();
  for (const auto& [name, a] : actions_) a->move_walls(box, interval, walls);
  return walls;
}

nlohmann::json StageActionList::halt_walls() const {
  nlohmann::json walls = nlohmann::json::object();
  for (const auto& [name, a] : actions_) a->halt_walls(walls);
  return walls;
}

bool StageActionList::ends_stage(const RowInputs& now, std::string& by, std::string& why) {
  bool ends = false;
  for (const auto& [name, a] : actions_) {
    std::string reason;
    if (a->ends_stage(now, reason) && !ends) ends = true, by = name, why = reason;
  }
  return ends;
}

void StageActionList::record(const RowInputs& in, Observables& row) {
  for (const auto& [name, a] : actions_) a->record(in, row);
}

void StageActionList::summarise(const Results& results, nlohmann::ordered_json& summary) const {
  for (const auto& [name, a] : actions_) a->summarise(results, summary);
}

nlohmann::json StageActionList::state() const {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, a] : actions_) out[name] = a->state();
  return out;
}

void StageActionList::restore(const nlohmann::json& state) {
  for (const auto& [name, a] : actions_) a->restore(state.value(name, nlohmann::json()));
}

}  // namespace cfddem
