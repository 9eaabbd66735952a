#include "contacts.hpp"

#include <cmath>
#include <vector>

#include <fmt/format.h>

#include <liggghts/atom.h>
#include <liggghts/compute.h>
#include <liggghts/lammps.h>
#include <liggghts/modify.h>
#include <liggghts/update.h>

namespace cfddem::dem {

namespace {

struct Contact {
  int type_a, type_b;  // LIGGGHTS atom types, i.e. case group index + 1
  double normal_force;
};

std::vector<Contact> list_contacts(LAMMPS_NS::LAMMPS* lmp) {
  auto* compute = lmp->modify->compute[lmp->modify->find_compute(kContactCompute)];
  if (compute->invoked_local != lmp->update->ntimestep) {
    compute->invoked_local = lmp->update->ntimestep;
    compute->compute_local();
  }
  // Columns: tag 1, tag 2, periodic flag, normal force (x, y, z).
  std::vector<Contact> out;
  auto* atom = lmp->atom;
  for (int row = 0; row < compute->size_local_rows; ++row) {
    const double* c = compute->array_local[row];
    const double force = std::sqrt(c[3] * c[3] + c[4] * c[4] + c[5] * c[5]);
    const int i = atom->map(static_cast<int>(c[0])), j = atom->map(static_cast<int>(c[1]));
    if (force <= 0 || i < 0 || j < 0) continue;
    out.push_back({std::min(atom->type[i], atom->type[j]), std::max(atom->type[i], atom->type[j]), force});
  }
  return out;
}

}  // namespace

std::map<std::string, double> contact_statistics(LAMMPS_NS::LAMMPS* lmp, const DemSpec& dem) {
  const auto contacts = list_contacts(lmp);
  double mean = 0;
  for (const auto& c : contacts) mean += c.normal_force;
  if (!contacts.empty()) mean /= static_cast<double>(contacts.size());
  std::map<std::string, double> out;
  const std::size_t groups = dem.particles.size();
  auto label = [&](int a, int b) { return fmt::format("{}-{}", dem.particles[a - 1].name, dem.particles[b - 1].name); };
  for (std::size_t a = 1; a <= groups; ++a)
    for (std::size_t b = a; b <= groups; ++b)
      for (const char* kind : {"strong", "weak"}) out[fmt::format("contacts.{}.{}", label(a, b), kind)] = 0;
  for (const auto& c : contacts)
    out[fmt::format("contacts.{}.{}", label(c.type_a, c.type_b), c.normal_force > mean ? "strong" : "weak")] += 1;
  out["contacts.count"] = static_cast<double>(contacts.size());
  out["contacts.mean_normal_force"] = mean;
  out["contacts.coordination_number"] = lmp->atom->nlocal > 0 ? 2.0 * contacts.size() / lmp->atom->nlocal : 0.0;
  return out;
}

}  // namespace cfddem::dem
