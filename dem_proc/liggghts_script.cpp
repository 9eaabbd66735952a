#include "liggghts_script.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cfddem/case/neighbour_bins.hpp"
#include "contacts.hpp"
#include "packing.hpp"

namespace cfddem::dem {

namespace {

// Walls reach this far (relative to the domain's size) beyond the domain's edges in
// their plane, inside the simulation box (DemSpec::simulation_box): when a side wall moves
// out, the walls next to it still close the corner, and no slit opens for the grains to
// leak through.
constexpr double kWallOverhang = 0.8 * kSimulationBoxMargin;

// One rectangle as two triangles, in the plane of `face` of `b`, overhanging its edges.
void write_face_stl(const std::filesystem::path& path, const Box& b, Face face) {
  const int axis = face_axis(face);
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const double level = face_is_max(face) ? b.max[axis] : b.min[axis];
  const auto size = b.size();
  auto edge = [&](int a, int at_max) {
    return at_max ? b.max[a] + kWallOverhang * size[a] : b.min[a] - kWallOverhang * size[a];
  };
  auto corner = [&](int cu, int cv) {
    Vec3 p{};
    p[axis] = level;
    p[u] = edge(u, cu);
    p[v] = edge(v, cv);
    return fmt::format("{:.9g} {:.9g} {:.9g}", p[0], p[1], p[2]);
  };
  Vec3 normal{};
  normal[axis] = face_is_max(face) ? -1 : 1;
  std::ofstream out(path);
  out << "solid " << face_name(face) << "\n";
  for (auto tri : {std::array<std::pair<int, int>, 3>{{{0, 0}, {1, 0}, {1, 1}}},
                   std::array<std::pair<int, int>, 3>{{{0, 0}, {1, 1}, {0, 1}}}}) {
    out << fmt::format(" facet normal {} {} {}\n  outer loop\n", normal[0], normal[1], normal[2]);
    for (auto [cu, cv] : tri) out << "   vertex " << corner(cu, cv) << "\n";
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid " << face_name(face) << "\n";
}

std::string growth_variable(const ParticleGroup& g) { return "grow_" + g.name; }

std::string repeated(std::size_t n, double value) {
  std::vector<std::string> v(n, fmt::format("{:.9g}", value));
  return fmt::format("{}", fmt::join(v, " "));
}

}  // namespace

std::string liggghts_path(const std::filesystem::path& path) {
  const std::string relative = std::filesystem::relative(path).string();
  if (relative.empty() || std::any_of(relative.begin(), relative.end(), [](unsigned char c) { return std::isspace(c); }))
    throw std::runtime_error(fmt::format("{}: LIGGGHTS cannot take this path (a space inside the run folder)", path.string()));
  return relative;
}

namespace {
std::string pair_matrix(const PairCoefficients& table) {
  std::vector<std::string> v;
  for (double x : table.values) v.push_back(fmt::format("{:.9g}", x));
  return fmt::format("{} {}", table.groups, fmt::join(v, " "));
}
}  // namespace

std::vector<std::string> pair_coefficient_commands(const DemSpec& dem, const PairCoefficients& friction,
                                                   const PairCoefficients& rolling_friction) {
  std::vector<std::string> cmds{
      fmt::format("fix {} all property/global coefficientFriction peratomtypepair {}", kFrictionFix, pair_matrix(friction))};
  if (dem.contact.rolling_model)
    cmds.push_back(fmt::format("fix {} all property/global coefficientRollingFriction peratomtypepair {}",
                               kRollingFrictionFix, pair_matrix(rolling_friction)));
  return cmds;
}

std::vector<std::string> stiffness_commands(const DemSpec& dem, double youngs_modulus) {
  std::vector<std::string> cmds;
  // LIGGGHTS refuses Young's moduli outside 5e6 - 1e9 Pa in SI units unless told they are meant.
  if (youngs_modulus > 1e9) cmds.push_back("hard_particles yes");
  if (youngs_modulus < 5e6) cmds.push_back("soft_particles yes");
  cmds.push_back(fmt::format("fix m_E all property/global youngsModulus peratomtype {}",
                             repeated(dem.particles.size(), youngs_modulus)));
  return cmds;
}

std::vector<std::string> gravity_commands(const DemSpec& dem, double density_scale) {
  const double g = norm(dem.gravity);
  if (g == 0) return {};
  return {fmt::format("fix {} all gravity {:.9g} vector {:.9g} {:.9g} {:.9g}", kGravityFix, g / density_scale,
                      dem.gravity[0] / g, dem.gravity[1] / g, dem.gravity[2] / g)};
}

std::vector<std::string> density_commands(const DemSpec& dem, double density_scale) {
  std::vector<std::string> cmds;
  for (std::size_t gi = 0; gi < dem.particles.size(); ++gi)
    cmds.push_back(fmt::format("set type {} density {:.9g}", gi + 1, density_scale * dem.particles[gi].density));
  return cmds;
}


std::vector<std::string> growth_commands(const DemSpec& dem) {
  std::vector<std::string> cmds;
  // reset no: the grown diameters stay when the run ends.
  for (const auto& g : dem.particles)
    cmds.push_back(fmt::format("fix {0} {1} adapt 1 atom diameter v_{0} reset no", growth_variable(g), group_id(g.name)));
  return cmds;
}

std::vector<std::string> growth_end_commands(const DemSpec& dem) {
  std::vector<std::string> cmds;
  for (const auto& g : dem.particles) cmds.push_back(fmt::format("unfix {}", growth_variable(g)));
  return cmds;
}

namespace {

std::vector<std::string> material_commands(const DemSpec& dem) {
  const auto n = dem.particles.size();
  const auto& c = dem.contact;
  std::vector<std::string> cmds = stiffness_commands(dem, c.youngs_modulus);
  cmds.push_back(fmt::format("fix m_nu all property/global poissonsRatio peratomtype {}", repeated(n, c.poisson_ratio)));
  cmds.push_back(fmt::format("fix m_e all property/global coefficientRestitution peratomtypepair {} {}", n,
                             repeated(n * n, c.restitution)));
  for (auto& cmd : pair_coefficient_commands(dem, c.friction, c.rolling_friction)) cmds.push_back(cmd);
  return cmds;
}

std::string contact_model(const DemSpec& dem) {
  return dem.contact.rolling_model ? "model hertz tangential history rolling_friction epsd2"
                                          : "model hertz tangential history";
}

}  // namespace

std::string group_id(const std::string& particle_group) { return "g_" + particle_group; }

std::vector<std::string> wall_contact_commands(const DemSpec& dem, std::optional<double> screen_level) {
  std::vector<std::string> meshes;
  for (Face f : kFaces)
    if (!(screen_level && dem.screen->face == f)) meshes.push_back(face_name(f));
  std::vector<std::string> cmds{fmt::format("fix {} all wall/gran {} mesh n_meshes {} meshes {}", kWallFix,
                                            contact_model(dem), meshes.size(), fmt::join(meshes, " "))};
  if (!screen_level) return cmds;
  // Only one mesh wall fix is allowed: the screen, which acts on the held groups only,
  // is a primitive plane at the face's current level.
  std::vector<std::string> held;
  for (const auto& g : dem.screen->holds) held.push_back(group_id(g));
  std::string group = held.front();
  if (held.size() > 1) {
    group = "held_by_screen";
    cmds.push_back(fmt::format("group {} union {}", group, fmt::join(held, " ")));
  }
  // store_force: what it carries is read back from the grains (DemSession::screen_force).
  cmds.push_back(fmt::format("fix {} {} wall/gran {} primitive type 1 {}plane {:.12g} store_force yes", kScreenFix,
                             group, contact_model(dem), "xyz"[face_axis(dem.screen->face)], *screen_level));
  return cmds;
}

namespace {

std::vector<std::string> wall_commands(const DemSpec& dem, const std::filesystem::path& workdir, bool write_files) {
  std::vector<std::string> cmds, names;
  for (Face f : kFaces) {
    const auto stl = workdir / fmt::format("{}.stl", face_name(f));
    if (write_files) write_face_stl(stl, dem.domain, f);
    cmds.push_back(fmt::format("fix {} all mesh/surface/stress file {} type 1", face_name(f), liggghts_path(stl)));
    names.push_back(face_name(f));
  }
  for (auto& c : wall_contact_commands(dem, std::nullopt)) cmds.push_back(c);
  for (auto& c : motion_variable_commands(dem, WallVelocities{}, full_size(dem))) cmds.push_back(c);
  for (const auto& name : names)
    cmds.push_back(fmt::format("fix move_{0} all move/mesh mesh {0} linear/variable v_{0}_vx v_{0}_vy v_{0}_vz", name));
  return cmds;
}

// Groups are static: membership follows the atom type each grain has from the start.
std::vector<std::string> group_commands(const DemSpec& dem) {
  std::vector<std::string> cmds;
  for (std::size_t gi = 0; gi < dem.particles.size(); ++gi)
    cmds.push_back(fmt::format("group {} type {}", group_id(dem.particles[gi].name), gi + 1));
  return cmds;
}

}  // namespace

std::vector<std::string> setup_commands(const DemSpec& dem, const std::filesystem::path& workdir,
                                        const std::string& restart, bool write_files, double placement_scale) {
  // Bin size 0: LIGGGHTS's own, half the neighbour cutoff.
  std::vector<std::string> cmds{fmt::format("atom_modify map array sort {} 0", dem.sort_interval)};
  if (restart.empty()) {
    for (const char* c : {"atom_style granular", "boundary f f f", "newton off", "units si"}) cmds.push_back(c);
    const Box box = dem.simulation_box();
    const std::array<double, 6> bounds{box.min[0], box.max[0], box.min[1], box.max[1], box.min[2], box.max[2]};
    const auto data = workdir / "initial_packing.data";
    if (write_files) write_data_file(data, initial_packing(dem, placement_scale), dem.particles.size(), bounds);
    cmds.push_back(fmt::format("read_data {}", liggghts_path(data)));
  } else {
    cmds.push_back(fmt::format("read_restart {}", liggghts_path(restart)));
    cmds.push_back("newton off");  // not kept in the restart; granular history needs it
  }
  cmds.push_back("communicate single vel yes");
  cmds.push_back(fmt::format("neighbor {:.9g} bin", dem.skin));
  const NeighbourBins bins = neighbour_bins(dem);
  cmds.push_back(bins.is_default ? std::string("neigh_modify delay 0")
                                 : fmt::format("neigh_modify delay 0 binsize {:.9g}", bins.size));
  for (auto& c : material_commands(dem)) cmds.push_back(c);
  cmds.push_back(fmt::format("pair_style gran {}", contact_model(dem)));
  cmds.push_back("pair_coeff * *");
  cmds.push_back(fmt::format("timestep {:.9g}", dem.timestep));
  for (auto& c : gravity_commands(dem, 1)) cmds.push_back(c);
  for (auto& c : wall_commands(dem, workdir, write_files)) cmds.push_back(c);
  if (restart.empty())
    for (auto& c : group_commands(dem)) cmds.push_back(c);
  cmds.push_back(fmt::format("fix {} all nve/sphere", kIntegrationFix));
  cmds.push_back(fmt::format("fix {} all external pf/callback 1 1", kFluidForceFix));
  cmds.push_back(kContactComputeCommand);
  return cmds;
}

GrowthRamps full_size(const DemSpec& dem) {
  GrowthRamps ramps;
  for (const auto& g : dem.particles) ramps.push_back({g.diameter, g.diameter});
  return ramps;
}

std::vector<std::string> motion_variable_commands(const DemSpec& dem, const WallVelocities& velocities,
                                                  const GrowthRamps& growth) {
  std::vector<std::string> cmds;
  for (std::size_t g = 0; g < dem.particles.size(); ++g)
    cmds.push_back(fmt::format("variable {} equal ramp({:.12g},{:.12g})", growth_variable(dem.particles[g]),
                               growth[g][0], growth[g][1]));
  for (Face f : kFaces)
    for (int a = 0; a < 3; ++a)
      cmds.push_back(fmt::format("variable {}_v{} equal {:.12g}", face_name(f), "xyz"[a],
                                 velocities[static_cast<int>(f)][a]));
  return cmds;
}

}  // namespace cfddem::dem
