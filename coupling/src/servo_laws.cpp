#include "cfddem/servo.hpp"

namespace cfddem {

ServoControllers& servo_controllers() {
  static ServoControllers controllers{"servo controller"};
  return controllers;
}

std::vector<std::string> servo_names() { return servo_controllers().names(); }
std::unique_ptr<ServoController> make_servo(const std::string& name, const ServoSettings& settings) {
  return servo_controllers().make(name, settings);
}

}  // namespace cfddem
