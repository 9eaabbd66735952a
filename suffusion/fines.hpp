// The fines of a gap-graded soil: the particle groups a screen lets through, or in a case
// without a screen every group smaller than the largest.
#pragma once

#include <string>
#include <vector>

#include "cfddem/case/case.hpp"

namespace cfddem::suffusion {

// Whether each particle group (by index) is a fines group.
std::vector<bool> fines_groups(const DemSpec& dem);
std::vector<std::string> fines_group_names(const DemSpec& dem);

}  // namespace cfddem::suffusion
