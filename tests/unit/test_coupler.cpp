// The coupler's own logic, without processes: the stage plan and where a resumed run
// takes it up, the resume cursor, the stage actions (the `until` rule, the erosion
// record, the triaxial summary) and the watchdog's limits.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "actions/servo.hpp"
#include "cfddem/case/case.hpp"
#include "cfddem/case/neighbour_bins.hpp"
#include "cfddem/case/stability.hpp"
#include "cfddem/case/stage_sections.hpp"
#include "cost_estimate.hpp"
#include "expect_error.hpp"
#include "results.hpp"
#include "run_folder.hpp"
#include "specimen.hpp"
#include "stage_action.hpp"
#include "stage_checkpoint.hpp"
#include "stage_plan.hpp"
#include "watchdog.hpp"

namespace fs = std::filesystem;
using namespace cfddem;

namespace {

const fs::path kQuick = fs::path(CFDDEM_SOURCE_DIR) / "cases/quick/specimen.yaml";

// The quick case's error with these overrides, empty where it loads.
std::string refused(const std::vector<std::string>& overrides) {
  try {
    load_case(kQuick, overrides);
  } catch (const CaseError& e) {
    return e.what();
  }
  return {};
}
const fs::path kSettling = fs::path(CFDDEM_SOURCE_DIR) / "cases/validation/settling.yaml";

// The resolved case as a file of its own, as the run folder keeps it.
fs::path write_case(const std::string& yaml) {
  const fs::path file = fs::temp_directory_path() / fmt::format("cfddem-resolved-{}.yaml", ::getpid());
  std::ofstream(file) << yaml;
  return file;
}

// A cube of side `side` whose six walls all carry `stress` (compression positive).
observables::DemState cube(double side, double stress) {
  observables::DemState s;
  for (Face f : kFaces) {
    const int i = static_cast<int>(f), a = face_axis(f);
    s.wall_position[i] = face_is_max(f) ? side : 0.0;
    // The grains push each wall outwards.
    s.wall_force[i][a] = (face_is_max(f) ? 1.0 : -1.0) * stress * side * side;
  }
  return s;
}

spdlog::logger g_log{"test"};

std::unique_ptr<StageAction> action(const std::string& name, const Case& c, const StageSpec& stage,
                                    const WallBox& start) {
  return stage_actions().make(name, {c, stage, start, g_log});
}

// Gives the stage its `key` section, read from YAML text by the action's own reader.
void add_section(StageSpec& stage, const Case& c, const std::string& key, const std::string& yaml) {
  const std::string file = "test";
  CaseReader section(YAML::Load(yaml), key, file);
  stage.sections[key] = stage_sections().at(key).read(section, c, stage);
  section.done();
}

StageSpec servo_stage(const Case& c, double target, const std::string& until) {
  StageSpec s{};
  s.name = "consolidate";
  s.sections["servo"] = ServoSpec{"adaptive", {kFaces.begin(), kFaces.end()}, target, 0.1, 0.5};
  add_section(s, c, "until", until);
  return s;
}

std::string error_of(const std::vector<std::string>& overrides) {
  try {
    load_case(kQuick, overrides);
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(StagePlan, BranchesRunOncePerConfiningPressureFromTheLastSharedStage) {
  const Case c = load_case(kQuick);
  const auto stages = plan(c);
  const std::size_t shared = c.branch_point(), per_pressure = c.stages.size() - shared;
  ASSERT_EQ(stages.size(), shared + per_pressure * c.branch_values.size());
  EXPECT_EQ(stages[shared].label, "consolidate_100kPa");
  EXPECT_TRUE(stages[shared].starts_branch);
  EXPECT_FALSE(stages[shared + 1].starts_branch);
  EXPECT_EQ(stages.back().label, "shear_400kPa");
  EXPECT_DOUBLE_EQ(servo_target(planned_spec(c, stages.back())), 400e3);
  // Every branch starts from the last shared stage's checkpoint; the stages inside one
  // go on from where the DEM is.
  EXPECT_EQ(starts_from(c, stages, shared + per_pressure, 0).value_or(""), c.stages[shared - 1].name);
  EXPECT_FALSE(starts_from(c, stages, shared + 1, 0).has_value());
}

TEST(StagePlan, AResumedRunStartsAfterTheLastStageThatCompletedWithItsCheckpoint) {
  const Case c = load_case(kQuick);
  const auto stages = plan(c);
  const nlohmann::json done = {{"generate", {}}, {"prepare", {}}, {"confine", {}}, {"seepage", {}}};
  EXPECT_EQ(first_to_run(stages, done, [](const std::string&) { return true; }), 4u);
  // A stage whose checkpoint is missing runs again.
  EXPECT_EQ(first_to_run(stages, done, [](const std::string& l) { return l != "prepare"; }), 1u);
  EXPECT_EQ(first_to_run(stages, nlohmann::json::object(), [](const std::string&) { return true; }), 0u);
  // It takes up from the checkpoint of the stage before the first it runs.
  EXPECT_EQ(starts_from(c, stages, 2, 2).value_or(""), "prepare");
}

TEST(StageCursor, ACheckpointsCursorReadsBackTheSame) {
  StageCursor c;
  c.done = 1200;
  c.next_output = 1300;
  c.next_snapshot = 5000;
  c.next_progress = 1500;
  c.start = {{"time", 0.25}, {"solid_volume", 1e-4}};
  c.wall_motion = {{"z_max", {0.0, 0.0, -0.1}}};
  c.elapsed = 12.5;
  nlohmann::ordered_json saved;
  c.save(saved);
  const auto back = StageCursor::load(nlohmann::json::parse(saved.dump()));
  EXPECT_EQ(back.done, 1200);
  EXPECT_EQ(back.next_output, 1300);
  EXPECT_EQ(back.next_snapshot, 5000);
  EXPECT_EQ(back.next_progress, 1500);
  EXPECT_EQ(back.start, c.start);
  EXPECT_EQ(back.wall_motion, nlohmann::json(c.wall_motion));
  EXPECT_DOUBLE_EQ(back.elapsed, 12.5);
}

TEST(UntilRule, EndsAStageOnlyAfterTheSpecimenStaysCalmLongEnough) {
  const Case c = load_case(kQuick);
  const StageSpec stage = servo_stage(c, 1e5, "{stress_tolerance: 0.01, kinetic_energy_ratio: 1.0e-5}");
  const WallBox start = wall_box(cube(0.1, 1e5)), off = wall_box(cube(0.1, 1.05e5));
  observables::DemState calm, restless;
  calm.solid_volume = restless.solid_volume = 6e-4;
  calm.kinetic_energy = 1e-6 * 1e5 * calm.solid_volume;
  restless.kinetic_energy = 100 * calm.kinetic_energy;
  const auto until = action("until", c, stage, start);
  std::string why;
  // Nine calm intervals are not enough (at least ten are needed).
  for (int i = 0; i < 9; ++i) EXPECT_FALSE(until->ends_stage({start, calm, nullptr}, why));
  // A moment off the target starts the count again.
  EXPECT_FALSE(until->ends_stage({off, calm, nullptr}, why));
  for (int i = 0; i < 9; ++i) EXPECT_FALSE(until->ends_stage({start, calm, nullptr}, why));
  EXPECT_TRUE(until->ends_stage({start, calm, nullptr}, why));
  EXPECT_NE(why.find("kinetic energy ratio below"), std::string::npos) << why;
  // Too much kinetic energy is not calm, whatever the stresses.
  const auto busy = action("until", c, stage, start);
  for (int i = 0; i < 20; ++i) EXPECT_FALSE(busy->ends_stage({start, restless, nullptr}, why));
}

TEST(UntilRule, ItsCountSurvivesACheckpoint) {
  const Case c = load_case(kQuick);
  const StageSpec stage = servo_stage(c, 1e5, "{stress_tolerance: 0.01, kinetic_energy_ratio: 1.0e-5}");
  const WallBox start = wall_box(cube(0.1, 1e5));
  observables::DemState still;
  still.solid_volume = 6e-4;
  std::string why;
  const auto until = action("until", c, stage, start);
  for (int i = 0; i < 9; ++i) until->ends_stage({start, still, nullptr}, why);
  const auto taken_up = action("until", c, stage, start);
  taken_up->restore(until->state());
  EXPECT_TRUE(taken_up->ends_stage({start, still, nullptr}, why));
}

// A box of 0.1 x 0.1 x `height` m whose walls carry 1e5 Pa, holding 6e-4 m3 of grains.
observables::DemState box_of_height(double height, double kinetic_energy = 0) {
  observables::DemState s = cube(0.1, 1e5);
  s.wall_position[static_cast<int>(Face::ZMax)] = height;
  s.solid_volume = 6e-4;
  s.kinetic_energy = kinetic_energy;
  return s;
}

// To e = 0.6 the 6e-4 m3 of grains need a box 0.096 m high: the top wall closes at its
// speed, closes the rest exactly in the last interval, then stands; the stage ends once
// the box is there and the grains are at rest, not before; a box already denser refuses.
TEST(TargetVoidRatio, ClosesToTheTargetsHeightAndEndsThereAtRest) {
  const Case c = load_case(kQuick);
  StageSpec stage{};
  stage.name = "prepare";
  add_section(stage, c, "target_void_ratio", "{void_ratio: 0.6, walls: [z_max], wall_speed: 0.5}");
  const WallBox start = wall_box(box_of_height(0.1));
  const auto rule = action("target_void_ratio", c, stage, start);
  const auto speed_at = [&](double height) {
    std::string why;
    const observables::DemState now = box_of_height(height);
    rule->ends_stage({wall_box(now), now, nullptr}, why);
    nlohmann::json walls = nlohmann::json::object();
    rule->move_walls(wall_box(now), 1e-3, walls);
    return walls.at("z_max").get<std::vector<double>>()[2];
  };
  EXPECT_DOUBLE_EQ(speed_at(0.1), -0.5);      // 4 mm to go: at its speed
  EXPECT_NEAR(speed_at(0.0962), -0.2, 1e-9);  // 0.2 mm to go in one interval of 1 ms
  EXPECT_NEAR(speed_at(0.096), 0.0, 1e-9);    // there: it stands
  std::string why;
  const observables::DemState there = box_of_height(0.096), restless = box_of_height(0.096, 1e-4 * 1e5 * 6e-4);
  EXPECT_FALSE(rule->ends_stage({wall_box(restless), restless, nullptr}, why));
  for (int i = 0; i < 9; ++i) EXPECT_FALSE(rule->ends_stage({wall_box(there), there, nullptr}, why));
  EXPECT_TRUE(rule->ends_stage({wall_box(there), there, nullptr}, why));
  EXPECT_NE(why.find("void ratio 0.6000 reached"), std::string::npos) << why;

  const auto late = action("target_void_ratio", c, stage, start);
  const observables::DemState denser = box_of_height(0.09);
  expect_error<std::runtime_error>(
      [&] {
        late->ends_stage({wall_box(denser), denser, nullptr}, why);
      },
      "below its target_void_ratio 0.6; the walls only close");
}

// Beside the measured permeability, Ergun's for the wall box's void ratio and the grains'
// Sauter diameter: in the viscous limit rho g n^3 d^2 / (150 mu (1 - n)^2), half of it
// where the inertial term (1.75 Re / (150 (1 - n)) of the viscous one) equals the
// viscous term; equal volumes of two sizes have the harmonic mean of their diameters.
TEST(Seepage, ReportsErgunsPermeabilityAndWhetherTheFlowIsDarcy) {
  const Case c = load_case(kQuick);
  const StageSpec& seepage = c.stages[3];
  const observables::DemState walls = cube(0.05, 1e4);
  const WallBox box = wall_box(walls);
  const auto row_at = [&](double velocity, double coarse, double fines) {
    observables::DemState dem = walls;
    dem.groups["coarse"] = {coarse, 0, 0, 0};
    dem.groups["fine"] = {fines, 0, 0, 0};
    observables::FluidState fluid;
    fluid.inflow[static_cast<int>(Face::ZMin)] = velocity * 0.05 * 0.05;  // flow up: z_min is the inlet
    Observables row{{"specimen.void_ratio", 0.4 / 0.6}};
    action("seepage", c, seepage, box)->record({box, dem, &fluid}, row);
    return row;
  };
  const double n = 0.4, d = 0.012, viscous_limit = 1000 * 9.81 * n * n * n * d * d / (150 * 1e-3 * (1 - n) * (1 - n));
  const Observables slow = row_at(1e-6, 1, 0);
  EXPECT_NEAR(slow.at("seepage.sauter_diameter"), d, 1e-12);
  EXPECT_NEAR(slow.at("seepage.ergun_permeability_cm_per_s") / (100 * viscous_limit), 1, 1e-3);
  EXPECT_LT(slow.at("seepage.ergun_inertial_share"), 1e-3);
  EXPECT_NEAR(slow.at("seepage.permeability_over_ergun"), 1e-6 / 3.2 / viscous_limit, 1e-9);
  const double even = 150 * (1 - n) / 1.75 * 1e-3 / (1000 * d);  // [m/s]: inertial = viscous
  const Observables fast = row_at(even, 1, 0);
  EXPECT_NEAR(fast.at("seepage.reynolds_number"), 150 * (1 - n) / 1.75, 1e-9);
  EXPECT_NEAR(fast.at("seepage.ergun_inertial_share"), 0.5, 1e-9);
  EXPECT_NEAR(fast.at("seepage.ergun_permeability_cm_per_s") / (100 * viscous_limit), 0.5, 1e-3);
  // One 12 mm grain and 216 of 2 mm: the same volume each.
  EXPECT_NEAR(row_at(1e-6, 1, 216).at("seepage.sauter_diameter"), 2 / (1 / 0.012 + 1 / 0.002), 1e-12);
}

// Fines that have not reached the screen yet do not end the stage; pouring through it
// they do not either; once the last window's erosion is below the rate it ends, and a
// checkpoint in between keeps what the rule has seen.
TEST(ErosionEndRule, EndsOnceErosionThatStartedHasStopped) {
  const Case c = load_case(kQuick, {"stages[seepage].until_erosion_stops={rate: 0.01, window: 0.02}"});
  const StageSpec& seepage = c.stages[3];
  const WallBox start = wall_box(cube(0.1, 1e4));
  const double fines = 1.0;  // kg at the start
  const auto at = [&](double time, double eroded) {
    observables::DemState s;
    s.time = time;
    s.groups["coarse"] = {};
    s.groups["fine"] = {0, fines - eroded, 0, eroded};
    return s;
  };
  // Eroded mass: nothing for 0.03 s, then 5 % of the fines per second for 0.03 s, then nothing.
  const auto eroded = [](double t) { return 0.05 * std::clamp(t - 0.03, 0.0, 0.03); };
  const auto rule = action("until_erosion_stops", c, seepage, start);
  std::string why;
  for (double t = 0; t < 0.0735; t += 0.002)
    EXPECT_FALSE(rule->ends_stage({start, at(t, eroded(t)), nullptr}, why)) << t;
  const auto taken_up = action("until_erosion_stops", c, seepage, start);
  taken_up->restore(nlohmann::json::parse(rule->state().dump()));
  // Over the window back from t the rate is (0.004 - 0.05 t) / 0.02 once erosion ended at
  // 0.06 s: 0.0125 at 0.075 s, 0.0075 at 0.077 s.
  EXPECT_FALSE(taken_up->ends_stage({start, at(0.075, eroded(0.075)), nullptr}, why));
  EXPECT_TRUE(taken_up->ends_stage({start, at(0.077, eroded(0.077)), nullptr}, why));
  EXPECT_NE(why.find("below 0.01"), std::string::npos) << why;
  // Erosion that never starts leaves the stage its duration.
  const auto calm = action("until_erosion_stops", c, seepage, start);
  for (double t2 = 0; t2 < 0.3; t2 += 0.002) EXPECT_FALSE(calm->ends_stage({start, at(t2, 0), nullptr}, why));
}

TEST(StageActions, EachStageGetsTheActionsItsKeysAskFor) {
  const Case c = load_case(kQuick);
  const WallBox start = wall_box(cube(0.1, 1e5));
  StageSpec plain{};
  plain.name = "settle";
  EXPECT_FALSE(StageActionList({c, plain, start, g_log}).moves_walls());
  const StageSpec servo = servo_stage(c, 1e5, "{stress_tolerance: 0.01, kinetic_energy_ratio: 1.0e-5}");
  const StageActionList with_servo({c, servo, start, g_log});
  EXPECT_TRUE(with_servo.moves_walls());
  EXPECT_DOUBLE_EQ(with_servo.wall_speed(), 0.1);
  // The quick specimen has a screen: every stage records erosion, the servo its walls.
  const auto state = with_servo.state();
  EXPECT_TRUE(state.contains("erosion") && state.contains("servo") && state.contains("until")) << state.dump();
  EXPECT_FALSE(state.contains("loading") || state.contains("seepage")) << state.dump();
  expect_error<std::invalid_argument>(
      [&] {
        stage_actions().make("shake", {c, plain, start, g_log});
      },
      "'shake' (valid: ");
}

TEST(StageSections, EachActionReadsItsOwnSectionAndAnUnknownStageKeyListsThem) {
  const Case c = load_case(kQuick);
  const auto& shear = c.stages.back();
  ASSERT_TRUE(shear.has("loading"));
  EXPECT_FALSE(shear.has("until"));
  // The resolved case holds the default the action's reader wrote, and reads back with it.
  const std::string loading = "loading: {strain_rate: 0.4, axis: z}";
  const Case bare = load_case(kQuick, {"stages[shear].loading={strain_rate: 0.4}"});
  EXPECT_NE(bare.resolved_yaml.find(loading), std::string::npos) << bare.resolved_yaml;
  const fs::path resolved = write_case(bare.resolved_yaml);
  EXPECT_NE(load_case(resolved).resolved_yaml.find(loading), std::string::npos);
  fs::remove(resolved);
  const auto unknown = error_of({"stages[shear].shake={amplitude: 1}"});
  EXPECT_NE(unknown.find("unknown key 'stages[5].shake'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("loading"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("until"), std::string::npos) << unknown;
  const auto inside = error_of({"stages[shear].loading.rate=0.1"});
  EXPECT_NE(inside.find("unknown key 'stages[5].loading.rate' (known keys here: axis, strain_rate)"), std::string::npos)
      << inside;
  const auto lone = error_of({"stages[0].until={stress_tolerance: 0.01}"});
  EXPECT_NE(lone.find("stages[0].until: expected a stage with a servo"), std::string::npos) << lone;
}

TEST(StageSections, ALoadingReportsItsInertialNumberToCheck) {
  const Case slow = load_case(kQuick, {"stages[shear].loading.strain_rate=0.4"}),
             fast = load_case(kQuick, {"stages[shear].loading.strain_rate=100"});
  auto inertial = [](const Case& c) {
    for (const auto& f : stability_report(c))
      if (f.name.find("inertial number") != std::string::npos) return f;
    return Finding{};
  };
  EXPECT_TRUE(inertial(slow).ok) << inertial(slow).explanation;
  EXPECT_FALSE(inertial(fast).ok) << inertial(fast).explanation;
  EXPECT_NEAR(inertial(fast).value / inertial(slow).value, 100 / 0.4, 1e-9);
}

TEST(StabilityReport, SaysWhatToChangeOnlyWhereALimitIsCrossed) {
  auto finding = [](const Case& c, const std::string& name) {
    for (const auto& f : stability_report(c))
      if (f.name == name) return f;
    return Finding{};
  };
  const Case settling = load_case(kSettling), fine_cells = load_case(kSettling, {"fluid.cells=[60, 60, 300]"});
  const auto roomy = finding(settling, "cell volume / largest particle volume");
  EXPECT_TRUE(roomy.ok);
  EXPECT_EQ(roomy.explanation.find("coarsen"), std::string::npos) << roomy.explanation;
  const auto cramped = finding(fine_cells, "cell volume / largest particle volume");
  EXPECT_FALSE(cramped.ok);
  EXPECT_NE(cramped.explanation.find("coarsen fluid.cells"), std::string::npos) << cramped.explanation;
  const auto rayleigh = finding(settling, "DEM step / Rayleigh step of the smallest particle");
  EXPECT_TRUE(rayleigh.ok);
  EXPECT_EQ(rayleigh.explanation.find("lower dem.timestep"), std::string::npos) << rayleigh.explanation;
  EXPECT_NE(finding(load_case(kSettling, {"dem.timestep=1e-3"}), rayleigh.name).explanation.find("lower dem.timestep"),
            std::string::npos);
}

// A stage's own E, step and density scale: the stage's exchange, check's Rayleigh figure
// for it (the step a fraction of the Rayleigh step makes is written into the resolved
// case), and the refusal of a scaled density with fluid unless asked for.
TEST(StageDemSettings, AStageJudgedWithItsOwnModulusStepAndDensity) {
  const Case c =
      load_case(kQuick, {"stages[shear].dem={youngs_modulus: 1.0e10, rayleigh_fraction: 0.15}",
                         "stages[consolidate].dem={youngs_modulus: 1.0e10, timestep: 1.0e-6, density_scale: 4}"});
  const StageSpec& shear = c.stages[5];
  const double rayleigh = smallest_rayleigh_step(c.dem, 1e10, 1);
  EXPECT_NEAR(rayleigh, 2.02e-5 * std::sqrt(2e8 / 1e10), 0.01e-5 * std::sqrt(2e8 / 1e10));
  EXPECT_DOUBLE_EQ(shear.dem.timestep, 0.15 * rayleigh);
  EXPECT_DOUBLE_EQ(c.exchange_time(shear), 100 * 0.15 * rayleigh);
  EXPECT_EQ(c.stages[0].dem.timestep, c.dem.timestep);
  const fs::path resolved = write_case(c.resolved_yaml);
  const Case again = load_case(resolved);
  fs::remove(resolved);
  EXPECT_DOUBLE_EQ(again.stages[5].dem.timestep, shear.dem.timestep);

  std::map<std::string, Finding> by_name;
  for (const auto& f : stability_report(c)) by_name[f.name] = f;
  EXPECT_NEAR(by_name.at("stage shear: DEM step / Rayleigh step of the smallest particle").value, 0.15, 1e-12);
  // Four times the density: the Rayleigh step twice as long.
  EXPECT_NEAR(by_name.at("stage consolidate: DEM step / Rayleigh step of the smallest particle").value,
              1e-6 / (2 * rayleigh), 1e-9);
  EXPECT_EQ(by_name.count("stage generate: DEM step / Rayleigh step of the smallest particle"), 0u);
  // (E / p)^(2/3) at the highest confining pressure, an accuracy bound only.
  const auto& stiffness = by_name.at("stage shear: stiffness number (E/p)^(2/3)");
  EXPECT_NEAR(stiffness.value, std::pow(1e10 / 4e5, 2.0 / 3.0), 1e-9);
  EXPECT_FALSE(stiffness.ok);
  EXPECT_FALSE(stiffness.stability);
  EXPECT_TRUE(by_name.at("stage shear: inertial number").ok);

  const auto with_fluid = refused({"stages[seepage].dem={density_scale: 10}"});
  EXPECT_NE(with_fluid.find("stages[3].dem.density_scale"), std::string::npos) << with_fluid;
  EXPECT_NE(with_fluid.find("density_scale_with_fluid"), std::string::npos) << with_fluid;
  EXPECT_EQ(refused({"stages[seepage].dem={density_scale: 10, density_scale_with_fluid: true}"}), "");
  EXPECT_NE(refused({"stages[shear].dem={rayleigh_fraction: 0.1, timestep: 1.0e-5}"}).find("either timestep"),
            std::string::npos);
}

// steps x particles / rate per planned stage, the per-pressure stages once per branch,
// the core-hours counting the fluid's process in the stages with fluid.
TEST(CostEstimate, ParticleStepsOverTheRate) {
  const Case c = load_case(kQuick, {"stages[shear].dem={timestep: 1.0e-6}"});
  const DemRates rates{4e6, 2e6, "test"};
  const auto cost = estimate_cost(c, rates);
  ASSERT_EQ(cost.size(), 4u + 2 * 3);
  const double particles = static_cast<double>(c.dem.capacity());
  const auto& seepage = cost[3];
  EXPECT_DOUBLE_EQ(seepage.steps, std::round(0.6 / c.stages[3].dem.timestep));
  EXPECT_DOUBLE_EQ(seepage.wall_seconds, seepage.steps * particles / 2e6);
  EXPECT_DOUBLE_EQ(seepage.core_hours, 2 * seepage.wall_seconds / 3600);
  for (const char* label : {"shear_100kPa", "shear_200kPa", "shear_400kPa"}) {
    const auto shear = std::find_if(cost.begin(), cost.end(), [&](const StageCost& s) { return s.stage == label; });
    ASSERT_NE(shear, cost.end()) << label;
    EXPECT_DOUBLE_EQ(shear->steps, std::round(0.375 / 1e-6));
    EXPECT_DOUBLE_EQ(shear->particle_steps, shear->steps * particles);
    EXPECT_DOUBLE_EQ(shear->core_hours, shear->particle_steps / 4e6 / 3600);
  }

  const fs::path file = fs::temp_directory_path() / fmt::format("cfddem-rates-{}.json", ::getpid());
  std::ofstream(file) << R"({"dry": 3e6, "with_fluid": 1e6, "measured_on": "here"})";
  EXPECT_DOUBLE_EQ(load_rates(file).with_fluid, 1e6);
  std::ofstream(file) << R"({"dry": 3e6})";  // runs without fluid: that kind from the dense specimen
  EXPECT_DOUBLE_EQ(load_rates(file).with_fluid, 1.5e6);
  std::ofstream(file) << R"({"measured_on": "nothing"})";
  expect_error<std::runtime_error>([&] { load_rates(file); }, file.string() + ": expected {\"dry\"");
  fs::remove(file);
  expect_error<std::runtime_error>([&] { load_rates(file); }, file.string() + ": no such rate file");
}

// The step each stage kind can take (docs/convergence.md, "The DEM step"): past 0.5 of
// the Rayleigh step the run is refused as unstable; a loading past 0.25 only warns, for
// its friction angle.
TEST(StabilityReport, TheStepEachStageCanTake) {
  auto by_name = [](const std::vector<std::string>& sets) {
    std::map<std::string, Finding> out;
    for (const auto& f : stability_report(load_case(kQuick, sets))) out[f.name] = f;
    return out;
  };
  const auto at_04 =
      by_name({"stages[consolidate].dem.rayleigh_fraction=0.4", "stages[shear].dem.rayleigh_fraction=0.4"});
  EXPECT_TRUE(at_04.at("stage consolidate: DEM step / Rayleigh step of the smallest particle").ok);
  EXPECT_TRUE(at_04.at("stage shear: DEM step / Rayleigh step of the smallest particle").ok);
  const Finding& loading = at_04.at("stage shear: DEM step / Rayleigh step in a loading");
  EXPECT_FALSE(loading.ok);
  EXPECT_FALSE(loading.stability);
  EXPECT_NE(loading.explanation.find("rayleigh_fraction to 0.2"), std::string::npos) << loading.explanation;
  EXPECT_EQ(at_04.count("stage consolidate: DEM step / Rayleigh step in a loading"), 0u);
  EXPECT_TRUE(by_name({}).at("stage shear: DEM step / Rayleigh step in a loading").ok);
  const Finding& past = by_name({"stages[consolidate].dem.rayleigh_fraction=0.6"})
                            .at("stage consolidate: DEM step / Rayleigh step of the smallest particle");
  EXPECT_FALSE(past.ok);
  EXPECT_TRUE(past.stability);
  EXPECT_NE(past.explanation.find("blew up at 0.59"), std::string::npos) << past.explanation;
}

// The expected cost takes a stage's length from earlier runs of the same stage settings
// (a different step or duration is the same stage; another gradient is not), at the
// nearest size, a run whose rule never fired counting as the whole duration; and the
// rate measured at the case's rank count.
TEST(CostEstimate, ExpectsAStageToRunAsLongAsItRanBefore) {
  const Case c = load_case(kQuick);
  const auto planned = plan(c);
  const std::string seepage = stage_settings(c, planned[3]);
  EXPECT_EQ(
      stage_settings(load_case(kQuick, {"stages[seepage].duration=1", "stages[seepage].dem.rayleigh_fraction=0.4"}),
                     planned[3]),
      seepage);
  EXPECT_NE(stage_settings(load_case(kQuick, {"stages[seepage].seepage.hydraulic_gradient=0.8"}), planned[3]), seepage);
  EXPECT_NE(stage_settings(c, planned[4]), stage_settings(c, planned[7]));  // two branches' consolidations

  const double n = static_cast<double>(c.dem.capacity());
  DemRates rates{4e6,
                 2e6,
                 "test",
                 {{2, {3e6, 1.5e6}}},
                 {{seepage, n, 0.1, true, "a", 1, 1e6}, {seepage, n, 0.2, true, "b", 1, 1e6}}};
  const auto cost = estimate_cost(c, rates);
  EXPECT_NEAR(cost[3].expected_seconds, 0.15, 1e-12);
  EXPECT_NEAR(cost[3].expected_wall_seconds, cost[3].particle_steps * 0.15 / 0.6 / 1e6, 1e-9);  // its own rate
  EXPECT_NEAR(cost[3].expected_core_hours, 2 * cost[3].expected_wall_seconds / 3600, 1e-12);
  EXPECT_NE(cost[3].length_basis.find("measured at this size (2 runs)"), std::string::npos) << cost[3].length_basis;
  EXPECT_DOUBLE_EQ(cost[5].expected_seconds, c.stages[5].duration);  // a shear: no earlier run
  EXPECT_NE(cost[5].length_basis.find("whole duration"), std::string::npos);

  rates.lengths = {
      {seepage, 2 * n, 0.1, true, "c"}, {seepage, 8 * n, 0.05, true, "d"}, {seepage, 2 * n, 9, false, "e"}};
  const auto far = estimate_cost(c, rates)[3];
  EXPECT_NEAR(far.expected_seconds, (0.1 + 0.6) / 2, 1e-12);  // "e" never ended: the whole 0.6 s
  EXPECT_NE(far.length_basis.find("extrapolated: measured at " + fmt::format("{:.0f}", 2 * n)), std::string::npos)
      << far.length_basis;

  const Case two = load_case(kQuick, {"processes.dem.ranks=2"});
  const auto shared = estimate_cost(two, rates)[5];
  EXPECT_NEAR(shared.wall_seconds, shared.particle_steps / 3e6 / 2, 1e-9 * shared.wall_seconds);
  EXPECT_NE(shared.length_basis.find("measured on 2 ranks"), std::string::npos) << shared.length_basis;

  const fs::path file = fs::temp_directory_path() / fmt::format("cfddem-lengths-{}.json", ::getpid());
  std::ofstream(file) << R"({"dry": 3e6, "with_fluid": 1e6, "per_rank": {"2": {"dry": 2e6, "with_fluid": 8e5}},
      "stage_lengths": [{"settings": "s", "particles": 10, "length": 0.5, "ended_by": "until", "run": "r"}]})";
  const DemRates read = load_rates(file);
  fs::remove(file);
  EXPECT_DOUBLE_EQ(read.per_rank.at(2).second, 8e5);
  ASSERT_EQ(read.lengths.size(), 1u);
  EXPECT_TRUE(read.lengths[0].ended_by_rule);
}

// A stiffness number (E / p)^(2/3) gives each branch its own modulus and, from its
// Rayleigh fraction, its own step: the stage holds the highest pressure's for whatever
// does not know the branch (check's figures), the plan and the cost each branch's own.
TEST(StageDemSettings, AStiffnessNumberGivesEachBranchItsOwnModulusAndStep) {
  const Case c = load_case(kQuick, {"stages[shear].dem={stiffness_number: 1000, rayleigh_fraction: 0.2}"});
  const StageDemSpec& shear = c.stages[5].dem;
  EXPECT_NEAR(shear.youngs_modulus, 4e5 * std::pow(1000, 1.5), 1e-6 * shear.youngs_modulus);
  const auto at_100 = stage_dem_at(shear, c.dem, 1e5);
  EXPECT_NEAR(at_100.youngs_modulus, 1e5 * std::pow(1000, 1.5), 1e-6 * at_100.youngs_modulus);
  EXPECT_DOUBLE_EQ(at_100.timestep, 0.2 * smallest_rayleigh_step(c.dem, at_100.youngs_modulus, 1));
  EXPECT_NEAR(at_100.timestep / shear.timestep, 2, 1e-9);  // a quarter of the modulus
  for (const auto& planned : plan(c))
    if (planned.label == "shear_100kPa") {
      EXPECT_DOUBLE_EQ(planned_spec(c, planned).dem.timestep, at_100.timestep);
    }
  const auto cost = estimate_cost(c, DemRates{4e6, 2e6, "test"});
  const auto steps = [&](const std::string& label) {
    return std::find_if(cost.begin(), cost.end(), [&](const StageCost& s) { return s.stage == label; })->steps;
  };
  EXPECT_NEAR(steps("shear_400kPa") / steps("shear_100kPa"), 2, 1e-6);

  std::map<std::string, Finding> by_name;
  for (const auto& f : stability_report(c)) by_name[f.name] = f;
  EXPECT_NEAR(by_name.at("stage shear: stiffness number (E/p)^(2/3)").value, 1000, 1e-6);
  EXPECT_NEAR(by_name.at("stage shear: DEM step / Rayleigh step of the smallest particle").value, 0.2, 1e-12);

  const fs::path resolved = write_case(c.resolved_yaml);
  const Case again = load_case(resolved);
  fs::remove(resolved);
  EXPECT_DOUBLE_EQ(again.stages[5].dem.timestep, shear.timestep);

  EXPECT_NE(
      refused({"stages[seepage].dem={stiffness_number: 1000, rayleigh_fraction: 0.2}"}).find("once per confining"),
      std::string::npos);
  EXPECT_NE(refused({"stages[shear].dem={stiffness_number: 1000, youngs_modulus: 1.0e10, rayleigh_fraction: 0.2}"})
                .find("stages[5].dem.youngs_modulus"),
            std::string::npos);
  EXPECT_NE(refused({"stages[shear].dem={stiffness_number: 1000}"}).find("rayleigh_fraction"), std::string::npos);
}

TEST(NeighbourBins, AFewPerParticleInASparseBoxAndLiggghtsOwnInADenseOne) {
  const Case fine = load_case(fs::path(CFDDEM_SOURCE_DIR) / "cases/validation/fine_settling.yaml");
  const auto sparse = neighbour_bins(fine.dem);
  EXPECT_FALSE(sparse.is_default);
  EXPECT_LE(sparse.count, 2 * kBinsPerParticle);
  EXPECT_GT(sparse.default_count, 1e8);  // half the cut-off over a 2 x 2 x 12 cm box
  const auto dense = neighbour_bins(load_case(kQuick).dem);
  EXPECT_TRUE(dense.is_default);
  EXPECT_DOUBLE_EQ(dense.count, dense.default_count);
  // A bin size the case sets is taken, and check flags one that makes too many.
  const Case fine_bins =
      load_case(fs::path(CFDDEM_SOURCE_DIR) / "cases/validation/fine_settling.yaml", {"dem.bin_size=1e-4"});
  EXPECT_DOUBLE_EQ(neighbour_bins(fine_bins.dem).size, 1e-4);
  bool flagged = false;
  for (const auto& f : stability_report(fine_bins))
    if (f.name == "LIGGGHTS neighbour bins per particle")
      flagged = !f.ok && f.explanation.find("dem.bin_size") != std::string::npos;
  EXPECT_TRUE(flagged);
}

TEST(WallBox, StressesAndSizeFromTheWallsReadings) {
  const WallBox box = wall_box(cube(0.2, 5e4));
  for (Face f : kFaces) EXPECT_NEAR(box.stress(f), 5e4, 1e-9);
  EXPECT_NEAR(box.volume(), 0.008, 1e-15);
}

TEST(ErosionRecord, RatioOfTheInitialFinesAndItsRate) {
  const Case c = load_case(kQuick);
  ASSERT_TRUE(c.dem.screen.has_value());
  const WallBox box = wall_box(cube(0.1, 1e5));
  const auto record = action("erosion", c, c.stages[0], box);
  const std::string fines = "fine";
  observables::DemState dem;
  dem.groups["coarse"] = {100, 10, 0, 0};
  dem.groups[fines] = {900, 0.9, 0, 0};
  Observables first{{"time", 1.0}};
  record->record({box, dem, nullptr}, first);
  EXPECT_DOUBLE_EQ(first.at("erosion.ratio"), 0);
  EXPECT_DOUBLE_EQ(first.at("erosion.rate"), 0);
  // A tenth of the fines gone half a second later; the coarse grains do not count.
  dem.groups[fines] = {810, 0.81, 90, 0.09};
  dem.groups["coarse"].removed_mass = 5;
  Observables second{{"time", 1.5}};
  record->record({box, dem, nullptr}, second);
  EXPECT_NEAR(second.at("erosion.ratio"), 0.1, 1e-12);
  EXPECT_NEAR(second.at("erosion.initial_fines_mass"), 0.9, 1e-12);
  EXPECT_NEAR(second.at("erosion.rate"), 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(second.at("erosion.eroded_count"), 90);
  // Taken up from a checkpoint after the first row (its state through JSON text, as
  // coupler.json keeps it), the rate is the same.
  const auto taken_up = action("erosion", c, c.stages[0], box);
  const auto after_first = action("erosion", c, c.stages[0], box);
  Observables first_again{{"time", 1.0}};
  dem.groups[fines] = {900, 0.9, 0, 0};
  after_first->record({box, dem, nullptr}, first_again);
  taken_up->restore(nlohmann::json::parse(after_first->state().dump()));
  dem.groups[fines] = {810, 0.81, 90, 0.09};
  Observables again{{"time", 1.5}};
  taken_up->record({box, dem, nullptr}, again);
  EXPECT_NEAR(again.at("erosion.rate"), 0.2, 1e-12);
}

TEST(TriaxialSummary, PeakResidualAndDilationFromTheRows) {
  const Case c = load_case(kQuick);
  const fs::path file = fs::temp_directory_path() / fmt::format("cfddem-triaxial-{}.h5", ::getpid());
  {
    Results results(file, false);
    results.begin_stage("shear");
    // q rises to a peak of 300 at 3 % strain and falls to 200 from 6 % on.
    for (int i = 0; i <= 100; ++i) {
      const double strain = 0.001 * i;
      const double q = strain <= 0.03 ? 1e4 * strain : std::max(200.0, 300 - 100 * (strain - 0.03) / 0.03);
      const double phi = 10 + q / 10, volumetric = strain <= 0.02 ? strain : 0.04 - strain;
      results.append({{"triaxial.axial_strain", strain},
                      {"triaxial.deviatoric_stress", q},
                      {"triaxial.friction_angle", phi},
                      {"triaxial.volumetric_strain", volumetric}});
    }
    StageSpec shear{};
    add_section(shear, c, "loading", "{axis: z, strain_rate: 0.1}");
    nlohmann::ordered_json stage_summary;
    action("triaxial", c, shear, wall_box(cube(0.1, 1e5)))->summarise(results, stage_summary);
    const auto summary = stage_summary.at("triaxial");
    EXPECT_NEAR(summary.at("peak_deviatoric_stress").get<double>(), 300, 1e-9);
    EXPECT_NEAR(summary.at("axial_strain_at_peak").get<double>(), 0.03, 1e-12);
    EXPECT_NEAR(summary.at("peak_friction_angle").get<double>(), 40, 1e-9);
    EXPECT_NEAR(summary.at("residual_deviatoric_stress").get<double>(), 200, 1e-9);
    EXPECT_NEAR(summary.at("residual_friction_angle").get<double>(), 30, 1e-9);
    EXPECT_NEAR(summary.at("largest_contraction").get<double>(), 0.02, 1e-12);
    EXPECT_NEAR(summary.at("final_volumetric_strain").get<double>(), -0.06, 1e-12);
  }
  fs::remove(file);
}

TEST(Watchdog, StopsAGrainThatCrossesATenthOfTheSmallestRadiusInOneStep) {
  const Case c = load_case(kSettling);
  const Watchdog watchdog(c);
  const Segment segment = Segment::create_private(c.segment_slots(), c.segment_cells());
  const double limit = 0.1 * 0.5 * c.dem.smallest_diameter() / c.dem.timestep;
  observables::DemState dem;
  dem.max_particle_speed = 0.9 * limit;
  EXPECT_NO_THROW(watchdog.check_interval(c.stages[0], 0.0, dem, nullptr, segment));
  dem.max_particle_speed = 1.1 * limit;
  try {
    watchdog.check_interval(c.stages[0], 0.0, dem, nullptr, segment);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("more than a tenth of the smallest radius"), std::string::npos) << e.what();
  }
}

TEST(Watchdog, StopsAPorosityFieldThatLostTheSolidAndAValueNoLongerFinite) {
  const Case c = load_case(kSettling);
  const Watchdog watchdog(c);
  const Segment segment = Segment::create_private(c.segment_slots(), c.segment_cells());
  observables::FluidState fluid;
  fluid.clipped_solid_share = 0.5 * kMostClippedSolid;
  EXPECT_NO_THROW(watchdog.check_interval(c.stages[0], 0.0, {}, &fluid, segment));
  fluid.clipped_solid_share = 2 * kMostClippedSolid;
  expect_error<std::runtime_error>([&] { watchdog.check_interval(c.stages[0], 0.0, {}, &fluid, segment); },
                                   "less solid than the particles");
  EXPECT_NO_THROW(watchdog.check_row({{"time", 1.0}}, c.stages[0], 1.0));
  expect_error<std::runtime_error>(
      [&] {
        watchdog.check_row({{"specimen.void_ratio", NAN}}, c.stages[0], 1.0);
      },
      "specimen.void_ratio is no longer finite");
}

TEST(RunLock, ASecondOneOnABusyFolderIsRefusedNamingTheHolderAndTheFolderIsFreeAfterIt) {
  const fs::path folder = fs::temp_directory_path() / fmt::format("cfddem-lock-{}", ::getpid());
  {
    const RunLock first(folder);
    try {
      const RunLock second(folder);
      ADD_FAILURE() << "a second lock was granted";
    } catch (const BusyFolder& e) {
      EXPECT_NE(std::string(e.what()).find(fmt::format("pid {}", ::getpid())), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(RunLock again(folder));
  fs::remove_all(folder);
}

TEST(Summary, TextThatIsNotUtf8IsReplacedNotThrownOn) {
  const fs::path file = fs::temp_directory_path() / fmt::format("cfddem-summary-{}.json", ::getpid());
  // LIGGGHTS's error text may carry bytes of another encoding.
  ASSERT_NO_THROW(write_json_atomically(file, {{"error", "Illegal read_data command \xe9\xff"}}));
  const auto back = nlohmann::json::parse(std::ifstream(file));
  EXPECT_EQ(back.at("error").get<std::string>().rfind("Illegal read_data command ", 0), 0u);
  fs::remove(file);
}
