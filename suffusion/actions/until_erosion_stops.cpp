// The end of erosion: a stage with an open screen ends before its duration once the
// fines it lets through have nearly stopped leaving, so that a specimen whose erosion is
// over does not pay for the rest of the seepage (stage key `until_erosion_stops`).
// Over the last `window` seconds the eroded mass must have grown by less than `rate`
// x window x the initial fines mass (the erosion ratio's own measure), after it grew
// faster than that over a window of the stage: erosion that never starts (the fines
// take a while to reach the screen) does not end it, and the stage runs its duration.
#include <fmt/format.h>

#include <algorithm>
#include <deque>

#include "cfddem/case/stage_sections.hpp"
#include "fines.hpp"
#include "stage_action.hpp"

namespace cfddem {

namespace {

struct ErosionEndSpec {
  double rate;    // of the initial fines mass per second [1/s]
  double window;  // [s]
};

ErosionEndSpec read_erosion_end(CaseReader& r, const Case& c, const StageSpec& stage) {
  if (!stage.screen) r.fail_here("a stage with an open screen (screen: true), through which the fines leave");
  const ErosionEndSpec spec{r.positive("rate", "a positive fraction of the initial fines mass per second [1/s]"),
                            r.positive("window", "a positive time [s]")};
  // A stage without fluid or moving walls is only looked at once per row.
  const double looked_at = std::max(c.exchange_time(stage), stage.output_interval);
  if (spec.window < 2 * looked_at)
    r.fail("window", fmt::format("at least two output intervals ({:.3g} s)", 2 * looked_at),
           fmt::format("{:g} s", spec.window));
  return spec;
}

class ErosionEnd final : public StageAction {
 public:
  ErosionEnd(const ErosionEndSpec& spec, const DemSpec& dem) : spec_(spec), fines_(suffusion::fines_group_names(dem)) {}

  bool ends_stage(const RowInputs& now, std::string& why) override {
    double eroded = 0, initial = 0;
    for (const auto& g : fines_) {
      const auto& tally = now.dem.groups.at(g);
      eroded += tally.removed_mass;
      initial += tally.removed_mass + tally.mass;
    }
    const double t = now.dem.time;
    samples_.push_back({t, eroded});
    // The oldest sample kept is the last one at least a window back.
    while (samples_.size() > 2 && samples_[1].time <= t - spec_.window) samples_.pop_front();
    const Sample& back = samples_.front();
    if (back.time > t - spec_.window || initial <= 0) return false;  // not a whole window yet
    const double rate = (eroded - back.eroded_mass) / (t - back.time) / initial;
    why = fmt::format("{:.3g} of the initial fines per second over the last {:g} s, below {:g}", rate, t - back.time,
                      spec_.rate);
    if (rate >= spec_.rate) eroding_ = true;
    return eroding_ && rate < spec_.rate;
  }

  nlohmann::json state() const override {
    nlohmann::json samples = nlohmann::json::array();
    for (const auto& s : samples_) samples.push_back({s.time, s.eroded_mass});
    return {{"eroding", eroding_}, {"samples", samples}};
  }

  void restore(const nlohmann::json& state) override {
    eroding_ = state.at("eroding");
    samples_.clear();
    for (const auto& s : state.at("samples")) samples_.push_back({s.at(0).get<double>(), s.at(1).get<double>()});
  }

 private:
  struct Sample {
    double time, eroded_mass;
  };
  ErosionEndSpec spec_;
  std::vector<std::string> fines_;
  std::deque<Sample> samples_;  // over the last window, one per interval
  bool eroding_ = false;        // faster than the rate over a window of this stage
};

const SectionActionRegistration<ErosionEndSpec> registration{
    "until_erosion_stops", {read_erosion_end, nullptr},
    [](const ErosionEndSpec& spec, const ActionContext& c) { return std::make_unique<ErosionEnd>(spec, c.c.dem); }};

}  // namespace

}  // namespace cfddem
