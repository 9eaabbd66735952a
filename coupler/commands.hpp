// `cfddem run`, `cfddem resume` and `cfddem check`.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "cfddem/models/registry.hpp"

namespace cfddem {

struct RunOptions {
  std::filesystem::path out;           // empty: runs/<case name>
  std::vector<std::string> overrides;  // key=value
  std::filesystem::path from;          // a run whose stage-end checkpoint this run starts from
  std::string from_stage;              // that stage's label
  std::string until;                   // the case's last stage to run (later ones skipped)
};

// Exit codes: 0 done, 1 the run failed or was interrupted, 2 bad input (nothing started).
int run_case(const std::filesystem::path& case_path, const RunOptions& options);
// `cfddem resume RUN_DIR`: continues an interrupted or failed run after the last stage
// that completed and left its checkpoint, with the folder's resolved case.
int resume_run(const std::filesystem::path& run_folder);
// Subcommands written in Python, installed beside cfddem as cfddem_<name>.py (`render`,
// `report`, `sweep`, ...). Replaces this process with the script.
int exec_script(const std::string& name, const std::vector<std::string>& arguments);
// The Python subcommands that parse their own arguments, {name: help}: the engine's
// (sweep, campaign) and those an application registers from its own file.
using ScriptCommands = Table<std::string>;
ScriptCommands& script_commands();
// Prints the case's stability figures and its cost estimate at the DEM rates of
// `rates` (a rate file; empty: the default one, cost_estimate.hpp).
int check_case(const std::filesystem::path& case_path, const std::vector<std::string>& overrides,
               const std::filesystem::path& rates = {});

// `cfddem check --stage-settings`: {stage label: {settings: stage_settings, particles:
// the case's}} of the case's plan, as JSON.
int print_stage_settings(const std::filesystem::path& case_path, const std::vector<std::string>& overrides);

}  // namespace cfddem
