// Constant strain-rate loading: the two walls along the axis close symmetrically so that
// the wall box's length along it shrinks at `strain_rate` (true strain rate); stage key
// `loading`. What the loading measures is an application's (suffusion/actions/triaxial.cpp).
#include "loading.hpp"

#include <algorithm>
#include <cmath>

#include "cfddem/case/stage_sections.hpp"
#include "servo.hpp"
#include "stage_action.hpp"

namespace cfddem {

namespace {

LoadingSpec read_loading(CaseReader& r, const Case&, const StageSpec& stage) {
  LoadingSpec l{};
  const auto axis = r.choice("axis", "z", {"x", "y", "z"});
  l.axis = axis[0] - 'x';
  l.strain_rate = r.required<double>("strain_rate", "a strain rate [1/s], compression positive");
  if (const ServoSpec* servo = servo_of(stage))
    for (Face f : servo->walls)
      if (face_axis(f) == l.axis)
        r.fail("axis", "an axis whose walls are not servo walls", fmt::format("{} (servo wall {})", axis, face_name(f)));
  return l;
}

// The grains' mean diameter weighted by their mass: the skeleton's grain.
double mass_mean_diameter(const DemSpec& dem) {
  double mass = 0, weighted = 0;
  for (const auto& g : dem.particles) {
    const double m = g.density * std::pow(g.diameter, 3) * static_cast<double>(g.count + g.positions.size());
    mass += m, weighted += m * g.diameter;
  }
  return mass > 0 ? weighted / mass : dem.largest_diameter();
}

// A loading's friction angle is converged at 0.2 of the Rayleigh step: at 0.3 and 0.4
// its plateau is 2 deg above 0.2's; consolidation and seepage are converged to 0.6.
constexpr double kRayleighLoading = 0.25;

// A loading's step, as an accuracy bound.
Finding loading_step_finding(const StageSpec& s, const DemSpec& dem) {
  const double ratio = s.dem.timestep / smallest_rayleigh_step(dem, s.dem.youngs_modulus, s.dem.density_scale);
  return {fmt::format("stage {}: DEM step / Rayleigh step in a loading", s.name), ratio, kRayleighLoading,
          ratio <= kRayleighLoading,
          fmt::format("dt_DEM = {:.3g} s{}", s.dem.timestep,
                      advice(ratio <= kRayleighLoading,
                             "the friction angle is converged at 0.2; at 0.3 and 0.4 the 5 x 5 x 7.5 specimen's "
                             "was 2 deg higher (docs/convergence.md): lower the stage's dem.rayleigh_fraction to 0.2")),
          false};
}

// Shear is quasi-static while the inertial number I = strain rate x d / sqrt(p / rho)
// stays below 1e-3; judged at the largest grain and the lowest stress the servo holds
// (the smallest branch value), with the stage's scaled density (a scaled mass raises I as
// its square root).
Finding inertial_finding(const Case& c, const StageSpec& s, const ServoSpec& servo) {
  const auto& loading = *s.section<LoadingSpec>("loading");
  double density = 0;
  for (const auto& g : c.dem.particles) density = std::max(density, g.density);
  density *= s.dem.density_scale;
  const double stress =
      s.per_branch ? *std::min_element(c.branch_values.begin(), c.branch_values.end()) : servo.target_stress;
  const auto inertial_number = [&](double d) { return std::abs(loading.strain_rate) * d / std::sqrt(stress / density); };
  const double inertial = inertial_number(c.dem.largest_diameter()), mean_diameter = mass_mean_diameter(c.dem);
  return {fmt::format("stage {}: inertial number", s.name), inertial, 1e-3, inertial < 1e-3,
           fmt::format("strain rate {:g} /s, largest grain {:g} m, held at {:g} Pa{}; {:.3g} at the mean grain "
                       "({:.3g} m by mass){}",
                       loading.strain_rate, c.dem.largest_diameter(), stress,
                       s.dem.density_scale == 1 ? "" : fmt::format(", density x {:g}", s.dem.density_scale),
                       inertial_number(mean_diameter), mean_diameter,
                       advice(inertial < kNearLimit * 1e-3, "quasi-static below 1e-3: lower loading.strain_rate"))};
}

std::vector<Finding> loading_findings(const Case& c, const StageSpec& s) {
  std::vector<Finding> out{loading_step_finding(s, c.dem)};
  if (const ServoSpec* servo = servo_of(s)) out.push_back(inertial_finding(c, s, *servo));
  return out;
}

class AxialLoading final : public StageAction {
 public:
  explicit AxialLoading(const LoadingSpec& spec) : spec_(spec) {}

  bool moves_walls() const override { return true; }

  void move_walls(const WallBox& now, double, nlohmann::json& walls) override {
    const double speed = 0.5 * spec_.strain_rate * now.size[spec_.axis];
    set(walls, speed);
  }

  void halt_walls(nlohmann::json& walls) const override { set(walls, 0); }

 private:
  void set(nlohmann::json& walls, double speed) const {
    Vec3 up{0, 0, 0}, down{0, 0, 0};
    up[spec_.axis] = speed;
    down[spec_.axis] = -speed;
    walls[face_name(kFaces[2 * spec_.axis])] = up;
    walls[face_name(kFaces[2 * spec_.axis + 1])] = down;
  }

  LoadingSpec spec_;
};

const SectionActionRegistration<LoadingSpec> registration{
    "loading", {read_loading, loading_findings, nullptr, nullptr, nullptr, {"servo"}},
    [](const LoadingSpec& spec, const ActionContext&) { return std::make_unique<AxialLoading>(spec); }};

}  // namespace

}  // namespace cfddem
