#include "openfoam_solver.hpp"

#define namespaceFoam  // fvCFD.H without its `using namespace Foam`
#include "fvCFD.H"

#include <stdexcept>

#include <fmt/format.h>

#include "cfddem/processes/ranks.hpp"
#include "field_report.hpp"
#include "foam_case.hpp"
#include "state_file.hpp"

namespace cfddem::cfd {

namespace {

// OpenFOAM's fatal errors arrive as Foam::error, whose what() carries no text.
template <class Body>
auto foam_call(Body&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const Foam::error& e) {
    throw std::runtime_error(fmt::format("OpenFOAM: {}", std::string(e.message())));
  }
}

Foam::vector to_foam(const Vec3& v) { return Foam::vector(v[0], v[1], v[2]); }

// Each rank keeps its own part of the state: rank 0 at `path`, rank K beside it.
std::string rank_path(const std::string& path) {
  return Foam::Pstream::master() ? path : fmt::format("{}.processor{}", path, Foam::Pstream::myProcNo());
}

}  // namespace

struct OpenFoamSolver::FoamState {
  std::unique_ptr<Foam::argList> args;
  std::unique_ptr<Foam::Time> time;
  std::unique_ptr<Foam::fvMesh> mesh;
  std::unique_ptr<Foam::volVectorField> U;               // interstitial [m/s]
  std::unique_ptr<Foam::volScalarField> p;               // P / rho [m2/s2]
  std::unique_ptr<Foam::volScalarField> porosity;        // [-]
  std::unique_ptr<Foam::surfaceScalarField> phi;         // n_f U_f . S [m3/s]
  std::unique_ptr<Foam::volScalarField> drag;            // beta / rho [1/s]
  std::unique_ptr<Foam::volVectorField> drag_velocity;   // sum K v_p / (rho V) [m/s2]
  Foam::label reference_cell = 0;
  Foam::scalar reference_value = 0;
};

namespace {

// With several ranks OpenFOAM starts MPI here and each rank reads its processor folder.
std::unique_ptr<Foam::argList> foam_arguments(const std::string& folder, bool parallel) {
  if (!parallel) Foam::argList::noParallel();
  Foam::argList::noFunctionObjects();
  static std::vector<std::string> words{"cfd_openfoam", "-case", folder};
  if (parallel) words.push_back("-parallel");
  static std::vector<char*> pointers;
  for (auto& w : words) pointers.push_back(w.data());
  int argc = static_cast<int>(words.size());
  char** argv = pointers.data();
  return std::make_unique<Foam::argList>(argc, argv);
}

template <class Field, class Value>
std::unique_ptr<Field> make_field(const Foam::fvMesh& mesh, const char* name, const Foam::dimensionSet& dims,
                                  const Value& value, bool write) {
  return std::make_unique<Field>(
      Foam::IOobject(name, mesh.time().timeName(), mesh, Foam::IOobject::NO_READ,
                     write ? Foam::IOobject::AUTO_WRITE : Foam::IOobject::NO_WRITE),
      mesh, Foam::dimensioned<Value>(name, dims, value), "zeroGradient");
}

// Walls pass nothing and inlets their set flow; only pressure faces leave it to the solve.
void constrain_boundary_flux(Foam::surfaceScalarField& flux, const Foam::volVectorField& U,
                             const Foam::volScalarField& eps, const Boundaries& bc) {
  const auto& mesh = U.mesh();
  for (Face fc : kFaces) {
    if (bc[static_cast<int>(fc)].kind == BoundaryKind::Pressure) continue;
    const Foam::label patch = mesh.boundaryMesh().findPatchID(face_name(fc));
    flux.boundaryFieldRef()[patch] =
        eps.boundaryField()[patch] * (U.boundaryField()[patch] & mesh.Sf().boundaryField()[patch]);
  }
}

// A field's values, inside and on every patch, component by component, and back.
template <class GeoField>
std::vector<double> pack(const GeoField& field) {
  std::vector<double> out;
  auto add = [&out](const auto& values) {
    for (const auto& v : values)
      for (Foam::direction d = 0; d < Foam::pTraits<typename GeoField::value_type>::nComponents; ++d)
        out.push_back(Foam::component(v, d));
  };
  add(field.primitiveField());
  for (const auto& patch : field.boundaryField()) add(patch);
  return out;
}

template <class GeoField>
void unpack(GeoField& field, const std::vector<double>& values, const std::string& name) {
  std::size_t next = 0;
  auto take = [&](auto& target) {
    for (auto& v : target)
      for (Foam::direction d = 0; d < Foam::pTraits<typename GeoField::value_type>::nComponents; ++d) {
        if (next == values.size()) throw std::runtime_error(fmt::format("the fluid state's {} is too short", name));
        Foam::setComponent(v, d) = values[next++];
      }
  };
  take(field.primitiveFieldRef());
  for (auto& patch : field.boundaryFieldRef()) {
    Foam::Field<typename GeoField::value_type> patch_values(patch);
    take(patch_values);
    patch == patch_values;  // forced: fixed-value patches take it too
  }
  if (next != values.size()) throw std::runtime_error(fmt::format("the fluid state's {} is too long", name));
}

}  // namespace

