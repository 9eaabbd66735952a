#include "peers.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>

#include "cfddem/models/fluid_solvers.hpp"
#include "stop_signals.hpp"

namespace fs = std::filesystem;

namespace cfddem {

namespace {

fs::path own_directory() { return fs::canonical("/proc/self/exe").parent_path(); }

// A launcher's first word as execv takes it: a path, or found on PATH.
fs::path find_launcher(const std::string& word, const char* key) {
  if (word.find('/') != std::string::npos && ::access(word.c_str(), X_OK) == 0) return word;
  const char* path = std::getenv("PATH");
  for (std::string dirs = path ? path : ""; !dirs.empty();) {
    const auto end = dirs.find(':');
    const fs::path candidate = fs::path(dirs.substr(0, end)) / word;
    if (word.find('/') == std::string::npos && ::access(candidate.c_str(), X_OK) == 0) return candidate;
    dirs = end == std::string::npos ? "" : dirs.substr(end + 1);
  }
  throw CaseError(fmt::format("{}: '{}' is not an executable (neither a path nor on PATH)", key, word));
}

}  // namespace

fs::path find_executable(const std::string& name, const std::string& when_missing) {
  const fs::path p = own_directory() / name;
  if (::access(p.c_str(), X_OK) != 0)
    throw CaseError(fmt::format("the executable {} was not found (looked in {}){}", name, own_directory().string(),
                                when_missing.empty() ? "" : ": " + when_missing));
  return p;
}

bool any_fluid_stage(const Case& c) {
  return std::any_of(c.stages.begin(), c.stages.end(), [](const StageSpec& s) { return s.fluid; });
}

void find_children(const Case& c) {
  find_executable("dem_proc");
  if (!c.dem_process.launcher.empty()) find_launcher(c.dem_process.launcher[0], "processes.dem.launcher");
  if (c.dem_process.ranks > 1) find_launcher("mpirun", "processes.dem.ranks");
  if (!any_fluid_stage(c)) return;
  find_executable(fluid_executable(c.fluid->solver), fluid_solver(c.fluid->solver).when_missing);
  if (!c.fluid_process.launcher.empty()) find_launcher(c.fluid_process.launcher[0], "processes.fluid.launcher");
  if (c.fluid_process.ranks > 1) find_launcher("mpirun", "processes.fluid.ranks");
}

Peers::Peers(const Case& c, const RunFolder& folder, Segment& segment) : case_(c), folder_(folder), segment_(segment) {
  if (!tcp()) return;
  keys_ = curve::make_key_pair();
  gatekeeper_ = std::make_unique<curve::Gatekeeper>(context_);
}

void Peers::start() {
  start_peer(dem, "dem_proc", "dem", protocol::Role::Dem, case_.dem_process);
  if (any_fluid_stage(case_))
    start_peer(fluid, fluid_executable(case_.fluid->solver), "cfd", protocol::Role::Fluid, case_.fluid_process);
}

// The coupler binds each child's endpoint (a socket in the run folder, or with TCP a port
// the system picks on the case's interface, which lets in only the child given the key
// pair made for it) and starts the child, through its launcher.
void Peers::start_peer(Peer& peer, const std::string& executable, const std::string& work, protocol::Role role,
                       const ProcessSpec& how) {
  const std::string bind = tcp() ? fmt::format("tcp://{}:*", case_.transport.interface) : folder_.endpoint(work);
  peer.client = std::make_unique<Client>(context_, executable, bind, role, tcp() ? &segment_ : nullptr,
                                         tcp() ? &keys_ : nullptr);
  std::vector<std::string> args{"--case", folder_.resolved_case().string(), "--endpoint", peer.client->endpoint()};
  if (tcp()) {
    gatekeeper_->admit_child(keys_, folder_.keys(work));
    args.insert(args.end(), {"--tcp", "--keys", folder_.keys(work).string()});
  } else {
    args.insert(args.end(), {"--segment", segment_.name()});
  }
  args.insert(args.end(), {"--workdir", folder_.workdir(work).string()});
  // The command line: the launcher's words, mpirun for several ranks, the executable.
  std::vector<std::string> words = how.launcher;
  if (how.ranks > 1) {
    words.insert(words.end(), {"mpirun", "-np", std::to_string(how.ranks), "--oversubscribe", "--bind-to", "none"});
    if (::geteuid() == 0) words.push_back("--allow-run-as-root");
  }
  fs::path program = find_executable(executable);
  if (!words.empty()) {
    args.insert(args.begin(), program.string());
    args.insert(args.begin(), words.begin() + 1, words.end());
    program = find_launcher(words[0], "launcher");
  }
  peer.process = std::make_unique<ChildProcess>(executable, program, args, folder_.logs() / (executable + ".log"));
}

void Peers::alive() {
  dem.process->check_alive();
  if (fluid.process) fluid.process->check_alive();
  if (stop_signals::count() > 1)
    throw std::runtime_error(fmt::format("stopped at once by a second signal {} ({}) at t = {:.6g} s",
                                         stop_signals::last(), strsignal(stop_signals::last()),
                                         segment_.header().dem_time));
}

protocol::Reply Peers::call(Peer& peer, const protocol::Request& request) {
  const auto timeout = std::chrono::milliseconds(static_cast<long>(case_.supervision.reply_timeout * 1000));
  const auto start = std::chrono::steady_clock::now();
  try {
    peer.last = peer.client->call(request, timeout, [this] { alive(); });
  } catch (const PeerTimeout& e) {
    throw ChildFailure(
        fmt::format("{} (it still runs but gave no answer for {:.0f} s, supervision.reply_timeout); "
                    "last lines of its log:\n{}",
                    e.what(), case_.supervision.reply_timeout, peer.process->log_tail()));
  }
  peer.busy_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return peer.last;
}

observables::DemState Peers::dem_state() const {
  return observables::read_dem_state(dem.last.values, case_.dem.particles);
}

observables::FluidState Peers::fluid_state() const { return observables::read_fluid_state(fluid.last.values); }

void Peers::shutdown(spdlog::logger& log) {
  for (Peer* p : {&dem, &fluid}) {
    if (!p->process) continue;
    try {
      call(*p, protocol::Request::shutdown());
    } catch (const std::exception& e) {
      log.warn("{} did not shut down cleanly: {}", p->process->name(), e.what());
    }
    p->process->stop(10);
  }
  if (gatekeeper_ && gatekeeper_->refused() > 0)
    log.warn("{} connection(s) to the run's TCP endpoints came with CURVE keys not of this run and were refused",
             gatekeeper_->refused());
}

}  // namespace cfddem
