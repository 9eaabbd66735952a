#include "stage_checkpoint.hpp"

#include <fstream>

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

}  // namespace cfddem
