// A run that starts from another run's stage-end checkpoint (`cfddem run CASE --from RUN
// --stage LABEL`): the specimen is prepared once, and each variant changes only the
// stages after it, so the specimen is not what differs between them.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cfddem/case/case.hpp"
#include "run_folder.hpp"

namespace cfddem {

// The stages of another run a new one starts after: their labels in the case's plan up to
// and including the one asked for, and their summaries (as a resumed run's `done`).
struct StartingPoint {
  std::filesystem::path source;
  std::vector<std::string> labels;
  nlohmann::ordered_json done;
};

// Throws CaseError when `source` did not complete the case's stages up to `stage` (a label
// of its plan) with their checkpoints, or holds another specimen (particle groups or DEM
// domain differ from `c`'s). Reads only.
StartingPoint starting_point(const Case& c, const std::filesystem::path& source, const std::string& stage);

// Puts into `folder` what the source had of those stages: the stage-end checkpoints, and
// their series and snapshots in results.h5.
void take_up(const StartingPoint& start, const RunFolder& folder);

}  // namespace cfddem
