// How the coupler drives the walls in a stage: the servo (one controller per servo
// wall, from the forces and positions dem_proc reports) and constant strain-rate
// loading; both give wall velocities as set_wall_motion takes them.
#pragma once

#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cfddem/case.hpp"
#include "cfddem/servo.hpp"
#include "specimen.hpp"

namespace cfddem {

class Results;

class WallServo {
 public:
  explicit WallServo(const ServoSpec& spec);
  // Velocities of the servo walls for the next `interval` seconds, as set_wall_motion takes them.
  nlohmann::json update(const WallBox& box, double interval);
  // The servo walls at rest, for the end of the stage.
  nlohmann::json halt() const;
  // Each servo wall's stress and relative stress error, for the time series.
  void record(const WallBox& box, Observables& row) const;
  // The largest relative stress error over the servo walls.
  double largest_error(const WallBox& box) const;
  // The controllers' learnt state, for a checkpoint inside a stage, and back.
  nlohmann::json state() const;
  void restore(const nlohmann::json& state);

 private:
  ServoSpec spec_;
  std::vector<std::unique_ptr<ServoController>> controllers_;  // one per spec_.walls entry
};

// Constant strain-rate loading: the two walls along the axis close symmetrically so
// that the wall box's length along it shrinks at `strain_rate` (true strain rate).
class AxialLoading {
 public:
  AxialLoading(const LoadingSpec& spec, const WallBox& start);
  nlohmann::json update(const WallBox& now) const;
  nlohmann::json halt() const;
  // Axial and volumetric strain since the stage began (engineering, compression
  // positive), deviatoric and mean stress, and the mobilised friction angle
  // sin(phi) = (s1 - s3) / (s1 + s3), with s3 the mean of the lateral stresses.
  void record(const WallBox& now, Observables& row) const;

 private:
  LoadingSpec spec_;
  double start_length_, start_volume_;
};

// Everything that drives the walls in one stage: its servo and its loading, if any.
class StageWalls {
 public:
  StageWalls(const StageSpec& stage, const WallBox& start);
  bool active() const { return servo_ || loading_; }
  nlohmann::json update(const WallBox& box, double interval);
  nlohmann::json halt() const;
  void record(const WallBox& box, Observables& row) const;
  // The stage's `until` rule, checked once per interval: servo walls within tolerance
  // and kinetic energy ratio small, without a break over the last tenth of the stage so
  // far (and at least 10 intervals), so that a passing moment does not end it.
  bool settled(const WallBox& box, double kinetic_energy, double solid_volume);
  // Where the servo and the `until` rule are, for a checkpoint inside a stage, and back.
  nlohmann::json state() const;
  void restore(const nlohmann::json& state);

 private:
  std::optional<UntilSpec> until_;
  long intervals_ = 0, calm_intervals_ = 0;
  std::optional<WallServo> servo_;
  std::optional<AxialLoading> loading_;
};

// A shear stage's result from its time series: peak deviatoric stress and the axial
// strain where it occurs, peak friction angle, residual friction angle and deviatoric
// stress (means over the last tenth of the axial strain), and volumetric strains
// (compression positive: the largest contraction, and the final value; dilation is
// final - largest).
nlohmann::json triaxial_summary(const Results& results);

}  // namespace cfddem
