// cfddem: the coupled CFD-DEM driver.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "stop_signals.hpp"

// A run has released all it holds when its command returns (children ended, segment and
// sockets removed, files closed, log flushed here): the process ends without the
// libraries' exit handlers, since HDF5's crashes on a file whose close failed (a full
// disk).
namespace {
[[noreturn]] void leave(int status) {
  spdlog::shutdown();
  std::fflush(nullptr);
  std::_Exit(status);
}

// Subcommands written in Python (cfddem::script_commands) parse their own arguments.
std::vector<CLI::App*> add_script_commands(CLI::App& app) {
  std::vector<CLI::App*> out;
  for (const auto& [name, help] : cfddem::script_commands().entries()) {
    auto* sub = app.add_subcommand(name, help);
    sub->prefix_command();
    sub->set_help_flag();  // --help is the script's own
    out.push_back(sub);
  }
  return out;
}

// `--set key=value`, repeatable, for `run` and `check`.
void add_overrides(CLI::App* sub, std::vector<std::string>& overrides) {
  sub->add_option("--set", overrides, "override a case key: key.sub=value (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

CLI::App* add_run_command(CLI::App& app, std::string& case_path, cfddem::RunOptions& options) {
  auto* run = app.add_subcommand("run", "run a case");
  run->add_option("case", case_path, "case file (YAML)")->required();
  run->add_option("--out", options.out, "run folder (default runs/<case name>)");
  add_overrides(run, options.overrides);
  auto* from = run->add_option("--from", options.from,
                               "start from this run's checkpoint at the end of --stage (the same specimen; "
                               "the case's settings apply from the next stage on)");
  run->add_option("--stage", options.from_stage, "the stage of --from to start after (its label, e.g. prepare)")
      ->needs(from);
  from->needs("--stage");
  run->add_option("--until", options.until,
                  "run the case's stages up to this one (its name) and skip the later ones, e.g. --from a "
                  "prepared specimen --stage prepare --until seepage");
  return run;
}

struct CheckOptions {
  std::string rates;
  bool stage_settings = false;
};

void add_check_command(CLI::App& app, std::string& case_path, std::vector<std::string>& overrides,
                       CheckOptions& check_options) {
  auto* check = app.add_subcommand("check", "validate a case and print its stability figures");
  check->add_option("case", case_path, "case file (YAML)")->required();
  add_overrides(check, overrides);
  check->add_option("--rates", check_options.rates,
                    "DEM rate file for the cost estimate (default $CFDDEM_RATES or ~/.local/share/cfddem/rates.json, "
                    "written by scripts/measure_rates.py)");
  check->add_flag("--stage-settings", check_options.stage_settings,
                  "print instead, as JSON, each planned stage's settings that decide how long it runs, and the "
                  "particles (what the rate file's stage lengths are matched by; scripts/measure_rates.py)");
}

}  // namespace

int main(int argc, char** argv) {
  cfddem::stop_signals::ignore_broken_pipes();
  CLI::App app{"cfddem: coupled CFD-DEM simulations (LIGGGHTS with a native or an OpenFOAM fluid solver)"};
  app.require_subcommand(1);
  std::string case_path, run_folder;
  cfddem::RunOptions options;
  CheckOptions check_options;
  auto* run = add_run_command(app, case_path, options);
  auto* resume = app.add_subcommand("resume", "continue an interrupted or failed run from its last stage checkpoint");
  resume->add_option("run_folder", run_folder, "the run's folder")->required();
  add_check_command(app, case_path, options.overrides, check_options);
  auto* render = app.add_subcommand("render", "pictures of a run from its snapshots, into RUN_FOLDER/pictures");
  render->add_option("run_folder", run_folder, "the run's folder")->required();
  auto* report = app.add_subcommand(
      "report", "an HTML report of a run or a campaign into FOLDER/report (index.html; cfddem run writes it too)");
  report->add_option("folder", run_folder, "a run's folder, or a campaign's")->required();
  const auto script_commands = add_script_commands(app);

  CLI11_PARSE(app, argc, argv);
  // The commands end their own failures in order; this is the last guard against
  // std::terminate on anything they let through.
  try {
    if (*run) leave(cfddem::run_case(case_path, options));
    if (*resume) leave(cfddem::resume_run(run_folder));
    if (*render) return cfddem::exec_script("render", {run_folder});
    if (*report) return cfddem::exec_script("report", {run_folder});
    for (auto* sub : script_commands)
      if (*sub) return cfddem::exec_script(sub->get_name(), sub->remaining());
    if (check_options.stage_settings) return cfddem::print_stage_settings(case_path, options.overrides);
    return cfddem::check_case(case_path, options.overrides, check_options.rates);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
