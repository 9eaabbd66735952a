#include "cfddem/wire/observables.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <type_traits>

namespace cfddem::observables {

namespace {

constexpr const char* kAxes = "xyz";

double at(const Values& values, const std::string& name) {
  const auto it = values.find(name);
  if (it == values.end()) throw std::runtime_error(fmt::format("a peer did not report {}", name));
  return it->second;
}

// Each value's name beside the member that holds it, so that writing and reading one
// go through the same table. "{}" in a name stands for a face or a group.
template <class S>
using Scalars = std::vector<std::pair<const char*, double S::*>>;
template <class S>
using PerFace = std::vector<std::pair<const char*, std::array<double, 6> S::*>>;

const Scalars<DemState> kDemScalars{{"time", &DemState::time},
                                    {"particles", &DemState::particles},
                                    {"solid_volume", &DemState::solid_volume},
                                    {"kinetic_energy", &DemState::kinetic_energy},
                                    {"max_particle_speed", &DemState::max_particle_speed}};
const PerFace<DemState> kDemPerFace{{"wall_position.{}", &DemState::wall_position}};
const Scalars<GroupTally> kGroupTallies{{"count.{}", &GroupTally::count},
                                        {"mass.{}", &GroupTally::mass},
                                        {"removed.{}.count", &GroupTally::removed_count},
                                        {"removed.{}.mass", &GroupTally::removed_mass}};
const Scalars<FluidState> kFluidScalars{{"fluid_time", &FluidState::fluid_time},
                                        {"max_fluid_speed", &FluidState::max_fluid_speed},
                                        {"courant", &FluidState::courant},
                                        {"explicit_convection", &FluidState::explicit_convection},
                                        {"min_porosity", &FluidState::min_porosity},
                                        {"clipped_solid_share", &FluidState::clipped_solid_share}};
const PerFace<FluidState> kFluidPerFace{{"inflow.{}", &FluidState::inflow},
                                        {"pressure.{}", &FluidState::face_pressure}};

std::string wall_force_name(Face f, int axis) { return fmt::format("wall_force.{}.{}", face_name(f), kAxes[axis]); }

// Calls visit(name, member) for every value of `s`, a const struct when writing and a
// mutable one when reading.
template <class S, class Visit>
void each_value(S& s, const Scalars<std::remove_const_t<S>>& scalars, const PerFace<std::remove_const_t<S>>& per_face,
                const std::string& group, Visit&& visit) {
  for (const auto& [name, member] : scalars) visit(fmt::format(fmt::runtime(name), group), s.*member);
  for (const auto& [name, member] : per_face)
    for (Face f : kFaces) visit(fmt::format(fmt::runtime(name), face_name(f)), (s.*member)[static_cast<int>(f)]);
}

template <class S, class Visit>
void each_dem_value(S& s, Visit&& visit) {
  each_value(s, kDemScalars, kDemPerFace, "", visit);
  for (Face f : kFaces)
    for (int a = 0; a < 3; ++a) visit(wall_force_name(f, a), s.wall_force[static_cast<int>(f)][a]);
  for (auto& [group, tally] : s.groups) each_value(tally, kGroupTallies, {}, group, visit);
}

auto writer(Values& out) {
  return [&out](const std::string& name, double value) { out[name] = value; };
}

auto reader(const Values& in) {
  return [&in](const std::string& name, double& value) { value = at(in, name); };
}

}  // namespace

void write(const DemState& s, Values& out) { each_dem_value(s, writer(out)); }

void write(const ContactStatistics& c, Values& out) {
  out["contacts.count"] = c.count;
  out["contacts.mean_normal_force"] = c.mean_normal_force;
  out["contacts.coordination_number"] = c.coordination_number;
  for (const auto& [label, classes] : c.classes) {
    out[fmt::format("contacts.{}.strong", label)] = classes.strong;
    out[fmt::format("contacts.{}.weak", label)] = classes.weak;
  }
}

void write(const FluidState& s, Values& out) { each_value(s, kFluidScalars, kFluidPerFace, "", writer(out)); }

void write(const FluidProfiles& p, std::map<std::string, std::vector<double>>& out) {
  out["z.pressure"] = p.pressure;
  out["z.porosity"] = p.porosity;
  out["z.superficial_velocity"] = p.superficial_velocity;
}

DemState read_dem_state(const Values& v, const std::vector<ParticleGroup>& groups) {
  DemState s;
  for (const auto& g : groups) s.groups[g.name] = {};
  each_dem_value(s, reader(v));
  return s;
}

FluidState read_fluid_state(const Values& v) {
  FluidState s;
  each_value(s, kFluidScalars, kFluidPerFace, "", reader(v));
  return s;
}

std::string dem_column(const std::string& name) { return "dem." + name; }
std::string fluid_column(const std::string& name) { return "fluid." + name; }

}  // namespace cfddem::observables