OpenFoamSolver::OpenFoamSolver(const Case& c, Segment& segment, const std::string& workdir)
    : GridSolver(c, segment), foam_(std::make_unique<FoamState>()) {
  const std::string folder = workdir + "/openfoam";
  const LaunchRank launched = launch_rank();
  if (launched.rank == 0) {  // the other ranks wait for it in OpenFOAM's start of MPI
    write_openfoam_case(c, folder, launched.count);
    make_mesh(folder, launched.count);
  }
  foam_->args = foam_arguments(folder, launched.count > 1);
  Foam::FatalError.throwExceptions();
  Foam::FatalIOError.throwExceptions();
  Foam::SolverPerformance<Foam::scalar>::debug = 0;  // no line per linear solve in the log
  Foam::SolverPerformance<Foam::vector>::debug = 0;
  foam_call([&] {
    auto& f = *foam_;
    f.time = std::make_unique<Foam::Time>(Foam::Time::controlDictName, *f.args);
    f.mesh = std::make_unique<Foam::fvMesh>(
        Foam::IOobject(Foam::fvMesh::defaultRegion, f.time->timeName(), *f.time, Foam::IOobject::MUST_READ));
    const auto& mesh = *f.mesh;
    f.U = make_field<Foam::volVectorField>(mesh, "U", Foam::dimVelocity, Foam::vector::zero, true);
    f.p = make_field<Foam::volScalarField>(mesh, "p", Foam::dimPressure / Foam::dimDensity, 0.0, true);
    f.porosity = make_field<Foam::volScalarField>(mesh, "porosity", Foam::dimless, 1.0, true);
    f.drag = make_field<Foam::volScalarField>(mesh, "drag", Foam::dimless / Foam::dimTime, 0.0, false);
    f.drag_velocity = make_field<Foam::volVectorField>(mesh, "drag_velocity", Foam::dimAcceleration,
                                                        Foam::vector::zero, false);
    f.phi = std::make_unique<Foam::surfaceScalarField>(
        Foam::IOobject("phi", f.time->timeName(), mesh, Foam::IOobject::NO_READ, Foam::IOobject::AUTO_WRITE),
        Foam::fvc::interpolate(*f.porosity) * Foam::fvc::flux(*f.U));
    f.mesh->setFluxRequired(f.p->name());
    f.porosity->oldTime();  // keep their previous step: dn/dt, the old flux
    f.phi->oldTime();
  });
  // Grid cell of every OpenFOAM cell (of this rank's part), from its centre: independent
  // of blockMesh's order and of the decomposition.
  const auto& centres = foam_->mesh->C();
  const Foam::label cells = Foam::returnReduce(foam_->mesh->nCells(), Foam::sumOp<Foam::label>());
  if (cells != grid_.count())
    throw std::runtime_error(fmt::format("the OpenFOAM mesh has {} cells, the case asks for {}", cells, grid_.count()));
  foam_cell_.assign(grid_.count(), -1);
  for (Foam::label cell = 0; cell < foam_->mesh->nCells(); ++cell) {
    std::array<int, 3> ijk;
    for (int a = 0; a < 3; ++a)
      ijk[a] = static_cast<int>(std::floor((centres[cell][a] - grid_.origin[a]) / grid_.spacing[a]));
    foam_cell_.at(grid_.index(ijk[0], ijk[1], ijk[2])) = cell;
  }
  fluid_ = foam_call([&] { return cell_fields(); });
}

