// The `until` rule: a stage with a servo ends before its duration once every servo wall
// is within `stress_tolerance` of the target and the kinetic energy ratio, kinetic
// energy / (mean wall stress x solid volume), is below `kinetic_energy_ratio`, without a
// break over the last tenth of the stage so far (and at least 10 intervals), so that a
// passing moment does not end it (stage key `until`).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "stage_action.hpp"

namespace cfddem {

namespace {

class UntilSettled final : public StageAction {
 public:
  UntilSettled(const UntilSpec& rule, const ServoSpec& servo) : rule_(rule), servo_(servo) {}

  bool ends_stage(const RowInputs& now, std::string& why) override {
    const WallBox& box = now.box;
    const double stress = (box.axis_stress(0) + box.axis_stress(1) + box.axis_stress(2)) / 3;
    const bool calm = largest_error(box) <= rule_.stress_tolerance && stress > 0 &&
                      now.dem.kinetic_energy / (stress * now.dem.solid_volume) <= rule_.kinetic_energy_ratio;
    ++intervals_;
    calm_intervals_ = calm ? calm_intervals_ + 1 : 0;
    why = fmt::format("stress within {:.2g}, kinetic energy ratio below {:.2g}", rule_.stress_tolerance,
                      rule_.kinetic_energy_ratio);
    return calm_intervals_ >= std::max<long>(10, intervals_ / 10);
  }

  nlohmann::json state() const override { return {{"intervals", intervals_}, {"calm_intervals", calm_intervals_}}; }

  void restore(const nlohmann::json& state, const Observables&) override {
    intervals_ = state.at("intervals");
    calm_intervals_ = state.at("calm_intervals");
  }

 private:
  // The largest relative stress error over the servo walls.
  double largest_error(const WallBox& box) const {
    double largest = 0;
    for (Face f : servo_.walls)
      largest = std::max(largest, std::abs(box.stress(f) - servo_.target_stress) / servo_.target_stress);
    return largest;
  }

  UntilSpec rule_;
  ServoSpec servo_;
  long intervals_ = 0, calm_intervals_ = 0;
};

// The case reader allows `until` only beside a servo, whose walls it watches.
const StageActionRegistration registration{
    stage_actions(), "until", [](const ActionContext& c) {
      return c.stage.until ? std::make_unique<UntilSettled>(*c.stage.until, *c.stage.servo) : nullptr;
    }};

}  // namespace

}  // namespace cfddem
