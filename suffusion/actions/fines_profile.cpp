// Where the fines are, layer by layer along z, in every stage: each layer's fines mass
// fraction (specimen.layer.<i>.fines_fraction, of the layer's solid mass) and
// specimen.fines_deviation, the largest relative deviation of a layer's fines mass from
// the mean layer's, the figure of how mixed the specimen is (0: every layer holds as many
// fines); and with a screen the fines still inside the walls
// (erosion.fines_in_specimen_mass). The fines' mass, not their mass fraction, makes the
// figure: in a specimen a few coarse grains wide one coarse grain more or less in a layer
// moves its mass fraction by a tenth, and says nothing of where the fines went. A stage with an open screen that starts
// from a segregated specimen measures how a layer drains, not a mixture: said as it
// begins, and in its summary.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "fines.hpp"
#include "stage_action.hpp"

namespace cfddem {

namespace {

// Above this fines deviation a specimen counts as segregated. The quick specimen's five
// layers hold about 140 fines each, whose counting noise is about 8 % (its random
// placement alone gives 0.10-0.13); a layer of fines at the bottom is several times the mean.
constexpr double kSegregatedDeviation = 0.25;

class FinesProfile final : public StageAction {
 public:
  explicit FinesProfile(const ActionContext& c)
      : dem_(c.c.dem),
        fine_(suffusion::fines_groups(c.c.dem)),
        screen_open_(c.stage.screen),
        stage_(c.stage.name),
        log_(c.log) {}

  void record(const RowInputs& in, Observables& row) override {
    if (!in.segment || !in.layers) throw std::logic_error("the fines' profile without the particles");
    const bool first_row = std::exchange(first_row_, false);  // the stage's state as it begins
    if (dem_.screen) row["erosion.fines_in_specimen_mass"] = mass_inside(in.box, *in.segment, dem_, fine_);
    const Layers& layers = *in.layers;
    const std::size_t n = layers.solid.size();
    std::vector<double> fraction(n, 0), fines_mass(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& mass = layers.group_mass[i];
      for (std::size_t g = 0; g < mass.size(); ++g)
        if (fine_[g]) fines_mass[i] += mass[g];
      const double total = std::accumulate(mass.begin(), mass.end(), 0.0);
      fraction[i] = total > 0 ? fines_mass[i] / total : 0.0;
      row[fmt::format("specimen.layer.{}.fines_fraction", i)] = fraction[i];
    }
    const double mean = n > 0 ? std::accumulate(fines_mass.begin(), fines_mass.end(), 0.0) / n : 0.0;
    if (!(mean > 0)) return;
    double deviation = 0;
    for (double m : fines_mass) deviation = std::max(deviation, std::abs(m / mean - 1));
    row["specimen.fines_deviation"] = deviation;
    if (first_row && screen_open_ && deviation > kSegregatedDeviation) warn_segregated(deviation, fraction);
  }

  void summarise(const Results&, nlohmann::ordered_json& summary) const override {
    if (!warning_.empty()) summary["warnings"].push_back(warning_);
  }

  // Past the first row, and what it said.
  nlohmann::json state() const override { return {{"first_row", first_row_}, {"warning", warning_}}; }
  void restore(const nlohmann::json& state) override {
    first_row_ = state.at("first_row");
    warning_ = state.at("warning");
  }

 private:
  void warn_segregated(double deviation, const std::vector<double>& fraction) {
    std::vector<std::string> layers;
    for (double f : fraction) layers.push_back(fmt::format("{:.3f}", f));
    warning_ = fmt::format(
        "the specimen is segregated: a layer holds {:.0f} % more or fewer fines than the mean layer (bound {:.0f} %); "
        "fines mass fraction per layer, bottom first: {}; its erosion is that of layers, not of a mixture",
        100 * deviation, 100 * kSegregatedDeviation, fmt::join(layers, ", "));
    log_.warn("stage {}: {}", stage_, warning_);
  }

  const DemSpec& dem_;
  std::vector<bool> fine_;
  bool screen_open_;
  std::string stage_;
  spdlog::logger& log_;
  bool first_row_ = true;
  std::string warning_;
};

const StageActionRegistration registration{
    "fines_profile", [](const ActionContext& c) { return std::make_unique<FinesProfile>(c); }};

}  // namespace

}  // namespace cfddem
