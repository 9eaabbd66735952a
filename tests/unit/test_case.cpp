#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "cfddem/case.hpp"

namespace fs = std::filesystem;
using cfddem::CaseError;
using cfddem::load_case;

namespace {

const fs::path kSettling = fs::path(CFDDEM_SOURCE_DIR) / "cases/validation/settling.yaml";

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

TEST(Case, RejectsSeedsLiggghtsWouldAbortOn) {
  const auto e = error_of(fs::path(CFDDEM_SOURCE_DIR) / "cases/validation/packed_bed.yaml",
                          {"dem.particles[0].seed=12345"});
  EXPECT_NE(e.find("prime"), std::string::npos) << e;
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
