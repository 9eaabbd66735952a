#include "coupled_run.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <optional>

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>
#include <zmq.hpp>

#include "cfddem/case.hpp"
#include "cfddem/channel.hpp"
#include "cfddem/segment.hpp"
#include "cfddem/stability.hpp"
#include "child_process.hpp"
#include "live_line.hpp"
#include "results.hpp"
#include "snapshots.hpp"
#include "run_folder.hpp"
#include "wall_control.hpp"

namespace fs = std::filesystem;
// Ordered, so that summary.json lists the stages in the order they ran.
using json = nlohmann::ordered_json;

namespace cfddem {

namespace {

// SIGINT or SIGTERM: the run stops after the current interval, with a checkpoint; a
// second one stops it at once.
std::atomic<int> g_stop_signal{0}, g_stop_count{0};
void on_stop_signal(int sig) {
  g_stop_signal = sig;
  ++g_stop_count;
}

fs::path own_directory() { return fs::canonical("/proc/self/exe").parent_path(); }

fs::path find_executable(const std::string& name) {
  const fs::path p = own_directory() / name;
  if (::access(p.c_str(), X_OK) != 0)
    throw CaseError(fmt::format("the executable {} was not found (looked in {}){}", name, own_directory().string(),
                                name == "cfd_openfoam" ? ": it is built only where OpenFOAM's headers were found; "
                                                         "the build's configure step printed why they were not"
                                                       : ""));
  return p;
}

// The fastest terminal velocity of any group alone in the fluid.
double largest_settling_speed(const Case& c) {
  if (!c.fluid) return 0;
  const auto law = make_drag_law(c.fluid->drag);
  double u = 0;
  for (const auto& g : c.dem.particles)
    u = std::max(u, terminal_velocity(*law, g.diameter, g.density, c.fluid->density, c.fluid->viscosity,
                                      norm(c.dem.gravity)));
  return u;
}

bool any_fluid_stage(const Case& c) {
  return std::any_of(c.stages.begin(), c.stages.end(), [](const StageSpec& s) { return s.fluid; });
}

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

// The child executables the case needs are beside this one, their launchers where the
// case says (throws naming a missing one).
void find_children(const Case& c) {
  find_executable("dem_proc");
  if (!c.dem_process.launcher.empty()) find_launcher(c.dem_process.launcher[0], "processes.dem.launcher");
  if (c.dem_process.ranks > 1) find_launcher("mpirun", "processes.dem.ranks");
  if (!any_fluid_stage(c)) return;
  find_executable("cfd_" + c.fluid->solver);
  if (!c.fluid_process.launcher.empty()) find_launcher(c.fluid_process.launcher[0], "processes.fluid.launcher");
  if (c.fluid_process.ranks > 1) find_launcher("mpirun", "processes.fluid.ranks");
}

// Where a stage is: the loop's counters and the walls' start and last motion, which a
// checkpoint inside the stage keeps beside the processes' own state.
struct StageCursor {
  std::int64_t done = 0, next_output = 0, next_snapshot = 0, next_progress = 0;
  std::map<std::string, double> start;   // dem_proc's values as the stage began
  json wall_motion = json::object();     // the walls' velocities sent last
  double elapsed = 0;                    // the stage's wall time before this process took it up [s]
};

// The share of the particles' volume the porosity field may lose to its floor.
constexpr double kMostClippedSolid = 0.05;

// One coupled process: its process, its channel and its last reply.
struct Peer {
  std::unique_ptr<ChildProcess> process;
  std::unique_ptr<Client> client;
  protocol::Reply last;
  double busy_seconds = 0;  // wall time spent waiting for this peer in the current stage
};

class CoupledRun {
 public:
  // `stage_done` is called with the summaries of every stage so far after each stage.
  CoupledRun(const Case& c, const RunFolder& folder, std::shared_ptr<spdlog::logger> log,
             std::shared_ptr<LiveLine> live, bool resuming, std::function<void(const json&)> stage_done)
      : case_(c), folder_(folder), log_(std::move(log)), live_(std::move(live)),
        segment_(tcp() ? Segment::create_private(c.segment_slots(), c.segment_cells())
                       : Segment::create(folder.segment_name(), c.segment_slots(), c.segment_cells())),
        guard_(folder.segment_name()), results_(folder.results(), resuming), stage_done_(std::move(stage_done)) {}

  // Runs the plan from its first stage without a checkpoint among `done` (the stage
  // summaries of an earlier, interrupted run of this folder; empty for a new run).
  json execute(json done);

