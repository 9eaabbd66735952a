#include <algorithm>
#include <cmath>

#include "cfddem/servo.hpp"

namespace cfddem {

namespace {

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
  double stiffness_ = 0;  // [N/m], 0 until measured
  bool has_last_ = false;
  WallReading last_{};
  double last_error_ = 0;  // [Pa]
  double integral_ = 0;    // sum of past stress errors [Pa]
};

constexpr double kSmoothing = 0.3;       // weight of a new stiffness sample
constexpr double kSmallestStep = 1e-12;  // [m] below this a secant is noise
constexpr double kLearningError = 0.05;  // learn the stiffness only while the error is this large
constexpr double kIntegralShare = 1.0;   // integral gain as a share of the proportional gain

double AdaptiveServo::velocity(const WallReading& wall, double interval) {
  const double error = settings_.target_stress - wall.force / wall.area;
  // Learn the stiffness from large corrections only: near the target, the specimen's
  // own deformation (dilation in shear) moves the force as much as the wall does.
  if (has_last_ && std::abs(last_error_) > kLearningError * settings_.target_stress) {
    const double dx = wall.position - last_.position;
    const double df = wall.force - last_.force;
    // From first contact on: a secant from zero force still bounds the stiffness.
    if (std::abs(dx) > kSmallestStep && wall.force > 0 && df / dx > 0) {
      const double learnt = stiffness_ > 0 ? (1 - kSmoothing) * stiffness_ + kSmoothing * df / dx : df / dx;
      // The integral's speed goes as its sum over the stiffness: a specimen that went
      // soft (past its peak) must not make a steady speed learnt against it grow, or
      // the wall leaves at its speed limit for good.
      if (learnt < stiffness_) integral_ *= learnt / stiffness_;
      stiffness_ = learnt;
    }
  }
  last_ = wall;
  last_error_ = error;
  has_last_ = true;
  // Until the first contact has shown the stiffness, approach as fast as allowed.
  if (stiffness_ <= 0) return error > 0 ? settings_.max_speed : -settings_.max_speed;
  if (wall.force <= 0) integral_ = 0;  // nothing to hold against: forget the steady speed
  // Proportional-integral on the stress, scaled by the stiffness: the integral carries
  // the steady wall speed that a deforming specimen needs, without a lasting error.
  const double scale = wall.area / (stiffness_ * interval);
  const double wanted = settings_.gain * scale * (error + kIntegralShare * (integral_ + error));
  const double speed = std::clamp(wanted, -settings_.max_speed, settings_.max_speed);
  if (speed == wanted && wall.force > 0) integral_ += error;  // no wind-up while the speed is limited
  return speed;
}

nlohmann::json AdaptiveServo::state() const {
  return {{"stiffness", stiffness_},   {"has_last", has_last_},
          {"last_force", last_.force}, {"last_position", last_.position},
          {"last_area", last_.area},   {"last_error", last_error_},
          {"integral", integral_}};
}

void AdaptiveServo::restore(const nlohmann::json& s) {
  stiffness_ = s.at("stiffness");
  has_last_ = s.at("has_last");
  last_ = {s.at("last_force"), s.at("last_position"), s.at("last_area")};
  last_error_ = s.at("last_error");
  integral_ = s.at("integral");
}

const Registration<ServoControllers> registration{
    servo_controllers(), "adaptive", [](const ServoSettings& s) { return std::make_unique<AdaptiveServo>(s); }};

}  // namespace

}  // namespace cfddem
