#include "cfddem/registry.hpp"
#include "servo/servo_laws.hpp"

namespace cfddem {

namespace {
// One line per servo controller.
const Registry<ServoController, const ServoSettings&>& registry() {
  static const Registry<ServoController, const ServoSettings&> laws{"servo controller", {
      {"adaptive", [](const ServoSettings& s) { return std::make_unique<AdaptiveServo>(s); }},
  }};
  return laws;
}
}  // namespace

std::vector<std::string> servo_names() { return registry().names(); }
std::unique_ptr<ServoController> make_servo(const std::string& name, const ServoSettings& settings) {
  return registry().make(name, settings);
}

}  // namespace cfddem
