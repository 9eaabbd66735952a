#include "cfddem/wire/protocol.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace cfddem::protocol {

namespace {

// Every command with its name on the wire, and what it carries with the TCP transport:
// the parts it reads from the coupler's copy and those it writes back, for each role.
struct CommandInfo {
  Command command;
  const char* name;
  std::vector<Part> dem_sent, dem_returned, fluid_sent, fluid_returned;
};

const std::vector<CommandInfo>& commands() {
  using P = Part;
  static const std::vector<CommandInfo> table{
      {Command::BeginStage, "begin_stage", {}, {}, {P::Particles}, {P::Forces, P::Cells}},
      {Command::ReadContacts, "read_contacts", {}, {P::Contacts}, {}, {}},
      {Command::Advance, "advance", {P::Forces}, {P::Particles}, {P::Particles}, {P::Forces, P::Cells}},
      {Command::ReadState, "read_state", {}, {P::Particles}, {}, {}},
      {Command::SetWallMotion, "set_wall_motion", {}, {}, {}, {}},
      {Command::WriteRestart, "write_restart", {}, {}, {}, {}},
      {Command::ReadRestart, "read_restart", {}, {P::Particles}, {P::Particles}, {P::Forces, P::Cells}},
      {Command::Shutdown, "shutdown", {}, {}, {}, {}},
  };
  return table;
}

const CommandInfo& info(Command c) {
  const auto& table = commands();
  return *std::find_if(table.begin(), table.end(), [c](const CommandInfo& i) { return i.command == c; });
}

}  // namespace

const char* command_name(Command c) { return info(c).name; }

Command command_from_name(const std::string& name) {
  std::vector<std::string> names;
  for (const auto& i : commands()) {
    if (name == i.name) return i.command;
    names.emplace_back(i.name);
  }
  throw std::runtime_error(fmt::format("unknown command '{}' (valid: {})", name, fmt::join(names, ", ")));
}

std::vector<Part> parts_sent(Role role, Command cmd) {
  return role == Role::Dem ? info(cmd).dem_sent : info(cmd).fluid_sent;
}

std::vector<Part> parts_returned(Role role, Command cmd) {
  return role == Role::Dem ? info(cmd).dem_returned : info(cmd).fluid_returned;
}

Request Request::begin_stage(int stage, std::map<std::string, double> pressures,
                             std::map<std::string, double> dem_settings, std::map<std::string, double> wall_planes) {
  Request r = of(Command::BeginStage);
  r.stage = stage;
  r.pressures = std::move(pressures);
  r.dem_settings = std::move(dem_settings);
  r.wall_planes = std::move(wall_planes);
  return r;
}

Request Request::advance(std::int64_t steps, double duration, nlohmann::json walls,
                         std::map<std::string, double> wall_planes) {
  Request r = of(Command::Advance);
  r.steps = steps;
  r.duration = duration;
  r.walls = std::move(walls);
  r.wall_planes = std::move(wall_planes);
  return r;
}

Request Request::set_wall_motion(nlohmann::json walls) {
  Request r = of(Command::SetWallMotion);
  r.walls = std::move(walls);
  return r;
}

std::map<std::string, double> wall_planes(const Box& walls) {
  std::map<std::string, double> out;
  for (Face f : kFaces) out[face_name(f)] = (face_is_max(f) ? walls.max : walls.min)[face_axis(f)];
  return out;
}

std::optional<Box> walls_of(const std::map<std::string, double>& planes) {
  Box b;
  for (Face f : kFaces) {
    const auto it = planes.find(face_name(f));
    if (it == planes.end()) return std::nullopt;
    (face_is_max(f) ? b.max : b.min)[face_axis(f)] = it->second;
  }
  return b;
}

Request Request::write_restart(std::string path) { return of(Command::WriteRestart, std::move(path)); }

Request Request::read_restart(std::string path) { return of(Command::ReadRestart, std::move(path)); }

}  // namespace cfddem::protocol
