#include "serve.hpp"

#include <fmt/format.h>

#include <map>

#include "cfddem/processes/child.hpp"
#include "cfddem/wire/observables.hpp"

namespace cfddem::cfd {

namespace {

void begin_stage(FluidSolver& solver, const Case& c, const protocol::Request& r) {
  if (r.stage < 0 || r.stage >= static_cast<int>(c.stages.size()))
    throw std::runtime_error(fmt::format("no stage {} in the case", r.stage));
  StageSpec stage = c.stages[r.stage];
  // The stage's actions make these faces pressure faces at these values (a seepage's
  // inlet and outlet): this process reads no action sections.
  for (const auto& [name, value] : r.pressures) {
    const auto face = face_from_name(name);
    if (!face) throw std::runtime_error(fmt::format("stage {}: '{}' is not a face of the fluid", stage.name, name));
    stage.boundaries[static_cast<int>(*face)] = {BoundaryKind::Pressure, value};
  }
  solver.begin_stage(stage, protocol::walls_of(r.wall_planes));
}

// One table of what a fluid process does for each command; every command ends with
// the observables.
protocol::Reply handle(FluidSolver& solver, const Case& c, const protocol::Request& r) {
  using protocol::Command;
  using Handler = void (*)(FluidSolver&, const Case&, const protocol::Request&);
  static const std::map<Command, Handler> table{
      {Command::BeginStage, begin_stage},
      {Command::Advance,
       [](FluidSolver& solver, const Case&, const protocol::Request& r) {
         if (!(r.duration > 0)) throw std::runtime_error("advance needs a positive duration");
         solver.advance(r.duration, protocol::walls_of(r.wall_planes));
       }},
      {Command::WriteRestart,
       [](FluidSolver& solver, const Case&, const protocol::Request& r) { solver.save(r.path); }},
      {Command::ReadRestart, [](FluidSolver& solver, const Case&, const protocol::Request& r) { solver.load(r.path); }},
      {Command::ReadState, [](FluidSolver&, const Case&, const protocol::Request&) {}},
      {Command::Shutdown, [](FluidSolver&, const Case&, const protocol::Request&) {}},
  };
  const auto it = table.find(r.command);
  if (it == table.end())
    throw std::runtime_error(fmt::format("a fluid process does not take '{}'", protocol::command_name(r.command)));
  it->second(solver, c, r);
  protocol::Reply reply;
  observables::FluidState state;
  observables::FluidProfiles profiles;
  solver.observe(state, profiles);
  observables::write(state, reply.values);
  observables::write(profiles, reply.profiles);
  return reply;
}

}  // namespace

int serve(int argc, char** argv, const std::string& solver_name, const SolverFactory& make_solver) {
  return run_child(argc, argv, "cfd_" + solver_name, protocol::Role::Fluid,
                   [&](const Case& c, Segment& segment, const ChildOptions& options) -> ChildHandler {
                     std::shared_ptr<FluidSolver> solver = make_solver(c, segment, options.workdir);
                     return [solver, &c](const protocol::Request& r) { return handle(*solver, c, r); };
                   });
}

}  // namespace cfddem::cfd
