// Servo walls: each of the stage's servo walls is moved by its own controller so that
// the grains' stress on it approaches the target (stage key `servo`). A target of
// `confining` is the branch's value: the stage runs once per value of the case's planned
// list (`confining_pressures`).
#include "servo.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "cfddem/case/stage_sections.hpp"
#include "cfddem/models/servo.hpp"
#include "stage_action.hpp"

namespace cfddem {

namespace {

// A stress, or `confining` where the case plans branches (or the stage is checked for
// its keys only): NaN, the branch's value.
double read_target(CaseReader& r, const Case& c, const StageSpec& stage) {
  const bool branching = !c.branch_values.empty() || stage.skipped;
  const char* expected = branching ? "a positive stress [Pa] or 'confining'"
                                   : "a positive stress [Pa] (or 'confining', with top-level confining_pressures)";
  const bool per_branch =
      r.has("target_stress") && r.raw("target_stress").IsScalar() && r.raw("target_stress").Scalar() == "confining";
  if (per_branch && !branching) r.fail("target_stress", expected, "'confining' without confining_pressures");
  return per_branch ? NAN : r.positive("target_stress", expected);
}

ServoSpec read_servo(CaseReader& r, const Case& c, const StageSpec& stage) {
  ServoSpec s{};
  // A controller is made once to judge its parameters, with placeholder settings (the
  // stage's own are read below).
  const auto controller = read_named_model(r, "controller", "name", "adaptive", servo_names(), [](const NamedModel& m) {
    std::map<std::string, double> used;
    make_servo(m.name, {1, 1, 0.5}, m.parameters, &used);
    return used;
  });
  s.controller = controller.name;
  s.controller_parameters = controller.parameters;
  s.walls = r.faces("walls", face_names());
  s.target_stress = read_target(r, c, stage);
  s.max_wall_speed = r.positive("max_wall_speed", "a positive speed [m/s]");
  s.gain = r.optional<double>("gain", 0.5, "a number in (0, 1]");
  if (!(s.gain > 0 && s.gain <= 1)) r.fail("gain", "a number in (0, 1]", fmt::format("{}", s.gain));
  if (stage.screen && c.dem.screen && holds_wall(s, c.dem.screen->face))
    r.fail_beside("screen", "a screen face that is not a servo wall", face_name(c.dem.screen->face));
  return s;
}

// The stiffness number kappa = (E / p)^(2/3) of a stage holding a stress p: the contacts'
// overlap relative to the grain is about kappa^-1. Below 1,000 the grains' compliance,
// not their arrangement, shapes the stress-strain curve. Taken at the highest stress, in
// the stages whose stress-strain response is a result: those run once per branch and
// those that load the specimen (not a preparation that only packs it).
std::vector<Finding> stiffness_findings(const Case& c, const StageSpec& s) {
  if (!(s.per_branch || s.has("loading"))) return {};
  constexpr double kLimit = 1000;
  const double stress = s.per_branch ? *std::max_element(c.branch_values.begin(), c.branch_values.end())
                                     : servo_of(s)->target_stress;
  // A stiffness number given as the limit makes it to rounding.
  const double kappa =
      s.dem.stiffness_number > 0 ? s.dem.stiffness_number : std::pow(s.dem.youngs_modulus / stress, 2.0 / 3.0);
  const char* raise = s.dem.stiffness_number > 0
                          ? "rigid grains need 1,000 or more: raise the stage's dem.stiffness_number where "
                            "strength is the result"
                          : "rigid grains need 1,000 or more: raise the stage's dem.youngs_modulus (and lower "
                            "its time step with it) where strength is the result";
  return {{fmt::format("stage {}: stiffness number (E/p)^(2/3)", s.name), kappa, kLimit, kappa >= kLimit,
           fmt::format("E = {:.3g} Pa at {:.3g} Pa{}", s.dem.youngs_modulus, stress,
                       advice(kappa >= kLimit / kNearLimit, raise)),
           false}};
}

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

const SectionActionRegistration<ServoSpec> registration{
    "servo",
    {read_servo, stiffness_findings, nullptr, nullptr,
     [](const std::any& value) { return std::isnan(std::any_cast<const ServoSpec&>(value).target_stress); }},
    [](const ServoSpec& spec, const ActionContext& c) { return std::make_unique<ServoWalls>(spec, servo_target(c.stage)); }};

}  // namespace

}  // namespace cfddem