 private:
  bool tcp() const { return case_.transport.kind == "tcp"; }
  void start_peer(Peer& peer, const std::string& name, const std::string& executable, const std::string& work,
                  protocol::Role role, const ProcessSpec& how);
  protocol::Reply call(Peer& peer, protocol::Request request);
  void alive();
  void stop_if_signalled() const;
  // `resume`: the coupler's part of a checkpoint inside this stage, to take it up from.
  void run_stage(const StageSpec& stage, int index, const std::string& label, json& stage_summaries,
                 const json* resume);
  void take_up_stage(const std::string& label, const json& resume, StageCursor& cursor, StageWalls& walls);
  void checkpoint(const std::string& label);
  void checkpoint_in_stage(const std::string& label, const StageSpec& stage, const StageCursor& cursor,
                           const StageWalls& walls);
  std::optional<json> stage_checkpoint_state() const;
  std::string progress(const std::string& label, std::int64_t done, std::int64_t total,
                       std::chrono::steady_clock::time_point stage_start) const;
  std::map<std::string, double> pressures_for(const StageSpec& stage, const WallBox& start) const;
  std::map<std::string, double> row(double wall_seconds) const;
  void check_blow_up(const std::map<std::string, double>& values, const StageSpec& stage) const;
  void check_interval(const StageSpec& stage) const;
  double largest_slip() const;
  [[noreturn]] void unstable(const StageSpec& stage, const std::string& what) const;
  void shutdown();
  void append_row(const StageSpec& stage, const WallBox& box, const StageWalls& walls);

