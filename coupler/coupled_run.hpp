// `cfddem run`, `cfddem resume` and `cfddem check`.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace cfddem {

struct RunOptions {
  std::filesystem::path out;             // empty: runs/<case name>
  std::vector<std::string> overrides;    // key=value
};

// Exit codes: 0 done, 1 the run failed or was interrupted, 2 bad input (nothing started).
int run_case(const std::filesystem::path& case_path, const RunOptions& options);
// `cfddem resume RUN_DIR`: continues an interrupted or failed run after the last stage
// that completed and left its checkpoint, with the folder's resolved case.
int resume_run(const std::filesystem::path& run_folder);
// `cfddem render RUN_FOLDER`: pictures from the run's snapshots (render.py, beside cfddem).
int render_run(const std::filesystem::path& run_folder);
int check_case(const std::filesystem::path& case_path, const std::vector<std::string>& overrides);

}  // namespace cfddem