bool OpenFoamSolver::local(int c) const { return foam_cell_[c] >= 0; }

void OpenFoamSolver::on_every_rank(const std::function<void()>& local_part) const {
  if (Foam::Pstream::parRun()) ranks::all_or_none(local_part);
  else local_part();
}

// The ranks' parts (zero where a rank has no cell) made whole on every rank.
void OpenFoamSolver::complete(std::vector<double>& values) const {
  if (Foam::Pstream::parRun()) ranks::sum(values);
}

OpenFoamSolver::~OpenFoamSolver() {
  try {
    write_fields();
  } catch (const std::exception&) {
    // Destructors must not throw; the last fields are then missing from the folder.
  }
  working_directory_.remove();
}

// Face kinds as OpenFOAM boundary conditions: walls are noSlip or slip with zero normal
// pressure gradient; inlets fix U (the superficial value over the face's porosity, set
// by update_inlets) and the pressure gradient; pressure faces fix p, and U has zero gradient.
void OpenFoamSolver::apply_boundaries() {
  auto& f = *foam_;
  auto& U = f.U->boundaryFieldRef();
  auto& p = f.p->boundaryFieldRef();
  for (Face fc : kFaces) {
    const Foam::label patch = f.mesh->boundaryMesh().findPatchID(face_name(fc));
    const Boundary& b = bc_[static_cast<int>(fc)];
    const auto& fv_patch = f.mesh->boundary()[patch];
    const char* u_type = b.kind == BoundaryKind::Wall ? (spec_.no_slip_walls ? "noSlip" : "slip")
                         : b.kind == BoundaryKind::Velocity ? "fixedValue"
                                                            : "zeroGradient";
    const char* p_type = b.kind == BoundaryKind::Pressure ? "fixedValue" : "zeroGradient";
    U.set(patch, Foam::fvPatchVectorField::New(u_type, fv_patch, *f.U));
    p.set(patch, Foam::fvPatchScalarField::New(p_type, fv_patch, *f.p));
    if (b.kind == BoundaryKind::Pressure) p[patch] == b.value / spec_.density;
  }
  // New patch fields hold no values until evaluated.
  f.U->correctBoundaryConditions();
  f.p->correctBoundaryConditions();
  update_inlets();
  if (f.p->needReference())
    Foam::setRefCell(*f.p, f.mesh->solutionDict().subDict("PISO"), f.reference_cell, f.reference_value);
}

void OpenFoamSolver::update_inlets() {
  auto& f = *foam_;
  for (Face fc : kFaces) {
    const Boundary& b = bc_[static_cast<int>(fc)];
    if (b.kind != BoundaryKind::Velocity) continue;
    const Foam::label patch = f.mesh->boundaryMesh().findPatchID(face_name(fc));
    const auto& eps = f.porosity->boundaryField()[patch];
    f.U->boundaryFieldRef()[patch] == -f.mesh->boundary()[patch].nf() * (b.value / eps);
  }
}

void OpenFoamSolver::set_porosity(const std::vector<double>& eps) {
  auto& field = foam_->porosity->primitiveFieldRef();
  for (int c = 0; c < grid_.count(); ++c)
    if (local(c)) field[foam_cell_[c]] = eps[c];
  foam_->porosity->correctBoundaryConditions();
}

// The particles may have moved while the fluid rested: take their porosity as it is
// now (no spurious dn/dt) and give them their forces before the first interval.
void OpenFoamSolver::begin_stage(const StageSpec& stage, const std::optional<Box>& dem_walls) {
  take_stage(stage, dem_walls);
  foam_call([&] {
    particles_.map_particles();
    const auto eps = particles_.porosity();
    set_porosity(eps);
    foam_->porosity->oldTime().primitiveFieldRef() = foam_->porosity->primitiveField();
    apply_boundaries();
    *foam_->phi = Foam::fvc::flux(*foam_->porosity * *foam_->U);
    write_fields();
    publish();
  });
}

