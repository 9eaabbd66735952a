// What the coarse skeleton's geometry lets through, in every row of a stage whose screen
// is open (constrictions.hpp): the constriction sizes of its throats inside the walls
// (throats.constriction_d10_diameter, _d50_, _d90_ [m]), the share of throats at least as
// wide as the smallest fine (throats.wider_than_fine_share) and the share of the fines
// inside the walls whose pore is joined to the outlet through throats at least as wide
// as themselves (throats.fines_joined_share), each also per layer along z
// (throats.layer.<i>.*). A fine that is not joined can leave only if the skeleton moves.
// The stage's summary keeps the constriction size distribution (every 5 %) and the shares,
// whole and per layer, as the stage began and as it ended.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "../constrictions.hpp"
#include "../fines.hpp"
#include "stage_action.hpp"

namespace cfddem {

namespace {

using suffusion::Sphere;

// The sorted sizes' value at share q (0..1).
double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  const double at = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(at));
  const auto above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (at - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

// A share, 0 where there is nothing to share (a row must be finite).
double share(double part, double whole) { return whole > 0 ? part / whole : 0.0; }

class Throats final : public StageAction {
 public:
  explicit Throats(const ActionContext& c) : dem_(c.c.dem), fine_(suffusion::fines_groups(c.c.dem)) {
    for (std::size_t g = 0; g < fine_.size(); ++g)
      if (fine_[g]) smallest_fine_ = std::min(smallest_fine_, dem_.particles[g].diameter);
  }

  void record(const RowInputs& in, Observables& row) override {
    if (!in.segment) throw std::logic_error("the throats without the particles");
    const auto& s = in.segment->slots();
    std::vector<Sphere> skeleton;
    std::map<double, std::vector<Vec3>> fines;  // by diameter
    for (std::uint64_t k = 0; k < in.segment->capacity(); ++k) {
      if (!s.alive[k]) continue;
      const Vec3 c{s.position[3 * k], s.position[3 * k + 1], s.position[3 * k + 2]};
      if (!in.box.bounds.contains(c)) continue;
      if (fine_.at(static_cast<std::size_t>(s.type[k] - 1)))
        fines[2 * s.radius[k]].push_back(c);
      else
        skeleton.push_back({c, s.radius[k]});
    }
    const suffusion::SkeletonPores pores(skeleton, in.box.bounds, dem_.screen->face, dem_.largest_diameter());
    const LayerGrid grid = layer_grid(in.box, dem_);
    std::vector<double> sizes;
    std::vector<double> wide(grid.count, 0), counted(grid.count, 0);
    double all_wide = 0;
    for (const auto& t : pores.throats()) {
      sizes.push_back(t.diameter);
      const bool passes = t.diameter >= smallest_fine_;
      all_wide += passes;
      if (const int i = grid.index(t.centroid[2]); i >= 0) wide[i] += passes, counted[i] += 1;
    }
    std::sort(sizes.begin(), sizes.end());
    row["throats.count"] = static_cast<double>(sizes.size());
    for (int q : {10, 50, 90}) row[fmt::format("throats.constriction_d{}_diameter", q)] = quantile(sizes, q / 100.0);
    row["throats.wider_than_fine_share"] = share(all_wide, static_cast<double>(sizes.size()));
    std::vector<double> joined(grid.count, 0), held(grid.count, 0);
    double all_joined = 0, all_fines = 0;
    for (const auto& [diameter, points] : fines) {
      const auto reach = pores.joined_to_outlet(points, diameter);
      for (std::size_t k = 0; k < points.size(); ++k) {
        all_joined += reach[k];
        all_fines += 1;
        if (const int i = grid.index(points[k][2]); i >= 0) joined[i] += reach[k], held[i] += 1;
      }
    }
    row["throats.fines_joined_share"] = share(all_joined, all_fines);
    for (int i = 0; i < grid.count; ++i) {
      row[fmt::format("throats.layer.{}.wider_than_fine_share", i)] = share(wide[i], counted[i]);
      row[fmt::format("throats.layer.{}.fines_joined_share", i)] = share(joined[i], held[i]);
    }
    latest_ = distribution(sizes, row, grid.count);
    if (first_.is_null()) first_ = latest_;
  }

  void summarise(const Results&, nlohmann::ordered_json& summary) const override {
    if (first_.is_null()) return;
    summary["throats"] = {{"begin", first_}, {"end", latest_}};
  }

  nlohmann::json state() const override { return {{"first", first_}, {"latest", latest_}}; }
  void restore(const nlohmann::json& state) override {
    first_ = state.at("first");
    latest_ = state.at("latest");
  }

 private:
  // The constriction size distribution [m] at every 5 %, with the row's shares, whole and
  // per layer (bottom first).
  static nlohmann::json distribution(const std::vector<double>& sorted, const Observables& row, int layers) {
    std::vector<double> at, wide, joined;
    for (int q = 0; q <= 100; q += 5) at.push_back(quantile(sorted, q / 100.0));
    for (int i = 0; i < layers; ++i) {
      wide.push_back(row.at(fmt::format("throats.layer.{}.wider_than_fine_share", i)));
      joined.push_back(row.at(fmt::format("throats.layer.{}.fines_joined_share", i)));
    }
    return {{"time", row.at("time")},
            {"constriction_quantiles", at},
            {"wider_than_fine_share", row.at("throats.wider_than_fine_share")},
            {"fines_joined_share", row.at("throats.fines_joined_share")},
            {"layers", {{"wider_than_fine_share", wide}, {"fines_joined_share", joined}}}};
  }

  const DemSpec& dem_;
  std::vector<bool> fine_;
  double smallest_fine_ = std::numeric_limits<double>::infinity();
  nlohmann::json first_, latest_;
};

const StageActionRegistration registration{"throats", [](const ActionContext& c) -> std::unique_ptr<StageAction> {
                                             if (!c.c.dem.screen || !c.stage.screen) return nullptr;
                                             return std::make_unique<Throats>(c);
                                           }};

}  // namespace

}  // namespace cfddem
