#include "wall_control.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "results.hpp"

namespace cfddem {

WallServo::WallServo(const ServoSpec& spec) : spec_(spec) {
  for (std::size_t i = 0; i < spec_.walls.size(); ++i)
    controllers_.push_back(make_servo(spec_.controller, {spec_.target_stress, spec_.max_wall_speed, spec_.gain}));
}

nlohmann::json WallServo::update(const WallBox& box, double interval) {
  nlohmann::json walls = nlohmann::json::object();
  for (std::size_t i = 0; i < spec_.walls.size(); ++i) {
    const Face f = spec_.walls[i];
    const double inward = controllers_[i]->velocity(box.walls[static_cast<int>(f)], interval);
    Vec3 velocity{0, 0, 0};
    velocity[face_axis(f)] = inward_sign(f) * inward;
    walls[face_name(f)] = velocity;
  }
  return walls;
}

nlohmann::json WallServo::halt() const {
  nlohmann::json walls = nlohmann::json::object();
  for (Face f : spec_.walls) walls[face_name(f)] = Vec3{0, 0, 0};
  return walls;
}

void WallServo::record(const WallBox& box, Observables& row) const {
  for (Face f : spec_.walls) {
    const double stress = box.stress(f);
    row[fmt::format("servo.{}.stress", face_name(f))] = stress;
    row[fmt::format("servo.{}.stress_error", face_name(f))] = (stress - spec_.target_stress) / spec_.target_stress;
  }
}

double WallServo::largest_error(const WallBox& box) const {
  double largest = 0;
  for (Face f : spec_.walls)
    largest = std::max(largest, std::abs(box.stress(f) - spec_.target_stress) / spec_.target_stress);
  return largest;
}

nlohmann::json WallServo::state() const {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : controllers_) out.push_back(c->state());
  return out;
}

void WallServo::restore(const nlohmann::json& state) {
  if (state.size() != controllers_.size())
    throw std::runtime_error(
        fmt::format("checkpoint: {} servo controllers, the stage has {}", state.size(), controllers_.size()));
  for (std::size_t i = 0; i < controllers_.size(); ++i) controllers_[i]->restore(state[i]);
}

AxialLoading::AxialLoading(const LoadingSpec& spec, const WallBox& start)
    : spec_(spec), start_length_(start.size[spec.axis]), start_volume_(start.volume()) {}

nlohmann::json AxialLoading::update(const WallBox& now) const {
  const double speed = 0.5 * spec_.strain_rate * now.size[spec_.axis];
  Vec3 up{0, 0, 0};
  up[spec_.axis] = speed;
  Vec3 down{0, 0, 0};
  down[spec_.axis] = -speed;
  return {{face_name(kFaces[2 * spec_.axis]), up}, {face_name(kFaces[2 * spec_.axis + 1]), down}};
}

nlohmann::json AxialLoading::halt() const {
  return {{face_name(kFaces[2 * spec_.axis]), Vec3{0, 0, 0}}, {face_name(kFaces[2 * spec_.axis + 1]), Vec3{0, 0, 0}}};
}

void AxialLoading::record(const WallBox& now, Observables& row) const {
  const int a = spec_.axis;
  const double s1 = now.axis_stress(a);
  const double s3 = 0.5 * (now.axis_stress((a + 1) % 3) + now.axis_stress((a + 2) % 3));
  row["triaxial.axial_strain"] = 1 - now.size[a] / start_length_;
  row["triaxial.volumetric_strain"] = 1 - now.volume() / start_volume_;
  row["triaxial.deviatoric_stress"] = s1 - s3;
  row["triaxial.mean_stress"] = (s1 + 2 * s3) / 3;
  row["triaxial.friction_angle"] = s1 + s3 > 0 ? std::asin((s1 - s3) / (s1 + s3)) * 180 / M_PI : 0.0;
}

StageWalls::StageWalls(const StageSpec& stage, const WallBox& start) : until_(stage.until) {
  if (stage.servo) servo_.emplace(*stage.servo);
  if (stage.loading) loading_.emplace(*stage.loading, start);
}

nlohmann::json StageWalls::update(const WallBox& box, double interval) {
  nlohmann::json walls = servo_ ? servo_->update(box, interval) : nlohmann::json::object();
  if (loading_) walls.update(loading_->update(box));
  return walls;
}

nlohmann::json StageWalls::halt() const {
  nlohmann::json walls = servo_ ? servo_->halt() : nlohmann::json::object();
  if (loading_) walls.update(loading_->halt());
  return walls;
}

void StageWalls::record(const WallBox& box, Observables& row) const {
  if (servo_) servo_->record(box, row);
  if (loading_) loading_->record(box, row);
}

bool StageWalls::settled(const WallBox& box, double kinetic_energy, double solid_volume) {
  if (!until_ || !servo_) return false;
  const double stress = (box.axis_stress(0) + box.axis_stress(1) + box.axis_stress(2)) / 3;
  const bool calm = servo_->largest_error(box) <= until_->stress_tolerance && stress > 0 &&
                    kinetic_energy / (stress * solid_volume) <= until_->kinetic_energy_ratio;
  ++intervals_;
  calm_intervals_ = calm ? calm_intervals_ + 1 : 0;
  return calm_intervals_ >= std::max<long>(10, intervals_ / 10);
}

nlohmann::json StageWalls::state() const {
  return {{"intervals", intervals_},
          {"calm_intervals", calm_intervals_},
          {"servo", servo_ ? servo_->state() : nlohmann::json::array()}};
}

void StageWalls::restore(const nlohmann::json& state) {
  intervals_ = state.at("intervals");
  calm_intervals_ = state.at("calm_intervals");
  if (servo_) servo_->restore(state.at("servo"));
}

nlohmann::json triaxial_summary(const Results& results) {
  const auto strain = results.column("triaxial.axial_strain"), q = results.column("triaxial.deviatoric_stress"),
             phi = results.column("triaxial.friction_angle"), volumetric = results.column("triaxial.volumetric_strain");
  if (strain.empty()) return nlohmann::json::object();
  const auto peak = static_cast<std::size_t>(std::max_element(q.begin(), q.end()) - q.begin());
  const double residual_from = 0.9 * strain.back();
  double phi_sum = 0, q_sum = 0, n = 0;
  for (std::size_t i = 0; i < strain.size(); ++i)
    if (strain[i] >= residual_from) phi_sum += phi[i], q_sum += q[i], n += 1;
  return {{"peak_deviatoric_stress", q[peak]},
          {"axial_strain_at_peak", strain[peak]},
          {"peak_friction_angle", *std::max_element(phi.begin(), phi.end())},
          {"residual_friction_angle", phi_sum / n},
          {"residual_deviatoric_stress", q_sum / n},
          {"final_axial_strain", strain.back()},
          {"largest_contraction", *std::max_element(volumetric.begin(), volumetric.end())},
          {"final_volumetric_strain", volumetric.back()}};
}

}  // namespace cfddem
