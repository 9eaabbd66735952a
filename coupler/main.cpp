// cfddem: the coupled CFD-DEM driver.
#include <CLI/CLI.hpp>

#include "coupled_run.hpp"

int main(int argc, char** argv) {
  CLI::App app{"cfddem: coupled CFD-DEM simulations of suffusion and triaxial tests"};
  app.require_subcommand(1);
  std::string case_path;
  cfddem::RunOptions options;

  auto* run = app.add_subcommand("run", "run a case");
  run->add_option("case", case_path, "case file (YAML)")->required();
  run->add_option("--out", options.out, "run folder (default runs/<case name>)");
  run->add_option("--set", options.overrides, "override a case key: key.sub=value (repeatable)")
      ->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);

  std::string run_folder;
  auto* resume = app.add_subcommand("resume", "continue an interrupted or failed run from its last stage checkpoint");
  resume->add_option("run_folder", run_folder, "the run's folder")->required();

  auto* check = app.add_subcommand("check", "validate a case and print its stability figures");
  check->add_option("case", case_path, "case file (YAML)")->required();
  check->add_option("--set", options.overrides, "override a case key: key.sub=value (repeatable)")
      ->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);

  auto* render = app.add_subcommand("render", "pictures of a run from its snapshots, into RUN_FOLDER/pictures");
  render->add_option("run_folder", run_folder, "the run's folder")->required();

  // The sweep's own parser (coupler/sweep.py) reads its arguments.
  auto* sweep = app.add_subcommand("sweep", "run a case over combinations of key values and chart cost against "
                                            "accuracy (cfddem sweep --help)");
  sweep->prefix_command();
  sweep->set_help_flag();  // --help is the sweep's own

  CLI11_PARSE(app, argc, argv);
  if (*run) return cfddem::run_case(case_path, options);
  if (*resume) return cfddem::resume_run(run_folder);
  if (*render) return cfddem::exec_script("render", {run_folder});
  if (*sweep) return cfddem::exec_script("sweep", sweep->remaining());
  return cfddem::check_case(case_path, options.overrides);
}
