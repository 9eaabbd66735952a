// Servo controllers for the specimen's walls, selected by name (`stages[].servo.controller`).
// The coupler runs them once per coupling interval: each servo wall has its own
// controller, which turns the stress the wall carries into the wall's inward speed.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cfddem/models/registry.hpp"

namespace cfddem {

struct ServoSettings {
  double target_stress;  // [Pa], compression positive
  double max_speed;      // [m/s] the wall never moves faster
  double gain;           // fraction of the stress error to close per update, in (0, 1]
};

struct WallReading {
  double force;     // compressive normal force on the wall [N]
  double position;  // inward displacement of the wall [m] (any fixed origin)
  double area;      // current loaded area [m2]
};

class ServoController {
 public:
  virtual ~ServoController() = default;
  // Inward wall speed [m/s] to hold until the next update, `interval` seconds from now.
  virtual double velocity(const WallReading& wall, double interval) = 0;
  // What it has learnt so far, for a checkpoint inside a stage, and back.
  virtual nlohmann::json state() const = 0;
  virtual void restore(const nlohmann::json& state) = 0;
};

// The controllers by name; each registers itself in its own file under coupling/src/models/servo/ and
// reads its own parameters (`controller: {name: NAME, PARAMETER: number}`).
using ServoControllers = Registry<ServoController, const ServoSettings&, ModelParameters&>;
ServoControllers& servo_controllers();
// Throws std::invalid_argument listing the valid names when `name` is unknown, or the
// controller's own when a parameter is not one of them; `used` gets every parameter it
// used, defaults included.
std::unique_ptr<ServoController> make_servo(const std::string& name, const ServoSettings& settings,
                                            const std::map<std::string, double>& parameters = {},
                                            std::map<std::string, double>* used = nullptr);
std::vector<std::string> servo_names();

}  // namespace cfddem
