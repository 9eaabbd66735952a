// One coupled run: the stage plan carried out over the child processes, interval by
// interval, with its rows, snapshots, checkpoints and summaries.
#pragma once

#include <spdlog/logger.h>

#include <chrono>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cfddem/case/case.hpp"
#include "cfddem/wire/segment.hpp"
#include "live_line.hpp"
#include "peers.hpp"
#include "results.hpp"
#include "run_folder.hpp"
#include "snapshots.hpp"
#include "specimen.hpp"
#include "stage_action.hpp"
#include "stage_checkpoint.hpp"
#include "stage_plan.hpp"
#include "watchdog.hpp"

namespace cfddem {

class CoupledRun {
 public:
  using json = nlohmann::ordered_json;
  // `stage_done` is called with the summaries of every stage so far after each stage.
  CoupledRun(const Case& c, const RunFolder& folder, std::shared_ptr<spdlog::logger> log,
             std::shared_ptr<LiveLine> live, bool resuming, std::function<void(const json&)> stage_done);

  // Runs the plan from its first stage without a checkpoint among `done` (the stage
  // summaries of an earlier, interrupted run of this folder; empty for a new run).
  json execute(json done);

 private:
  struct Stage;  // a stage under way
  // `resume`: the coupler's part of a checkpoint inside this stage, to take it up from.
  json run_stage(const StageSpec& spec, int index, const std::string& label, const nlohmann::json* resume);
  Stage begin_stage(const StageSpec& spec, int index, const std::string& label, const nlohmann::json* resume);
  void take_up(Stage& stage, const nlohmann::json& resume);
  void report_damage(const std::vector<PlannedStage>& stages, std::size_t first, json& summaries);
  bool run_interval(Stage& stage);
  void output(Stage& stage, const WallBox& box, bool settled);
  void report_progress(Stage& stage);
  json finish(const Stage& stage);
  void append_row(Stage& stage, const WallBox& box);
  void checkpoint_in_stage(const Stage& stage);
  void checkpoint_written();  // the clock of the next one, and the disk guard's estimate
  void stop_if_signalled() const;
  std::string progress(const Stage& stage) const;
  double wall_seconds_since(std::chrono::steady_clock::time_point t) const;

  const Case& case_;
  const RunFolder& folder_;
  std::shared_ptr<spdlog::logger> log_;
  std::shared_ptr<LiveLine> live_;
  Segment segment_;
  SegmentGuard guard_;
  Results results_;
  Snapshots snapshots_{case_, folder_.snapshot_index()};
  Peers peers_;
  Watchdog watchdog_{case_};
  StageCheckpoint stage_checkpoint_{folder_};
  DiskGuard disk_{folder_};
  std::function<void(const json&)> stage_done_;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_checkpoint_ = started_;
};

}  // namespace cfddem
