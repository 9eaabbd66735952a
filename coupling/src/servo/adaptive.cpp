#include <algorithm>
#include <cmath>

#include "servo_laws.hpp"

namespace cfddem {

namespace {
constexpr double kSmoothing = 0.3;       // weight of a new stiffness sample
constexpr double kSmallestStep = 1e-12;  // [m] below this a secant is noise
}  // namespace

double AdaptiveServo::velocity(const WallReading& wall, double interval) {
  if (has_last_) {
    const double dx = wall.position - last_.position;
    const double df = wall.force - last_.force;
    // From first contact on: a secant from zero force still bounds the stiffness.
    if (std::abs(dx) > kSmallestStep && wall.force > 0 && df / dx > 0)
      stiffness_ = stiffness_ > 0 ? (1 - kSmoothing) * stiffness_ + kSmoothing * df / dx : df / dx;
  }
  last_ = wall;
  has_last_ = true;
  const double error = settings_.target_stress - wall.force / wall.area;
  double speed;
  if (wall.force <= 0 || stiffness_ <= 0)
    speed = error > 0 ? settings_.max_speed : -settings_.max_speed;
  else
    speed = settings_.gain * error * wall.area / (stiffness_ * interval);
  return std::clamp(speed, -settings_.max_speed, settings_.max_speed);
}

}  // namespace cfddem
