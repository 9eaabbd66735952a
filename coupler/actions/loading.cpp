// Constant strain-rate loading: the two walls along the axis close symmetrically so that
// the wall box's length along it shrinks at `strain_rate` (true strain rate), with the
// triaxial test's measures in the rows and its result in the stage's summary (stage key
// `loading`).
#include <algorithm>
#include <cmath>

#include "cfddem/case/stage_sections.hpp"
#include "results.hpp"
#include "stage_action.hpp"

namespace cfddem {

namespace {

// The two walls normal to `axis` close at a constant strain rate of the wall box's length
// along it (true strain rate, compression positive).
struct LoadingSpec {
  int axis;            // 0, 1, 2 for x, y, z
  double strain_rate;  // [1/s]
};

LoadingSpec read_loading(CaseReader& r, const Case&, const StageSpec& stage) {
  LoadingSpec l{};
  const auto axis = r.choice("axis", "z", {"x", "y", "z"});
  l.axis = axis[0] - 'x';
  l.strain_rate = r.required<double>("strain_rate", "a strain rate [1/s], compression positive");
  if (stage.servo)
    for (Face f : stage.servo->walls)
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

// Shear is quasi-static while the inertial number I = strain rate x d / sqrt(p / rho)
// stays below 1e-3; judged at the largest grain and the lowest confining stress, with the
// stage's scaled density (a scaled mass raises I as its square root).
std::vector<Finding> loading_findings(const Case& c, const StageSpec& s) {
  if (!s.servo) return {};
  const auto& loading = *s.section<LoadingSpec>("loading");
  double density = 0;
  for (const auto& g : c.dem.particles) density = std::max(density, g.density);
  density *= s.dem.density_scale;
  const double stress = s.per_confining_pressure
                            ? *std::min_element(c.confining_pressures.begin(), c.confining_pressures.end())
                            : s.servo->target_stress;
  const auto inertial_number = [&](double d) { return std::abs(loading.strain_rate) * d / std::sqrt(stress / density); };
  const double inertial = inertial_number(c.dem.largest_diameter()), mean_diameter = mass_mean_diameter(c.dem);
  return {{fmt::format("stage {}: inertial number", s.name), inertial, 1e-3, inertial < 1e-3,
           fmt::format("strain rate {:g} /s, largest grain {:g} m, confining {:g} Pa{}; {:.3g} at the mean grain "
                       "({:.3g} m by mass){}",
                       loading.strain_rate, c.dem.largest_diameter(), stress,
                       s.dem.density_scale == 1 ? "" : fmt::format(", density x {:g}", s.dem.density_scale),
                       inertial_number(mean_diameter), mean_diameter,
                       advice(inertial < kNearLimit * 1e-3, "quasi-static below 1e-3: lower loading.strain_rate"))}};
}

class AxialLoading final : public StageAction {
 public:
  AxialLoading(const LoadingSpec& spec, const WallBox& start)
      : spec_(spec), start_length_(start.size[spec.axis]), start_volume_(start.volume()) {}

  bool moves_walls() const override { return true; }

  void move_walls(const WallBox& now, double, nlohmann::json& walls) override {
    const double speed = 0.5 * spec_.strain_rate * now.size[spec_.axis];
    set(walls, speed);
  }

  void halt_walls(nlohmann::json& walls) const override { set(walls, 0); }

  // Axial and volumetric strain since the stage began (engineering, compression
  // positive), deviatoric and mean stress, and the mobilised friction angle
  // sin(phi) = (s1 - s3) / (s1 + s3), with s3 the mean of the lateral stresses.
  void record(const RowInputs& in, Observables& row) override {
    const int a = spec_.axis;
    const WallBox& now = in.box;
    const double s1 = now.axis_stress(a);
    const double s3 = 0.5 * (now.axis_stress((a + 1) % 3) + now.axis_stress((a + 2) % 3));
    row[kAxialStrain] = 1 - now.size[a] / start_length_;
    row[kVolumetricStrain] = 1 - now.volume() / start_volume_;
    row[kDeviatoricStress] = s1 - s3;
    row["triaxial.mean_stress"] = (s1 + 2 * s3) / 3;
    row[kFrictionAngle] = s1 + s3 > 0 ? std::asin((s1 - s3) / (s1 + s3)) * 180 / M_PI : 0.0;
  }

  void summarise(const Results& results, nlohmann::ordered_json& summary) const override {
    summary["triaxial"] = triaxial_test(results);
  }

 private:
  static constexpr const char* kAxialStrain = "triaxial.axial_strain";
  static constexpr const char* kVolumetricStrain = "triaxial.volumetric_strain";
  static constexpr const char* kDeviatoricStress = "triaxial.deviatoric_stress";
  static constexpr const char* kFrictionAngle = "triaxial.friction_angle";

  // Peak deviatoric stress and the axial strain where it occurs, peak friction angle,
  // residual friction angle and deviatoric stress (means over the last tenth of the axial
  // strain), and volumetric strains (compression positive: the largest contraction, and
  // the final value; dilation is final - largest).
  static nlohmann::json triaxial_test(const Results& results) {
    const auto strain = results.column(kAxialStrain), q = results.column(kDeviatoricStress),
               phi = results.column(kFrictionAngle), volumetric = results.column(kVolumetricStrain);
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

  void set(nlohmann::json& walls, double speed) const {
    Vec3 up{0, 0, 0}, down{0, 0, 0};
    up[spec_.axis] = speed;
    down[spec_.axis] = -speed;
    walls[face_name(kFaces[2 * spec_.axis])] = up;
    walls[face_name(kFaces[2 * spec_.axis + 1])] = down;
  }

  LoadingSpec spec_;
  double start_length_, start_volume_;
};

const SectionActionRegistration<LoadingSpec> registration{
    "loading", {read_loading, loading_findings},
    [](const LoadingSpec& spec, const ActionContext& c) { return std::make_unique<AxialLoading>(spec, c.start); }};

}  // namespace

}  // namespace cfddem
