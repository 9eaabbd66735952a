// The OpenFOAM fluid solver: the same locally averaged equations as the native solver
// (model A, interstitial velocity U, pressure P above hydrostatic),
//   d(n)/dt + div(n U) = 0
//   d(n U)/dt + div(phi U) - div(n nu grad U) = -n grad(P)/rho - beta (U - U_p)/rho
// solved on an OpenFOAM mesh from blockMesh with a PISO loop of OpenFOAM's finite-volume
// operators: porosity in the time derivative, the convecting flux and continuity, and
// the particles' drag implicit in the momentum matrix. The particle side (porosity,
// drag law, forces) is the shared ParticleCoupling, so the two solvers differ only in
// the fluid. On several ranks (processes.fluid.ranks) the mesh is decomposed: every rank
// solves its part, takes the particle side whole and keeps its cells' share of it.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "grid_solver.hpp"
#include "plain_working_directory.hpp"

namespace cfddem::cfd {

class OpenFoamSolver final : public GridSolver {
 public:
  // Writes and meshes the OpenFOAM case in `workdir`/openfoam.
  OpenFoamSolver(const Case& c, Segment& segment, const std::string& workdir);
  ~OpenFoamSolver() override;
  void begin_stage(const StageSpec& stage, const std::optional<Box>& dem_walls) override;
  void observe(observables::FluidState& state, observables::FluidProfiles& profiles) const override;
  void save(const std::string& path) const override;
  void load(const std::string& path) override;

 private:
  struct FoamState;  // OpenFOAM's objects, kept out of this header

  std::vector<double> porosity_now() const override;
  void take_drag_sources() override;
  void substep(double dt, const std::vector<double>& porosity_before,
               const std::vector<double>& porosity_after) override;
  void check_finite() const override;
  void publish() override;
  void guarded(const std::function<void()>& part) const override;

  bool local(int cell) const;  // a grid cell of this rank's part of the mesh
  void complete(std::vector<double>& values) const;
  // A part without MPI that may fail on one rank alone: then it fails on all.
  void on_every_rank(const std::function<void()>& local_part) const;
  void apply_boundaries();
  void set_porosity(const std::vector<double>& eps);
  void update_inlets();
  void piso_step();
  CellFields cell_fields() const;
  std::vector<double> cell_pressure() const;
  void write_fields() const;

  PlainWorkingDirectory working_directory_;  // first: OpenFOAM's tools and the case are made in it
  std::unique_ptr<FoamState> foam_;
  std::vector<int> foam_cell_;  // OpenFOAM's cell label of each grid cell (-1: another rank's)
};

}  // namespace cfddem::cfd