  const Case& case_;
  const RunFolder& folder_;
  std::shared_ptr<spdlog::logger> log_;
  std::shared_ptr<LiveLine> live_;
  Segment segment_;
  SegmentGuard guard_;
  Results results_;
  Snapshots snapshots_{case_, folder_.snapshot_index()};
  zmq::context_t context_;
  Peer dem_, cfd_;
  ErosionRecord erosion_{case_.dem};
  std::function<void(const json&)> stage_done_;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_checkpoint_ = started_;
  double settling_speed_ = largest_settling_speed(case_);  // [m/s], 0 without a fluid
};

// The coupler binds each child's endpoint (a socket in the run folder, or with TCP a port
// the system picks on the case's interface) and starts the child, through its launcher.
void CoupledRun::start_peer(Peer& peer, const std::string& name, const std::string& executable,
                            const std::string& work, protocol::Role role, const ProcessSpec& how) {
  const std::string bind = tcp() ? fmt::format("tcp://{}:*", case_.transport.interface) : folder_.endpoint(work);
  peer.client = std::make_unique<Client>(context_, name, bind, role, tcp() ? &segment_ : nullptr);
  std::vector<std::string> args{"--case", folder_.resolved_case().string(), "--endpoint", peer.client->endpoint()};
  if (tcp()) args.push_back("--tcp");
  else args.insert(args.end(), {"--segment", segment_.name()});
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
  peer.process = std::make_unique<ChildProcess>(name, program, args, folder_.logs() / (name + ".log"));
}

void CoupledRun::alive() {
  dem_.process->check_alive();
  if (cfd_.process) cfd_.process->check_alive();
  if (g_stop_count > 1)
    throw std::runtime_error(fmt::format("stopped at once by a second signal {} ({}) at t = {:.6g} s",
                                         g_stop_signal.load(), strsignal(g_stop_signal), segment_.header().dem_time));
}

void CoupledRun::stop_if_signalled() const {
  if (g_stop_signal)
    throw std::runtime_error(fmt::format("stopped by signal {} ({}) at t = {:.6g} s; `cfddem resume {}` continues "
                                         "from its last checkpoint", g_stop_signal.load(), strsignal(g_stop_signal),
                                         segment_.header().dem_time, folder_.root.string()));
}

protocol::Reply CoupledRun::call(Peer& peer, protocol::Request request) {
  const auto timeout = std::chrono::milliseconds(static_cast<long>(case_.supervision.reply_timeout * 1000));
  const auto start = std::chrono::steady_clock::now();
  try {
    peer.last = peer.client->call(request, timeout, [this] { alive(); });
  } catch (const PeerTimeout& e) {
    throw ChildFailure(fmt::format("{} (it still runs but gave no answer for {:.0f} s, supervision.reply_timeout); "
                                   "last lines of its log:\n{}", e.what(), case_.supervision.reply_timeout,
                                   peer.process->log_tail()));
  }
  peer.busy_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return peer.last;
}

// Coupler-side observables read straight from shared memory, beside the peers' values.
std::map<std::string, double> CoupledRun::row(double wall_seconds) const {
  std::map<std::string, double> r;
  for (const auto& [k, v] : dem_.last.values) r["dem." + k] = v;
  for (const auto& [k, v] : cfd_.last.values) r["fluid." + k] = v;
  const auto& s = segment_.slots();
  Vec3 force{0, 0, 0}, velocity{0, 0, 0};
  double volume = 0, height = 0, count = 0;
  for (std::uint64_t k = 0; k < segment_.capacity(); ++k) {
    if (!s.alive[k]) continue;
    for (int a = 0; a < 3; ++a) {
      force[a] += s.force_explicit[3 * k + a] +
                  s.drag_coefficient[k] * (s.fluid_velocity[3 * k + a] - s.velocity[3 * k + a]);
      velocity[a] += s.velocity[3 * k + a];
    }
    volume += 4.0 / 3.0 * M_PI * std::pow(s.radius[k], 3);
    height += s.position[3 * k + 2];
    count += 1;
  }
  for (int a = 0; a < 3; ++a) {
    r[fmt::format("particles.fluid_force.{}", "xyz"[a])] = force[a];
    r[fmt::format("particles.mean_velocity.{}", "xyz"[a])] = count > 0 ? velocity[a] / count : 0.0;
  }
  r["particles.volume"] = volume;
  r["particles.mean_z"] = count > 0 ? height / count : 0.0;
  r["time"] = segment_.header().dem_time;
  r["wall_time"] = wall_seconds;
  return r;
}

void CoupledRun::check_blow_up(const std::map<std::string, double>& values, const StageSpec& stage) const {
  for (const auto& [k, v] : values)
    if (!std::isfinite(v)) unstable(stage, fmt::format("{} is no longer finite", k));
}

// After every interval: a grain that moves more than a tenth of the smallest radius in
// one DEM step, a porosity field that lost more than 5 % of the solid to its floor,
// (native solver, explicit convection) a fluid Courant number above 1, or in a fluid a
// grain far faster than anything there could drive it or slipping past the fluid far
// faster than it settles, means the run has left the range where its methods hold; it
// stops there.
void CoupledRun::check_interval(const StageSpec& stage) const {
  const double speed = dem_.last.values.at("max_particle_speed");
  const double limit = 0.1 * 0.5 * case_.dem.smallest_diameter() / case_.dem.timestep;
  if (!std::isfinite(speed) || speed > limit)
    unstable(stage, fmt::format("a grain moves at {:.3g} m/s, more than a tenth of the smallest radius per DEM "
                                "step ({:.3g} m/s)", speed, limit));
  // Cells much smaller than the grains: the porosity floor clips whole cells inside them,
  // and the drag and buoyancy the fluid applies no longer match the particles' volume.
  if (stage.fluid) {
    const double clipped = cfd_.last.values.at("clipped_solid_share");
    if (clipped > kMostClippedSolid)
      unstable(stage, fmt::format("the porosity field holds {:.1f} % less solid than the particles (the cells are so "
                                  "small that the porosity floor clips them; at most {:.0f} % is allowed)",
                                  100 * clipped, 100 * kMostClippedSolid));
  }
  if (stage.fluid && case_.fluid->solver == "native") {
    const double courant = cfd_.last.values.at("courant");
    if (!std::isfinite(courant) || courant > 1)
      unstable(stage, fmt::format("the fluid's Courant number is {:.3g}, above 1 (its convection is explicit)",
                                  courant));
  }
  if (stage.fluid) {
    // In a fluid no grain outruns, by far, its settling speed plus the fluid and the walls;
    // nor slips past the fluid around it much faster than it settles (explicit forces
    // past their interval drag grain and fluid into a growing oscillation together).
    const double reach = settling_speed_ + cfd_.last.values.at("max_fluid_speed") +
                         (stage.servo ? stage.servo->max_wall_speed : 0.0);
    if (speed > 10 * reach)
      unstable(stage, fmt::format("a grain moves at {:.3g} m/s, more than ten times its settling speed plus the "
                                  "fluid's and the walls' ({:.3g} m/s)", speed, reach));
    const double slip = largest_slip();
    if (slip > 10 * settling_speed_)
      unstable(stage, fmt::format("a grain slips past the fluid at {:.3g} m/s, more than ten times the fastest "
                                  "settling speed ({:.3g} m/s)", slip, settling_speed_));
  }
}

// The fastest grain relative to the fluid at it [m/s], from the last exchange.
double CoupledRun::largest_slip() const {
  const auto& s = segment_.slots();
  double largest = 0;
  for (std::uint64_t k = 0; k < segment_.capacity(); ++k) {
    if (!s.alive[k]) continue;
    const double* v = s.velocity + 3 * k;
    const double* u = s.fluid_velocity + 3 * k;
    largest = std::max(largest, std::hypot(v[0] - u[0], v[1] - u[1], v[2] - u[2]));
  }
  return largest;
}

// Names the limits of `cfddem check` this case crosses, with what to change.
void CoupledRun::unstable(const StageSpec& stage, const std::string& what) const {
  std::string crossed;
  for (const auto& f : stability_report(case_))
    if (!f.ok) crossed += fmt::format("\n  {}: {:.3g} (limit {:.3g}): {}", f.name, f.value, f.limit, f.explanation);
  throw std::runtime_error(fmt::format(
      "stage {}: the run became unstable at t = {:.6g} s: {}.{}", stage.name, segment_.header().dem_time, what,
      crossed.empty() ? " None of the limits `cfddem check` knows is crossed; lower dem.timestep and "
                        "coupling.interval"
                      : " Limits this case crosses:" + crossed));
}

// A seepage stage's inlet pressure above hydrostatic, i rho_f |g| L, from the
// specimen's length L between its walls as the stage begins.
std::map<std::string, double> CoupledRun::pressures_for(const StageSpec& stage, const WallBox& start) const {
  if (!stage.seepage) return {};
  const double length = start.size[face_axis(stage.seepage->inlet)];
  const double pressure = stage.seepage->hydraulic_gradient * case_.fluid->density * norm(case_.dem.gravity) * length;
  log_->info("  seepage: i = {:g} over L = {:.4g} m: {} at {:.5g} Pa above hydrostatic, {} at 0",
             stage.seepage->hydraulic_gradient, length, face_name(stage.seepage->inlet), pressure,
             face_name(stage.seepage->outlet));
  const int a = face_axis(stage.seepage->inlet);
  const double fluid_section = case_.fluid->domain.volume() / case_.fluid->domain.size()[a];
  if (std::abs(start.cross_section(a) / fluid_section - 1) > 0.01)
    log_->warn("  seepage: the specimen's cross-section ({:.4g} m2) differs from the fluid domain's ({:.4g} m2): "
               "the fluid does not see the DEM walls, so part of the flow bypasses the specimen",
               start.cross_section(a), fluid_section);
  return {{face_name(stage.seepage->inlet), pressure}};
}

void CoupledRun::run_stage(const StageSpec& stage, int index, const std::string& label, json& stage_summaries,
                           const json* resume) {
  log_->info("stage {} ({} s{}){}", label, stage.duration, stage.fluid ? ", with fluid" : "",
             resume ? fmt::format(": taken up at t = {:.6g} s", resume->at("time").get<double>()) : "");
  call(dem_, {protocol::command::kBeginStage, index});
  StageCursor cursor;
  cursor.start = resume ? resume->at("start").get<std::map<std::string, double>>() : dem_.last.values;
  const WallBox start = wall_box(cursor.start);
  if (stage.fluid) {
    call(cfd_, {protocol::command::kBeginStage, index, 0, "", json::object(), pressures_for(stage, start)});
    if (resume) call(cfd_, {protocol::command::kReadRestart, -1, 0, resume->at("fluid_state").get<std::string>()});
  } else {
    cfd_.last = {};
  }
  StageWalls walls(stage, start);
  const auto steps_of = [&](double seconds) {
    return std::max<std::int64_t>(1, std::llround(seconds / case_.dem.timestep));
  };
  const auto total = static_cast<std::int64_t>(std::llround(stage.duration / case_.dem.timestep));
  const auto output_every = steps_of(stage.output_interval), snapshot_every = steps_of(stage.snapshot_interval);
  if (resume) {
    take_up_stage(label, *resume, cursor, walls);
  } else {
    results_.begin_stage(label);
    snapshots_.begin_stage(results_.file(), results_.stage_group(), segment_.header().dem_time);
    dem_.busy_seconds = cfd_.busy_seconds = 0;
    // The first row is the state the stage starts from.
    call(dem_, {protocol::command::kReadContacts});
    append_row(stage, start, walls);
    if (snapshots_.none_yet()) snapshots_.write(segment_, stage.fluid);
    cursor.next_snapshot = snapshot_every;
    cursor.next_progress = total / 10;
  }
  const auto stage_start =
      std::chrono::steady_clock::now() - std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                             std::chrono::duration<double>(cursor.elapsed));
  // With nothing to exchange or control, the DEM runs from one output row to the next.
  const std::int64_t chunk = stage.fluid || walls.active() ? stage.coupling_interval : output_every;
  auto& done = cursor.done;
  auto next_live = std::chrono::steady_clock::now();
  for (bool settled = false; done < total && !settled;) {
    stop_if_signalled();
    const std::int64_t steps = std::min<std::int64_t>(chunk, total - done);
    const bool output_row =
        done + steps >= std::min(cursor.next_output, cursor.next_snapshot) || done + steps == total;
    call(dem_, {protocol::command::kAdvance, -1, steps});
    std::optional<WallBox> box;  // the walls as this interval left them
    if (walls.active() || output_row) box = wall_box(dem_.last.values);
    settled = walls.active() && walls.settled(*box, dem_.last.values.at("kinetic_energy"),
                                              dem_.last.values.at("solid_volume"));
    if (stage.fluid) call(cfd_, {protocol::command::kAdvance, -1, steps});
    check_interval(stage);
    if (walls.active()) {
      cursor.wall_motion = walls.update(*box, case_.exchange_time(stage));
      call(dem_, {protocol::command::kSetWallMotion, -1, 0, "", cursor.wall_motion});
    }
    done += steps;
    if (output_row || settled) {
      call(dem_, {protocol::command::kReadContacts});
      append_row(stage, *box, walls);
      if (done >= cursor.next_output) cursor.next_output += output_every;
      if (done >= cursor.next_snapshot || done == total || settled) {
        snapshots_.write(segment_, stage.fluid);
        cursor.next_snapshot += snapshot_every;
      }
    }
    if (done >= cursor.next_progress) {
      log_->info("  {}", progress(label, done, total, stage_start));
      cursor.next_progress += std::max<std::int64_t>(1, total / 10);
    } else if (live_->enabled() && std::chrono::steady_clock::now() > next_live) {
      live_->show(progress(label, done, total, stage_start));
      next_live = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
    }
    if (settled)
      log_->info("  {} settled at t = {:.4g} s (stress within {:.2g}, kinetic energy ratio below {:.2g})", label,
                 segment_.header().dem_time, stage.until->stress_tolerance, stage.until->kinetic_energy_ratio);
    const bool due = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint_).count() >=
                     case_.supervision.checkpoint_interval;
    if (done < total && !settled && (due || g_stop_signal)) {
      cursor.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_start).count();
      checkpoint_in_stage(label, stage, cursor, walls);
    }
  }
  if (walls.active()) call(dem_, {protocol::command::kSetWallMotion, -1, 0, "", walls.halt()});
  if (stage.fluid) results_.write_profiles(cfd_.last.profiles);
  json summary = results_.stage_summary();
  summary["wall_time"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_start).count();
  summary["dem_wall_time"] = dem_.busy_seconds;
  summary["fluid_wall_time"] = cfd_.busy_seconds;
  summary["steps"] = done;
  summary["ended_by"] = done < total ? "until" : "duration";
  if (stage.loading) summary["triaxial"] = triaxial_summary(results_);
  stage_summaries[label] = summary;
}

