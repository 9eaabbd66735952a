#include "wall_servo.hpp"

#include <cmath>

#include <fmt/format.h>

namespace cfddem {

namespace {

double value(const std::map<std::string, double>& v, const std::string& key) {
  const auto it = v.find(key);
  if (it == v.end()) throw std::runtime_error(fmt::format("dem_proc did not report {}", key));
  return it->second;
}

double position(Face f, const std::map<std::string, double>& v) {
  return value(v, fmt::format("wall_position.{}", face_name(f)));
}

// +1 when the wall's inward normal points along +axis (the min faces).
double inward_sign(Face f) { return face_is_max(f) ? -1.0 : 1.0; }

// Area between the four walls around face f.
double loaded_area(Face f, const std::map<std::string, double>& v) {
  double area = 1;
  for (int a = 0; a < 3; ++a) {
    if (a == face_axis(f)) continue;
    area *= position(kFaces[2 * a + 1], v) - position(kFaces[2 * a], v);
  }
  return area;
}

WallReading reading(Face f, const std::map<std::string, double>& v) {
  const double force = value(v, fmt::format("wall_force.{}.{}", face_name(f), "xyz"[face_axis(f)]));
  // The grains push the wall outwards: the compressive force is minus its inward component.
  return {-inward_sign(f) * force, inward_sign(f) * position(f, v), loaded_area(f, v)};
}

}  // namespace

double wall_stress(Face f, const std::map<std::string, double>& dem_values) {
  const WallReading r = reading(f, dem_values);
  return r.force / r.area;
}

WallServo::WallServo(const ServoSpec& spec) : spec_(spec) {
  for (std::size_t i = 0; i < spec_.walls.size(); ++i)
    controllers_.push_back(make_servo(spec_.controller, {spec_.target_stress, spec_.max_wall_speed, spec_.gain}));
}

nlohmann::json WallServo::update(const std::map<std::string, double>& dem_values, double interval) {
  nlohmann::json walls = nlohmann::json::object();
  for (std::size_t i = 0; i < spec_.walls.size(); ++i) {
    const Face f = spec_.walls[i];
    const double inward = controllers_[i]->velocity(reading(f, dem_values), interval);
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

void WallServo::record(const std::map<std::string, double>& dem_values, std::map<std::string, double>& row) const {
  for (Face f : spec_.walls) {
    const double stress = wall_stress(f, dem_values);
    row[fmt::format("servo.{}.stress", face_name(f))] = stress;
    row[fmt::format("servo.{}.stress_error", face_name(f))] = (stress - spec_.target_stress) / spec_.target_stress;
  }
}

}  // namespace cfddem
