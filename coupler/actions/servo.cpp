// Servo walls: each of the stage's servo walls is moved by its own controller so that
// the grains' stress on it approaches the target (stage key `servo`).
#include "cfddem/models/servo.hpp"

#include <fmt/format.h>

#include "stage_action.hpp"

namespace cfddem {

namespace {

class ServoWalls final : public StageAction {
 public:
  ServoWalls(const ServoSpec& spec, double target) : spec_(spec), target_(target) {
    for (std::size_t i = 0; i < spec_.walls.size(); ++i)
      controllers_.push_back(
          make_servo(spec_.controller, {target_, spec_.max_wall_speed, spec_.gain}, spec_.controller_parameters));
  }

  bool moves_walls() const override { return true; }
  double wall_speed() const override { return spec_.max_wall_speed; }

  void move_walls(const WallBox& box, double interval, nlohmann::json& walls) override {
    for (std::size_t i = 0; i < spec_.walls.size(); ++i) {
      const Face f = spec_.walls[i];
      Vec3 velocity{0, 0, 0};
      velocity[face_axis(f)] = inward_sign(f) * controllers_[i]->velocity(box.walls[static_cast<int>(f)], interval);
      walls[face_name(f)] = velocity;
    }
  }

  void halt_walls(nlohmann::json& walls) const override {
    for (Face f : spec_.walls) walls[face_name(f)] = Vec3{0, 0, 0};
  }

  // Each servo wall's stress and relative stress error.
  void record(const RowInputs& in, Observables& row) override {
    for (Face f : spec_.walls) {
      const double stress = in.box.stress(f);
      row[fmt::format("servo.{}.stress", face_name(f))] = stress;
      row[fmt::format("servo.{}.stress_error", face_name(f))] = (stress - target_) / target_;
    }
  }

  // The controllers' learnt state.
  nlohmann::json state() const override {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& c : controllers_) out.push_back(c->state());
    return out;
  }

  void restore(const nlohmann::json& state) override {
    if (state.size() != controllers_.size())
      throw std::runtime_error(
          fmt::format("checkpoint: {} servo controllers, the stage has {}", state.size(), controllers_.size()));
    for (std::size_t i = 0; i < controllers_.size(); ++i) controllers_[i]->restore(state[i]);
  }

 private:
  ServoSpec spec_;
  double target_;  // [Pa]: its own, or the branch's value
  std::vector<std::unique_ptr<ServoController>> controllers_;  // one per spec_.walls entry
};

const StageActionRegistration registration{
    "servo",
    [](const ActionContext& c) {
      return c.stage.servo ? std::make_unique<ServoWalls>(*c.stage.servo, servo_target(c.stage)) : nullptr;
    }};

}  // namespace

}  // namespace cfddem
