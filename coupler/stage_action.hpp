// A stage action: one feature of a stage on the coupler's side (servo walls, strain
// loading, the `until` rule; an application's own, as suffusion/actions/ holds), each in
// its own file that registers it. The stage loop calls the actions of the stage and knows
// none of them: each says what the fluid must be told as the stage begins, moves its
// walls every interval, may end the stage, adds its own columns to the rows and entries
// to the stage's summary, and keeps its own state in a checkpoint inside the stage.
#pragma once

#include <spdlog/logger.h>

#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cfddem/case/case.hpp"
#include "cfddem/wire/observables.hpp"
#include "cfddem/models/registry.hpp"
#include "cfddem/case/stage_sections.hpp"
#include "specimen.hpp"

namespace cfddem {

class Results;

// What an action is made from: the case, its stage (as it runs in its branch) and the
// specimen's walls as the stage begins.
struct ActionContext {
  const Case& c;
  const StageSpec& stage;
  const WallBox& start;
  spdlog::logger& log;
};

// What a row is made from, after an interval: the walls, the DEM's and (in a stage with
// fluid, else nullptr) the fluid's state; for a row, the particles in shared memory and
// the layers measured in them (nullptr between rows, and for an action tried alone).
struct RowInputs {
  const WallBox& box;
  const observables::DemState& dem;
  const observables::FluidState* fluid;
  const Segment* segment = nullptr;
  const Layers* layers = nullptr;
};

class StageAction {
 public:
  virtual ~StageAction() = default;
  // Pressure faces the fluid takes at their value for this stage ({face: Pa}).
  virtual void fluid_pressures(std::map<std::string, double>& /*pressures*/) const {}
  virtual bool moves_walls() const { return false; }
  // The fastest it moves a wall [m/s] (the watchdog allows grains that speed).
  virtual double wall_speed() const { return 0; }
  // The velocities of its walls for the next `interval` seconds, as set_wall_motion takes them.
  virtual void move_walls(const WallBox& /*box*/, double /*interval*/, nlohmann::json& /*walls*/) {}
  virtual void halt_walls(nlohmann::json& /*walls*/) const {}
  // Called once per interval: whether the stage has reached its end before its duration,
  // and why (for the log).
  virtual bool ends_stage(const RowInputs& /*now*/, std::string& /*why*/) { return false; }
  virtual void record(const RowInputs& /*in*/, Observables& /*row*/) {}
  virtual void summarise(const Results& /*results*/, nlohmann::ordered_json& /*summary*/) const {}
  // Its state for a checkpoint inside the stage, and back. The checkpoint keeps all an
  // action needs: the rows may be lost with a damaged results file.
  virtual nlohmann::json state() const { return nullptr; }
  virtual void restore(const nlohmann::json& /*state*/) {}
};

// Kinetic energy / (mean wall stress x solid volume): a stage's grains are at rest under
// their load where this is small (about 1e-5); infinite while the walls carry nothing.
double kinetic_energy_ratio(const RowInputs& now);

// Whether a condition has held without a break over the last tenth of a stage so far (and
// at least 10 intervals), so that a passing moment does not end the stage.
class SettledSpell {
 public:
  bool update(bool calm);  // once per interval
  nlohmann::json state() const { return {{"intervals", intervals_}, {"calm_intervals", calm_intervals_}}; }
  void restore(const nlohmann::json& state);

 private:
  long intervals_ = 0, calm_intervals_ = 0;
};

// The factory of an action gives nullptr for a stage that does not use it.
using StageActions = Registry<StageAction, const ActionContext&>;
StageActions& stage_actions();
// An action registers itself once, from its own file of its name, with the case section
// it owns when it has one (the case reader reads the stage key of the action's name).
struct StageActionRegistration {
  StageActionRegistration(const std::string& name, StageActions::Factory make,
                          std::optional<StageSection> section = std::nullopt);
};

// An action made from its own section's value (of type Spec), in the stages that have
// the section: `make(spec, context)` gives the action.
template <class Spec>
struct SectionActionRegistration {
  template <class Make>
  SectionActionRegistration(const std::string& name, StageSection section, Make make)
      : registration(
            name,
            [name, make](const ActionContext& c) -> std::unique_ptr<StageAction> {
              const Spec* spec = c.stage.section<Spec>(name);
              if (!spec) return nullptr;
              return make(*spec, c);
            },
            std::move(section)) {}
  StageActionRegistration registration;
};

// The actions of one stage, in name order, called together.
class StageActionList {
 public:
  explicit StageActionList(const ActionContext& context);
  std::map<std::string, double> fluid_pressures() const;
  bool moves_walls() const;
  double wall_speed() const;
  nlohmann::json move_walls(const WallBox& box, double interval);
  nlohmann::json halt_walls() const;
  // Every action is asked every interval (a rule counts the intervals it has seen); the
  // first that ends the stage gives its name (`by`) and why.
  bool ends_stage(const RowInputs& now, std::string& by, std::string& why);
  void record(const RowInputs& in, Observables& row);
  void summarise(const Results& results, nlohmann::ordered_json& summary) const;
  // {action name: its state}, and back.
  nlohmann::json state() const;
  void restore(const nlohmann::json& state);

 private:
  std::vector<std::pair<std::string, std::unique_ptr<StageAction>>> actions_;
};

}  // namespace cfddem
