// The servo controllers compiled into the library; each is defined in its own file.
#pragma once

#include "cfddem/servo.hpp"

namespace cfddem {

// Proportional-integral control with the gain set from the specimen's measured
// stiffness against the wall (secant dF/dx of successive updates), so the same settings
// are stable for soft and stiff specimens: each update closes `gain` of the stress
// error, and the integral holds the target while the specimen deforms under the wall.
// Until the wall has first touched the specimen it approaches at the largest speed.
class AdaptiveServo final : public ServoController {
 public:
  explicit AdaptiveServo(const ServoSettings& s) : settings_(s) {}
  double velocity(const WallReading& wall, double interval) override;
  nlohmann::json state() const override;
  void restore(const nlohmann::json& state) override;

 private:
  ServoSettings settings_;
  double stiffness_ = 0;   // [N/m], 0 until measured
  bool has_last_ = false;
  WallReading last_{};
  double last_error_ = 0;  // [Pa]
  double integral_ = 0;    // sum of past stress errors [Pa]
};

}  // namespace cfddem
