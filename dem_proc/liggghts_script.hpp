// Translates the case's DEM section into LIGGGHTS input commands.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cfddem/case/case.hpp"

namespace cfddem::dem {

// Fix IDs the session refers to after set-up.
inline constexpr const char* kIntegrationFix = "integration";
inline constexpr const char* kFluidForceFix = "fluid_force";
inline constexpr const char* kWallFix = "walls";
inline constexpr const char* kScreenFix = "screen";
inline constexpr const char* kGravityFix = "gravity";
inline constexpr const char* kFrictionFix = "m_mu";
inline constexpr const char* kRollingFrictionFix = "m_mur";

// The LIGGGHTS group of a case's particle group.
std::string group_id(const std::string& particle_group);

// Contact with the walls: all six meshes, or, with the screen open at `screen_level`,
// the five others and the screen plane acting on the held groups only.
std::vector<std::string> wall_contact_commands(const DemSpec& dem, std::optional<double> screen_level);

// Commands that build the box, materials, walls (one STL plane per face, written into
// `workdir`, named after the face) and the particles of the case; or, given a restart
// file, the box and particles of that file with the case's models around them.
// `write_files`: false on all MPI ranks but the first, which writes the files they read.
// `placement_scale`: new grains are placed at this fraction of their diameters (a first
// stage's grain_growth grows them).
std::vector<std::string> setup_commands(const DemSpec& dem, const std::filesystem::path& workdir,
                                        const std::string& restart = "", bool write_files = true,
                                        double placement_scale = 1);

// (Re)defines the sliding friction and (with the rolling model) the rolling resistance of
// every pair of grain types and of grains with the walls; LIGGGHTS reads them at its next
// set-up.
std::vector<std::string> pair_coefficient_commands(const DemSpec& dem, const PairCoefficients& friction,
                                                   const PairCoefficients& rolling_friction);
// The contacts' Young's modulus, for every grain and the walls.
std::vector<std::string> stiffness_commands(const DemSpec& dem, double youngs_modulus);
// Gravity on the grains' true mass when their inertia is scaled by `density_scale`
// (none at an infinite scale).
std::vector<std::string> gravity_commands(const DemSpec& dem, double density_scale);
// Every group's density times `density_scale` (gravity_commands give the weight to match).
std::vector<std::string> density_commands(const DemSpec& dem, double density_scale);

// Grains that grow (a stage's grain_growth): LIGGGHTS's fix adapt sets every grain's
// diameter, and its mass at its density, each step from its group's ramp over the run
// (motion_variable_commands).
std::vector<std::string> growth_commands(const DemSpec& dem);
std::vector<std::string> growth_end_commands(const DemSpec& dem);

// A path as a LIGGGHTS command takes it: relative to dem_proc's working directory, its own
// folder in the run folder (ChildOptions::enter_workdir), because LIGGGHTS splits a command
// at spaces and a run folder's path may hold some; the names inside a run folder hold none.
std::string liggghts_path(const std::filesystem::path& path);

using WallVelocities = std::array<Vec3, 6>;  // indexed by Face
// Each particle group's diameter over the next run, from and to [m] (case order).
using GrowthRamps = std::vector<std::array<double, 2>>;
GrowthRamps full_size(const DemSpec& dem);

// Commands that set the velocities of all six walls, and the grains' diameters, from now
// on. Every wall moves by `fix move/mesh linear/variable` on three equal-style variables
// defined with the walls, so a new velocity is a variable redefinition: no fix change, no
// LIGGGHTS set-up (4 ms for 1000 particles here); a growing group's `fix adapt` reads its
// own variable. LIGGGHTS moves a redefined variable to the end of its list while the
// fixes keep the index they found at set-up; redefining all of them, always in the order
// of definition and after every other variable, restores every index.
std::vector<std::string> motion_variable_commands(const DemSpec& dem, const WallVelocities& velocities,
                                                  const GrowthRamps& growth);

}  // namespace cfddem::dem
