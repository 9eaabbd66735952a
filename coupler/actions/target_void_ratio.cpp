// Compaction to a void ratio: the stage's walls, all on one axis, close at `wall_speed`
// until the wall box's void ratio (box volume / solid volume - 1, the rows'
// specimen.void_ratio) is `void_ratio`, then stand; the stage ends once the grains are at
// rest under the load that leaves on the walls (stage key `target_void_ratio`). A
// preparation to a stress packs stiffer contacts looser; this one gives every stiffness
// the same void ratio, as a study of the stiffness needs. The walls follow the same path
// in time whatever the DEM step.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "cfddem/case/stage_sections.hpp"
#include "results.hpp"
#include "servo.hpp"
#include "stage_action.hpp"

namespace cfddem {

namespace {

struct TargetVoidRatioSpec {
  double void_ratio;            // [-]
  std::vector<Face> walls;      // on one axis
  double wall_speed;            // [m/s], each wall
  double kinetic_energy_ratio;  // [-], at rest below it
};

std::vector<Face> read_walls(CaseReader& r, const StageSpec& stage) {
  const std::vector<Face> walls = r.faces("walls", {"z_max"});
  const ServoSpec* servo = servo_of(stage);
  for (Face face : walls) {
    if (face_axis(face) != face_axis(walls.front()))
      r.fail("walls", "walls on one axis (the box closes along it)",
             fmt::format("{} after {}", face_name(face), face_name(walls.front())));
    if (servo && holds_wall(*servo, face)) r.fail("walls", "walls the stage's servo does not move", face_name(face));
  }
  return walls;
}

TargetVoidRatioSpec read_target(CaseReader& r, const Case& c, const StageSpec& stage) {
  TargetVoidRatioSpec t{};
  t.void_ratio = r.positive("void_ratio", "a positive void ratio [-], of the whole wall box");
  // The walls start on the domain's faces: a box that holds the grains at the target
  // already needs no compaction.
  const double domain_ratio = c.dem.domain.volume() / c.dem.solid_volume() - 1;
  if (!(t.void_ratio < domain_ratio))
    r.fail("void_ratio", fmt::format("a void ratio below the domain's {:.3f} (its grains fill it at that already)", domain_ratio),
           fmt::format("{}", t.void_ratio));
  t.walls = read_walls(r, stage);
  t.wall_speed = r.positive("wall_speed", 0.05, "a positive speed [m/s]");
  t.kinetic_energy_ratio = r.positive("kinetic_energy_ratio", 1e-5, "a positive ratio");
  r.done();
  return t;
}

class TargetVoidRatio final : public StageAction {
 public:
  TargetVoidRatio(const TargetVoidRatioSpec& spec, const std::string& stage)
      : spec_(spec), stage_(stage), axis_(face_axis(spec.walls.front())) {}

  bool moves_walls() const override { return true; }
  double wall_speed() const override { return spec_.wall_speed; }

  // Each wall closes its share of the length still to go, at most at wall_speed.
  void move_walls(const WallBox& box, double interval, nlohmann::json& walls) override {
    const double target_length = target_volume_ / box.cross_section(axis_);
    const double share = std::max(0.0, box.size[axis_] - target_length) / static_cast<double>(spec_.walls.size());
    for (Face f : spec_.walls) {
      Vec3 velocity{0, 0, 0};
      velocity[axis_] = inward_sign(f) * std::min(spec_.wall_speed, share / interval);
      walls[face_name(f)] = velocity;
    }
  }

  void halt_walls(nlohmann::json& walls) const override {
    for (Face f : spec_.walls) walls[face_name(f)] = Vec3{0, 0, 0};
  }

  // Called before every move: the target volume follows the grains' solid volume.
  bool ends_stage(const RowInputs& now, std::string& why) override {
    target_volume_ = now.dem.solid_volume * (1 + spec_.void_ratio);
    const double void_ratio = now.box.volume() / now.dem.solid_volume - 1;
    if (first_ && void_ratio < spec_.void_ratio - kReached)
      throw std::runtime_error(fmt::format(
          "stage {}: the specimen's void ratio is {:.4f} as the stage begins, below its target_void_ratio {:g}; "
          "the walls only close (a looser target, or a looser packing before this stage)",
          stage_, void_ratio, spec_.void_ratio));
    first_ = false;
    const bool reached = std::abs(void_ratio - spec_.void_ratio) <= kReached;
    why = fmt::format("void ratio {:.4f} reached, kinetic energy ratio below {:.2g}", void_ratio,
                      spec_.kinetic_energy_ratio);
    return spell_.update(reached && kinetic_energy_ratio(now) <= spec_.kinetic_energy_ratio);
  }

  // The stress its walls carry: at the target, what the packing holds there.
  void record(const RowInputs& in, Observables& row) override {
    double stress = 0;
    for (Face f : spec_.walls) stress += in.box.stress(f) / static_cast<double>(spec_.walls.size());
    row["target_void_ratio.wall_stress"] = stress;
  }

  void summarise(const Results& results, nlohmann::ordered_json& summary) const override {
    summary["target_void_ratio"] = {{"void_ratio", spec_.void_ratio},
                                    {"reached", results.column("specimen.void_ratio").back()},
                                    {"wall_stress", results.column("target_void_ratio.wall_stress").back()}};
  }

  nlohmann::json state() const override { return spell_.state(); }

  void restore(const nlohmann::json& state) override {
    spell_.restore(state);
    first_ = false;
  }

 private:
  // Of the void ratio: 3 micrometres of wall travel on the quick specimen (the last interval
  // closes the rest exactly).
  static constexpr double kReached = 1e-4;

  TargetVoidRatioSpec spec_;
  std::string stage_;
  int axis_;
  double target_volume_ = 0;  // [m3]
  bool first_ = true;
  SettledSpell spell_;
};

const SectionActionRegistration<TargetVoidRatioSpec> registration{
    "target_void_ratio", {read_target, nullptr, nullptr, nullptr, nullptr, {"servo"}}, [](const TargetVoidRatioSpec& spec, const ActionContext& c) {
      return std::make_unique<TargetVoidRatio>(spec, c.stage.name);
    }};

}  // namespace

}  // namespace cfddem
