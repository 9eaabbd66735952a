// Where the eroded fines came from, in every row of a stage whose screen is open: each
// fine is placed as the stage begins in a slice along z, the two end slices one coarse
// diameter deep against the end walls and dem.measurement_layers equal slices between
// them, and a slice's erosion ratio is the mass of its fines that left the specimen over
// their mass (erosion.slice.<i>.ratio, bottom first). erosion.interior_ratio is that of
// the slices between the ends, the soil's own; erosion.ends_ratio that of the two end
// slices, and erosion.ends_share their part of what left. erosion.at_screen_ratio: the
// fines not yet removed that have passed the screen or sit in its plane, which the
// screen's closing removes (ScreenSpec::passed). fines.moved_share: of the
// fines there as the stage began, those that left or moved farther than their own
// diameter (fines.interior_moved_share: of the interior's).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "../fines.hpp"
#include "cfddem/case/geometry.hpp"
#include "stage_action.hpp"

namespace cfddem {

namespace {

// A fine as the stage began.
struct Origin {
  std::uint64_t slot;
  int slice;
  Vec3 position;
  double mass;  // [kg]
};

class ErosionBySlice final : public StageAction {
 public:
  explicit ErosionBySlice(const ActionContext& c)
      : dem_(c.c.dem), fine_(suffusion::fines_groups(c.c.dem)), slices_(c.c.dem.measurement_layers + 2) {}

  void record(const RowInputs& in, Observables& row) override {
    if (!in.segment) throw std::logic_error("the erosion by slice without the particles");
    const auto& s = in.segment->slots();
    if (!placed_) place(in);
    std::vector<double> initial(slices_, 0), eroded(slices_, 0), count(slices_, 0), moved(slices_, 0);
    for (const auto& o : origins_) {
      const bool gone = !s.alive[o.slot];
      initial[o.slice] += o.mass;
      eroded[o.slice] += gone ? o.mass : 0.0;
      count[o.slice] += 1;
      moved[o.slice] += gone || distance(o.position, s, o.slot) > 2 * s.radius[o.slot];
    }
    const int last = slices_ - 1;
    auto sum = [](const std::vector<double>& v, int from, int to) {
      double total = 0;
      for (int i = from; i <= to; ++i) total += v[i];
      return total;
    };
    for (int i = 0; i < slices_; ++i) row[fmt::format("erosion.slice.{}.ratio", i)] = ratio(eroded[i], initial[i]);
    row["erosion.interior_ratio"] = ratio(sum(eroded, 1, last - 1), sum(initial, 1, last - 1));
    const double ends_eroded = eroded[0] + eroded[last];
    row["erosion.ends_ratio"] = ratio(ends_eroded, initial[0] + initial[last]);
    row["erosion.ends_share"] = ratio(ends_eroded, sum(eroded, 0, last));
    row["erosion.at_screen_ratio"] = ratio(at_screen(in), sum(initial, 0, last));
    row["fines.moved_share"] = ratio(sum(moved, 0, last), sum(count, 0, last));
    row["fines.interior_moved_share"] = ratio(sum(moved, 1, last - 1), sum(count, 1, last - 1));
  }

  // Every fine's origin: the checkpoint keeps them (the rows may be lost).
  nlohmann::json state() const override {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& o : origins_)
      out.push_back({o.slot, o.slice, o.position[0], o.position[1], o.position[2], o.mass});
    return {{"placed", placed_}, {"origins", out}};
  }
  void restore(const nlohmann::json& state) override {
    placed_ = state.at("placed");
    origins_.clear();
    for (const auto& o : state.at("origins"))
      origins_.push_back({o.at(0).get<std::uint64_t>(),
                          o.at(1).get<int>(),
                          {o.at(2).get<double>(), o.at(3).get<double>(), o.at(4).get<double>()},
                          o.at(5).get<double>()});
  }

 private:
  // 0 where there is nothing to share (a row must be finite).
  static double ratio(double part, double whole) { return whole > 0 ? part / whole : 0.0; }

  static double distance(const Vec3& from, const protocol::SlotArrays& s, std::uint64_t k) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) d2 += std::pow(s.position[3 * k + a] - from[a], 2);
    return std::sqrt(d2);
  }

  // The mass of the fines not yet removed that have passed the screen or sit in its plane:
  // the closing screen will remove them (upward, below the critical gradient, fines
  // gather there, held up in the fluid cell that straddles the screen).
  double at_screen(const RowInputs& in) const {
    const ScreenSpec& screen = *dem_.screen;
    const int axis = face_axis(screen.face);
    const double level = face_is_max(screen.face) ? in.box.bounds.max[axis] : in.box.bounds.min[axis];
    const auto& s = in.segment->slots();
    double mass = 0;
    for (const auto& o : origins_)
      if (s.alive[o.slot] && screen.passed(s.position[3 * o.slot + axis], level, s.radius[o.slot])) mass += o.mass;
    return mass;
  }

  // The fines inside the walls as the stage begins, each in its slice.
  void place(const RowInputs& in) {
    const auto& s = in.segment->slots();
    const double bottom = in.box.bounds.min[2], top = in.box.bounds.max[2], end = dem_.largest_diameter();
    const double inner = (top - bottom - 2 * end) / (slices_ - 2);
    for (std::uint64_t k = 0; k < in.segment->capacity(); ++k) {
      if (!s.alive[k]) continue;
      const auto group = static_cast<std::size_t>(s.type[k] - 1);
      const double z = s.position[3 * k + 2];
      if (!fine_.at(group) || z < bottom || z > top) continue;
      int slice = 0;
      if (z > top - end)
        slice = slices_ - 1;
      else if (z >= bottom + end && inner > 0)
        slice = std::clamp(1 + static_cast<int>((z - bottom - end) / inner), 1, slices_ - 2);
      const double mass = dem_.particles[group].density * sphere_volume(s.radius[k]);
      origins_.push_back({k, slice, {s.position[3 * k], s.position[3 * k + 1], z}, mass});
    }
    placed_ = true;
  }

  const DemSpec& dem_;
  std::vector<bool> fine_;
  int slices_;
  bool placed_ = false;
  std::vector<Origin> origins_;
};

const StageActionRegistration registration{"erosion_by_slice",
                                           [](const ActionContext& c) -> std::unique_ptr<StageAction> {
                                             if (!c.c.dem.screen || !c.stage.screen) return nullptr;
                                             return std::make_unique<ErosionBySlice>(c);
                                           }};

}  // namespace

}  // namespace cfddem
