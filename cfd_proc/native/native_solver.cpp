#include "native_solver.hpp"

#include "field_report.hpp"
#include "state_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cfddem::cfd {

NativeSolver::NativeSolver(const Case& c, Segment& segment)
    : GridSolver(c, segment), n_(c.fluid->cells), h_(grid_.spacing) {
  cells_ = grid_.count();
  for (int d = 0; d < 3; ++d) {
    Index3 s = n_;
    s[d] += 1;
    const std::size_t faces = static_cast<std::size_t>(s[0]) * s[1] * s[2];
    velocity_[d].assign(faces, 0.0);
    diag_[d].assign(faces, 1.0);
    source_[d].assign(faces, 0.0);
  }
  pressure_.assign(cells_, 0.0);
  porosity_.assign(cells_, 1.0);
  iterative_.setTolerance(kPressureTolerance);
  fluid_ = cell_fields();
}

int NativeSolver::face(int d, const Index3& c) const {
  Index3 s = n_;
  s[d] += 1;
  return c[0] + s[0] * (c[1] + s[1] * c[2]);
}

// The particles may have moved while the fluid rested: take their porosity as it is
// now (no spurious dn/dt) and give them their forces before the first interval.
void NativeSolver::begin_stage(const StageSpec& stage, const std::optional<Box>& dem_walls) {
  take_stage(stage, dem_walls);
  particles_.map_particles();
  porosity_ = particles_.porosity();
  publish();
}

Vec3 NativeSolver::cell_velocity(int c) const {
  const Index3 ijk = cell_index(c);
  Vec3 u;
  for (int d = 0; d < 3; ++d) {
    Index3 hi = ijk;
    hi[d] += 1;
    u[d] = 0.5 * (velocity_[d][face(d, ijk)] + velocity_[d][face(d, hi)]);
  }
  return u;
}

// Central difference inside; one-sided at the domain's faces.
Vec3 NativeSolver::cell_pressure_gradient(const Index3& c) const {
  Vec3 g;
  for (int d = 0; d < 3; ++d) {
    Index3 lo = c, hi = c;
    lo[d] = std::max(c[d] - 1, 0);
    hi[d] = std::min(c[d] + 1, n_[d] - 1);
    const double span = (hi[d] - lo[d]) * h_[d];
    g[d] = span > 0 ? (pressure_[cell(hi)] - pressure_[cell(lo)]) / span : 0.0;
  }
  return g;
}

CellFields NativeSolver::cell_fields() const {
  CellFields f{std::vector<Vec3>(cells_), std::vector<Vec3>(cells_), porosity_};
  for (int c = 0; c < cells_; ++c) {
    f.velocity[c] = cell_velocity(c);
    f.pressure_gradient[c] = cell_pressure_gradient(cell_index(c));
  }
  return f;
}

void NativeSolver::end_interval(const std::vector<double>& porosity, double duration) {
  porosity_ = porosity;
  time_ += duration;
}

void NativeSolver::publish() {
  fluid_ = cell_fields();
  particles_.publish(fluid_, pressure_, time_);
}

void NativeSolver::save(const std::string& path) const {
  write_state(path, {{"velocity.x", velocity_[0]}, {"velocity.y", velocity_[1]}, {"velocity.z", velocity_[2]},
                     {"pressure", pressure_}, {"porosity", porosity_}, {"time", {time_, last_step_}}});
}

void NativeSolver::load(const std::string& path) {
  const SolverState state = read_state(path);
  for (int d = 0; d < 3; ++d)
    velocity_[d] = state_array(state, fmt::format("velocity.{}", "xyz"[d]), velocity_[d].size());
  pressure_ = state_array(state, "pressure", pressure_.size());
  porosity_ = state_array(state, "porosity", porosity_.size());
  const auto& time = state_array(state, "time", 2);
  time_ = time[0];
  last_step_ = time[1];
  particles_.map_particles();
  publish();
}

void NativeSolver::substep(double dt, const std::vector<double>& eps_old, const std::vector<double>& eps_new) {
  porosity_ = eps_new;
  predict(dt, eps_new);
  solve_pressure(dt, eps_old, eps_new);
  correct();
}

// Velocity of component d at the face next to f along axis e (offset -1 or +1), with
// ghost values behind the domain's faces: no-slip walls and inlets mirror with a sign
// change, slip walls and pressure faces mirror as they are.
double NativeSolver::neighbour_velocity(int d, Index3 f, int e, int offset) const {
  const double here = velocity_[d][face(d, f)];
  f[e] += offset;
  const int limit = e == d ? n_[e] : n_[e] - 1;
  if (f[e] >= 0 && f[e] <= limit) return velocity_[d][face(d, f)];
  const Boundary& b = boundary(e, offset > 0);
  const bool mirror_negative =
      b.kind == BoundaryKind::Velocity || (b.kind == BoundaryKind::Wall && spec_.no_slip_walls);
  return mirror_negative ? -here : here;
}