void OpenFoamSolver::take_drag_sources() {
  auto& K = foam_->drag->primitiveFieldRef();
  auto& Kv = foam_->drag_velocity->primitiveFieldRef();
  for (int c = 0; c < grid_.count(); ++c) {
    if (!local(c)) continue;
    K[foam_cell_[c]] = drag_.coefficient[c] / spec_.density;
    Kv[foam_cell_[c]] = to_foam(drag_.coefficient_velocity[c]) / spec_.density;
  }
}

void OpenFoamSolver::guarded(const std::function<void()>& part) const { foam_call(part); }

// The cells of another rank's part hold 1: this rank neither has nor writes them.
std::vector<double> OpenFoamSolver::porosity_now() const {
  std::vector<double> eps(grid_.count());
  const auto& now = foam_->porosity->primitiveField();
  for (int c = 0; c < grid_.count(); ++c) eps[c] = local(c) ? now[foam_cell_[c]] : 1.0;
  return eps;
}

void OpenFoamSolver::substep(double dt, const std::vector<double>&, const std::vector<double>& porosity_after) {
  foam_->time->setDeltaT(dt);
  ++*foam_->time;
  set_porosity(porosity_after);
  update_inlets();
  piso_step();
}

// The fluid as the particles see it, on every rank; rank 0 writes the forces and cells.
void OpenFoamSolver::publish() {
  fluid_ = cell_fields();
  const auto pressure = cell_pressure();
  if (Foam::Pstream::master()) particles_.publish(fluid_, pressure, foam_->time->value());
}

// PISO with the momentum balance taken at the faces, as the native solver's staggered
// grid has it: the face's inertia and drag are the means of its two cells', and the old
// time enters through the old flux itself. Interpolating cell velocities instead let an
// odd-even pressure pattern grow at a bed's surface, where porosity and drag jump, and
// the bed's pressure drop came out 3-4 % high. Cell velocities are rebuilt from the face
// fluxes, so the particles see the flow that satisfies continuity.
void OpenFoamSolver::piso_step() {
  namespace fvm = Foam::fvm;
  namespace fvc = Foam::fvc;
  auto& f = *foam_;
  auto& U = *f.U;
  auto& p = *f.p;
  auto& eps = *f.porosity;
  auto& phi = *f.phi;
  const Foam::dimensionedScalar nu("nu", Foam::dimViscosity, spec_.viscosity / spec_.density);
  const Foam::surfaceScalarField eps_f(fvc::interpolate(eps));
  Foam::fvVectorMatrix transport(fvm::div(phi, U) - fvm::laplacian(nu * eps_f, U) + fvm::Sp(*f.drag, U) ==
                                 *f.drag_velocity);
  Foam::solve(fvm::ddt(eps, U) + transport == -eps * fvc::grad(p));
  const Foam::surfaceScalarField old_flux(phi.oldTime() / f.time->deltaT());
  // The face's inertia and drag do not change between correctors; only H does.
  const Foam::surfaceScalarField rA_f(1.0 / fvc::interpolate(transport.A() + eps / f.time->deltaT()));
  for (int corrector = 0; corrector < kPisoCorrectors; ++corrector) {
    Foam::surfaceScalarField phiHbyA("phiHbyA", eps_f * rA_f * (fvc::flux(transport.H()) + old_flux));
    constrain_boundary_flux(phiHbyA, U, eps, bc_);
    if (p.needReference()) Foam::adjustPhi(phiHbyA, U, p);
    Foam::fvScalarMatrix pEqn(fvm::laplacian(eps_f * eps_f * rA_f, p) == fvc::div(phiHbyA) + fvc::ddt(eps));
    pEqn.setReference(f.reference_cell, f.reference_value);
    pEqn.solve();
    phi = phiHbyA - pEqn.flux();
    U.primitiveFieldRef() = fvc::reconstruct(phi / eps_f)().primitiveField();
    U.correctBoundaryConditions();
  }
}

