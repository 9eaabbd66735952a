#include <algorithm>
#include <cmath>

#include "cfddem/models/servo.hpp"

namespace cfddem {

namespace {

// Proportional-integral control with the gain set from the specimen's measured
// stiffness against the wall (secant dF/dx of successive updates), so the same settings
// are stable for soft and stiff specimens: each update closes `gain` of the stress
// error, and the integral holds the target while the specimen deforms under the wall.
// Until the wall has first touched the specimen it approaches at the largest speed.
// Parameters: integral_share (1: the integral gain as a share of the proportional one),
// smoothing (0.3: the weight of a new stiffness sample) and learning_error (0.05: the
// stiffness is learnt only while the stress error is this share of the target).
class AdaptiveServo final : public ServoController {
 public:
  AdaptiveServo(const ServoSettings& s, ModelParameters& p)
      : settings_(s),
        integral_share_(p.number("integral_share", 1.0)),
        smoothing_(p.number("smoothing", 0.3)),
        learning_error_(p.number("learning_error", 0.05)) {
    if (!(integral_share_ >= 0 && smoothing_ > 0 && smoothing_ <= 1 && learning_error_ >= 0))
      throw std::invalid_argument(
          "servo controller adaptive needs integral_share >= 0, smoothing in (0, 1], learning_error >= 0");
  }
  double velocity(const WallReading& wall, double interval) override;
  nlohmann::json state() const override;
  void restore(const nlohmann::json& state) override;

 private:
  ServoSettings settings_;
  double integral_share_, smoothing_, learning_error_;
  double stiffness_ = 0;  // [N/m], 0 until measured
  bool has_last_ = false;
  WallReading last_{};
  double last_error_ = 0;  // [Pa]
  double integral_ = 0;    // sum of past stress errors [Pa]
};

constexpr double kSmallestStep = 1e-12;  // [m] below this a secant is noise

double AdaptiveServo::velocity(const WallReading& wall, double interval) {
  const double error = settings_.target_stress - wall.force / wall.area;
  // Learn the stiffness from large corrections only: near the target, the specimen's
  // own deformation (dilation in shear) moves the force as much as the wall does.
  if (has_last_ && std::abs(last_error_) > learning_error_ * settings_.target_stress) {
    const double dx = wall.position - last_.position;
    const double df = wall.force - last_.force;
    // From first contact on: a secant from zero force still bounds the stiffness.
    if (std::abs(dx) > kSmallestStep && wall.force > 0 && df / dx > 0) {
      const double learnt = stiffness_ > 0 ? (1 - smoothing_) * stiffness_ + smoothing_ * df / dx : df / dx;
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
  const double wanted = settings_.gain * scale * (error + integral_share_ * (integral_ + error));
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
    servo_controllers(), "adaptive",
    [](const ServoSettings& s, ModelParameters& p) { return std::make_unique<AdaptiveServo>(s, p); }};

}  // namespace

}  // namespace cfddem