// Back where a checkpoint inside the stage left it: its rows and snapshots so far (later
// ones dropped), the erosion rate's last point, the servo's learnt state, the walls' motion.
void CoupledRun::take_up_stage(const std::string& label, const json& resume, StageCursor& cursor, StageWalls& walls) {
  cursor.done = resume.at("done");
  cursor.next_output = resume.at("next_output");
  cursor.next_snapshot = resume.at("next_snapshot");
  cursor.next_progress = resume.at("next_progress");
  cursor.wall_motion = resume.at("wall_motion");
  cursor.elapsed = resume.at("stage_wall_time");
  erosion_.resume_after(results_.resume_stage(label, resume.at("rows")));
  snapshots_.resume_stage(results_.file(), results_.stage_group(), resume.at("snapshots"));
  walls.restore(resume.at("walls"));
  if (!cursor.wall_motion.empty()) call(dem_, {protocol::command::kSetWallMotion, -1, 0, "", cursor.wall_motion});
  dem_.busy_seconds = resume.at("dem_wall_time");
  cfd_.busy_seconds = resume.at("fluid_wall_time");
  started_ -= std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(resume.at("run_wall_time").get<double>()));
}

// How far a stage is, how many grains are left, how long it took so far and will take
// (at its own pace; a stage that ends by its `until` rule ends sooner): logged every
// tenth of the stage, and on a terminal shown live in between.
std::string CoupledRun::progress(const std::string& label, std::int64_t done, std::int64_t total,
                                 std::chrono::steady_clock::time_point stage_start) const {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_start).count();
  const double left = done > 0 ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
  return fmt::format("{} {:3.0f} %  t = {:.4g} s  {} grains  {:.0f} s so far, about {:.0f} s to go", label,
                     100.0 * done / total, segment_.header().dem_time, segment_.header().live_count, elapsed, left);
}

