// What the processes report after each command (protocol::Reply::values), declared once:
// dem_proc and the fluid solvers fill these types, the coupler reads them back, and only
// observables.cpp spells their names. In results.h5 every value becomes a column, its
// name after "dem." or "fluid.".
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "cfddem/case/case.hpp"

namespace cfddem::observables {

using Values = std::map<std::string, double>;

// One particle group, by its name in the case.
struct GroupTally {
  double count = 0;          // grains in the simulation [-]
  double mass = 0;           // their mass [kg]
  double removed_count = 0;  // grains removed beyond the screen so far [-]
  double removed_mass = 0;   // [kg]
};

// dem_proc, after every command.
struct DemState {
  double time = 0;                        // simulated time [s]
  double particles = 0;                   // grains in the simulation [-]
  double solid_volume = 0;                // their volume [m3]
  double kinetic_energy = 0;              // translational [J]
  double max_particle_speed = 0;          // [m/s]
  std::array<double, 6> wall_position{};  // each wall's plane along its axis [m], by Face
  std::array<Vec3, 6> wall_force{};       // the grains' force on each wall [N], by Face
  std::map<std::string, GroupTally> groups;
};

// dem_proc, after read_contacts, beside its state: the force chains.
struct ContactStatistics {
  double count = 0;                // particle-particle contacts [-]
  double mean_normal_force = 0;    // [N]
  double coordination_number = 0;  // 2 contacts / particles [-]
  // Per class of the two groups' names in case order (e.g. coarse-fine): contacts whose
  // normal force is above the mean (strong, the backbone of the force chains) and not.
  struct Classes {
    double strong = 0, weak = 0;
  };
  std::map<std::string, Classes> classes;
};

// A fluid solver, after every command.
struct FluidState {
  double fluid_time = 0;                  // [s]
  double max_fluid_speed = 0;             // interstitial [m/s]
  double courant = 0;                     // largest cell Courant number of the last fluid step [-]
  double explicit_convection = 0;  // 1: the solver's convection is explicit, its Courant number must stay below 1
  double min_porosity = 1;                // [-]
  double clipped_solid_share = 0;         // share of the particles' volume the porosity floor removed [-]
  std::array<double, 6> inflow{};         // volume flow into the domain through each face [m3/s]
  std::array<double, 6> face_pressure{};  // mean pressure above hydrostatic of the cells at each face [Pa]
};

// The fluid's layer averages along z (protocol::Reply::profiles), one value per cell layer.
struct FluidProfiles {
  std::vector<double> pressure;              // [Pa] above hydrostatic
  std::vector<double> porosity;              // [-]
  std::vector<double> superficial_velocity;  // z component [m/s]
};

void write(const DemState& state, Values& out);
void write(const ContactStatistics& contacts, Values& out);
void write(const FluidState& state, Values& out);
void write(const FluidProfiles& profiles, std::map<std::string, std::vector<double>>& out);

// Read back; a value that is missing throws, naming it.
DemState read_dem_state(const Values& values, const std::vector<ParticleGroup>& groups);
FluidState read_fluid_state(const Values& values);

// The names of a process's values in the rows of results.h5.
std::string dem_column(const std::string& name);
std::string fluid_column(const std::string& name);

}  // namespace cfddem::observables
