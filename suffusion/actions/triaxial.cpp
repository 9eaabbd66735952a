// The triaxial test's measures in a stage that loads the specimen (stage key `loading`)
// within servo-held walls: axial and volumetric strain, deviatoric and mean stress and the
// mobilised friction angle in the rows, and the test's result (peak and residual) in the
// stage's summary.
#include <algorithm>
#include <cmath>

#include "actions/loading.hpp"
#include "results.hpp"
#include "stage_action.hpp"

namespace cfddem {

namespace {

class TriaxialTest final : public StageAction {
 public:
  TriaxialTest(const LoadingSpec& spec, const WallBox& start)
      : axis_(spec.axis), start_length_(start.size[spec.axis]), start_volume_(start.volume()) {}

  // Axial and volumetric strain since the stage began (engineering, compression
  // positive), deviatoric and mean stress, and the mobilised friction angle
  // sin(phi) = (s1 - s3) / (s1 + s3), with s3 the mean of the lateral stresses.
  void record(const RowInputs& in, Observables& row) override {
    const WallBox& now = in.box;
    const double s1 = now.axis_stress(axis_);
    const double s3 = 0.5 * (now.axis_stress((axis_ + 1) % 3) + now.axis_stress((axis_ + 2) % 3));
    row[kAxialStrain] = 1 - now.size[axis_] / start_length_;
    row[kVolumetricStrain] = 1 - now.volume() / start_volume_;
    row[kDeviatoricStress] = s1 - s3;
    row["triaxial.mean_stress"] = (s1 + 2 * s3) / 3;
    row[kFrictionAngle] = s1 + s3 > 0 ? std::asin((s1 - s3) / (s1 + s3)) * 180 / M_PI : 0.0;
  }

  void summarise(const Results& results, nlohmann::ordered_json& summary) const override {
    summary["triaxial"] = test_result(results);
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
  static nlohmann::json test_result(const Results& results) {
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

  int axis_;
  double start_length_, start_volume_;
};

const StageActionRegistration registration{"triaxial", [](const ActionContext& c) -> std::unique_ptr<StageAction> {
  const auto* loading = c.stage.section<LoadingSpec>("loading");
  if (!loading) return nullptr;
  return std::make_unique<TriaxialTest>(*loading, c.start);
}};

}  // namespace

}  // namespace cfddem