// Each stage ends with a checkpoint of the DEM: branches start from one, and a run
// can be taken up again from it; it supersedes any checkpoint inside the stage.
void CoupledRun::checkpoint(const std::string& label) {
  call(dem_, {protocol::command::kWriteRestart, -1, 0, folder_.checkpoint(label).string()});
  fs::remove_all(folder_.stage_checkpoint());
  last_checkpoint_ = std::chrono::steady_clock::now();
}

// Every supervision.checkpoint_interval of wall time, and on SIGINT/SIGTERM: the DEM's
// restart, the fluid's state and the coupler's cursor, written into a fresh folder that
// then replaces the last one (renamed aside, never a moment without a whole one).
void CoupledRun::checkpoint_in_stage(const std::string& label, const StageSpec& stage, const StageCursor& cursor,
                                     const StageWalls& walls) {
  const fs::path dir = folder_.stage_checkpoint(), fresh = dir.string() + ".tmp", aside = dir.string() + ".old";
  fs::remove_all(fresh);
  fs::create_directories(fresh);
  call(dem_, {protocol::command::kWriteRestart, -1, 0, (fresh / "dem.restart").string()});
  if (stage.fluid) call(cfd_, {protocol::command::kWriteRestart, -1, 0, (fresh / "fluid.state").string()});
  const double run_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  write_json_atomically(fresh / "coupler.json",
                        {{"stage", label}, {"time", segment_.header().dem_time}, {"done", cursor.done},
                         {"next_output", cursor.next_output}, {"next_snapshot", cursor.next_snapshot},
                         {"next_progress", cursor.next_progress}, {"start", cursor.start},
                         {"wall_motion", cursor.wall_motion}, {"walls", walls.state()}, {"rows", results_.rows()},
                         {"snapshots", snapshots_.state()}, {"stage_wall_time", cursor.elapsed},
                         {"dem_wall_time", dem_.busy_seconds}, {"fluid_wall_time", cfd_.busy_seconds},
                         {"run_wall_time", run_wall}});
  fs::remove_all(aside);
  if (fs::exists(dir)) fs::rename(dir, aside);
  fs::rename(fresh, dir);
  fs::remove_all(aside);
  last_checkpoint_ = std::chrono::steady_clock::now();
  log_->info("  checkpoint inside {} at t = {:.6g} s", label, segment_.header().dem_time);
}

