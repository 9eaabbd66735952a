#include "readers.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include "cfddem/case/geometry.hpp"
#include "cfddem/case/stability.hpp"

namespace cfddem {

namespace {

ContactSpec read_contact(CaseReader r, const std::vector<ParticleGroup>& groups) {
  ContactSpec c{};
  c.youngs_modulus = r.positive("youngs_modulus", "a positive number [Pa]");
  c.poisson_ratio = r.required<double>("poisson_ratio", "a number in (0, 0.5)");
  if (!(c.poisson_ratio > 0 && c.poisson_ratio < 0.5))
    r.fail("poisson_ratio", "a number in (0, 0.5)", fmt::format("{}", c.poisson_ratio));
  // LIGGGHTS's own range: it aborts at or below 0.05.
  c.restitution = r.required<double>("restitution", "a number in (0.05, 1]");
  if (!(c.restitution > 0.05 && c.restitution <= 1))
    r.fail("restitution", "a number in (0.05, 1]", fmt::format("{}", c.restitution));
  c.friction = read_pair_coefficients(r, "friction", PairCoefficients::uniform(groups.size(), 0.5), groups);
  c.rolling_friction = read_pair_coefficients(r, "rolling_friction", PairCoefficients::uniform(groups.size(), 0), groups);
  c.rolling_model = c.rolling_friction.any_positive();
  r.done();
  return c;
}

bool inside(const Box& b, const Vec3& p, double margin) {
  for (int a = 0; a < 3; ++a)
    if (!(p[a] >= b.min[a] + margin && p[a] <= b.max[a] - margin)) return false;  // NaN is outside
  return true;
}

// Particles of a group poured as a fines content: a mass fraction of the fines in the
// fines plus the group `of` (listed before it), n_f = FC / (1 - FC) m_of / m_grain.
int fines_count(CaseReader r, const ParticleGroup& fines, const std::vector<ParticleGroup>& earlier) {
  const auto of = r.required<std::string>("of", "the name of a particle group listed before this one");
  const auto it = std::find_if(earlier.begin(), earlier.end(), [&](const ParticleGroup& g) { return g.name == of; });
  if (it == earlier.end()) r.fail("of", "the name of a particle group listed before this one", of);
  const double fc = r.required<double>("mass_fraction", "a fines mass fraction in (0, 1)");
  if (!(fc > 0 && fc < 1)) r.fail("mass_fraction", "a fines mass fraction in (0, 1)", fmt::format("{}", fc));
  r.done();
  const double coarse_mass = (it->count + static_cast<double>(it->positions.size())) * it->density * std::pow(it->diameter, 3);
  return static_cast<int>(std::lround(fc / (1 - fc) * coarse_mass / (fines.density * std::pow(fines.diameter, 3))));
}

// Random close packing of equal spheres (solid fraction 0.64): no packing of one size
// reaches a lower void ratio.
constexpr double kLoosestReachableLimit = 1 / 0.64 - 1;

// The grains that alone fill a specimen of the given size at the given void ratio.
int skeleton_count(CaseReader r, const ParticleGroup& g, const Box& domain) {
  const Vec3 size = r.vec3("specimen_size", "three positive lengths [m]");
  const auto room = domain.size();
  for (int a = 0; a < 3; ++a)
    if (!(size[a] > 0 && size[a] <= room[a]))
      r.fail("specimen_size", "three positive lengths no larger than the DEM domain",
             fmt::format("[{}]", fmt::join(size, ", ")));
  const double e = r.required<double>("void_ratio", "a void ratio [-]");
  if (!(e >= kLoosestReachableLimit))
    r.fail("void_ratio", fmt::format("a void ratio that a packing of equal spheres can reach (at least {:.3f}, "
                                     "random close packing)", kLoosestReachableLimit), fmt::format("{}", e));
  r.done();
  const double grain = sphere_volume(g.diameter / 2);
  return static_cast<int>(std::lround(size[0] * size[1] * size[2] / (1 + e) / grain));
}

ParticleGroup read_group(CaseReader r, const Box& domain, const std::vector<ParticleGroup>& earlier) {
  ParticleGroup g;
  g.name = r.required<std::string>("name", "a name");
  g.diameter = r.positive("diameter", "a positive number [m]");
  g.density = r.positive("density", "a positive number [kg/m3]");
  const auto size = domain.size();
  if (g.diameter >= *std::min_element(size.begin(), size.end()))
    r.fail("diameter", "a diameter smaller than the DEM domain", fmt::format("{} m", g.diameter));
  if (r.has("positions")) {
    for (auto& p : r.required<std::vector<std::vector<double>>>("positions", "a list of [x, y, z]")) {
      if (p.size() != 3) r.fail("positions", "a list of [x, y, z]", fmt::format("{} numbers", p.size()));
      Vec3 v{p[0], p[1], p[2]};
      if (!inside(domain, v, g.diameter / 2))
        r.fail("positions", "positions inside the DEM domain", fmt::format("[{}]", fmt::join(p, ", ")));
      g.positions.push_back(v);
    }
  } else {
    const int ways = r.has("fines_content") + r.has("count") + r.has("fills");
    if (ways > 1) r.fail("count", "one of count, fills or fines_content", "more than one");
    g.count = r.has("fines_content") ? fines_count(r.child("fines_content"), g, earlier)
              : r.has("fills")       ? skeleton_count(r.child("fills"), g, domain)
                                     : r.required<int>("count", "a positive whole number");
    if (g.count <= 0 || g.count > 50'000'000)
      r.fail("count", "a whole number from 1 to 50,000,000", fmt::format("{}", g.count));
    g.region = r.box("region");
    if (!inside(domain, g.region.min, 0) || !inside(domain, g.region.max, 0))
      r.fail("region", "a region inside the DEM domain", "one outside it");
    const auto room = g.region.size();
    if (*std::min_element(room.begin(), room.end()) < g.diameter)
      r.fail("region", "a region at least one grain diameter wide on every side", "a narrower one");
    g.seed = r.optional<std::uint64_t>("seed", 15485863, "a non-negative whole number (random seed)");
  }
  r.done();
  return g;
}

Face read_face(CaseReader& r, const std::string& key) { return *face_from_name(r.choice(key, "z_min", face_names())); }

ScreenSpec read_screen(CaseReader r, const std::vector<ParticleGroup>& groups) {
  ScreenSpec s{};
  s.face = read_face(r, "face");
  for (const auto& name : r.required<std::vector<std::string>>("holds", "a list of particle group names")) {
    if (std::none_of(groups.begin(), groups.end(), [&](const ParticleGroup& g) { return g.name == name; }))
      r.fail("holds", "names of dem.particles groups", name);
    s.holds.push_back(name);
  }
  s.removal_distance = r.positive("removal_distance", "a positive distance beyond the screen [m]");
  r.done();
  return s;
}

}  // namespace

DemSpec read_dem(CaseReader r) {
  DemSpec d{};
  d.timestep = r.positive("timestep", "a positive number [s]");
  d.domain = r.box("domain");
  d.gravity = r.vec3("gravity", Vec3{0, 0, -9.81}, "three numbers [m/s2]");
  for (auto& g : r.list("particles")) {
    d.particles.push_back(read_group(g, d.domain, d.particles));
    for (std::size_t i = 0; i + 1 < d.particles.size(); ++i)
      if (d.particles[i].name == d.particles.back().name)
        g.fail("name", "a particle group name used once", d.particles.back().name);
  }
  d.contact = read_contact(r.child("contact"), d.particles);
  d.skin = r.positive("skin", 0.25 * d.smallest_diameter(), "a positive number [m]");
  // Measured on the dense 38,000-grain specimen: 1.7-1.9 times faster sorted; below
  // 10,000 grains the default keeps the order the particles were made in.
  d.sort_interval = r.optional<int>("sort_interval", d.capacity() > 10000 ? 1000 : 0,
                                    "a whole number of DEM steps, 0 for never");
  if (d.sort_interval < 0)
    r.fail("sort_interval", "a whole number of DEM steps, 0 for never", fmt::format("{}", d.sort_interval));
  if (r.has("screen")) d.screen = read_screen(r.child("screen"), d.particles);
  d.bin_size = r.optional<double>("bin_size", 0.0, "a non-negative length [m], 0 for dem_proc's choice");
  if (!(d.bin_size >= 0))
    r.fail("bin_size", "a non-negative length [m], 0 for dem_proc's choice", fmt::format("{}", d.bin_size));
  d.measurement_inset = r.optional<double>("measurement_inset", d.largest_diameter(), "a non-negative length [m]");
  const auto size = d.domain.size();
  if (!(d.measurement_inset >= 0 && 2 * d.measurement_inset < *std::min_element(size.begin(), size.end())))
    r.fail("measurement_inset", "a non-negative length below half the DEM domain's smallest side",
           fmt::format("{}", d.measurement_inset));
  d.measurement_layers = r.optional<int>("measurement_layers", 5, "a whole number of layers from 1 to 100");
  if (d.measurement_layers < 1 || d.measurement_layers > 100)
    r.fail("measurement_layers", "a whole number of layers from 1 to 100", fmt::format("{}", d.measurement_layers));
  r.done();
  return d;
}

PairCoefficients read_pair_coefficients(CaseReader& r, const std::string& key, const PairCoefficients& fallback,
                                        const std::vector<ParticleGroup>& groups) {
  // Each pair once, "a-b" with a listed first, and its two spellings.
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  std::vector<std::string> names;
  std::map<std::string, std::size_t> spelt;
  for (std::size_t a = 0; a < groups.size(); ++a)
    for (std::size_t b = a; b < groups.size(); ++b) {
      spelt[groups[a].name + "-" + groups[b].name] = spelt[groups[b].name + "-" + groups[a].name] = pairs.size();
      pairs.push_back({a, b});
      names.push_back(groups[a].name + "-" + groups[b].name);
    }
  const std::string expected =
      fmt::format("a non-negative number, or one for each pair of particle groups ({})", fmt::join(names, ", "));
  PairCoefficients out = fallback;
  if (r.has(key) && r.raw(key).IsMap()) {
    CaseReader table = r.child(key);
    std::set<std::size_t> given;
    for (const auto& name : table.unread()) {
      const auto it = spelt.find(name);
      if (it == spelt.end()) table.fail(name, fmt::format("a pair of particle groups ({})", fmt::join(names, ", ")), "an unknown pair");
      if (!given.insert(it->second).second) table.fail(name, "each pair once", "a pair named twice");
      const auto [a, b] = pairs[it->second];
      out.set(a, b, table.required<double>(name, "a non-negative number"));
    }
    for (std::size_t k = 0; k < pairs.size(); ++k)
      if (!given.count(k)) table.fail(names[k], expected, "nothing");
  } else if (r.has(key)) {
    out = PairCoefficients::uniform(groups.size(), r.required<double>(key, expected.c_str()));
  }
  // The resolved case names every pair.
  YAML::Node resolved(YAML::NodeType::Map);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const double value = out.at(pairs[k].first, pairs[k].second);
    if (!(value >= 0)) r.fail(key, expected, fmt::format("{} for {}", value, names[k]));
    resolved[names[k]] = YAML::Load(fmt::format("{}", value));
  }
  r.resolve(key, resolved);
  return out;
}

}  // namespace cfddem
