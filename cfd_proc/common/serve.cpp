#include "serve.hpp"

#include <cstdio>

#include <fmt/format.h>
#include <zmq.hpp>

#include "cfddem/channel.hpp"
#include "cfddem/child_options.hpp"
#include "cfddem/ranks.hpp"

namespace cfddem::cfd {

namespace {

protocol::Reply handle(FluidSolver& solver, const Case& c, const protocol::Request& r) {
  namespace cmd = protocol::command;
  protocol::Reply reply;
  if (r.command == cmd::kBeginStage) {
    if (r.stage < 0 || r.stage >= static_cast<int>(c.stages.size()))
      throw std::runtime_error(fmt::format("no stage {} in the case", r.stage));
    StageSpec stage = c.stages[r.stage];
    for (const auto& [name, value] : r.pressures) {
      const auto face = face_from_name(name);
      if (!face || stage.boundaries[static_cast<int>(*face)].kind != BoundaryKind::Pressure)
        throw std::runtime_error(fmt::format("stage {}: '{}' is not a pressure face of the fluid", stage.name, name));
      stage.boundaries[static_cast<int>(*face)].value = value;
    }
    solver.begin_stage(stage);
  } else if (r.command == cmd::kAdvance) {
    if (r.steps <= 0) throw std::runtime_error("advance needs a positive number of steps");
    solver.advance(static_cast<double>(r.steps) * c.dem.timestep);
  } else if (r.command == cmd::kWriteRestart) {
    solver.save(r.path);
  } else if (r.command == cmd::kReadRestart) {
    solver.load(r.path);
  } else if (r.command != cmd::kReadState && r.command != cmd::kShutdown) {
    throw std::runtime_error(fmt::format("unknown command '{}'", r.command));
  }
  solver.observe(reply);
  return reply;
}

}  // namespace

int serve(int argc, char** argv, const std::string& solver_name, const SolverFactory& make_solver) {
  CLI::App app{fmt::format("cfddem fluid process ({})", solver_name)};
  ChildOptions options;
  add_child_options(app, options);
  CLI11_PARSE(app, argc, argv);
  try {
    const Case c = load_case(options.case_path);
    Segment segment = open_segment(options, c);
    auto solver = make_solver(c, segment, options.workdir);
    auto carry_out = [&](const protocol::Request& r) { return handle(*solver, c, r); };
    // A decomposed solver (MPI started by it) answers the coupler from rank 0 alone.
    const bool several = ranks::several();
    if (several && !ranks::root()) {
      ranks::follow(carry_out);
      return 0;
    }
    zmq::context_t ctx;
    Server server(ctx, options.endpoint, protocol::Role::Fluid, options.tcp ? &segment : nullptr);
    server.serve([&](const protocol::Request& r) {
      if (!several) return carry_out(r);
      ranks::hand_on(r);
      return ranks::together([&] { return carry_out(r); });
    });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cfd_%s: %s\n", solver_name.c_str(), e.what());
    return 1;
  }
  return 0;
}

}  // namespace cfddem::cfd
