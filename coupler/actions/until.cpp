// The `until` rule: a stage with a servo ends before its duration once every servo wall
// is within `stress_tolerance` of the target and the kinetic energy ratio, kinetic
// energy / (mean wall stress x solid volume), is below `kinetic_energy_ratio`, without a
// break over the last tenth of the stage so far (and at least 10 intervals), so that a
// passing moment does not end it (stage key `until`).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "cfddem/case/stage_sections.hpp"
#include "servo.hpp"
#include "stage_action.hpp"

namespace cfddem {

namespace {

struct UntilSpec {
  double stress_tolerance;      // relative
  double kinetic_energy_ratio;  // [-]
};

UntilSpec read_until(CaseReader& r, const Case&, const StageSpec& stage) {
  if (!servo_of(stage)) r.fail_here("a stage with a servo (the rule watches the servo walls)");
  return {r.positive("stress_tolerance", 0.01, "a positive relative tolerance"),
          r.positive("kinetic_energy_ratio", 1e-5, "a positive ratio")};
}

class UntilSettled final : public StageAction {
 public:
  UntilSettled(const UntilSpec& rule, const ServoSpec& servo, double target)
      : rule_(rule), servo_(servo), target_(target) {}

  bool ends_stage(const RowInputs& now, std::string& why) override {
    const bool calm = largest_error(now.box) <= rule_.stress_tolerance &&
                      kinetic_energy_ratio(now) <= rule_.kinetic_energy_ratio;
    why = fmt::format("stress within {:.2g}, kinetic energy ratio below {:.2g}", rule_.stress_tolerance,
                      rule_.kinetic_energy_ratio);
    return spell_.update(calm);
  }

  nlohmann::json state() const override { return spell_.state(); }

  void restore(const nlohmann::json& state) override { spell_.restore(state); }

 private:
  // The largest relative stress error over the servo walls.
  double largest_error(const WallBox& box) const {
    double largest = 0;
    for (Face f : servo_.walls)
      largest = std::max(largest, std::abs(box.stress(f) - target_) / target_);
    return largest;
  }

  UntilSpec rule_;
  ServoSpec servo_;
  double target_;  // [Pa], the servo's
  SettledSpell spell_;
};

// Its section is read only beside a servo, whose walls it watches.
const SectionActionRegistration<UntilSpec> registration{
    "until", {read_until, nullptr, nullptr, nullptr, nullptr, {"servo"}}, [](const UntilSpec& spec, const ActionContext& c) {
      return std::make_unique<UntilSettled>(spec, *servo_of(c.stage), servo_target(c.stage));
    }};

}  // namespace

}  // namespace cfddem
