#include "substeps.hpp"

#include <algorithm>
#include <cmath>

namespace cfddem::cfd {

double run_substeps(double duration, double largest_step, const std::vector<double>& porosity_start,
                    const std::vector<double>& porosity_end, const Substep& step) {
  const int steps = std::max(1, static_cast<int>(std::ceil(duration / largest_step - 1e-9)));
  const double dt = duration / steps;
  std::vector<double> before = porosity_start, after(porosity_start.size());
  for (int s = 1; s <= steps; ++s) {
    const double w = static_cast<double>(s) / steps;
    for (std::size_t c = 0; c < after.size(); ++c) after[c] = (1 - w) * porosity_start[c] + w * porosity_end[c];
    step(dt, before, after);
    before = after;
  }
  return dt;
}

}  // namespace cfddem::cfd
