// Which fines carry load, in every row (from the contacts dem_proc wrote into the segment
// for the row): fines.loaded_share, the share of the fines with a contact pressed harder
// than the mean coarse-coarse contact; fines.stress_share, the fines' contacts' part of
// the grains' contact stress (the sum of normal force times branch length, whose trace
// over the volume is three times the mean stress); fines.without_contact_share, the
// fines that touch no grain (loose in the pores). Each is 0 without fines or contacts
// (a row must be finite); the segment has room for every contact (kContactsPerSlot).
#include <algorithm>
#include <cmath>

#include "../fines.hpp"
#include "stage_action.hpp"

namespace cfddem {

namespace {

class FinesLoad final : public StageAction {
 public:
  explicit FinesLoad(const ActionContext& c) : fine_(suffusion::fines_groups(c.c.dem)) {}

  void record(const RowInputs& in, Observables& row) override {
    if (!in.segment) throw std::logic_error("the fines' load without the particles");
    const auto& h = in.segment->header();
    const auto& s = in.segment->slots();
    const auto& contacts = in.segment->contacts();
    auto is_fine = [&](std::uint64_t k) { return fine_.at(static_cast<std::size_t>(s.type[k] - 1)); };
    double coarse_force = 0, coarse_contacts = 0, stress = 0, fines_stress = 0;
    for (std::uint64_t c = 0; c < h.contact_count; ++c) {
      const auto a = static_cast<std::uint64_t>(contacts.tags[2 * c] - 1),
                 b = static_cast<std::uint64_t>(contacts.tags[2 * c + 1] - 1);
      const double f = contacts.normal_force[c];
      double branch2 = 0;
      for (int x = 0; x < 3; ++x) branch2 += std::pow(s.position[3 * a + x] - s.position[3 * b + x], 2);
      const double moment = f * std::sqrt(branch2);
      stress += moment;
      if (is_fine(a) || is_fine(b))
        fines_stress += moment;
      else
        coarse_force += f, coarse_contacts += 1;
    }
    const double mean_coarse = coarse_contacts > 0 ? coarse_force / coarse_contacts : INFINITY;
    std::vector<double> strongest(h.capacity, 0);
    std::vector<bool> touched(h.capacity, false);
    for (std::uint64_t c = 0; c < h.contact_count; ++c)
      for (int end = 0; end < 2; ++end) {
        const auto k = static_cast<std::uint64_t>(contacts.tags[2 * c + end] - 1);
        strongest[k] = std::max(strongest[k], contacts.normal_force[c]);
        touched[k] = true;
      }
    double fines = 0, loaded = 0, loose = 0;
    for (std::uint64_t k = 0; k < h.capacity; ++k) {
      if (!s.alive[k] || !is_fine(k)) continue;
      fines += 1;
      loaded += strongest[k] > mean_coarse;
      loose += !touched[k];
    }
    row["fines.loaded_share"] = fines > 0 ? loaded / fines : 0.0;
    row["fines.stress_share"] = stress > 0 ? fines_stress / stress : 0.0;
    row["fines.without_contact_share"] = fines > 0 ? loose / fines : 0.0;
  }

 private:
  std::vector<bool> fine_;
};

const StageActionRegistration registration{"fines_load", [](const ActionContext& c) -> std::unique_ptr<StageAction> {
                                             if (!c.c.dem.screen) return nullptr;
                                             return std::make_unique<FinesLoad>(c);
                                           }};

}  // namespace

}  // namespace cfddem