CellFields OpenFoamSolver::cell_fields() const {
  const auto& f = *foam_;
  // The pressure gradient as the fluid's momentum equation has it (piso_step).
  const Foam::volVectorField grad_p(Foam::fvc::grad(*f.p));
  const int n = grid_.count();
  std::vector<double> values(7 * n, 0.0);  // velocity, pressure gradient, porosity
  for (int c = 0; c < n; ++c) {
    if (!local(c)) continue;
    const int cell = foam_cell_[c];
    for (int a = 0; a < 3; ++a) {
      values[3 * c + a] = f.U->primitiveField()[cell][a];
      values[3 * (n + c) + a] = grad_p[cell][a] * spec_.density;
    }
    values[6 * n + c] = f.porosity->primitiveField()[cell];
  }
  complete(values);
  CellFields out{std::vector<Vec3>(n), std::vector<Vec3>(n), std::vector<double>(values.begin() + 6 * n, values.end())};
  for (int c = 0; c < n; ++c)
    for (int a = 0; a < 3; ++a) {
      out.velocity[c][a] = values[3 * c + a];
      out.pressure_gradient[c][a] = values[3 * (n + c) + a];
    }
  return out;
}

std::vector<double> OpenFoamSolver::cell_pressure() const {
  std::vector<double> out(grid_.count(), 0.0);
  for (int c = 0; c < grid_.count(); ++c)
    if (local(c)) out[c] = foam_->p->primitiveField()[foam_cell_[c]] * spec_.density;
  complete(out);
  return out;
}

void OpenFoamSolver::save(const std::string& path) const {
  foam_call([&] {
    const auto& f = *foam_;
    write_state(rank_path(path), {{"U", pack(*f.U)}, {"p", pack(*f.p)}, {"porosity", pack(*f.porosity)}, {"phi", pack(*f.phi)},
                       {"time", {f.time->value(), static_cast<double>(f.time->timeIndex()), last_step_}}});
  });
}

void OpenFoamSolver::load(const std::string& path) {
  foam_call([&] {
    auto& f = *foam_;
    on_every_rank([&] {  // each rank's own file: one may fail where the others do not
      const SolverState state = read_state(rank_path(path));
      const auto& time = state_array(state, "time", 3);
      f.time->setTime(time[0], static_cast<Foam::label>(time[1]));
      last_step_ = time[2];
      unpack(*f.U, state_array(state, "U", pack(*f.U).size()), "U");
      unpack(*f.p, state_array(state, "p", pack(*f.p).size()), "p");
      unpack(*f.porosity, state_array(state, "porosity", pack(*f.porosity).size()), "porosity");
      unpack(*f.phi, state_array(state, "phi", pack(*f.phi).size()), "phi");
    });
    particles_.map_particles();
    publish();
  });
}

// Writes U, p, porosity and phi into the case folder's directory for the current time.
void OpenFoamSolver::write_fields() const { foam_call([&] { foam_->time->writeNow(); }); }

void OpenFoamSolver::check_finite() const {
  const auto& U = foam_->U->primitiveField();
  const auto& p = foam_->p->primitiveField();
  bool finite = true;
  for (Foam::label c = 0; c < U.size(); ++c) finite = finite && std::isfinite(Foam::mag(U[c])) && std::isfinite(p[c]);
  if (!Foam::returnReduce(finite, Foam::andOp<bool>()))
      throw std::runtime_error(
          fmt::format("the fluid solution is no longer finite at t = {:.6g} s: check the Courant number and the "
                      "coupling interval with `cfddem check`",
                      foam_->time->value()));
}

void OpenFoamSolver::observe(observables::FluidState& state, observables::FluidProfiles& profiles) const {
  const auto& f = *foam_;
  state.fluid_time = f.time->value();
  double max_speed = 0, courant = 0;
  for (const auto& u : f.U->primitiveField()) {
    max_speed = std::max(max_speed, static_cast<double>(Foam::mag(u)));
    for (int a = 0; a < 3; ++a) courant = std::max(courant, std::abs(u[a]) * last_step_ / grid_.spacing[a]);
  }
  state.max_fluid_speed = Foam::returnReduce(max_speed, Foam::maxOp<double>());
  state.courant = Foam::returnReduce(courant, Foam::maxOp<double>());
  state.min_porosity = Foam::gMin(f.porosity->primitiveField());
  state.clipped_solid_share = particles_.clipped_solid_share();
  for (Face fc : kFaces) {
    const Foam::label patch = f.mesh->boundaryMesh().findPatchID(face_name(fc));
    state.inflow[static_cast<int>(fc)] = -Foam::gSum(f.phi->boundaryField()[patch]);
  }
  report_cells(state, profiles, grid_, cell_pressure(), fluid_);
}

}  // namespace cfddem::cfd
