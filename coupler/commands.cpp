#include "commands.hpp"
#include "cost_estimate.hpp"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>

#include "cfddem/case/case.hpp"
#include "cfddem/case/stability.hpp"
#include "case_rules.hpp"
#include "child_process.hpp"
#include "coupled_run.hpp"
#include "live_line.hpp"
#include "peers.hpp"
#include "results.hpp"
#include "run_folder.hpp"
#include "start_from.hpp"
#include "stop_signals.hpp"

namespace fs = std::filesystem;
// Ordered, so that summary.json lists the stages in the order they ran.
using json = nlohmann::ordered_json;

namespace cfddem {

namespace {

std::shared_ptr<spdlog::logger> make_logger(const fs::path& file, bool truncate, std::shared_ptr<LiveLine> live) {
  auto console = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  console->set_pattern("[%H:%M:%S] %^%l%$ %v");
  auto above_live_line = std::make_shared<ConsoleAboveLiveLine>(console, std::move(live));
  auto to_file = std::make_shared<spdlog::sinks::basic_file_sink_mt>(file.string(), truncate);
  auto log = std::make_shared<spdlog::logger>("cfddem", spdlog::sinks_init_list{above_live_line, to_file});
  log->set_pattern("[%H:%M:%S] %^%l%$ %v");
  log->flush_on(spdlog::level::info);
  return log;
}

json findings_json(const std::vector<Finding>& findings) {
  json out = json::array();
  for (const auto& f : findings)
    out.push_back({{"name", f.name},
                   {"value", f.value},
                   {"limit", std::isinf(f.limit) ? json() : json(f.limit)},
                   {"ok", f.ok},
                   {"kind", f.stability ? "stability" : "accuracy"},
                   {"explanation", f.explanation}});
  return out;
}

void print_findings(const std::vector<Finding>& findings, spdlog::logger& log) {
  for (const auto& f : findings) {
    const auto limit = std::isinf(f.limit) ? std::string("no limit") : fmt::format("limit {:.3g}", f.limit);
    if (f.ok)
      log.info("{}: {:.3g} ({}) ok; {}", f.name, f.value, limit, f.explanation);
    else
      log.warn("{}: {:.3g} ({}) NOT OK{}; {}", f.name, f.value, limit, f.stability ? "" : " for accuracy",
               f.explanation);
  }
}

std::string duration_text(double seconds) {
  if (seconds < 120) return fmt::format("{:.3g} s", seconds);
  if (seconds < 7200) return fmt::format("{:.3g} min", seconds / 60);
  if (seconds < 2 * 86400) return fmt::format("{:.3g} h", seconds / 3600);
  return fmt::format("{:.3g} days", seconds / 86400);
}

// Per stage and in total: DEM steps, particle-steps, wall time and core-hours, at most
// and as expected from the stage lengths of earlier runs.
void print_cost(const std::vector<StageCost>& costs, const DemRates& rates, spdlog::logger& log) {
  log.info("cost at {:.3g} particle-steps/s per DEM core dry, {:.3g} with fluid, measured on {}:", rates.dry,
           rates.with_fluid, rates.measured_on);
  double particle_steps = 0, wall = 0, core_hours = 0, expected_wall = 0, expected_core_hours = 0;
  for (const auto& s : costs) {
    log.info("  stage {}: {:.4g} DEM steps x {:.0f} particles = {:.4g} particle-steps, {}, {:.3g} core-h at most; "
             "expected {:.4g} s: {}, {:.3g} core-h; {}",
             s.stage, s.steps, s.particles, s.particle_steps, duration_text(s.wall_seconds), s.core_hours,
             s.expected_seconds, duration_text(s.expected_wall_seconds),
             s.expected_core_hours, s.length_basis);
    particle_steps += s.particle_steps, wall += s.wall_seconds, core_hours += s.core_hours;
    expected_wall += s.expected_wall_seconds, expected_core_hours += s.expected_core_hours;
  }
  log.info("  total: {:.4g} particle-steps, {}, {:.3g} core-h at most (grains removed beyond a screen leave); expected {}, {:.3g} core-h",
           particle_steps, duration_text(wall), core_hours, duration_text(expected_wall), expected_core_hours);
}

// The cost expected before a run starts, in its log; none (and a warning) where the rate
// file cannot be read, which does not stop the run.
std::vector<StageCost> cost_before_run(const Case& c, spdlog::logger& log) {
  try {
    const DemRates rates = load_rates();
    auto costs = estimate_cost(c, rates);
    print_cost(costs, rates, log);
    return costs;
  } catch (const std::exception& e) {
    log.warn("no cost estimate: {}", e.what());
    return {};
  }
}

// Each finished stage's measured cost beside what was expected of it before the run.
json with_estimates(json stages, const std::vector<StageCost>& costs) {
  for (const auto& s : costs)
    if (stages.contains(s.stage) && stages[s.stage].contains("cost")) {
      auto& cost = stages[s.stage]["cost"];
      cost["expected_core_hours"] = s.expected_core_hours;
      cost["expected_length"] = s.expected_seconds;
      cost["expected_from"] = s.length_basis;
      cost["upper_bound_core_hours"] = s.core_hours;
    }
  return stages;
}

// Runs (or resumes) the case in its folder; summary.json is rewritten after every
// stage, so a run that dies keeps what it finished.
// The run's report (report/index.html, `cfddem report`), whatever its status: a failed
// run's is worth reading too. CFDDEM_REPORT=off leaves it out (the test suite's runs).
void write_report(const RunFolder& folder, spdlog::logger& log) {
  const char* wanted = std::getenv("CFDDEM_REPORT");
  if (wanted && std::string(wanted) == "off") return;
  const fs::path report_log = folder.logs() / "report.log";
  try {
    ChildProcess report("cfddem report", find_executable("cfddem_report.py"), {folder.root.string()}, report_log);
    const std::string how = report.stop(900);
    if (how == "exited with status 0")
      log.info("report: {}", (folder.root / "report" / "index.html").string());
    else
      log.warn("no report: cfddem report {}; see {}", how, report_log.string());
  } catch (const std::exception& e) {
    log.warn("no report: {}", e.what());
  }
}

// `started_from`: {run, stage} of a run started from another's checkpoint (else null).
int execute_run(const Case& c, RunFolder& folder, const json& done, bool resuming, const json& started_from = nullptr) {
  stop_signals::install();
  auto live = std::make_shared<LiveLine>();
  auto log = make_logger(folder.logs() / "coupler.log", !resuming, live);
  log->info("{} {} in {}", resuming ? "resume" : "run", c.name, folder.root.string());
  const auto findings = stability_report(c);
  print_findings(findings, *log);
  const std::vector<StageCost> costs = cost_before_run(c, *log);

  adopt_orphans();
  // The stages done before (resumed, or taken from another run) stay in the summary even
  // if this run stops before it completes one of its own.
  json summary = {{"case", c.name}, {"stability", findings_json(findings)}, {"status", "running"}, {"stages", done}};
  if (!started_from.is_null()) {
    log->info("from {} after its stage {}", started_from["run"].get<std::string>(), started_from["stage"].get<std::string>());
    summary["started_from"] = started_from;
  }
  const auto started = std::chrono::steady_clock::now();
  auto write_summary = [&](const json& stages) {
    summary["stages"] = with_estimates(stages, costs);
    summary["wall_time"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    write_json_atomically(folder.summary(), summary);
  };
  // Never throws: the children are ended and the segment and sockets removed after it
  // whatever else fails (a full disk may refuse the summary too).
  auto fail = [&](const std::string& what) {
    log->error("{}", what);
    summary["status"] = stop_signals::last() ? "interrupted" : "failed";
    summary["error"] = what;
    try {
      write_summary(summary.value("stages", json::object()));
    } catch (const std::exception& e) {
      log->error("{} (summary.json keeps what it said before)", e.what());
    }
    return 1;
  };
  int status = 0;
  try {
    // At once, so that a run from another's checkpoint killed in its first stage of its
    // own is taken up after the stages it started from, not from the beginning.
    write_summary(done);
    // A run from another's checkpoint keeps the stages copied into its results, as a resumed one does.
    CoupledRun run(c, folder, log, live, resuming || !done.empty(), write_summary);
    const json stages = run.execute(done);
    summary["status"] = "completed";
    write_summary(stages);
  } catch (const std::exception& e) {
    status = fail(e.what());
  } catch (const H5::Exception& e) {  // HDF5's exceptions are not std::exceptions
    status = fail(fmt::format("{}: {}", folder.results().string(), e.getDetailMsg()));
  }
  live->clear();
  end_orphans(2.0);
  folder.remove_endpoints();
  log->info("{}: {} in {:.1f} s; results in {}", c.name, summary["status"].get<std::string>(),
            summary["wall_time"].get<double>(), folder.root.string());
  write_report(folder, *log);
  return status;
}

}  // namespace

ScriptCommands& script_commands() {
  static ScriptCommands table("Python subcommand");
  return table;
}

namespace {
const Registration<ScriptCommands> sweep{
    script_commands(), "sweep",
    "run a case over combinations of key values and chart cost against accuracy (cfddem sweep --help)"};
const Registration<ScriptCommands> campaign{script_commands(), "campaign",
                                            "run every specimen of a programme, resume interrupted ones, then "
                                            "figures and tables over all (cfddem campaign --help); --slurm writes "
                                            "a job array instead"};
}  // namespace

int exec_script(const std::string& name, const std::vector<std::string>& arguments) {
  try {
    const std::string script = find_executable("cfddem_" + name + ".py").string();
    std::vector<char*> argv{const_cast<char*>(script.c_str())};
    for (const auto& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    // The results package of this checkout, whichever checkout the machine's .pth names
    // (scripts/setup.sh writes it for the last one set up).
    const char* given = std::getenv("PYTHONPATH");
    ::setenv("PYTHONPATH", (std::string(CFDDEM_PYTHON_DIR) + (given && *given ? std::string(":") + given : "")).c_str(), 1);
    ::execv(script.c_str(), argv.data());
    std::fprintf(stderr, "error: could not start %s: %s\n", script.c_str(), std::strerror(errno));
  } catch (const CaseError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
  }
  return 2;
}

int check_case(const fs::path& case_path, const std::vector<std::string>& overrides, const fs::path& rates) {
  try {
    const Case c = load_case(case_path, overrides);
    check_case_rules(c);
    auto log = spdlog::stderr_color_mt("check");
    log->set_pattern("%^%l%$ %v");
    const auto findings = stability_report(c);
    print_findings(findings, *log);
    const DemRates measured = load_rates(rates);
    print_cost(estimate_cost(c, measured), measured, *log);
    return std::all_of(findings.begin(), findings.end(), [](const Finding& f) { return f.ok || !f.stability; }) ? 0 : 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
}

int print_stage_settings(const fs::path& case_path, const std::vector<std::string>& overrides) {
  try {
    const Case c = load_case(case_path, overrides);
    json out = json::object();
    for (const auto& planned : plan(c))
      out[planned.label] = {{"settings", stage_settings(c, planned)}, {"particles", c.dem.capacity()}};
    fmt::print("{}\n", out.dump(2));
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
}

int run_case(const fs::path& case_path, const RunOptions& options) {
  std::optional<Case> c;
  std::optional<RunLock> lock;
  std::optional<RunFolder> folder;
  json done = json::object();
  try {
    auto overrides = options.overrides;
    if (!options.until.empty()) {
      const auto skips = skips_after(case_path, overrides, options.until);
      overrides.insert(overrides.end(), skips.begin(), skips.end());
    }
    c = load_case(case_path, overrides);
    check_case_rules(*c);
    find_children(*c);
    const fs::path out = options.out.empty() ? fs::path("runs") / c->name : options.out;
    std::optional<StartingPoint> start;
    if (!options.from.empty()) {
      if (fs::exists(out) && fs::exists(options.from) && fs::equivalent(out, options.from))
        throw CaseError(fmt::format("--out {}: the folder of --from itself (a new run replaces its folder)", out.string()));
      start = starting_point(*c, options.from, options.from_stage);
    }
    lock.emplace(out);
    folder.emplace(out);
    std::ofstream(folder->resolved_case()) << c->resolved_yaml;
    if (start) {
      take_up(*start, *folder);
      done = start->done;
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const H5::Exception& e) {
    fmt::print(stderr, "error: --from {}: {}\n", options.from.string(), e.getDetailMsg());
    return 2;
  }
  const json started_from = options.from.empty() ? json() : json{{"run", fs::absolute(options.from).string()},
                                                                   {"stage", options.from_stage}};
  return execute_run(*c, *folder, done, false, started_from);
}

int resume_run(const fs::path& run_folder) {
  std::optional<Case> c;
  std::optional<RunLock> lock;
  std::optional<RunFolder> folder;
  json done = json::object();
  try {
    // A folder a run is working in is refused before it is read (it may not have a
    // summary yet); the lock is created only in a folder that is a run's.
    if (fs::is_regular_file(run_folder / "run.lock")) lock.emplace(run_folder);
    const fs::path summary = run_folder / "summary.json";
    // A coupler killed outright inside its first stage wrote no summary, but maybe a
    // checkpoint inside the stage.
    const bool inside_first_stage =
        !fs::is_regular_file(summary) && (fs::is_directory(run_folder / "checkpoints/in_stage") ||
                                          fs::is_directory(run_folder / "checkpoints/in_stage.old"));
    if (!fs::is_regular_file(summary) && !inside_first_stage)
      throw CaseError(
          fmt::format("{}: no summary.json and no checkpoint here: not a run folder, or it stopped "
                      "before its first checkpoint (run it again instead)",
                      run_folder.string()));
    if (!lock) lock.emplace(run_folder);
    if (!inside_first_stage) {
      done = json::parse(std::ifstream(summary));
      if (done.value("status", "") == "completed")
        throw CaseError(fmt::format("{}: the run completed; nothing to resume", run_folder.string()));
      done = done.value("stages", json::object());
    }
    c = load_case(run_folder / "case.yaml");
    find_children(*c);
    folder.emplace(run_folder, RunFolder::Keep::Results);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  return execute_run(*c, *folder, done, true);
}

}  // namespace cfddem
