#include "stage_checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include "results.hpp"

namespace fs = std::filesystem;

namespace cfddem {

void StageCursor::save(nlohmann::ordered_json& out) const {
  out["done"] = done;
  out["next_output"] = next_output;
  out["next_snapshot"] = next_snapshot;
  out["next_progress"] = next_progress;
  out["start"] = start;
  out["wall_motion"] = wall_motion;
  out["stage_wall_time"] = elapsed;
}

StageCursor StageCursor::load(const nlohmann::json& in) {
  StageCursor c;
  c.done = in.at("done");
  c.next_output = in.at("next_output");
  c.next_snapshot = in.at("next_snapshot");
  c.next_progress = in.at("next_progress");
  c.start = in.at("start").get<std::map<std::string, double>>();
  c.wall_motion = in.at("wall_motion");
  c.elapsed = in.at("stage_wall_time");
  return c;
}

void StageCheckpoint::write(const std::function<void(const fs::path& dir)>& write_processes,
                            const nlohmann::ordered_json& coupler) const {
  const fs::path dir = folder_.stage_checkpoint(), fresh = dir.string() + ".tmp", aside = dir.string() + ".old";
  fs::remove_all(fresh);
  fs::create_directories(fresh);
  write_processes(fresh);
  write_json_atomically(fresh / "coupler.json", coupler);
  fs::remove_all(aside);
  if (fs::exists(dir)) fs::rename(dir, aside);
  fs::rename(fresh, dir);
  fs::remove_all(aside);
}

// A crash between the two renames leaves the newest one aside.
std::optional<nlohmann::json> StageCheckpoint::newest() const {
  for (const fs::path& dir : {folder_.stage_checkpoint(), fs::path(folder_.stage_checkpoint().string() + ".old")}) {
    if (!fs::is_regular_file(dir / "coupler.json") || !fs::is_regular_file(dir / "dem.restart")) continue;
    nlohmann::json state = nlohmann::json::parse(std::ifstream(dir / "coupler.json"));
    state["dem_restart"] = (dir / "dem.restart").string();
    state["fluid_state"] = (dir / "fluid.state").string();
    return state;
  }
  return std::nullopt;
}

void StageCheckpoint::remove() const { fs::remove_all(folder_.stage_checkpoint()); }

namespace {

// The largest checkpoint in the folder [bytes]: a stage-end one (restart and tallies) or
// the folder of one inside a stage.
std::uintmax_t largest_checkpoint(const RunFolder& folder) {
  std::map<std::string, std::uintmax_t> sizes;
  for (const auto& entry : fs::recursive_directory_iterator(folder.checkpoints())) {
    if (!entry.is_regular_file()) continue;
    const auto relative = fs::relative(entry.path(), folder.checkpoints());
    // in_stage/* together; a stage's X.restart with its X.restart.json.
    const std::string key = relative.has_parent_path() ? relative.begin()->string()
                                                       : relative.string().substr(0, relative.string().find(".restart"));
    sizes[key] += entry.file_size();
  }
  std::uintmax_t largest = 0;
  for (const auto& [name, size] : sizes) largest = std::max(largest, size);
  return largest;
}

}  // namespace

void DiskGuard::checkpoint_written() { largest_checkpoint_ = largest_checkpoint(folder_); }

void DiskGuard::require_room() const {
  constexpr std::uintmax_t kRowsReserve = 4'000'000;
  const std::uintmax_t needed = largest_checkpoint_ + kRowsReserve, free = fs::space(folder_.root).available;
  if (free >= needed) return;
  throw std::runtime_error(fmt::format("{}: {:.2f} MB free on its disk, less than the {:.2f} MB of its largest "
                                       "checkpoint and the next rows: stopped before writing them (free some "
                                       "space, then `cfddem resume {}`)",
                                       folder_.root.string(), free / 1e6, needed / 1e6, folder_.root.string()));
}

}  // namespace cfddem
