#include "contacts.hpp"

#include <fmt/format.h>
#include <liggghts/atom.h>
#include <liggghts/compute.h>
#include <liggghts/lammps.h>
#include <liggghts/modify.h>
#include <liggghts/update.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "cfddem/processes/ranks.hpp"

namespace cfddem::dem {

namespace {

struct Contact {
  int type_a, type_b;  // LIGGGHTS atom types, i.e. case group index + 1
  int tag_a, tag_b;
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
    out.push_back({std::min(atom->type[i], atom->type[j]), std::max(atom->type[i], atom->type[j]), atom->tag[i],
                   atom->tag[j], force});
  }
  return out;
}

// As many as the segment has room for; the header says how many there were.
void write_contacts(const std::vector<Contact>& contacts, Segment& segment) {
  auto& h = segment.header();
  const auto& arrays = segment.contacts();
  h.contacts_found = contacts.size();
  h.contact_count = std::min<std::uint64_t>(contacts.size(), h.contact_capacity);
  for (std::uint64_t k = 0; k < h.contact_count; ++k) {
    arrays.tags[2 * k] = contacts[k].tag_a;
    arrays.tags[2 * k + 1] = contacts[k].tag_b;
    arrays.normal_force[k] = contacts[k].normal_force;
  }
}

}  // namespace

// Every rank's contacts on rank 0, each pair once (a pair across two ranks' domains is
// listed by both).
std::vector<Contact> gather_contacts(const std::vector<Contact>& local) {
  std::vector<double> flat;
  for (const auto& c : local)
    flat.insert(flat.end(), {double(c.type_a), double(c.type_b), double(c.tag_a), double(c.tag_b), c.normal_force});
  const std::vector<double> all = ranks::gather(flat);
  std::vector<Contact> out;
  std::set<std::pair<int, int>> seen;
  for (std::size_t k = 0; k + 4 < all.size(); k += 5) {
    const int a = static_cast<int>(all[k + 2]), b = static_cast<int>(all[k + 3]);
    if (!seen.insert({std::min(a, b), std::max(a, b)}).second) continue;
    out.push_back({static_cast<int>(all[k]), static_cast<int>(all[k + 1]), a, b, all[k + 4]});
  }
  return out;
}

observables::ContactStatistics read_contacts(LAMMPS_NS::LAMMPS* lmp, const DemSpec& dem, Segment& segment) {
  const auto local = list_contacts(lmp);
  const double particles = ranks::sum(lmp->atom->nlocal);
  const auto contacts = ranks::count() > 1 ? gather_contacts(local) : local;
  observables::ContactStatistics out;
  if (!ranks::root()) return out;
  write_contacts(contacts, segment);
  double mean = 0;
  for (const auto& c : contacts) mean += c.normal_force;
  if (!contacts.empty()) mean /= static_cast<double>(contacts.size());
  const std::size_t groups = dem.particles.size();
  auto label = [&](int a, int b) { return fmt::format("{}-{}", dem.particles[a - 1].name, dem.particles[b - 1].name); };
  for (std::size_t a = 1; a <= groups; ++a)
    for (std::size_t b = a; b <= groups; ++b) out.classes[label(a, b)] = {};
  for (const auto& c : contacts) {
    auto& classes = out.classes[label(c.type_a, c.type_b)];
    (c.normal_force > mean ? classes.strong : classes.weak) += 1;
  }
  out.count = static_cast<double>(contacts.size());
  out.mean_normal_force = mean;
  out.coordination_number = particles > 0 ? 2.0 * contacts.size() / particles : 0.0;
  return out;
}

}  // namespace cfddem::dem
