#include <algorithm>
#include <cmath>
#include <optional>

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
  double steady_speed_ = 0;  // [m/s] the integral of the stress error, as the speed it gives
  // A checkpoint of the earlier form keeps the sum of the stress errors [Pa]; it becomes
  // a speed once the interval is known.
  std::optional<double> error_sum_;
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
    if (std::abs(dx) > kSmallestStep && wall.force > 0 && df / dx > 0)
      stiffness_ = stiffness_ > 0 ? (1 - kSmoothing) * stiffness_ + kSmoothing * df / dx : df / dx;
  }
  last_ = wall;
  last_error_ = error;
  has_last_ = true;
  // Until the first contact has shown the stiffness, approach as fast as allowed.
  if (stiffness_ <= 0) return error > 0 ? settings_.max_speed : -settings_.max_speed;
  if (error_sum_) steady_speed_ = settings_.gain * wall.area / (stiffness_ * interval) * *error_sum_;
  error_sum_.reset();
  if (wall.force <= 0) steady_speed_ = 0;  // nothing to hold against: forget the steady speed
  // Proportional-integral on the stress, scaled by the stiffness: the integral carries
  // the steady wall speed that a deforming specimen needs, without a lasting error.
  // The integral is kept as the speed it gives: a stiffness learnt anew then changes how
  // fast it follows the error, not the speed it has already learnt.
  const double step = settings_.gain * wall.area / (stiffness_ * interval) * error;  // [m/s]
  const double wanted = step + kIntegralShare * (steady_speed_ + step);
  const double speed = std::clamp(wanted, -settings_.max_speed, settings_.max_speed);
  if (speed == wanted && wall.force > 0)  // no wind-up while the speed is limited
    steady_speed_ = std::clamp(steady_speed_ + step, -settings_.max_speed, settings_.max_speed);
  return speed;
}

nlohmann::json AdaptiveServo::state() const {
  return {{"stiffness", stiffness_},   {"has_last", has_last_},
          {"last_force", last_.force}, {"last_position", last_.position},
          {"last_area", last_.area},   {"last_error", last_error_},
          {"steady_speed", steady_speed_}};
}

void AdaptiveServo::restore(const nlohmann::json& s) {
  stiffness_ = s.at("stiffness");
  has_last_ = s.at("has_last");
  last_ = {s.at("last_force"), s.at("last_position"), s.at("last_area")};
  last_error_ = s.at("last_error");
  if (s.contains("steady_speed")) steady_speed_ = s.at("steady_speed");
  else error_sum_ = s.at("integral").get<double>();
}

const Registration<ServoControllers> registration{
    servo_controllers(), "adaptive", [](const ServoSettings& s) { return std::make_unique<AdaptiveServo>(s); }};

}  // namespace

}  // namespace cfddem
