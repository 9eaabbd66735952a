#include "fines.hpp"

namespace cfddem::suffusion {

std::vector<bool> fines_groups(const DemSpec& dem) {
  std::vector<bool> fine;
  for (const auto& g : dem.particles)
    fine.push_back(dem.screen ? !dem.screen->holds_group(g.name) : g.diameter < dem.largest_diameter());
  return fine;
}

std::vector<std::string> fines_group_names(const DemSpec& dem) {
  const auto fine = fines_groups(dem);
  std::vector<std::string> names;
  for (std::size_t g = 0; g < fine.size(); ++g)
    if (fine[g]) names.push_back(dem.particles[g].name);
  return names;
}

}  // namespace cfddem::suffusion