// Component e of the velocity at the position of face f of axis d (e != d).
double NativeSolver::velocity_at_face(int d, const Index3& f, int e) const {
  Index3 left = f;
  left[d] = std::max(f[d] - 1, 0);
  Index3 right = f;
  right[d] = std::min(f[d], n_[d] - 1);
  double sum = 0;
  for (const Index3& c : {left, right}) {
    Index3 hi = c;
    hi[e] += 1;
    sum += velocity_[e][face(e, c)] + velocity_[e][face(e, hi)];
  }
  return 0.25 * sum;
}

// Momentum predictor: a_f U_f = H_f - n_f dP/dx_d, stored as diag_ and source_.
void NativeSolver::predict(double dt, const std::vector<double>& eps) {
  const double rho = spec_.density, mu = spec_.viscosity;
  for (int d = 0; d < 3; ++d)
    for_each_face(d, [&](const Index3& f, int idx) {
      const bool on_min = f[d] == 0, on_max = f[d] == n_[d];
      Index3 left = f, right = f;
      left[d] -= 1;
      if (on_min || on_max) {
        const Index3 inner = on_min ? right : left;
        const Boundary& b = boundary(d, on_max);
        const int c = cell(inner);
        if (b.kind == BoundaryKind::Pressure) {
          diag_[d][idx] = eps[c] * rho / dt + drag_.coefficient[c];
          source_[d][idx] = eps[c] * rho * velocity_[d][idx] / dt + drag_.coefficient_velocity[c][d];
        } else {
          const double inflow = b.kind == BoundaryKind::Velocity ? b.value / eps[c] : 0.0;
          velocity_[d][idx] = on_min ? inflow : -inflow;
        }
        return;
      }
      const int cl = cell(left), cr = cell(right);
      const double eps_f = 0.5 * (eps[cl] + eps[cr]);
      const double u = velocity_[d][idx];
      double convection = 0, laplacian = 0;
      for (int e = 0; e < 3; ++e) {
        const double lo = neighbour_velocity(d, f, e, -1), hi = neighbour_velocity(d, f, e, +1);
        const double carrier = e == d ? u : velocity_at_face(d, f, e);
        convection += carrier * (carrier > 0 ? u - lo : hi - u) / h_[e];
        laplacian += (hi - 2 * u + lo) / (h_[e] * h_[e]);
      }
      diag_[d][idx] = eps_f * rho / dt + 0.5 * (drag_.coefficient[cl] + drag_.coefficient[cr]);
      source_[d][idx] = eps_f * (rho * (u / dt - convection) + mu * laplacian) +
                        0.5 * (drag_.coefficient_velocity[cl][d] + drag_.coefficient_velocity[cr][d]);
    });
}

// Continuity with the predictor substituted: sum_f G_f (P_c - P_nb) = -div(n H / a) - dn/dt.
void NativeSolver::solve_pressure(double dt, const std::vector<double>& eps_old, const std::vector<double>& eps_new) {
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(cells_) * 7);
  Eigen::VectorXd rhs(cells_);
  Index3 c;
  for (c[2] = 0; c[2] < n_[2]; ++c[2])
    for (c[1] = 0; c[1] < n_[1]; ++c[1])
      for (c[0] = 0; c[0] < n_[0]; ++c[0]) {
        const int row = cell(c);
        double centre = 0, b = -(eps_new[row] - eps_old[row]) / dt;
        for (int d = 0; d < 3; ++d)
          for (int side : {-1, +1}) {
            Index3 f = c;
            if (side > 0) f[d] += 1;
            const int idx = face(d, f);
            Index3 nb = c;
            nb[d] += side;
            const bool boundary_face = nb[d] < 0 || nb[d] >= n_[d];
            const double eps_f = boundary_face ? eps_new[row] : 0.5 * (eps_new[row] + eps_new[cell(nb)]);
            if (boundary_face && boundary(d, side > 0).kind != BoundaryKind::Pressure) {
              b -= side * eps_f * velocity_[d][idx] / h_[d];
              continue;
            }
            const double spacing = boundary_face ? 0.5 * h_[d] : h_[d];
            const double g = eps_f * eps_f / (diag_[d][idx] * spacing * h_[d]);
            centre += g;
            b -= side * eps_f * source_[d][idx] / (diag_[d][idx] * h_[d]);
            if (boundary_face)
              b += g * boundary(d, side > 0).value;
            else
              entries.emplace_back(row, cell(nb), -g);
          }
        entries.emplace_back(row, row, centre);
        rhs[row] = b;
      }
  matrix_.resize(cells_, cells_);
  matrix_.setFromTriplets(entries.begin(), entries.end());
  const Eigen::VectorXd p = cells_ <= kDirectSolveCells ? solve_directly(rhs) : solve_iteratively(rhs);
  std::copy(p.data(), p.data() + cells_, pressure_.begin());
}