// The coupler's part of the newest whole checkpoint inside a stage, with its files'
// paths (a crash between the two renames leaves it aside).
std::optional<json> CoupledRun::stage_checkpoint_state() const {
  for (const fs::path& dir : {folder_.stage_checkpoint(), fs::path(folder_.stage_checkpoint().string() + ".old")}) {
    if (!fs::is_regular_file(dir / "coupler.json") || !fs::is_regular_file(dir / "dem.restart")) continue;
    json state = json::parse(std::ifstream(dir / "coupler.json"));
    state["dem_restart"] = (dir / "dem.restart").string();
    state["fluid_state"] = (dir / "fluid.state").string();
    return state;
  }
  return std::nullopt;
}

void CoupledRun::append_row(const StageSpec& stage, const WallBox& box, const StageWalls& walls) {
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  auto values = row(wall);
  record_specimen(box, segment_.slots(), segment_.capacity(), case_.dem, values);
  erosion_.record(values);
  if (stage.seepage) record_seepage(*stage.seepage, box, values);
  walls.record(box, values);
  check_blow_up(values, stage);
  results_.append(values);
}

void CoupledRun::shutdown() {
  for (Peer* p : {&dem_, &cfd_}) {
    if (!p->process) continue;
    try {
      call(*p, {protocol::command::kShutdown});
    } catch (const std::exception& e) {
      log_->warn("{} did not shut down cleanly: {}", p->process->name(), e.what());
    }
    p->process->stop(10);
  }
}

// The stages in the order they run: the shared ones, then the per-pressure ones once
// per confining pressure, each branch starting from the last shared stage's checkpoint.
struct PlannedStage {
  int index;                       // into the case's stages
  std::string label;               // its name in the results
  std::optional<double> pressure;  // the branch's confining pressure
  bool starts_branch = false;
};

