// A checkpoint inside a stage: a folder of the DEM's restart (dem.restart), the fluid's
// state (fluid.state, stages with fluid) and the coupler's cursor (coupler.json),
// written whole under a temporary name and then put in place of the last one, so that
// there is never a moment without a whole one.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "run_folder.hpp"

namespace cfddem {

// Where a stage is: the loop's counters and the walls' start and last motion, which a
// checkpoint inside the stage keeps beside the processes' own state.
struct StageCursor {
  std::int64_t done = 0, next_output = 0, next_snapshot = 0, next_progress = 0;
  std::map<std::string, double> start;                    // dem_proc's values as the stage began
  nlohmann::json wall_motion = nlohmann::json::object();  // the walls' velocities sent last
  double elapsed = 0;                                     // the stage's wall time before this process took it up [s]

  // The cursor as coupler.json keeps it, and back.
  void save(nlohmann::ordered_json& out) const;
  static StageCursor load(const nlohmann::json& in);
};

class StageCheckpoint {
 public:
  explicit StageCheckpoint(const RunFolder& folder) : folder_(folder) {}
  // `write_processes(dir)` has the processes write their files into the new folder;
  // `coupler` becomes its coupler.json.
  void write(const std::function<void(const std::filesystem::path& dir)>& write_processes,
             const nlohmann::ordered_json& coupler) const;
  // The coupler's part of the newest whole checkpoint, with its files' paths
  // (dem_restart, fluid_state); none when there is none.
  std::optional<nlohmann::json> newest() const;
  // A stage-end checkpoint supersedes it.
  void remove() const;

 private:
  const RunFolder& folder_;
};

// Room on the run folder's disk. Before a row, a checkpoint or a stage is written the run
// needs as much free space as its largest checkpoint (the estimate of the next one) and a
// reserve for the rows (HDF5 grows its file a chunk of every column at a time); else it
// stops with a message instead of writing half a checkpoint or a results file that no
// longer closes. A disk that fills up from elsewhere within one row can still damage
// results.h5, which a resume then rebuilds (results_salvage.hpp). The checkpoints are
// measured when one has been written, not every row.
class DiskGuard {
 public:
  explicit DiskGuard(const RunFolder& folder) : folder_(folder) { checkpoint_written(); }
  void checkpoint_written();
  // Throws with what is missing and how to go on.
  void require_room() const;

 private:
  const RunFolder& folder_;
  std::uintmax_t largest_checkpoint_ = 0;  // [bytes]
};

}  // namespace cfddem
