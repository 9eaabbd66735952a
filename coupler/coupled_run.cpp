#include "coupled_run.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cstring>
#include <utility>

#include "cost_estimate.hpp"
#include "stage_plan.hpp"
#include "stop_signals.hpp"

namespace fs = std::filesystem;

namespace cfddem {

namespace {
using Clock = std::chrono::steady_clock;
using json = CoupledRun::json;

// Which of a stage's first `rows` rows a damaged results file lost, and in how many
// columns; empty when it lost none.
std::string lost_rows(const Results& results, const std::string& stage, std::size_t rows) {
  const auto columns = results.stored_rows(stage);
  std::size_t first = columns.empty() ? 0 : rows, short_columns = 0;
  for (const auto& [name, stored] : columns)
    if (stored < rows) first = std::min(first, stored), ++short_columns;
  if (first >= rows) return "";
  return fmt::format("rows {}-{} of {} were lost in {} with a damaged results.h5 (kept as {})", first, rows - 1, rows,
                     columns.empty() ? "every column" : fmt::format("{} of its {} columns", short_columns, columns.size()),
                     results.rebuilt()->kept_as.filename().string());
}

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

// The contact coefficients LIGGGHTS held per pair of groups as the stage began
// ({friction: {"a-b": mu}, rolling_friction: {...}}), from dem_proc's contact.* values.
json held_contacts(const std::map<std::string, double>& start) {
  json out = json::object();
  const std::string prefix = "contact.";
  for (const auto& [key, value] : start) {
    if (key.rfind(prefix, 0) != 0) continue;
    const auto dot = key.find('.', prefix.size());
    if (dot == std::string::npos) continue;
    out[key.substr(prefix.size(), dot - prefix.size())][key.substr(dot + 1)] = value;
  }
  return out;
}

// What the stage cost (the expected cost is put beside it, commands.cpp).
json measured_cost(const Case& c, const StageSpec& spec, const json& summary) {
  const int cores = stage_cores(c, spec);
  return {{"core_hours", summary.at("wall_time").get<double>() * cores / 3600},
          {"cores", cores},
          {"length", summary.at("steps").get<double>() * spec.dem.timestep}};
}
}  // namespace

struct CoupledRun::Stage {
  const StageSpec& spec;
  std::string label;
  StageCursor cursor;
  StageActionList actions;
  std::int64_t total, output_every, snapshot_every;
  std::int64_t chunk;  // DEM steps per call: the coupling interval, or one output row to the next
  Clock::time_point started = Clock::now(), next_live = Clock::now();
  bool settled = false;
  std::string ended_by = "duration";  // or the stage action whose rule ended it
  nlohmann::json next_motion = nlohmann::json::object();  // the walls' motion the next advance carries
  std::vector<std::string> warnings;   // for its summary
};

CoupledRun::CoupledRun(const Case& c, const RunFolder& folder, std::shared_ptr<spdlog::logger> log,
                       std::shared_ptr<LiveLine> live, bool resuming, std::function<void(const json&)> stage_done)
    : case_(c),
      folder_(folder),
      log_(std::move(log)),
      live_(std::move(live)),
      segment_(c.transport.kind == "tcp"
                   ? Segment::create_private(c.segment_slots(), c.segment_cells())
                   : Segment::create(folder.segment_name(), c.segment_slots(), c.segment_cells())),
      guard_(folder.segment_name()),
      results_(folder.results(), resuming),
      peers_(c, folder, segment_),
      stage_done_(std::move(stage_done)) {}

double CoupledRun::wall_seconds_since(Clock::time_point t) const {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

void CoupledRun::stop_if_signalled() const {
  if (const int sig = stop_signals::last())
    throw std::runtime_error(
        fmt::format("stopped by signal {} ({}) at t = {:.6g} s; `cfddem resume {}` continues "
                    "from its last checkpoint",
                    sig, strsignal(sig), segment_.header().dem_time, folder_.root.string()));
}

json CoupledRun::execute(json done) {
  peers_.start();
  peers_.call(peers_.dem, protocol::Request::read_state());
  const auto stages = plan(case_);
  // Resume after the last stage that both completed and left its checkpoint, inside the
  // next one when a checkpoint there is newer.
  const std::size_t first = first_to_run(
      stages, done, [&](const std::string& label) { return fs::is_regular_file(folder_.checkpoint(label)); });
  json summaries = json::object();
  for (std::size_t i = 0; i < first; ++i) summaries[stages[i].label] = done[stages[i].label];
  std::optional<nlohmann::json> inside = stage_checkpoint_.newest();
  if (inside && (first == stages.size() || inside->at("stage") != stages[first].label)) inside.reset();
  if (inside)
    log_->info("resuming inside stage {} at t = {:.6g} s", stages[first].label, inside->at("time").get<double>());
  else if (first > 0)
    log_->info("resuming after stage {}", stages[first - 1].label);
  if (results_.rebuilt()) report_damage(stages, first, summaries);
  for (std::size_t i = first; i < stages.size(); ++i) {
    const nlohmann::json* taken_up = i == first && inside ? &*inside : nullptr;
    if (taken_up)
      peers_.call(peers_.dem, protocol::Request::read_restart(taken_up->at("dem_restart").get<std::string>()));
    else if (const auto from = starts_from(case_, stages, i, first))
      peers_.call(peers_.dem, protocol::Request::read_restart(folder_.checkpoint(*from).string()));
    disk_.require_room();
    const StageSpec spec = planned_spec(case_, stages[i]);
    auto& summary = summaries[stages[i].label] = run_stage(spec, stages[i].index, stages[i].label, taken_up);
    summary["cost"] = measured_cost(case_, spec, summary);
    // What a reader needs to place the stage without parsing its label.
    summary["stage"] = case_.stages[stages[i].index].name;
    // The branch's value, under the planned list's name.
    if (stages[i].branch_value) summary["confining_pressure"] = *stages[i].branch_value;
    // Each stage ends with a checkpoint of the DEM: branches start from one, and a run
    // can be taken up again from it; it supersedes any checkpoint inside the stage.
    disk_.require_room();
    peers_.call(peers_.dem, protocol::Request::write_restart(folder_.checkpoint(stages[i].label).string()));
    stage_checkpoint_.remove();
    checkpoint_written();
    stage_done_(summaries);
  }
  peers_.shutdown(*log_);
  return summaries;
}

json CoupledRun::run_stage(const StageSpec& spec, int index, const std::string& label, const nlohmann::json* resume) {
  log_->info("stage {} ({} s{}){}", label, spec.duration, spec.fluid ? ", with fluid" : "",
             resume ? fmt::format(": taken up at t = {:.6g} s", resume->at("time").get<double>()) : "");
  Stage stage = begin_stage(spec, index, label, resume);
  while (stage.cursor.done < stage.total && !stage.settled) {
    stop_if_signalled();
    stage.settled = run_interval(stage);
    report_progress(stage);
    const bool due = wall_seconds_since(last_checkpoint_) >= case_.supervision.checkpoint_interval;
    if (stage.cursor.done < stage.total && !stage.settled && (due || stop_signals::last())) {
      stage.cursor.elapsed = wall_seconds_since(stage.started);
      checkpoint_in_stage(stage);
    }
  }
  return finish(stage);
}

// The processes begin the stage; the coupler's side starts from the state they are in
// (or, taken up, from where a checkpoint inside the stage left it).
CoupledRun::Stage CoupledRun::begin_stage(const StageSpec& spec, int index, const std::string& label,
                                          const nlohmann::json* resume) {
  // The stage's DEM settings as planned: a branch's are those at its own pressure.
  peers_.call(peers_.dem, protocol::Request::begin_stage(index, {}, dem_settings(spec.dem)));
  StageCursor cursor = resume ? StageCursor::load(*resume) : StageCursor{};
  if (!resume) cursor.start = peers_.dem.last.values;
  const WallBox start = wall_box(observables::read_dem_state(cursor.start, case_.dem.particles));
  StageActionList actions({case_, spec, start, *log_});
  if (spec.fluid) {
    peers_.call(peers_.fluid, protocol::Request::begin_stage(index, actions.fluid_pressures(), {},
                                                             protocol::wall_planes(start.bounds)));
    if (resume)
      peers_.call(peers_.fluid, protocol::Request::read_restart(resume->at("fluid_state").get<std::string>()));
  } else {
    peers_.fluid.last = {};
  }
  const auto steps_of = [&](double s) { return std::max<std::int64_t>(1, std::llround(s / spec.dem.timestep)); };
  Stage stage{spec,
              label,
              cursor,
              std::move(actions),
              std::llround(spec.duration / spec.dem.timestep),
              steps_of(spec.output_interval),
              steps_of(spec.snapshot_interval),
              0};
  // With nothing to exchange or control, the DEM runs from one output row to the next.
  stage.chunk = spec.fluid || stage.actions.moves_walls() ? spec.coupling_interval : stage.output_every;
  if (resume) {
    take_up(stage, *resume);
    return stage;
  }
  results_.begin_stage(label);
  snapshots_.begin_stage(results_.file(), results_.stage_group(), segment_.header().dem_time);
  peers_.dem.busy_seconds = peers_.fluid.busy_seconds = 0;
  // The first row is the state the stage starts from.
  peers_.call(peers_.dem, protocol::Request::read_contacts());
  append_row(stage, start);
  if (snapshots_.none_yet()) snapshots_.write(segment_, spec.fluid);
  stage.cursor.next_snapshot = stage.snapshot_every;
  stage.cursor.next_progress = stage.total / 10;
  return stage;
}

// A damaged results file was taken up in a copy of what could be read: what it lost goes
// in the log, and the rows each finished stage lost in that stage's warnings.
void CoupledRun::report_damage(const std::vector<PlannedStage>& stages, std::size_t first, json& summaries) {
  const auto& rebuilt = *results_.rebuilt();
  log_->warn("{} could not be read whole: kept as {}; the run goes on in a copy of what could be read. Unreadable: {}",
             folder_.results().string(), rebuilt.kept_as.string(), fmt::join(rebuilt.unreadable, "; "));
  for (std::size_t i = 0; i < first; ++i) {
    auto& summary = summaries[stages[i].label];
    const std::string lost = lost_rows(results_, stages[i].label, summary.value("rows", std::size_t{0}));
    if (lost.empty()) continue;
    summary["warnings"].push_back(lost);
    log_->warn("stage {}: {}", stages[i].label, lost);
  }
}

// Back where a checkpoint inside the stage left it: its rows and snapshots so far (later
// ones dropped; rows a damaged file lost are NaN), the actions' state, the walls' motion.
void CoupledRun::take_up(Stage& stage, const nlohmann::json& resume) {
  const std::size_t rows = resume.at("rows");
  if (const auto lost = results_.rebuilt() ? lost_rows(results_, stage.label, rows) : ""; !lost.empty()) {
    stage.warnings.push_back(fmt::format("of the rows before its checkpoint, {}; they are NaN", lost));
    log_->warn("stage {}: {}", stage.label, stage.warnings.back());
  }
  results_.resume_stage(stage.label, rows);
  snapshots_.resume_stage(results_.file(), results_.stage_group(), resume.at("snapshots"));
  stage.actions.restore(resume.at("actions"));
  stage.next_motion = stage.cursor.wall_motion;
  peers_.dem.busy_seconds = resume.at("dem_wall_time");
  peers_.fluid.busy_seconds = resume.at("fluid_wall_time");
  started_ -= seconds(resume.at("run_wall_time").get<double>());
  stage.started = Clock::now() - seconds(stage.cursor.elapsed);
}

// One coupling interval: the DEM advances (with the walls' motion for it), the walls' rule
// is checked, the fluid follows, the watchdog looks, the walls' next motion is worked out
// (it rides on the next advance), and a row is written when due.
// Returns whether the stage's `until` rule has ended it.
bool CoupledRun::run_interval(Stage& stage) {
  auto& cursor = stage.cursor;
  const std::int64_t steps = std::min<std::int64_t>(stage.chunk, stage.total - cursor.done);
  const bool output_row =
      cursor.done + steps >= std::min(cursor.next_output, cursor.next_snapshot) || cursor.done + steps == stage.total;
  peers_.call(peers_.dem, protocol::Request::advance(steps, steps * stage.spec.dem.timestep,
                                                     std::exchange(stage.next_motion, nlohmann::json::object())));
  const auto dem = peers_.dem_state();
  const WallBox box = wall_box(dem);  // the walls as this interval left them
  std::string why;
  const bool settled = stage.actions.ends_stage({box, dem, nullptr}, stage.ended_by, why);
  std::optional<observables::FluidState> fluid;
  if (stage.spec.fluid) {
    peers_.call(peers_.fluid, protocol::Request::advance(steps, steps * stage.spec.dem.timestep, nlohmann::json::object(),
                                                         protocol::wall_planes(box.bounds)));
    fluid = peers_.fluid_state();
  }
  watchdog_.check_interval(stage.spec, stage.actions.wall_speed(), dem, fluid ? &*fluid : nullptr, segment_);
  if (stage.actions.moves_walls())
    stage.next_motion = cursor.wall_motion = stage.actions.move_walls(box, case_.exchange_time(stage.spec));
  cursor.done += steps;
  if (output_row || settled) output(stage, box, settled);
  if (settled)
    log_->info("  {} ended by its {} rule at t = {:.4g} s ({})", stage.label, stage.ended_by,
               segment_.header().dem_time, why);
  return settled;
}

// A row, with the contacts, and a snapshot when one is due.
void CoupledRun::output(Stage& stage, const WallBox& box, bool settled) {
  auto& cursor = stage.cursor;
  peers_.call(peers_.dem, protocol::Request::read_contacts());
  append_row(stage, box);
  if (cursor.done >= cursor.next_output) cursor.next_output += stage.output_every;
  if (cursor.done >= cursor.next_snapshot || cursor.done == stage.total || settled) {
    snapshots_.write(segment_, stage.spec.fluid);
    cursor.next_snapshot += stage.snapshot_every;
  }
}

// Logged every tenth of the stage, and on a terminal shown live in between.
void CoupledRun::report_progress(Stage& stage) {
  if (stage.cursor.done >= stage.cursor.next_progress) {
    log_->info("  {}", progress(stage));
    stage.cursor.next_progress += std::max<std::int64_t>(1, stage.total / 10);
  } else if (live_->enabled() && Clock::now() > stage.next_live) {
    live_->show(progress(stage));
    stage.next_live = Clock::now() + std::chrono::milliseconds(500);
  }
}

// How far a stage is, how many grains are left, how long it took so far and will take
// (at its own pace; a stage that ends by its `until` rule ends sooner).
std::string CoupledRun::progress(const Stage& stage) const {
  const auto done = stage.cursor.done, total = stage.total;
  const double elapsed = wall_seconds_since(stage.started);
  const double left = done > 0 ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
  return fmt::format("{} {:3.0f} %  t = {:.4g} s  {} grains  {:.0f} s so far, about {:.0f} s to go", stage.label,
                     100.0 * done / total, segment_.header().dem_time, segment_.header().live_count, elapsed, left);
}

json CoupledRun::finish(const Stage& stage) {
  if (stage.actions.moves_walls())
    peers_.call(peers_.dem, protocol::Request::set_wall_motion(stage.actions.halt_walls()));
  if (stage.spec.fluid) results_.write_profiles(peers_.fluid.last.profiles);
  json summary = results_.stage_summary();
  summary["wall_time"] = wall_seconds_since(stage.started);
  summary["dem_wall_time"] = peers_.dem.busy_seconds;
  summary["fluid_wall_time"] = peers_.fluid.busy_seconds;
  summary["steps"] = stage.cursor.done;
  // What the stage ran at: a stiffness number gives each branch its own.
  summary["youngs_modulus"] = stage.spec.dem.youngs_modulus;
  summary["timestep"] = stage.spec.dem.timestep;
  summary["ended_by"] = stage.ended_by;
  summary["contacts"] = held_contacts(stage.cursor.start);
  if (!stage.warnings.empty()) summary["warnings"] = stage.warnings;
  stage.actions.summarise(results_, summary);
  return summary;
}

// The peers' values, what the segment and the walls say, each stage feature's columns.
void CoupledRun::append_row(Stage& stage, const WallBox& box) {
  Observables row;
  for (const auto& [k, v] : peers_.dem.last.values) row[observables::dem_column(k)] = v;
  for (const auto& [k, v] : peers_.fluid.last.values) row[observables::fluid_column(k)] = v;
  record_particles(segment_, row);
  row["time"] = segment_.header().dem_time;
  row["wall_time"] = wall_seconds_since(started_);
  record_specimen(box, segment_, case_.dem, row);
  const Layers layers = measure_layers(box, segment_, case_.dem);
  record_layers(layers, row);
  const auto dem = peers_.dem_state();
  std::optional<observables::FluidState> fluid;
  if (stage.spec.fluid) fluid = peers_.fluid_state();
  stage.actions.record({box, dem, fluid ? &*fluid : nullptr, &segment_, &layers}, row);
  watchdog_.check_row(row, stage.spec, segment_.header().dem_time);
  disk_.require_room();
  results_.append(row);
}

// Every supervision.checkpoint_interval of wall time, and on SIGINT/SIGTERM: the DEM's
// restart, the fluid's state and the coupler's cursor.
void CoupledRun::checkpoint_in_stage(const Stage& stage) {
  disk_.require_room();
  json coupler = {{"stage", stage.label}, {"time", segment_.header().dem_time}};
  stage.cursor.save(coupler);
  coupler["actions"] = stage.actions.state();
  coupler["rows"] = results_.rows();
  coupler["snapshots"] = snapshots_.state();
  coupler["dem_wall_time"] = peers_.dem.busy_seconds;
  coupler["fluid_wall_time"] = peers_.fluid.busy_seconds;
  coupler["run_wall_time"] = wall_seconds_since(started_);
  stage_checkpoint_.write(
      [&](const fs::path& dir) {
        peers_.call(peers_.dem, protocol::Request::write_restart((dir / "dem.restart").string()));
        if (stage.spec.fluid)
          peers_.call(peers_.fluid, protocol::Request::write_restart((dir / "fluid.state").string()));
      },
      coupler);
  checkpoint_written();
  log_->info("  checkpoint inside {} at t = {:.6g} s", stage.label, segment_.header().dem_time);
}

void CoupledRun::checkpoint_written() {
  last_checkpoint_ = Clock::now();
  disk_.checkpoint_written();
}

}  // namespace cfddem
