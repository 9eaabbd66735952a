// The wire format: the shared-memory segment layout and the command messages.
// This is the only place either is defined; every process checks kLayoutVersion at attach.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cfddem/case/case.hpp"

namespace cfddem::protocol {

inline constexpr std::uint64_t kMagic = 0x31304d4544444643ULL;  // "CFDDEM01"
inline constexpr std::uint32_t kLayoutVersion = 2;
// Room for contacts per particle slot: a dense packing has about 3 (coordination 6).
inline constexpr std::uint64_t kContactsPerSlot = 8;

// Fixed-size header at offset 0 of the segment.
struct SegmentHeader {
  std::uint64_t magic;
  std::uint32_t layout_version;
  std::uint32_t reserved;
  std::uint64_t capacity;    // number of particle slots (slot = LIGGGHTS tag - 1)
  std::uint64_t live_count;  // particles written by the DEM side at its last advance
  std::uint64_t dem_step;    // DEM step of the particle state in the arrays
  double dem_time;           // simulated time of that state [s]
  std::uint64_t force_step;  // DEM step at which the fluid wrote the forces
  std::uint64_t cell_count;  // fluid grid cells (0 without a fluid)
  std::uint64_t contact_capacity;
  std::uint64_t contact_count;   // contacts the DEM side wrote at its last read_contacts
  std::uint64_t contacts_found;  // contacts it found (more than the capacity: the rest is cut)
  double fluid_time;             // simulated time of the cell fields [s]
  std::uint64_t padding[4];
};
static_assert(sizeof(SegmentHeader) == 128, "header must stay 128 bytes");

// Per-slot arrays (struct of arrays). Vectors are stored as xyz triples. The force a
// particle feels at DEM step s is
//   force_explicit + drag_coefficient * (fluid_velocity - v(s)),
// so explicit coupling sends drag_coefficient = 0 and implicit coupling sends the
// pressure-gradient force in force_explicit and the drag as (K, u_f).
struct SlotArrays {
  double* radius;            // [m]
  double* position;          // [m], 3 per slot
  double* velocity;          // [m/s], 3 per slot
  double* force_explicit;    // [N], 3 per slot, written by the fluid side
  double* drag_coefficient;  // [kg/s], written by the fluid side
  double* fluid_velocity;    // [m/s], 3 per slot, interstitial fluid velocity at the particle
  std::int32_t* type;        // LIGGGHTS atom type
  std::uint8_t* alive;       // 1 if the slot holds a particle, 0 for a hole
};

// The fluid force on the particle in slot k along `axis` when it moves at `velocity`
// along it: the one place the force law above is written.
inline double fluid_force(const SlotArrays& s, std::uint64_t k, int axis, double velocity) {
  return s.force_explicit[3 * k + axis] + s.drag_coefficient[k] * (s.fluid_velocity[3 * k + axis] - velocity);
}

// The fluid grid's cell fields, written by the fluid side after every solve, in grid
// order (x fastest, then y, then z).
struct CellArrays {
  double* porosity;  // [-]
  double* pressure;  // [Pa] above hydrostatic
  double* velocity;  // [m/s], 3 per cell, interstitial
};

// Particle-particle contacts, written by the DEM side on read_contacts.
struct ContactArrays {
  std::int32_t* tags;    // the two particles' LIGGGHTS tags, 2 per contact
  double* normal_force;  // [N], magnitude
};

struct Layout {
  SlotArrays slots;
  CellArrays cells;
  ContactArrays contacts;
};

// Doubles first, then 32-bit integers, then bytes: every array stays aligned.
inline std::size_t segment_bytes(std::uint64_t capacity, std::uint64_t cells, std::uint64_t contacts) {
  const std::size_t doubles = capacity * (1 + 3 + 3 + 3 + 1 + 3) + cells * (1 + 1 + 3) + contacts;
  const std::size_t ints = capacity + 2 * contacts;
  return sizeof(SegmentHeader) + doubles * sizeof(double) + ints * sizeof(std::int32_t) + capacity;
}

inline Layout map_segment(void* base, const SegmentHeader& h) {
  auto* d = reinterpret_cast<double*>(static_cast<char*>(base) + sizeof(SegmentHeader));
  auto take = [&d](std::uint64_t n) {
    double* p = d;
    d += n;
    return p;
  };
  Layout l{};
  l.slots.radius = take(h.capacity);
  l.slots.position = take(3 * h.capacity);
  l.slots.velocity = take(3 * h.capacity);
  l.slots.force_explicit = take(3 * h.capacity);
  l.slots.drag_coefficient = take(h.capacity);
  l.slots.fluid_velocity = take(3 * h.capacity);
  l.cells.porosity = take(h.cell_count);
  l.cells.pressure = take(h.cell_count);
  l.cells.velocity = take(3 * h.cell_count);
  l.contacts.normal_force = take(h.contact_capacity);
  auto* i = reinterpret_cast<std::int32_t*>(d);
  l.slots.type = i;
  l.contacts.tags = i + h.capacity;
  l.slots.alive = reinterpret_cast<std::uint8_t*>(i + h.capacity + 2 * h.contact_capacity);
  return l;
}

// Parts of the segment. On one host every process maps the same segment; with the TCP
// transport (processes on different hosts) each has its own copy and the parts travel as
// frames after a message's JSON: a request carries what the command reads, a reply what
// it wrote (parts_sent, parts_returned), the coupler's copy being the hub between them.
enum class Part : std::uint8_t {
  Particles,  // radius, position, velocity, type, alive; live_count, dem_step, dem_time
  Contacts,   // the contacts written; contact_count, contacts_found
  Forces,     // force_explicit, drag_coefficient, fluid_velocity; force_step
  Cells,      // the fluid's cell fields; fluid_time
};
enum class Role { Dem, Fluid };

// Commands the coupler sends (ZeroMQ request/reply; arrays only with the TCP transport).
enum class Command {
  BeginStage,     // stage: index into the case's stages; pressures: {face: Pa} for the fluid;
                  // wall_planes (fluid): {face: level [m]} of the DEM's six walls, the
                  // space beyond those on the fluid's wall faces being solid to it
  ReadContacts,   // returns contact statistics and writes the contacts' arrays
  Advance,        // steps: DEM steps of this interval; duration: its simulated time [s];
                  // walls (DEM): their velocities from this interval on, when they change;
                  // wall_planes (fluid, as with BeginStage): where the DEM's walls are
  ReadState,      // returns observables only
  SetWallMotion,  // walls: {name: [vx, vy, vz]}
  WriteRestart,   // path
  ReadRestart,    // path: replaces the scene
  Shutdown,
};
// The name of a command on the wire, and back (throws naming the valid ones).
const char* command_name(Command c);
Command command_from_name(const std::string& name);

// What a command reads from the coupler's copy (TCP transport): the DEM integrates with
// the fluid's forces, the fluid maps the particles.
std::vector<Part> parts_sent(Role role, Command cmd);
// What a command writes, sent back with its reply.
std::vector<Part> parts_returned(Role role, Command cmd);

// One command and its arguments; built by the named constructors, which say which
// arguments each command takes.
struct Request {
  Command command = Command::ReadState;
  int stage = -1;
  std::int64_t steps = 0;
  double duration = 0;  // [s] the DEM's steps take the stage's step each, the fluid takes the time
  std::string path;
  nlohmann::json walls = nlohmann::json::object();
  // Pressure faces whose value the coupler sets for this stage (an application's inlet, say).
  std::map<std::string, double> pressures;
  // BeginStage, to dem_proc: the stage's DEM settings as planned, a branch's its own
  // (youngs_modulus [Pa], timestep [s], density_scale; cfddem::dem_settings).
  std::map<std::string, double> dem_settings;
  // To the fluid: the DEM's walls as the stage begins and at each interval's end.
  std::map<std::string, double> wall_planes;

