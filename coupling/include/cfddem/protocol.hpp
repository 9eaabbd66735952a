// The wire format: the shared-memory segment layout and the command messages.
// This is the only place either is defined; every process checks kLayoutVersion at attach.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cfddem::protocol {

inline constexpr std::uint64_t kMagic = 0x31304d4544444643ULL;  // "CFDDEM01"
inline constexpr std::uint32_t kLayoutVersion = 1;

// Fixed-size header at offset 0 of the segment.
struct SegmentHeader {
  std::uint64_t magic;
  std::uint32_t layout_version;
  std::uint32_t reserved;
  std::uint64_t capacity;        // number of particle slots (slot = LIGGGHTS tag - 1)
  std::uint64_t live_count;      // particles written by the DEM side at its last advance
  std::uint64_t dem_step;        // DEM step of the particle state in the arrays
  double dem_time;               // simulated time of that state [s]
  std::uint64_t force_step;      // DEM step at which the fluid wrote the forces
  std::uint64_t padding[1];
};
static_assert(sizeof(SegmentHeader) == 64, "header must stay 64 bytes");

// Per-slot arrays, laid out one after another behind the header (struct of arrays).
// Vectors are stored as xyz triples. The force a particle feels at DEM step s is
//   force_explicit + drag_coefficient * (fluid_velocity - v(s)),
// so explicit coupling sends drag_coefficient = 0 and implicit coupling sends the
// pressure-gradient force in force_explicit and the drag as (K, u_f).
struct SlotArrays {
  double* radius;          // [m]
  double* position;        // [m], 3 per slot
  double* velocity;        // [m/s], 3 per slot
  double* force_explicit;  // [N], 3 per slot, written by the fluid side
  double* drag_coefficient;// [kg/s], written by the fluid side
  double* fluid_velocity;  // [m/s], 3 per slot, interstitial fluid velocity at the particle
  std::int32_t* type;      // LIGGGHTS atom type
  std::uint8_t* alive;     // 1 if the slot holds a particle, 0 for a hole
};

inline std::size_t segment_bytes(std::uint64_t capacity) {
  const std::size_t doubles = capacity * (1 + 3 + 3 + 3 + 1 + 3);
  return sizeof(SegmentHeader) + doubles * sizeof(double) + capacity * sizeof(std::int32_t) +
         capacity;
}

inline SlotArrays map_slots(void* base, std::uint64_t capacity) {
  auto* d = reinterpret_cast<double*>(static_cast<char*>(base) + sizeof(SegmentHeader));
  SlotArrays a{};
  a.radius = d;               d += capacity;
  a.position = d;             d += 3 * capacity;
  a.velocity = d;             d += 3 * capacity;
  a.force_explicit = d;       d += 3 * capacity;
  a.drag_coefficient = d;     d += capacity;
  a.fluid_velocity = d;       d += 3 * capacity;
  a.type = reinterpret_cast<std::int32_t*>(d);
  a.alive = reinterpret_cast<std::uint8_t*>(a.type + capacity);
  return a;
}

// Commands the coupler sends (ZeroMQ request/reply; only small messages, never arrays).
namespace command {
inline constexpr const char* kBeginStage = "begin_stage";   // stage: index into case stages;
                                                            // pressures: {face: Pa} for the fluid
inline constexpr const char* kReadContacts = "read_contacts";  // returns contact statistics
inline constexpr const char* kAdvance = "advance";          // steps: DEM steps of this interval
inline constexpr const char* kReadState = "read_state";     // returns observables only
inline constexpr const char* kSetWallMotion = "set_wall_motion";  // walls: {name: [vx,vy,vz]}
inline constexpr const char* kWriteRestart = "write_restart";     // path
inline constexpr const char* kReadRestart = "read_restart";       // path: replaces the scene
inline constexpr const char* kShutdown = "shutdown";
}  // namespace command

struct Request {
  std::string command;
  int stage = -1;
  std::int64_t steps = 0;
  std::string path;
  nlohmann::json walls = nlohmann::json::object();
  // Pressure faces whose value the coupler sets for this stage (a seepage's inlet).
  std::map<std::string, double> pressures;
};

struct Reply {
  bool ok = true;
  std::string error;             // the peer's own message when ok == false
  std::map<std::string, double> values;  // observables of the peer after the command
  // Short profiles (e.g. layer averages along the flow axis), keyed by name.
  std::map<std::string, std::vector<double>> profiles;
};

inline void to_json(nlohmann::json& j, const Request& r) {
  j = {{"command", r.command}, {"stage", r.stage}, {"steps", r.steps}, {"path", r.path},
       {"walls", r.walls}, {"pressures", r.pressures}};
}
inline void from_json(const nlohmann::json& j, Request& r) {
  r.command = j.at("command").get<std::string>();
  r.stage = j.value("stage", -1);
  r.steps = j.value("steps", std::int64_t{0});
  r.path = j.value("path", std::string{});
  r.walls = j.value("walls", nlohmann::json::object());
  r.pressures = j.value("pressures", std::map<std::string, double>{});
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
