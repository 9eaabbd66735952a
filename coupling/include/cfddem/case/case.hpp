// The case file: the single source of truth for a run. All units SI.
// Loading fills every default into the YAML tree, so the tree written into the run
// folder (`resolved_yaml`) is the complete, resolved case that every process reads.
#pragma once

#include <algorithm>
#include <any>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cfddem/models/drag.hpp"

namespace cfddem {

using Vec3 = std::array<double, 3>;
inline double norm(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

struct Box {
  Vec3 min{}, max{};
  Vec3 size() const { return {max[0] - min[0], max[1] - min[1], max[2] - min[2]}; }
  double volume() const { return (max[0] - min[0]) * (max[1] - min[1]) * (max[2] - min[2]); }
  bool contains(const Vec3& p) const {
    for (int a = 0; a < 3; ++a)
      if (!(p[a] >= min[a] && p[a] <= max[a])) return false;  // NaN is outside
    return true;
  }
};

// A bad case file: the message names the file, the key and what was expected.
struct CaseError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A coefficient for each pair of particle groups (by index), the same both ways round,
// as LIGGGHTS's peratomtypepair matrices take it. The walls are of the first group's
// material: a grain of group g meets a wall with the pair (first group, g).
struct PairCoefficients {
  std::size_t groups = 0;
  std::vector<double> values;  // groups x groups, row by row
  static PairCoefficients uniform(std::size_t groups, double value) {
    return {groups, std::vector<double>(groups * groups, value)};
  }
  double at(std::size_t a, std::size_t b) const { return values.at(a * groups + b); }
  void set(std::size_t a, std::size_t b, double value) { values.at(a * groups + b) = values.at(b * groups + a) = value; }
  bool any_positive() const {
    for (double v : values)
      if (v > 0) return true;
    return false;
  }
  bool operator==(const PairCoefficients& o) const { return groups == o.groups && values == o.values; }
  bool operator!=(const PairCoefficients& o) const { return !(*this == o); }
};

struct ContactSpec {
  double youngs_modulus;     // [Pa]
  double poisson_ratio;      // [-]
  double restitution;        // [-]
  PairCoefficients friction;          // sliding friction coefficient per pair [-]
  PairCoefficients rolling_friction;  // epsd2 rolling resistance coefficient per pair [-]
  // Whether the contacts carry a rolling-resistance torque: some pair has a positive
  // coefficient in the contact or in a stage (the model is one for the whole run).
  bool rolling_model = false;
};

// Particles of one size. Either explicit positions or a number placed at random,
// without overlaps, in `region`: `count`; `fills: {specimen_size: [x, y, z],
// void_ratio: e}`, the number that alone fill such a specimen at that void ratio (the
// coarse skeleton, the same whatever the fines content); or `fines_content: {of: GROUP,
// mass_fraction: FC}`, the number that makes these grains FC of the mass of themselves
// and GROUP.
struct ParticleGroup {
  std::string name;
  double diameter;           // [m]
  double density;            // [kg/m3]
  std::vector<Vec3> positions;
  int count = 0;
  Box region{};
  std::uint64_t seed = 0;    // of the random placement
};

enum class Face { XMin, XMax, YMin, YMax, ZMin, ZMax };
inline constexpr std::array<Face, 6> kFaces{Face::XMin, Face::XMax, Face::YMin,
                                            Face::YMax, Face::ZMin, Face::ZMax};
const char* face_name(Face f);
std::vector<std::string> face_names();
std::optional<Face> face_from_name(const std::string& name);
inline int face_axis(Face f) { return static_cast<int>(f) / 2; }
inline bool face_is_max(Face f) { return static_cast<int>(f) % 2 == 1; }

// A face that can open into a screen: it holds the listed particle groups and lets
// the others through; those that pass beyond it by `removal_distance` are removed and
// counted. Stages open it with `screen: true`.
struct ScreenSpec {
  Face face;
  std::vector<std::string> holds;   // particle group names
  double removal_distance;          // [m]
  bool holds_group(const std::string& group) const {
    return std::find(holds.begin(), holds.end(), group) != holds.end();
  }
  // A grain through the screen, or in its plane at `level`, has left the specimen when the
  // screen closes into a wall: its centre (`coordinate` along the screen's axis) less than
  // 0.9 of its radius inside the plane (one at rest on the wall overlaps it by far less).
  bool passed(double coordinate, double level, double radius) const {
    const double inside = (face_is_max(face) ? level - coordinate : coordinate - level);
    return inside < 0.9 * radius;
  }
};

struct DemSpec {
  double timestep;           // [s]
  Box domain;
  Vec3 gravity;              // [m/s2]
  double skin;               // neighbour list skin [m]
  // DEM steps between LIGGGHTS's spatial sorts of the particles in memory (0: never).
  // Large specimens run faster sorted (the neighbours' data stays close in the cache).
  int sort_interval;
  ContactSpec contact;
  std::vector<ParticleGroup> particles;
  std::optional<ScreenSpec> screen;
  // Void ratio is also measured in the wall box shrunk by this on every side, away
  // from the looser packing against the walls.
  double measurement_inset;  // [m]
  // The specimen is also measured in this many equal layers along z between its end
  // walls less measurement_inset: each layer's void ratio, and what actions measure in it.
  int measurement_layers;
  // Edge of LIGGGHTS's neighbour bins [m]; 0: dem_proc's choice (cfddem/case/neighbour_bins.hpp).
  double bin_size;
  std::uint64_t capacity() const;  // shared-memory slots needed
  double smallest_diameter() const;
  double largest_diameter() const;
  double solid_volume() const;  // of every grain at full size [m3]
  // LIGGGHTS's simulation box: the domain with half its size again on every side, so that
  // moving walls stay inside, and beyond a screen room to remove the grains that pass it.
  Box simulation_box() const;
};

inline constexpr double kSimulationBoxMargin = 0.5;  // of the domain's size, on every side

// wall: no flow through; velocity: prescribed superficial velocity into the domain
// [m/s]; pressure: prescribed pressure in excess of hydrostatic [Pa].
enum class BoundaryKind { Wall, Velocity, Pressure };
struct Boundary {
  BoundaryKind kind = BoundaryKind::Wall;
  double value = 0.0;
};
using Boundaries = std::array<Boundary, 6>;  // indexed by Face

struct FluidSpec {
  std::string solver;        // a registered fluid solver (fluid_solvers.hpp), e.g. native
  double density;            // [kg/m3]
  double viscosity;          // dynamic [Pa s]
  Box domain;
  std::array<int, 3> cells;
  double timestep;           // largest fluid step [s]; the interval is split evenly
  DragSpec drag;
  std::string force_treatment;  // explicit | implicit
  double porosity_floor;     // [-]
  bool no_slip_walls;
  Boundaries boundaries;
  // The solver's own options (`fluid.<solver>`, fluid_solvers.hpp), defaults included.
  std::map<std::string, std::string> options;

  std::uint64_t cell_count() const { return static_cast<std::uint64_t>(cells[0]) * cells[1] * cells[2]; }
};

// The DEM's numerical settings for one stage (stage key `dem`; the case's `dem` values
// where the stage sets none). dem_proc applies them as the stage begins, to the
// specimen it continues from.
struct StageDemSpec {
  double youngs_modulus;  // of the contacts [Pa]
  double timestep;        // [s]
  // The grains' inertia is this times their mass, their weight is not (gravity acts on
  // the true mass): a quasi-static stage may run at larger steps.
  double density_scale;   // [-]
  // A stage run once per branch, whose value is the stress p the branch holds, may set its
  // modulus by the stiffness number kappa = (E / p)^(2/3) instead, so that every branch's
  // contacts overlap alike; its step is then rayleigh_fraction of the Rayleigh step at each
  // branch's modulus. 0 where unset; youngs_modulus and timestep then hold the branch at
  // the largest value's (the stiffest, a safe figure for what does not know the branch).
  double stiffness_number;   // [-]
  double rayleigh_fraction;  // [-], 0 where the step was given in seconds
};

// Grains grown to their diameters in the stage that begins the run: placed without
// overlaps at `initial_scale` of their diameters, then grown at a steady rate for
// `duration` seconds and held at full size for the rest of the stage (stage key
// `grain_growth`). Without gravity, the grains of every size are packed where they were
// placed: the mixture stays as mixed as its random placement.
struct GrainGrowthSpec {
  double initial_scale;  // of every group's diameter, in (0, 1]
  double duration;       // [s]
};

// The stage's DEM settings in the branch of value p [Pa] (or as they are, where the stage
// sets no stiffness number).
StageDemSpec stage_dem_at(const StageDemSpec& s, const DemSpec& dem, double branch_value);
// What dem_proc is sent as a stage begins (protocol::Request::dem_settings), and back
// (throws naming a missing setting).
std::map<std::string, double> dem_settings(const StageDemSpec& s);
StageDemSpec from_dem_settings(const std::map<std::string, double>& settings);

struct StageSpec {
  std::string name;
  double duration;           // simulated time [s]
  bool fluid;                // solve the fluid in this stage
  bool integrate;            // move the particles (false: a fixed bed)
  double output_interval;    // simulated time between time-series rows [s]
  double snapshot_interval;  // simulated time between snapshots for ParaView [s]
  int coupling_interval;     // DEM steps per exchange in this stage (default: the case's)
  Boundaries boundaries;     // the fluid's, with this stage's overrides applied
  bool screen;               // the DEM's screen face is open
  bool gravity;              // the grains have weight (dem.gravity) in this stage
  std::optional<GrainGrowthSpec> grain_growth;
  // Sliding friction and rolling resistance per pair of groups (and with the walls) in
  // this stage, e.g. none while a specimen is packed to a dense state; the contact's
  // otherwise.
  PairCoefficients friction, rolling_friction;
  StageDemSpec dem;
  // The stage runs once per value of the case's planned list (Case::branch_values), as
  // one of its sections asks (StageSection::per_branch).
  bool per_branch;
  // Left out of the run (`skip: true`, or after `--until`): checked for its keys only, not
  // for what only a stage that runs needs (a planned list to branch over).
  bool skipped;
  // In a planned stage of a branch, that branch's value of the planned list [Pa]
  // (planned_spec sets it; the actions read it, the servo as its target).
  std::optional<double> branch_value;
  // The stage's own sections beyond these keys, each read by the stage action that
  // registered it (cfddem/case/stage_sections.hpp), {key: its value}. A process that reads the
  // coupler's resolved case only for its own keys keeps the keys with empty values.
  std::map<std::string, std::any> sections;

  bool has(const std::string& key) const { return sections.count(key) > 0; }
  // The section's value, or nullptr where the stage has no such section.
  template <class T>
  const T* section(const std::string& key) const {
    const auto it = sections.find(key);
    return it == sections.end() ? nullptr : std::any_cast<T>(&it->second);
  }
};

struct SupervisionSpec {
  double reply_timeout;      // [s] a child that does not answer within this ends the run
  double checkpoint_interval;  // [s] of wall time between checkpoints inside a stage
};

// How the processes reach each other: one shared-memory segment on one host, or TCP
// with the arrays inside the messages, for processes on different hosts.
struct TransportSpec {
  std::string kind;       // shared_memory | tcp
  std::string interface;  // tcp: the IPv4 address the coupler binds and the children connect to
};

// How a child process is started: words put before its executable (none: directly),
// e.g. [ip, netns, exec, host_b] or [ssh, node2]; the run folder must be where it runs too.
struct ProcessSpec {
  std::vector<std::string> launcher;
  int ranks;  // MPI ranks under mpirun (dem_proc: LIGGGHTS's domain decomposition; cfd_openfoam: its mesh's)
};

struct Case {
  std::string name;
  std::filesystem::path source;
  DemSpec dem;
  std::optional<FluidSpec> fluid;
  int coupling_interval;     // DEM steps per exchange
  SupervisionSpec supervision;
  TransportSpec transport;
  ProcessSpec dem_process, fluid_process;
  std::vector<StageSpec> stages;
  // The planned list (top-level key `confining_pressures` [Pa]): after the last shared
  // stage the specimen branches, and the stages run once per branch run from its
  // checkpoint once for each of these values.
  std::vector<double> branch_values;
  std::string resolved_yaml; // the complete case with every default filled in

  double exchange_time() const { return coupling_interval * dem.timestep; }
  double exchange_time(const StageSpec& s) const { return s.coupling_interval * s.dem.timestep; }
  // The segment's particle slots and fluid cells for this case.
  std::uint64_t segment_slots() const;
  std::uint64_t segment_cells() const;
  // Index of the first per-pressure stage (stages.size() when there is none).
  std::size_t branch_point() const;
};

// How a stage's action sections are taken: read by the readers registered for them (the
// coupler, and whatever judges a case), or kept unread by a process that has no readers
// and takes the coupler's resolved case only for its own keys.
enum class ActionSections { Read, Unread };

// `cfddem run --until NAME`: the overrides that skip every stage after the one named NAME,
// so that the resolved case says so too. Throws CaseError naming the case's stages when
// none is called NAME.
std::vector<std::string> skips_after(const std::filesystem::path& path, const std::vector<std::string>& overrides,
                                     const std::string& last);

// Reads, overrides (`key.sub=value`, list items by index) and validates a case file.
Case load_case(const std::filesystem::path& path, const std::vector<std::string>& overrides = {},
               ActionSections sections = ActionSections::Read);

}  // namespace cfddem
