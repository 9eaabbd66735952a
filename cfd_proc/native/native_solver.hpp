// The native fluid solver: locally averaged incompressible Navier-Stokes with porosity
// on a structured box grid (staggered, finite volume), model-A force split:
//   d(n)/dt + div(n U) = 0
//   n rho (dU/dt + U.grad U) = -n grad P - beta (U - U_p) + n mu lap U
// U is the interstitial velocity, P the pressure above hydrostatic (gravity then acts on
// the fluid only through P), beta = sum of particle drag coefficients per unit volume.
// Each step: explicit convection and viscosity, implicit drag, and a pressure equation
// that carries the drag in its coefficients, so stiff beds stay stable.
#pragma once

#include <array>
#include <vector>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "grid_solver.hpp"

namespace cfddem::cfd {

class NativeSolver final : public GridSolver {
 public:
  NativeSolver(const Case& c, Segment& segment);
  void begin_stage(const StageSpec& stage, const std::optional<Box>& dem_walls) override;
  void observe(observables::FluidState& state, observables::FluidProfiles& profiles) const override;
  void save(const std::string& path) const override;
  void load(const std::string& path) override;

 private:
  std::vector<double> porosity_now() const override { return porosity_; }
  void substep(double dt, const std::vector<double>& eps_old, const std::vector<double>& eps_new) override;
  void end_interval(const std::vector<double>& porosity, double duration) override;
  void check_finite() const override;
  void publish() override;

  using Index3 = std::array<int, 3>;

  int cell(const Index3& c) const { return grid_.index(c[0], c[1], c[2]); }
  Index3 cell_index(int c) const { return {c % n_[0], (c / n_[0]) % n_[1], c / (n_[0] * n_[1])}; }
  int face(int d, const Index3& c) const;
  // Calls visit(face index triple, face number) for every face normal to axis d.
  template <class Visit>
  void for_each_face(int d, Visit&& visit) const {
    Index3 s = n_;
    s[d] += 1;
    Index3 f;
    for (f[2] = 0; f[2] < s[2]; ++f[2])
      for (f[1] = 0; f[1] < s[1]; ++f[1])
        for (f[0] = 0; f[0] < s[0]; ++f[0]) visit(f, face(d, f));
  }
  const Boundary& boundary(int axis, bool max_side) const { return bc_[2 * axis + (max_side ? 1 : 0)]; }

  void predict(double dt, const std::vector<double>& eps);
  void solve_pressure(double dt, const std::vector<double>& eps_old, const std::vector<double>& eps_new);
  void correct();
  double neighbour_velocity(int d, Index3 f, int e, int offset) const;
  double velocity_at_face(int d, const Index3& f, int e) const;
  Vec3 cell_velocity(int c) const;
  Vec3 cell_pressure_gradient(const Index3& c) const;
  CellFields cell_fields() const;

  Index3 n_;
  Vec3 h_;
  int cells_;

  std::array<std::vector<double>, 3> velocity_;   // interstitial, at faces
  std::array<std::vector<double>, 3> diag_;       // a_f of the last predictor
  std::array<std::vector<double>, 3> source_;     // H_f of the last predictor
  std::vector<double> pressure_;                  // above hydrostatic, at cells
  std::vector<double> porosity_;                  // at cells
  double time_ = 0;

  // The pressure equation: a sparse Cholesky factorisation on small grids, conjugate
  // gradients with an incomplete Cholesky preconditioner on large ones, where the
  // factorisation's fill grows fastest (scripts/bench_solvers.py: on 1,000 cells the
  // factorisation takes 1.7 ms a step and CG 3.2 ms; on 14,580 cells 263 ms and 63 ms).
  static constexpr int kDirectSolveCells = 4000;
  static constexpr double kPressureTolerance = 1e-10;  // CG's relative residual
  Eigen::VectorXd solve_directly(const Eigen::VectorXd& rhs);
  Eigen::VectorXd solve_iteratively(const Eigen::VectorXd& rhs);
  Eigen::SparseMatrix<double> matrix_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> factor_;
  bool pattern_analysed_ = false;
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                           Eigen::IncompleteCholesky<double>>
      iterative_;
};

}  // namespace cfddem::cfd
