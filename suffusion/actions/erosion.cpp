// Erosion of the groups a screen lets through, in every stage of a case with a screen,
// from dem_proc's tallies: eroded count and mass, erosion ratio (eroded / initial fines
// mass) and its rate between rows [1/s].
#include <fmt/format.h>

#include <optional>
#include <stdexcept>

#include "fines.hpp"
#include "stage_action.hpp"

namespace cfddem {

namespace {

double time_of(const Observables& row) {
  const auto it = row.find("time");
  if (it == row.end()) throw std::logic_error("a row without its time");
  return it->second;
}

class ErosionRecord final : public StageAction {
 public:
  explicit ErosionRecord(const DemSpec& dem) : fines_(suffusion::fines_group_names(dem)) {}

  void record(const RowInputs& in, Observables& row) override {
    if (fines_.empty()) return;
    double count = 0, mass = 0, remaining = 0;
    for (const auto& g : fines_) {
      const auto& tally = in.dem.groups.at(g);
      count += tally.removed_count;
      mass += tally.removed_mass;
      remaining += tally.mass;
    }
    const double ratio = mass + remaining > 0 ? mass / (mass + remaining) : 0.0;
    const double time = time_of(row);
    row["erosion.eroded_count"] = count;
    row["erosion.eroded_mass"] = mass;
    row["erosion.initial_fines_mass"] = mass + remaining;
    row["erosion.ratio"] = ratio;
    // A stage's first row has no rate yet.
    row["erosion.rate"] =
        previous_ && time > previous_->first ? (ratio - previous_->second) / (time - previous_->first) : 0.0;
    previous_ = {time, ratio};
  }

  // The last row's time and ratio, for the rate at the row after a checkpoint.
  nlohmann::json state() const override {
    return previous_ ? nlohmann::json{previous_->first, previous_->second} : nlohmann::json();
  }
  void restore(const nlohmann::json& state) override {
    if (state.is_array()) previous_ = {state.at(0).get<double>(), state.at(1).get<double>()};
  }

 private:
  std::vector<std::string> fines_;
  std::optional<std::pair<double, double>> previous_;  // time, erosion ratio
};

const StageActionRegistration registration{
    "erosion",
    [](const ActionContext& c) { return c.c.dem.screen ? std::make_unique<ErosionRecord>(c.c.dem) : nullptr; }};

}  // namespace

}  // namespace cfddem
