#include "cfddem/models/servo.hpp"

namespace cfddem {

ServoControllers& servo_controllers() {
  static ServoControllers controllers{"servo controller"};
  return controllers;
}

std::vector<std::string> servo_names() { return servo_controllers().names(); }
std::unique_ptr<ServoController> make_servo(const std::string& name, const ServoSettings& settings,
                                            const std::map<std::string, double>& parameters,
                                            std::map<std::string, double>* used) {
  ModelParameters given(parameters);
  auto controller = servo_controllers().make(name, settings, given);
  given.check_all_used(fmt::format("servo controller {}", name));
  if (used) *used = given.used();
  return controller;
}

}  // namespace cfddem
