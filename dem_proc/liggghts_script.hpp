// Translates the case's DEM section into LIGGGHTS input commands.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "cfddem/case.hpp"

namespace cfddem::dem {

// Fix IDs the session refers to after set-up.
inline constexpr const char* kIntegrationFix = "integration";
inline constexpr const char* kFluidForceFix = "fluid_force";

// Commands that build the box, materials, walls (one STL plane per face, written into
// `workdir`, named after the face) and the particles of the case; or, given a restart
// file, the box and particles of that file with the case's models around them.
std::vector<std::string> setup_commands(const DemSpec& dem, const std::filesystem::path& workdir,
                                        const std::string& restart = "");

// Commands that move wall `name` at a constant velocity from now on.
std::vector<std::string> wall_motion_commands(const std::string& name, const Vec3& velocity);

}  // namespace cfddem::dem