  static Request begin_stage(int stage, std::map<std::string, double> pressures = {},
                             std::map<std::string, double> dem_settings = {},
                             std::map<std::string, double> wall_planes = {});
  // The walls' next motion rides on the interval it applies to: one call per interval.
  static Request advance(std::int64_t steps, double duration, nlohmann::json walls = nlohmann::json::object(),
                         std::map<std::string, double> wall_planes = {});
  static Request read_state() { return {}; }
  static Request read_contacts() { return of(Command::ReadContacts); }
  static Request set_wall_motion(nlohmann::json walls);
  static Request write_restart(std::string path);
  static Request read_restart(std::string path);
  static Request shutdown() { return of(Command::Shutdown); }

 private:
  static Request of(Command c) {
    Request r;
    r.command = c;
    return r;
  }
  static Request of(Command c, std::string path) {
    Request r = of(c);
    r.path = std::move(path);
    return r;
  }
};

struct Reply {
  bool ok = true;
  std::string error;                     // the peer's own message when ok == false
  std::map<std::string, double> values;  // observables of the peer after the command (observables.hpp)
  // Short profiles (e.g. layer averages along the flow axis), keyed by name.
  std::map<std::string, std::vector<double>> profiles;
};

// The DEM's six walls as Request::wall_planes carries them ({face: level [m]}), and back
// (none unless all six are there).
std::map<std::string, double> wall_planes(const Box& walls);
std::optional<Box> walls_of(const std::map<std::string, double>& planes);

inline void to_json(nlohmann::json& j, const Request& r) {
  j = {{"command", command_name(r.command)},
       {"stage", r.stage},
       {"steps", r.steps},
       {"duration", r.duration},
       {"path", r.path},
       {"walls", r.walls},
       {"pressures", r.pressures},
       {"dem_settings", r.dem_settings},
       {"wall_planes", r.wall_planes}};
}
inline void from_json(const nlohmann::json& j, Request& r) {
  r.command = command_from_name(j.at("command").get<std::string>());
  r.stage = j.value("stage", -1);
  r.steps = j.value("steps", std::int64_t{0});
  r.duration = j.value("duration", 0.0);
  r.path = j.value("path", std::string{});
  r.walls = j.value("walls", nlohmann::json::object());
  r.pressures = j.value("pressures", std::map<std::string, double>{});
  r.dem_settings = j.value("dem_settings", std::map<std::string, double>{});
  r.wall_planes = j.value("wall_planes", std::map<std::string, double>{});
}
inline void to_json(nlohmann::json& j, const Reply& r) {
  j = {{"ok", r.ok}, {"error", r.error}, {"values", r.values}, {"profiles", r.profiles}};
}
inline void from_json(const nlohmann::json& j, Reply& r) {
  r.ok = j.at("ok").get<bool>();
  r.error = j.value("error", std::string{});
  r.values = j.value("values", std::map<std::string, double>{});
  r.profiles = j.value("profiles", std::map<std::string, std::vector<double>>{});
}

}  // namespace cfddem::protocol