Eigen::VectorXd NativeSolver::solve_directly(const Eigen::VectorXd& rhs) {
  if (!pattern_analysed_) {
    factor_.analyzePattern(matrix_);
    pattern_analysed_ = true;
  }
  factor_.factorize(matrix_);
  if (factor_.info() != Eigen::Success)
    throw std::runtime_error(fmt::format("fluid pressure equation could not be factorised at t = {:.6g} s", time_));
  return factor_.solve(rhs);
}

// From the last step's pressure, which a fluid step changes little.
Eigen::VectorXd NativeSolver::solve_iteratively(const Eigen::VectorXd& rhs) {
  iterative_.compute(matrix_);
  if (iterative_.info() != Eigen::Success)
    throw std::runtime_error(fmt::format("fluid pressure equation could not be preconditioned at t = {:.6g} s", time_));
  const Eigen::Map<const Eigen::VectorXd> previous(pressure_.data(), cells_);
  Eigen::VectorXd p = iterative_.solveWithGuess(rhs, previous);
  if (iterative_.info() != Eigen::Success)
    throw std::runtime_error(fmt::format("fluid pressure equation did not converge at t = {:.6g} s ({} iterations, "
                                         "relative residual {:.3g}): check the Courant number with `cfddem check`",
                                         time_, iterative_.iterations(), iterative_.error()));
  return p;
}

void NativeSolver::correct() {
  for (int d = 0; d < 3; ++d)
    for_each_face(d, [&](const Index3& f, int idx) {
      const bool on_min = f[d] == 0, on_max = f[d] == n_[d];
      Index3 left = f, right = f;
      left[d] -= 1;
      double gradient;
      double eps_f;
      if (on_min || on_max) {
        const Boundary& b = boundary(d, on_max);
        if (b.kind != BoundaryKind::Pressure) return;
        const int c = cell(on_min ? right : left);
        eps_f = porosity_[c];
        gradient = (on_min ? pressure_[c] - b.value : b.value - pressure_[c]) / (0.5 * h_[d]);
      } else {
        const int cl = cell(left), cr = cell(right);
        eps_f = 0.5 * (porosity_[cl] + porosity_[cr]);
        gradient = (pressure_[cr] - pressure_[cl]) / h_[d];
      }
      velocity_[d][idx] = (source_[d][idx] - eps_f * gradient) / diag_[d][idx];
    });
}

void NativeSolver::check_finite() const {
  auto finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  if (!finite(pressure_) || !finite(velocity_[0]) || !finite(velocity_[1]) || !finite(velocity_[2]))
    throw std::runtime_error(
        fmt::format("the fluid solution is no longer finite at t = {:.6g} s: check the Courant number and the "
                    "coupling interval with `cfddem check`",
                    time_));
}

void NativeSolver::observe(observables::FluidState& state, observables::FluidProfiles& profiles) const {
  state.fluid_time = time_;
  double max_speed = 0, courant = 0;
  for (int d = 0; d < 3; ++d)
    for (double u : velocity_[d]) {
      max_speed = std::max(max_speed, std::abs(u));
      courant = std::max(courant, std::abs(u) * last_step_ / h_[d]);
    }
  state.max_fluid_speed = max_speed;
  state.courant = courant;
  state.explicit_convection = 1;
  state.min_porosity = *std::min_element(porosity_.begin(), porosity_.end());
  state.clipped_solid_share = particles_.clipped_solid_share();
  // Flow into the domain through each face.
  for (Face fc : kFaces) {
    const int d = face_axis(fc);
    const bool max_side = face_is_max(fc);
    const int u = (d + 1) % 3, w = (d + 2) % 3;
    double inflow = 0;
    Index3 c;
    c[d] = max_side ? n_[d] - 1 : 0;
    for (c[u] = 0; c[u] < n_[u]; ++c[u])
      for (c[w] = 0; c[w] < n_[w]; ++c[w]) {
        Index3 f = c;
        if (max_side) f[d] += 1;
        inflow += (max_side ? -1 : 1) * porosity_[cell(c)] * velocity_[d][face(d, f)] * h_[u] * h_[w];
      }
    state.inflow[static_cast<int>(fc)] = inflow;
  }
  report_cells(state, profiles, grid_, pressure_, fluid_);
}

}  // namespace cfddem::cfd
