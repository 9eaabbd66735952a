// The servo control of a stage: reads the walls' forces and positions that dem_proc
// reports, runs one controller per servo wall and gives the walls' new velocities.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cfddem/case.hpp"
#include "cfddem/servo.hpp"

namespace cfddem {

// Compressive stress on each wall [Pa], from dem_proc's `wall_force.*` and `wall_position.*`.
double wall_stress(Face f, const std::map<std::string, double>& dem_values);

class WallServo {
 public:
  explicit WallServo(const ServoSpec& spec);
  // Velocities of the servo walls for the next `interval` seconds, as set_wall_motion takes them.
  nlohmann::json update(const std::map<std::string, double>& dem_values, double interval);
  // The servo walls at rest, for the end of the stage.
  nlohmann::json halt() const;
  // Each servo wall's stress and relative stress error, for the time series.
  void record(const std::map<std::string, double>& dem_values, std::map<std::string, double>& row) const;

 private:
  ServoSpec spec_;
  std::vector<std::unique_ptr<ServoController>> controllers_;  // one per spec_.walls entry
};

}  // namespace cfddem
