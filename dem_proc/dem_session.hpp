// One LIGGGHTS instance driven by the coupler's commands.
#pragma once

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "cfddem/case/case.hpp"
#include "cfddem/wire/observables.hpp"
#include "cfddem/wire/protocol.hpp"
#include "cfddem/wire/segment.hpp"
#include "liggghts_script.hpp"

namespace LAMMPS_NS { class LAMMPS; }

namespace cfddem::dem {

class DemSession {
 public:
  DemSession(const Case& c, Segment& segment, const std::filesystem::path& workdir);
  ~DemSession();
  DemSession(const DemSession&) = delete;
  DemSession& operator=(const DemSession&) = delete;

  protocol::Reply handle(const protocol::Request& request);

  // Called by LIGGGHTS every DEM step: the fluid force of every local particle.
  void fill_fluid_force(int nlocal, const int* tags, double** force) const;

 private:
  void command(const std::string& text);
  void set_up(const std::string& restart);
  // `dem_settings`: the stage's as the coupler planned them (a branch's its own).
  void begin_stage(int index, const std::map<std::string, double>& dem_settings);
  void apply_dem_settings(const StageDemSpec& dem);
  void write_pair_coefficients(std::map<std::string, double>& values) const;
  void set_gravity(bool on);
  void begin_growth(const StageSpec& stage);
  bool grow_over(std::int64_t steps);
  std::vector<double> group_diameters() const;
  double time() const;  // simulated [s]
  void advance(std::int64_t steps);
  void publish_state();
  Vec3 screen_force() const;
  void set_wall_motion(const nlohmann::json& walls);
  void define_motion();
  void set_screen(bool open);
  void remove_passed_particles();
  void remove_grains_in_transit();
  void remove_and_count(const std::string& delete_command);
  void write_checkpoint(const std::string& path);
  void read_checkpoint(const std::string& path);
  observables::DemState observables();
  std::optional<double> wall_position(Face f) const;

  const Case& case_;
  Segment& segment_;
  std::filesystem::path workdir_;
  LAMMPS_NS::LAMMPS* lmp_ = nullptr;
  bool fluid_forces_ = false;
  bool integrating_ = true;
  bool needs_setup_ = true;  // after a fix changed, LIGGGHTS must set up before running
  WallVelocities wall_velocities_{};
  bool screen_open_ = false;
  double removal_level_ = 0;  // [m] past it along the screen's axis, grains leave
  bool gravity_on_ = true;
  // Each group's diameter growth rate [m/s] while grains grow, empty otherwise, and its
  // diameter over the next run.
  std::vector<double> growth_rates_;
  GrowthRamps growth_ramps_;
  PairCoefficients friction_, rolling_friction_;  // between grains now
  double youngs_modulus_ = 0, density_scale_ = 1, timestep_ = 0;  // LIGGGHTS's now
  // The simulated time at a DEM step, from which it goes on at timestep_ per step.
  struct Clock {
    double time;
    std::int64_t step;
  } clock_{0, 0};
  std::vector<double> removed_count_, removed_mass_;  // per particle group, cumulative
  // dem/stages.liggghts: the commands each stage began with, under `# stage NAME`, so
  // the DEM side of a stage can be rerun in LIGGGHTS alone (scripts/bench_coupling_overhead.py).
  std::ofstream stage_log_;
  struct ScreenFilter {
    bool verbose = true;   // during set-up everything is shown
    std::string pending;   // the part of a line not yet ended
  } screen_filter_;
};

}  // namespace cfddem::dem
