#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "actions/servo.hpp"
#include "cfddem/case/case.hpp"
#include "expect_error.hpp"

namespace fs = std::filesystem;
using cfddem::CaseError;
using cfddem::load_case;

namespace {

const fs::path kSettling = fs::path(CFDDEM_SOURCE_DIR) / "cases/validation/settling.yaml";
const fs::path kQuick = fs::path(CFDDEM_SOURCE_DIR) / "cases/quick/specimen.yaml";

std::string error_of(const fs::path& path, const std::vector<std::string>& overrides) {
  try {
    load_case(path, overrides);
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}

fs::path write_temp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(Case, ValidationScenesLoad) {
  for (const char* name : {"settling", "packed_bed", "fluidisation"}) {
    const auto c = load_case(fs::path(CFDDEM_SOURCE_DIR) / "cases/validation" / (std::string(name) + ".yaml"));
    EXPECT_EQ(c.name, name);
    EXPECT_TRUE(c.fluid.has_value());
    EXPECT_GT(c.dem.capacity(), 0u);
  }
}

TEST(Case, DefaultsAreWrittenIntoTheResolvedCase) {
  const auto c = load_case(kSettling);
  EXPECT_NE(c.resolved_yaml.find("porosity_floor"), std::string::npos);
  EXPECT_NE(c.resolved_yaml.find("reply_timeout"), std::string::npos);
  // The resolved case is itself a complete case that resolves to the same text.
  const auto again = load_case(write_temp("resolved.yaml", c.resolved_yaml));
  EXPECT_EQ(again.resolved_yaml, c.resolved_yaml);
  EXPECT_EQ(again.stages[0].duration, c.stages[0].duration);
}

TEST(Case, OverridesReachNestedKeysAndListItems) {
  const auto c = load_case(kSettling, {"fluid.cells=[3, 3, 15]", "stages[0].duration=0.1", "coupling.interval=5"});
  EXPECT_EQ(c.fluid->cells[2], 15);
  EXPECT_DOUBLE_EQ(c.stages[0].duration, 0.1);
  EXPECT_EQ(c.coupling_interval, 5);
  EXPECT_DOUBLE_EQ(c.exchange_time(), 5 * c.dem.timestep);
}

TEST(Case, OverridesNameAListItemByItsName) {
  const auto c = load_case(kQuick, {"stages[seepage].duration=0.2", "dem.particles[fine].seed=7"});
  const auto seepage =
      std::find_if(c.stages.begin(), c.stages.end(), [](const auto& s) { return s.name == "seepage"; });
  ASSERT_NE(seepage, c.stages.end());
  EXPECT_DOUBLE_EQ(seepage->duration, 0.2);
  EXPECT_EQ(c.dem.particles[1].seed, 7);
  // An unknown name lists the names there are; an index past the end says how many.
  const auto unknown = error_of(kQuick, {"stages[soak].duration=1"});
  EXPECT_NE(unknown.find("'soak' is not an index or a name of that list (names: generate, prepare"), std::string::npos)
      << unknown;
  const auto past = error_of(kQuick, {"stages[9].duration=1"});
  EXPECT_NE(past.find("9 is not an index of that list"), std::string::npos) << past;
  // `~` removes a key: the seepage without its servo holds no wall.
  EXPECT_NE(cfddem::servo_of(load_case(kQuick).stages[3]), nullptr);
  EXPECT_EQ(cfddem::servo_of(load_case(kQuick, {"stages[seepage].servo=~"}).stages[3]), nullptr);
}

TEST(Case, StageBoundariesOverrideTheFluidsOwn) {
  const auto c = load_case(fs::path(CFDDEM_SOURCE_DIR) / "cases/validation/packed_bed.yaml");
  const auto inlet = static_cast<int>(cfddem::Face::ZMin);
  EXPECT_DOUBLE_EQ(c.stages[1].boundaries[inlet].value, 0.001);
  EXPECT_DOUBLE_EQ(c.stages.back().boundaries[inlet].value, 0.1);
  EXPECT_EQ(c.stages[4].boundaries[inlet].kind, cfddem::BoundaryKind::Pressure);
  EXPECT_FALSE(c.stages[1].integrate);
  EXPECT_FALSE(c.stages[0].fluid);
}

TEST(Case, ErrorsNameTheFileTheKeyAndTheExpectation) {
  const std::string file = kSettling.string();
  auto e = error_of(kSettling, {"dem.timestep=0"});
  EXPECT_NE(e.find(file), std::string::npos) << e;
  EXPECT_NE(e.find("dem.timestep"), std::string::npos) << e;
  EXPECT_NE(e.find("positive"), std::string::npos) << e;

  e = error_of(kSettling, {"dem.contact.restitution=two"});
  EXPECT_NE(e.find("dem.contact.restitution"), std::string::npos) << e;
  EXPECT_NE(e.find("'two'"), std::string::npos) << e;

  e = error_of(kSettling, {"fluid.force_treatment=sometimes"});
  EXPECT_NE(e.find("explicit, implicit"), std::string::npos) << e;

  e = error_of(kSettling, {"dem.particles[0].density=.inf"});
  EXPECT_NE(e.find("dem.particles[0].density"), std::string::npos) << e;

  e = error_of(kSettling, {"stages[0].colour=blue"});
  EXPECT_NE(e.find("unknown key 'stages[0].colour'"), std::string::npos) << e;

  e = error_of(kSettling, {"fluid.cells=[4, 0, 4]"});
  EXPECT_NE(e.find("fluid.cells"), std::string::npos) << e;
}

TEST(Case, SeveralFluidRanksOnlyForADecomposableSolverOverSharedMemory) {
  auto e = error_of(kSettling, {"processes.fluid.ranks=2"});
  EXPECT_NE(e.find("processes.fluid"), std::string::npos) << e;
  EXPECT_NE(e.find("unless fluid.solver is openfoam"), std::string::npos) << e;
  e = error_of(kSettling, {"fluid.solver=openfoam", "processes.fluid.ranks=2", "transport.kind=tcp"});
  EXPECT_NE(e.find("with transport kind tcp"), std::string::npos) << e;
  EXPECT_EQ(error_of(kSettling, {"fluid.solver=openfoam", "processes.fluid.ranks=2"}), "");
}

// A servo controller's parameters, like a drag law's: the resolved case holds every
// parameter the controller used, defaults included, in the shortest form that reads back.
TEST(Case, AServoControllerTakesItsOwnParameters) {
  const auto c = cfddem::load_case(kQuick, {"stages[consolidate].servo.controller={name: adaptive, smoothing: 0.5}"});
  EXPECT_EQ(cfddem::servo_of(c.stages[4])->controller, "adaptive");
  EXPECT_EQ(cfddem::servo_of(c.stages[4])->controller_parameters.size(), 3u);
  EXPECT_DOUBLE_EQ(cfddem::servo_of(c.stages[4])->controller_parameters.at("smoothing"), 0.5);
  EXPECT_NE(
      c.resolved_yaml.find("controller: {name: adaptive, smoothing: 0.5, integral_share: 1, learning_error: 0.05}"),
      std::string::npos)
      << c.resolved_yaml;
  EXPECT_EQ(cfddem::servo_of(cfddem::load_case(kQuick, {}).stages[4])->controller_parameters.at("smoothing"), 0.3);
  const auto e = error_of(kQuick, {"stages[consolidate].servo.controller={name: adaptive, gain: 0.5}"});
  EXPECT_NE(e.find("servo controller adaptive has no parameter 'gain'"), std::string::npos) << e;
}

// A solver's own section holds the words it declared, defaults included; only bare words
// pass, a key it did not declare is refused, an unknown solver lists the registered ones.
TEST(Case, AFluidSolverReadsItsOwnSection) {
  const auto c = cfddem::load_case(kSettling, {"fluid.solver=openfoam", "fluid.openfoam.pressure_solver=GAMG"});
  EXPECT_EQ(c.fluid->options.at("pressure_solver"), "GAMG");
  EXPECT_EQ(c.fluid->options.at("velocity_solver"), "PBiCGStab");
  EXPECT_TRUE(cfddem::load_case(kSettling, {}).fluid->options.empty());
  auto e = error_of(kSettling, {"fluid.solver=openfoam", "fluid.openfoam.pressure_solver='PCG; rm'"});
  EXPECT_NE(e.find("fluid.openfoam.pressure_solver: expected an OpenFOAM linear solver name"), std::string::npos) << e;
  e = error_of(kSettling, {"fluid.native.tolerance=1e-6"});
  EXPECT_NE(e.find("unknown key 'fluid.native.tolerance' (known keys here: none)"), std::string::npos) << e;
  e = error_of(kSettling, {"fluid.solver=lattice_boltzmann"});
  EXPECT_NE(e.find("expected one of native, openfoam"), std::string::npos) << e;
}

TEST(Case, LargeSpecimensAreSortedInMemoryByDefault) {
  EXPECT_EQ(load_case(kSettling).dem.sort_interval, 0);
  EXPECT_EQ(load_case(fs::path(CFDDEM_SOURCE_DIR) / "cases/benchmark/paper_dense.yaml").dem.sort_interval, 1000);
  EXPECT_EQ(load_case(kSettling, {"dem.sort_interval=50"}).dem.sort_interval, 50);
  EXPECT_NE(error_of(kSettling, {"dem.sort_interval=-1"}).find("dem.sort_interval"), std::string::npos);
}

TEST(Case, RejectsAPourRegionNarrowerThanItsGrains) {
  const auto e = error_of(fs::path(CFDDEM_SOURCE_DIR) / "cases/validation/packed_bed.yaml",
                          {"dem.particles[0].region.max[2]=0.0005"});
  EXPECT_NE(e.find("dem.particles[0].region"), std::string::npos) << e;
}

TEST(Case, FluidStageNeedsAFluidSection) {
  const auto p = write_temp("no_fluid.yaml", R"(
dem:
  timestep: 1.0e-5
  domain: {min: [0, 0, 0], max: [0.01, 0.01, 0.01]}
  contact: {youngs_modulus: 1.0e7, poisson_ratio: 0.3, restitution: 0.5}
  particles: [{name: a, diameter: 0.002, density: 2700, positions: [[0.005, 0.005, 0.005]]}]
stages: [{name: s, duration: 0.1, fluid: true}]
)");
  const auto e = error_of(p, {});
  EXPECT_NE(e.find("stages[0].fluid"), std::string::npos) << e;
}

TEST(Case, FinesContentSetsTheFinesCount) {
  const auto base = write_temp("gap_graded.yaml", R"(
dem:
  timestep: 5.0e-7
  domain: {min: [0, 0, 0], max: [0.09, 0.09, 0.135]}
  contact: {youngs_modulus: 1.0e9, poisson_ratio: 0.3, restitution: 0.5}
  particles:
    - {name: coarse, diameter: 0.012, density: 2720, count: 100, region: {min: [0, 0, 0], max: [0.09, 0.09, 0.135]}}
    - {name: fine, diameter: 0.002, density: 2720, region: {min: [0, 0, 0], max: [0.09, 0.09, 0.135]},
       fines_content: {of: coarse, mass_fraction: 0.1}}
stages: [{name: pour, duration: 0.1}]
)");
  // FC / (1 - FC) x 6^3 fines per coarse grain: 24, 54 and 93 at 10, 20 and 30 %.
  EXPECT_EQ(load_case(base).dem.particles[1].count, 2400);
  EXPECT_EQ(load_case(base, {"dem.particles[1].fines_content.mass_fraction=0.2"}).dem.particles[1].count, 5400);
  EXPECT_EQ(load_case(base, {"dem.particles[1].fines_content.mass_fraction=0.3"}).dem.particles[1].count, 9257);
  const auto c = load_case(base, {"dem.particles[1].fines_content.mass_fraction=0.3"});
  const double coarse = 100 * std::pow(0.012, 3), fines = c.dem.particles[1].count * std::pow(0.002, 3);
  EXPECT_NEAR(fines / (fines + coarse), 0.3, 1e-4);
  EXPECT_NE(error_of(base, {"dem.particles[1].fines_content.of=gravel"}).find("fines_content.of"), std::string::npos);
  EXPECT_NE(error_of(base, {"dem.particles[1].count=5"}).find("one of count, fills or fines_content"),
            std::string::npos);
}

namespace {}

TEST(Case, CoarseSkeletonCountIsTheSameForEveryFinesContent) {
  const auto fc10 = load_case(kQuick, {"dem.particles[1].fines_content.mass_fraction=0.1"});
  const auto fc30 = load_case(kQuick, {"dem.particles[1].fines_content.mass_fraction=0.3"});
  // 36 x 36 x 48 mm at e = 0.75: V / (1 + e) / (pi d^3 / 6) = 39.3 grains of 12 mm.
  EXPECT_EQ(fc10.dem.particles[0].count, 39);
  EXPECT_EQ(fc30.dem.particles[0].count, 39);
  EXPECT_EQ(fc10.dem.particles[1].count, std::lround(0.1 / 0.9 * 39 * 216));
  EXPECT_EQ(fc30.dem.particles[1].count, std::lround(0.3 / 0.7 * 39 * 216));
}

TEST(Case, SeepageMakesTheFlowFacesPressureFaces) {
  const auto c = load_case(kQuick);  // flowing up, the screen on z_max
  for (auto f : {cfddem::Face::ZMin, cfddem::Face::ZMax})
    EXPECT_EQ(c.stages[3].boundaries[static_cast<int>(f)].kind, cfddem::BoundaryKind::Pressure);
  EXPECT_EQ(c.stages[3].boundaries[static_cast<int>(cfddem::Face::XMin)].kind, cfddem::BoundaryKind::Wall);
  // The stages without seepage keep the fluid's own faces.
  EXPECT_EQ(c.stages[0].boundaries[static_cast<int>(cfddem::Face::ZMin)].kind,
            c.fluid->boundaries[static_cast<int>(cfddem::Face::ZMin)].kind);
  // Downward flow leaves through z_min: a screen on z_max would hold back what it erodes.
  expect_error([] { load_case(kQuick, {"stages[seepage].seepage.flow_direction=down"}); },
               "stages[3].screen: expected a screen on the seepage outlet z_min (dem.screen.face: z_min), where "
               "the fines leave, got dem.screen.face z_max");
}

TEST(Case, PerPressureStagesComeLastAndSkippedStagesAreLeftOut) {
  const auto c = load_case(kQuick, {"confining_pressures=[100000, 200000]"});
  EXPECT_EQ(c.branch_point(), 4u);
  EXPECT_TRUE(c.stages[5].per_branch);
  EXPECT_TRUE(std::isnan(cfddem::servo_of(c.stages[4])->target_stress));
  const auto intact = load_case(kQuick, {"stages[seepage].skip=true"});
  ASSERT_EQ(intact.stages.size(), 5u);
  EXPECT_EQ(intact.stages[3].name, "consolidate");
  EXPECT_EQ(intact.branch_point(), 3u);
  EXPECT_NE(error_of(kQuick, {"stages[0].skip=true", "stages[1].skip=true", "stages[confine].skip=true",
                              "stages[seepage].skip=true"})
                .find("a shared stage before the per-pressure stages"),
            std::string::npos);
}

// A skipped stage is checked for its keys, not for what only a running one needs: the
// per-pressure stages left out, with or without confining pressures, is a case that loads.
TEST(Case, ASkippedStageNeedsNoConfiningPressures) {
  const std::vector<std::string> dry{"stages[consolidate].skip=true", "stages[shear].skip=true"};
  auto without = dry;
  without.push_back("confining_pressures=[]");
  EXPECT_EQ(load_case(kQuick, without).stages.size(), 4u);
  EXPECT_EQ(load_case(kQuick, dry).stages.size(), 4u);
  EXPECT_NE(error_of(kQuick, {"confining_pressures=[]"}).find("'confining' without confining_pressures"),
            std::string::npos);
  auto typo = dry;
  typo.push_back("stages[consolidate].servo.target_stres=1000");
  EXPECT_NE(error_of(kQuick, typo).find("stages[4].servo.target_stres"), std::string::npos) << error_of(kQuick, typo);
}

// `cfddem run --until NAME` skips the stages after NAME, in the resolved case too.
TEST(Case, UntilAStageSkipsTheLaterOnes) {
  const auto skips = cfddem::skips_after(kQuick, {}, "seepage");
  EXPECT_EQ(skips, (std::vector<std::string>{"stages[4].skip=true", "stages[5].skip=true"}));
  const auto c = load_case(kQuick, skips);
  ASSERT_EQ(c.stages.size(), 4u);
  EXPECT_EQ(c.stages.back().name, "seepage");
  EXPECT_NE(c.resolved_yaml.find("skip: true"), std::string::npos);
  expect_error<cfddem::CaseError>([] { cfddem::skips_after(kQuick, {}, "shaer"); },
                                  "--until shaer: " + kQuick.string() +
                                      " has no stage of that name (its stages: generate, prepare, confine, seepage, "
                                      "consolidate, shear)");
}

TEST(Case, AVoidRatioTargetNeedsRoomToCloseAndWallsOfItsOwnOnOneAxis) {
  EXPECT_NE(error_of(kQuick, {"stages[seepage].target_void_ratio={void_ratio: 0.9}"}).find("below the domain's 0.851"),
            std::string::npos);
  EXPECT_NE(error_of(kQuick, {"stages[seepage].target_void_ratio={void_ratio: 0.8, walls: [z_max, x_min]}"})
                .find("walls on one axis"),
            std::string::npos);
  EXPECT_NE(
      error_of(kQuick, {"stages[1].target_void_ratio={void_ratio: 0.8}"}).find("walls the stage's servo does not move"),
      std::string::npos);
}

TEST(Case, GrainsGrowInTheFirstStageOnlyAndWithinItsDuration) {
  const auto c = load_case(kQuick);
  ASSERT_TRUE(c.stages[0].grain_growth.has_value());
  EXPECT_DOUBLE_EQ(c.stages[0].grain_growth->initial_scale, 0.75);
  EXPECT_FALSE(c.stages[0].gravity);
  EXPECT_TRUE(c.stages[3].gravity);  // the default: seepage has weight
  EXPECT_NE(error_of(kQuick, {"stages[1].grain_growth={initial_scale: 0.8, duration: 0.01}"})
                .find("grain_growth in the first stage only"),
            std::string::npos);
  EXPECT_NE(error_of(kQuick, {"stages[0].grain_growth.duration=0.2"}).find("no longer than the stage (0.1 s)"),
            std::string::npos);
  EXPECT_NE(error_of(kQuick, {"stages[0].grain_growth.initial_scale=1.2"}).find("a fraction in (0, 1]"),
            std::string::npos);
  EXPECT_NE(error_of(kQuick, {"stages[0].gravity=sometimes"}).find("stages[0].gravity"), std::string::npos);
}

// Friction and rolling resistance per pair of groups: one number for every pair or each
// pair named once (either way round), per stage too; the resolved case names every pair
// and reads back the same; a stage's rolling resistance turns the rolling model on for
// the whole run.
TEST(Case, ContactsTakeACoefficientPerPairOfGroups) {
  const auto c =
      load_case(kQuick, {"dem.contact.friction={coarse-coarse: 0.5, fine-coarse: 0.3, fine-fine: 0.1}",
                         "stages[seepage].rolling_friction={coarse-coarse: 0.05, coarse-fine: 0, fine-fine: 0}"});
  EXPECT_EQ(c.dem.contact.friction.at(0, 1), 0.3);
  EXPECT_EQ(c.dem.contact.friction.at(1, 0), 0.3);
  EXPECT_EQ(c.dem.contact.friction.at(1, 1), 0.1);
  EXPECT_EQ(c.stages[0].friction.at(1, 1), 0.0);  // the generate stage's own 0, for every pair
  EXPECT_EQ(c.stages[1].friction, c.dem.contact.friction);
  EXPECT_EQ(c.stages[3].rolling_friction.at(0, 1), 0.0);
  EXPECT_EQ(c.stages[4].rolling_friction.at(0, 1), 0.05);
  EXPECT_NE(c.resolved_yaml.find("coarse-fine: 0.3"), std::string::npos) << c.resolved_yaml;
  const auto again = load_case(write_temp("pairs.yaml", c.resolved_yaml));
  EXPECT_EQ(again.dem.contact.friction, c.dem.contact.friction);
  EXPECT_EQ(again.stages[3].rolling_friction, c.stages[3].rolling_friction);

  EXPECT_FALSE(load_case(kSettling).dem.contact.rolling_model);
  EXPECT_TRUE(load_case(kSettling, {"stages[0].rolling_friction=0.1"}).dem.contact.rolling_model);
}

TEST(Case, APairTableNamesEveryPairOfItsGroupsOnce) {
  auto e = error_of(kQuick, {"dem.contact.friction={coarse-coarse: 0.5, coarse-fine: 0.3}"});
  EXPECT_NE(e.find("dem.contact.friction.fine-fine: expected a non-negative number, or one for each pair of particle "
                   "groups (coarse-coarse, coarse-fine, fine-fine), got nothing"),
            std::string::npos)
      << e;
  e = error_of(kQuick, {"stages[1].friction={coarse-coarse: 0.5, coarse-sand: 0.3, fine-fine: 0.1}"});
  EXPECT_NE(e.find("stages[1].friction.coarse-sand: expected a pair of particle groups"), std::string::npos) << e;
  e = error_of(kQuick,
               {"dem.contact.rolling_friction={coarse-coarse: 0.5, coarse-fine: 0.3, fine-coarse: 0.2, fine-fine: 0}"});
  EXPECT_NE(e.find("dem.contact.rolling_friction.fine-coarse: expected each pair once"), std::string::npos) << e;
  e = error_of(kQuick, {"dem.contact.friction={coarse-coarse: 0.5, coarse-fine: -0.3, fine-fine: 0.1}"});
  EXPECT_NE(e.find("dem.contact.friction: expected a non-negative number"), std::string::npos) << e;
  EXPECT_NE(e.find("-0.3 for coarse-fine"), std::string::npos) << e;
  e = error_of(kQuick, {"stages[0].friction=slippery"});
  EXPECT_NE(e.find("stages[0].friction"), std::string::npos) << e;
}
