// The fluid's part of one coupling interval, shared by every solver: the interval split
// evenly into sub-steps no longer than the case's fluid step, with the porosity blended
// linearly from what it was at the interval's start to what the particles make it now.
#pragma once

#include <functional>
#include <vector>

namespace cfddem::cfd {

using Substep = std::function<void(double dt, const std::vector<double>& porosity_before,
                                   const std::vector<double>& porosity_after)>;

// Calls `step` once per sub-step, in order; returns the sub-step's length [s].
double run_substeps(double duration, double largest_step, const std::vector<double>& porosity_start,
                    const std::vector<double>& porosity_end, const Substep& step);

}  // namespace cfddem::cfd