std::vector<PlannedStage> plan(const Case& c) {
  std::vector<PlannedStage> out;
  const auto branch = static_cast<int>(c.branch_point()), count = static_cast<int>(c.stages.size());
  for (int i = 0; i < branch; ++i) out.push_back({i, c.stages[i].name, std::nullopt});
  for (double p : c.confining_pressures)
    for (int i = branch; i < count; ++i) out.push_back({i, branch_label(c.stages[i].name, p), p, i == branch});
  return out;
}

json CoupledRun::execute(json done) {
  start_peer(dem_, "dem_proc", "dem_proc", "dem", protocol::Role::Dem, case_.dem_process);
  if (any_fluid_stage(case_))
    start_peer(cfd_, "cfd_" + case_.fluid->solver, "cfd_" + case_.fluid->solver, "cfd", protocol::Role::Fluid,
               case_.fluid_process);
  call(dem_, {protocol::command::kReadState});
  const auto stages = plan(case_);
  // Resume after the last stage that both completed and left its checkpoint, inside the
  // next one when a checkpoint there is newer.
  std::size_t first = 0;
  while (first < stages.size() && done.contains(stages[first].label) &&
         fs::is_regular_file(folder_.checkpoint(stages[first].label)))
    ++first;
  json summaries = json::object();
  for (std::size_t i = 0; i < first; ++i) summaries[stages[i].label] = done[stages[i].label];
  std::optional<json> inside = stage_checkpoint_state();
  if (inside && (first == stages.size() || inside->at("stage") != stages[first].label)) inside.reset();
  if (inside) log_->info("resuming inside stage {} at t = {:.6g} s", stages[first].label, inside->at("time").get<double>());
  else if (first > 0) log_->info("resuming after stage {}", stages[first - 1].label);
  const std::string shared = case_.branch_point() > 0 ? case_.stages[case_.branch_point() - 1].name : "";
  for (std::size_t i = first; i < stages.size(); ++i) {
    const auto& planned = stages[i];
    const json* resume = i == first && inside ? &*inside : nullptr;
    // Every branch starts from the same state (the case reader makes sure a shared
    // stage comes first); a resumed run starts from the checkpoint it stopped after.
    if (resume) call(dem_, {protocol::command::kReadRestart, -1, 0, resume->at("dem_restart").get<std::string>()});
    else if (planned.starts_branch) call(dem_, {protocol::command::kReadRestart, -1, 0, folder_.checkpoint(shared).string()});
    else if (i == first && first > 0)
      call(dem_, {protocol::command::kReadRestart, -1, 0, folder_.checkpoint(stages[i - 1].label).string()});
    StageSpec stage = case_.stages[planned.index];
    if (planned.pressure) stage.servo->target_stress = *planned.pressure;
    run_stage(stage, planned.index, planned.label, summaries, resume);
    checkpoint(planned.label);
    stage_done_(summaries);
  }
  shutdown();
  return summaries;
}

std::shared_ptr<spdlog::logger> make_logger(const fs::path& file, bool truncate, std::shared_ptr<LiveLine> live) {
  auto console = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  console->set_pattern("[%H:%M:%S] %^%l%$ %v");
  auto above_live_line = std::make_shared<ConsoleAboveLiveLine>(console, std::move(live));
  auto to_file = std::make_shared<spdlog::sinks::basic_file_sink_mt>(file.string(), truncate);
  auto log = std::make_shared<spdlog::logger>("cfddem", spdlog::sinks_init_list{above_live_line, to_file});
  log->set_pattern("[%H:%M:%S] %^%l%$ %v");
  log->flush_on(spdlog::level::info);
  return log;
}

json findings_json(const std::vector<Finding>& findings) {
  json out = json::array();
  for (const auto& f : findings)
    out.push_back({{"name", f.name}, {"value", f.value}, {"limit", std::isinf(f.limit) ? json() : json(f.limit)},
                   {"ok", f.ok}, {"explanation", f.explanation}});
  return out;
}

void print_findings(const std::vector<Finding>& findings, spdlog::logger& log) {
  for (const auto& f : findings) {
    const auto limit = std::isinf(f.limit) ? std::string("no limit") : fmt::format("limit {:.3g}", f.limit);
    if (f.ok) log.info("{}: {:.3g} ({}) ok; {}", f.name, f.value, limit, f.explanation);
    else log.warn("{}: {:.3g} ({}) NOT OK; {}", f.name, f.value, limit, f.explanation);
  }
}

}  // namespace

