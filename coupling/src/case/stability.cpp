#include "cfddem/case/stability.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cfddem/case/geometry.hpp"
#include "cfddem/case/neighbour_bins.hpp"
#include "cfddem/case/stage_sections.hpp"

namespace cfddem {

double rayleigh_step(double radius, double density, double youngs_modulus, double poisson_ratio) {
  const double shear_modulus = youngs_modulus / (2 * (1 + poisson_ratio));
  return M_PI * radius * std::sqrt(density / shear_modulus) / (0.1631 * poisson_ratio + 0.8766);
}

double smallest_rayleigh_step(const DemSpec& dem, double youngs_modulus, double density_scale) {
  double step = INFINITY;
  for (const auto& g : dem.particles)
    step = std::min(step, rayleigh_step(g.diameter / 2, density_scale * g.density, youngs_modulus,
                                        dem.contact.poisson_ratio));
  return step;
}

double terminal_velocity(const DragLaw& law, double diameter, double particle_density,
                         double fluid_density, double viscosity, double gravity) {
  const double volume = M_PI * diameter * diameter * diameter / 6;
  const double net_weight = (particle_density - fluid_density) * gravity * volume;
  auto excess = [&](double u) {
    return law.coefficient({diameter, 1.0, u, fluid_density, viscosity}) * u - net_weight;
  };
  double lo = 0, hi = 1;
  while (excess(hi) < 0 && hi < 1e6) hi *= 2;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {

// Where the explicit integration of Hertz contacts fails (docs/convergence.md, "The DEM
// step"): a shear blew up at 0.59 of the Rayleigh step on the 5 x 5 x 7.5 specimen, and
// at 0.75-0.8 within its first interval on the quick one; consolidations held to 0.8.
constexpr double kRayleighStability = 0.5;
constexpr double kRayleighAdvised = 0.4;  // converged in seepage and consolidation
// `size_scale`: the grains' size against their diameters (a growth starts below 1); the
// Rayleigh step goes with the radius.
Finding rayleigh_finding(const std::string& where, double timestep, double youngs_modulus, double density_scale,
                         const DemSpec& dem, const char* keys, double size_scale = 1) {
  const double dt_r = size_scale * smallest_rayleigh_step(dem, youngs_modulus, density_scale);
  const double ratio = timestep / dt_r;
  const std::string grown = size_scale != 1 ? fmt::format(" at {:g} of its size (grains that grow)", size_scale) : "";
  return {where + "DEM step / Rayleigh step of the smallest particle" + grown, ratio, kRayleighStability,
          ratio <= kRayleighStability,
          fmt::format("dt_DEM = {:.3g} s, Rayleigh step = {:.3g} s (E = {:.3g} Pa{}){}", timestep, dt_r,
                      youngs_modulus, density_scale == 1 ? "" : fmt::format(", density x {:g}", density_scale),
                      // 1 %: a rayleigh_fraction of 0.4 lands a hair above 0.4 once the branch's modulus is rounded in.
                      advice(ratio <= 1.01 * kRayleighAdvised,
                             fmt::format("a shear blew up at 0.59 (docs/convergence.md); keep the ratio at 0.4 "
                                         "or less ({})",
                                         keys)))};
}

// The case's own settings, and each stage that sets its own.
std::vector<Finding> rayleigh_findings(const Case& c) {
  const DemSpec& dem = c.dem;
  std::vector<Finding> out{rayleigh_finding("", dem.timestep, dem.contact.youngs_modulus, 1, dem,
                                            "lower dem.timestep or dem.contact.youngs_modulus")};
  for (const auto& s : c.stages) {
    const double size = s.grain_growth ? s.grain_growth->initial_scale : 1.0;
    if (s.dem.timestep != dem.timestep || s.dem.youngs_modulus != dem.contact.youngs_modulus ||
        s.dem.density_scale != 1 || size != 1)
      out.push_back(rayleigh_finding(fmt::format("stage {}: ", s.name), s.dem.timestep, s.dem.youngs_modulus,
                                     s.dem.density_scale, dem,
                                     "lower the stage's dem.timestep or dem.rayleigh_fraction", size));
  }
  return out;
}

// The fastest fluid speed the case can plausibly produce: inflow, the settling speed of
// the largest particle, and the Bernoulli speed of the largest imposed pressure.
double speed_estimate(const Case& c, const DragLaw& law) {
  const FluidSpec& f = *c.fluid;
  double u = 0;
  for (const auto& g : c.dem.particles)
    u = std::max(u, terminal_velocity(law, g.diameter, g.density, f.density, f.viscosity, norm(c.dem.gravity)));
  for (const auto& s : c.stages) {
    // What a stage's actions drive at run time (a seepage's inlet pressure, ...).
    for (const auto& [key, value] : s.sections)
      if (const auto& drives = stage_sections().at(key).fluid_speed) u = std::max(u, drives(c, value));
    for (const auto& b : s.boundaries) {
      if (b.kind == BoundaryKind::Velocity) u = std::max(u, std::abs(b.value) / f.porosity_floor);
      if (b.kind == BoundaryKind::Pressure) u = std::max(u, std::sqrt(2 * std::abs(b.value) / f.density));
    }
  }
  return u;
}

std::vector<Finding> fluid_findings(const Case& c) {
  const FluidSpec& f = *c.fluid;
  const auto law = make_drag_law(f.drag);
  const Vec3 size = f.domain.size();
  double dx_min = INFINITY, cell_volume = 1;
  for (int a = 0; a < 3; ++a) {
    dx_min = std::min(dx_min, size[a] / f.cells[a]);
    cell_volume *= size[a] / f.cells[a];
  }
  // Over the stages with a fluid: the shortest exchange bounds the fluid's step, the
  // longest sets how far explicit forces lag.
  double shortest = INFINITY, longest = 0;
  for (const auto& s : c.stages)
    if (s.fluid) shortest = std::min(shortest, c.exchange_time(s)), longest = std::max(longest, c.exchange_time(s));
  if (longest == 0) shortest = longest = c.exchange_time();
  const double fluid_step = std::min(f.timestep, shortest);
  const double speed = speed_estimate(c, *law);
  const double courant = speed * fluid_step / dx_min;

  double tau = INFINITY;
  for (const auto& g : c.dem.particles) {
    const double u_t = terminal_velocity(*law, g.diameter, g.density, f.density, f.viscosity, norm(c.dem.gravity));
    const double mass = g.density * sphere_volume(g.diameter / 2);
    tau = std::min(tau, mass / law->coefficient({g.diameter, 1.0, u_t, f.density, f.viscosity}));
  }
  const double interval_ratio = longest / tau;
  const bool explicit_forces = f.force_treatment == "explicit";
  const double volume_ratio =
      cell_volume / sphere_volume(c.dem.largest_diameter() / 2);

  return {
      {"fluid Courant number", courant, 1.0, courant < 1.0,
       fmt::format("|U| <= {:.3g} m/s (estimated), fluid step {:.3g} s, smallest cell {:.3g} m{}", speed,
                   fluid_step, dx_min, advice(courant < kNearLimit, "lower fluid.timestep or coarsen fluid.cells"))},
      {"exchange interval / particle relaxation time", interval_ratio, explicit_forces ? 0.5 : INFINITY,
       !explicit_forces || interval_ratio < 0.5,
       fmt::format("interval {:.3g} s, drag relaxation time of the smallest particle {:.3g} s; "
                   "{}", longest, tau,
                   explicit_forces ? "explicit forces oscillate and grow past about half of it: lower "
                                     "coupling.interval or use fluid.force_treatment: implicit"
                                   : "implicit forces are re-evaluated every DEM step")},
      {"cell volume / largest particle volume", volume_ratio, 1.0, volume_ratio >= 1.0,
       volume_ratio >= 1.0 / kNearLimit
           ? fmt::format("a cell holds {:.3g} volumes of the largest particle", volume_ratio)
           : std::string("cells smaller than a particle are allowed (its volume is spread over the cells "
                         "it overlaps), but porosity then varies strongly from cell to cell, and where cells "
                         "fill up the porosity floor clips them (the run stops past 5 % of the solid): coarsen "
                         "fluid.cells")},
  };
}

// LIGGGHTS's neighbour bins: their memory follows the box, not the particles, unless
// they are coarse enough (dem_proc's choice, or dem.bin_size).
Finding bins_finding(const Case& c) {
  const NeighbourBins bins = neighbour_bins(c.dem);
  const double per_particle = bins.count / std::max<double>(1, c.dem.capacity()), limit = 2 * kBinsPerParticle;
  const bool ok = per_particle <= limit;
  return {"LIGGGHTS neighbour bins per particle", per_particle, limit, ok,
          fmt::format("{:.3g} bins of {:.3g} m, about {:.3g} MB{}{}", bins.count, bins.size, bins.bytes() / 1e6,
                      bins.is_default ? "" : fmt::format(" (LIGGGHTS's own half cut-off would make {:.3g})",
                                                         bins.default_count),
                      advice(per_particle <= kNearLimit * limit, "raise dem.bin_size, or leave it out for dem_proc's choice"))};
}

// What each stage's action sections say (the inertial number of a strain loading, ...).
std::vector<Finding> section_findings(const Case& c) {
  std::vector<Finding> out;
  for (const auto& s : c.stages)
    for (const auto& [key, value] : s.sections) {
      const auto& findings = stage_sections().at(key).findings;
      if (!findings) continue;
      for (auto& f : findings(c, s)) out.push_back(std::move(f));
    }
  return out;
}

}  // namespace

// What the contacts are made of, per pair of groups: the case's and each stage's that
// differs. The figure is the lowest sliding friction; no limit, the table is the point.
Finding contacts_finding(const std::string& where, const PairCoefficients& friction,
                         const PairCoefficients& rolling, const DemSpec& dem) {
  std::vector<std::string> pairs;
  double lowest = INFINITY;
  for (std::size_t a = 0; a < dem.particles.size(); ++a)
    for (std::size_t b = a; b < dem.particles.size(); ++b) {
      lowest = std::min(lowest, friction.at(a, b));
      pairs.push_back(fmt::format("{}-{} {:g} / {:g}", dem.particles[a].name, dem.particles[b].name,
                                  friction.at(a, b), dem.contact.rolling_model ? rolling.at(a, b) : 0.0));
    }
  return {where + "contacts (lowest sliding friction)", lowest, INFINITY, true,
          fmt::format("sliding friction / rolling resistance per pair: {}; the walls are {}'s{}", fmt::join(pairs, ", "),
                      dem.particles.front().name, dem.contact.rolling_model ? "" : " (no rolling resistance model)"),
          false};
}

std::vector<Finding> contact_findings(const Case& c) {
  const ContactSpec& contact = c.dem.contact;
  std::vector<Finding> out{contacts_finding("", contact.friction, contact.rolling_friction, c.dem)};
  for (const auto& s : c.stages)
    if (s.friction != contact.friction || (contact.rolling_model && s.rolling_friction != contact.rolling_friction))
      out.push_back(contacts_finding(fmt::format("stage {}: ", s.name), s.friction, s.rolling_friction, c.dem));
  return out;
}

std::vector<Finding> stability_report(const Case& c) {
  std::vector<Finding> findings = rayleigh_findings(c);
  for (auto& f : contact_findings(c)) findings.push_back(f);
  findings.push_back(bins_finding(c));
  for (auto& f : section_findings(c)) findings.push_back(f);
  if (c.fluid) {
    auto more = fluid_findings(c);
    findings.insert(findings.end(), more.begin(), more.end());
  }
  return findings;
}

}  // namespace cfddem
