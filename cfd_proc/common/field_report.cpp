#include "field_report.hpp"

namespace cfddem::cfd {

void report_cells(observables::FluidState& state, observables::FluidProfiles& profiles, const StructuredGrid& grid,
                  const std::vector<double>& pressure, const CellFields& fluid) {
  const auto& n = grid.cells;
  for (Face fc : kFaces) {
    const int d = face_axis(fc);
    const int u = (d + 1) % 3, w = (d + 2) % 3;
    std::array<int, 3> c;
    c[d] = face_is_max(fc) ? n[d] - 1 : 0;
    double sum = 0;
    for (c[u] = 0; c[u] < n[u]; ++c[u])
      for (c[w] = 0; c[w] < n[w]; ++c[w]) sum += pressure[grid.index(c[0], c[1], c[2])];
    state.face_pressure[static_cast<int>(fc)] = sum / (n[u] * n[w]);
  }
  std::vector<double> p(n[2], 0), eps(n[2], 0), flux(n[2], 0);
  const double layer = n[0] * n[1];
  for (int c = 0; c < grid.count(); ++c) {
    const int k = c / (n[0] * n[1]);
    p[k] += pressure[c] / layer;
    eps[k] += fluid.porosity[c] / layer;
    flux[k] += fluid.porosity[c] * fluid.velocity[c][2] / layer;
  }
  profiles = {p, eps, flux};
}

}  // namespace cfddem::cfd