int exec_script(const std::string& name, const std::vector<std::string>& arguments) {
  try {
    const std::string script = find_executable("cfddem_" + name + ".py").string();
    std::vector<char*> argv{const_cast<char*>(script.c_str())};
    for (const auto& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(script.c_str(), argv.data());
    std::fprintf(stderr, "error: could not start %s: %s\n", script.c_str(), std::strerror(errno));
  } catch (const CaseError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
  }
  return 2;
}

int check_case(const fs::path& case_path, const std::vector<std::string>& overrides) {
  try {
    const Case c = load_case(case_path, overrides);
    auto log = spdlog::stderr_color_mt("check");
    log->set_pattern("%^%l%$ %v");
    const auto findings = stability_report(c);
    print_findings(findings, *log);
    return std::all_of(findings.begin(), findings.end(), [](const Finding& f) { return f.ok; }) ? 0 : 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
}

namespace {

// Runs (or resumes) the case in its folder; summary.json is rewritten after every
// stage, so a run that dies keeps what it finished.
int execute_run(const Case& c, RunFolder& folder, const json& done, bool resuming) {
  auto live = std::make_shared<LiveLine>();
  auto log = make_logger(folder.logs() / "coupler.log", !resuming, live);
  log->info("{} {} in {}", resuming ? "resume" : "run", c.name, folder.root.string());
  const auto findings = stability_report(c);
  print_findings(findings, *log);

  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  adopt_orphans();
  json summary = {{"case", c.name}, {"stability", findings_json(findings)}, {"status", "running"}};
  const auto started = std::chrono::steady_clock::now();
  auto write_summary = [&](const json& stages) {
    summary["stages"] = stages;
    summary["wall_time"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    write_json_atomically(folder.summary(), summary);
  };
  auto fail = [&](const std::string& what) {
    log->error("{}", what);
    summary["status"] = g_stop_signal ? "interrupted" : "failed";
    summary["error"] = what;
    write_summary(summary.value("stages", json::object()));
    return 1;
  };
  int status = 0;
  try {
    CoupledRun run(c, folder, log, live, resuming, write_summary);
    const json stages = run.execute(done);
    summary["status"] = "completed";
    write_summary(stages);
  } catch (const std::exception& e) {
    status = fail(e.what());
  } catch (const H5::Exception& e) {  // HDF5's exceptions are not std::exceptions
    status = fail(fmt::format("{}: {}", folder.results().string(), e.getDetailMsg()));
  }
  live->clear();
  end_orphans(2.0);
  folder.remove_endpoints();
  log->info("{}: {} in {:.1f} s; results in {}", c.name, summary["status"].get<std::string>(),
            summary["wall_time"].get<double>(), folder.root.string());
  return status;
}

}  // namespace

int run_case(const fs::path& case_path, const RunOptions& options) {
  std::optional<Case> c;
  std::optional<RunFolder> folder;
  try {
    c = load_case(case_path, options.overrides);
    find_children(*c);
    folder.emplace(options.out.empty() ? fs::path("runs") / c->name : options.out);
    std::ofstream(folder->resolved_case()) << c->resolved_yaml;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  return execute_run(*c, *folder, json::object(), false);
}

int resume_run(const fs::path& run_folder) {
  std::optional<Case> c;
  std::optional<RunFolder> folder;
  json done = json::object();
  try {
    const fs::path summary = run_folder / "summary.json";
    // A coupler killed outright inside its first stage wrote no summary, but maybe a
    // checkpoint inside the stage.
    const bool inside_first_stage = !fs::is_regular_file(summary) &&
                                    (fs::is_directory(run_folder / "checkpoints/in_stage") ||
                                     fs::is_directory(run_folder / "checkpoints/in_stage.old"));
    if (!fs::is_regular_file(summary) && !inside_first_stage)
      throw CaseError(fmt::format("{}: no summary.json and no checkpoint here: not a run folder, or it stopped "
                                  "before its first checkpoint (run it again instead)", run_folder.string()));
    if (!inside_first_stage) {
      done = json::parse(std::ifstream(summary));
      if (done.value("status", "") == "completed")
        throw CaseError(fmt::format("{}: the run completed; nothing to resume", run_folder.string()));
      done = done.value("stages", json::object());
    }
    c = load_case(run_folder / "case.yaml");
    find_children(*c);
    folder.emplace(run_folder, RunFolder::Keep::Results);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  return execute_run(*c, *folder, done, true);
}

}  // namespace cfddem
