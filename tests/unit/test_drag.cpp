#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "cfddem/case/case.hpp"
#include "cfddem/models/drag.hpp"
#include "cfddem/case/stability.hpp"
#include "expect_error.hpp"

using cfddem::DragQuery;

namespace {
constexpr double kRho = 1000, kMu = 1e-3, kD = 0.002;
}

TEST(DiFelice, StaysFiniteAsTheSlipVanishes) {
  const auto law = cfddem::make_drag_law("di_felice");
  const double k0 = law->coefficient({kD, 1.0, 0.0, kRho, kMu});
  EXPECT_TRUE(std::isfinite(k0));
  // Cd -> 23.04 / Re at low Re: K -> 2.88 pi mu d, 4 % below Stokes.
  EXPECT_NEAR(k0 / (2.88 * M_PI * kMu * kD), 1.0, 1e-3);
  EXPECT_NEAR(law->coefficient({kD, 1.0, 1e-9, kRho, kMu}), k0, 1e-3 * k0);
}

TEST(DiFelice, MatchesTheClosedFormAtModerateReynolds) {
  const auto law = cfddem::make_drag_law("di_felice");
  const double n = 0.4, u = 0.05;
  const double re = n * kRho * kD * u / kMu;
  const double cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
  const double chi = 3.7 - 0.65 * std::exp(-std::pow(1.5 - std::log10(re), 2) / 2);
  // Model-A drag is n times the paper's total force 1/8 Cd rho pi d^2 u^2 n^(1-chi).
  const double total = 0.125 * cd * kRho * M_PI * kD * kD * u * u * std::pow(n, 1 - chi);
  EXPECT_NEAR(law->coefficient({kD, n, u, kRho, kMu}) * u, n * total, 1e-9 * total);
}

// The closed form at porosities from a dense bed to a lone grain and particle Reynolds
// numbers from creeping flow to 1000, where chi and Cd change most.
TEST(DiFelice, MatchesTheClosedFormOverPorosityAndReynolds) {
  const auto law = cfddem::make_drag_law("di_felice");
  for (const double n : {0.35, 0.45, 0.6, 0.8, 0.95, 1.0})
    for (const double re : {0.01, 0.3, 3.0, 30.0, 300.0, 1000.0}) {
      const double u = re * kMu / (n * kRho * kD);
      const double cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
      const double chi = 3.7 - 0.65 * std::exp(-std::pow(1.5 - std::log10(re), 2) / 2);
      const double total = 0.125 * cd * kRho * M_PI * kD * kD * u * u * std::pow(n, 1 - chi);
      EXPECT_NEAR(law->coefficient({kD, n, u, kRho, kMu}) * u / (n * total), 1.0, 1e-9) << "n " << n << ", Re " << re;
    }
}

TEST(DiFelice, DenserBedsDragMore) {
  const auto law = cfddem::make_drag_law("di_felice");
  EXPECT_GT(law->coefficient({kD, 0.4, 0.01, kRho, kMu}), 5 * law->coefficient({kD, 1.0, 0.01, kRho, kMu}));
}

TEST(DragRegistry, UnknownNameListsTheValidOnes) {
  try {
    cfddem::make_drag_law("stokes_typo");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stokes_typo"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("di_felice"), std::string::npos);
  }
}

TEST(Stability, TerminalVelocityBalancesTheBuoyantWeight) {
  const auto law = cfddem::make_drag_law("di_felice");
  const double u = cfddem::terminal_velocity(*law, kD, 2720, kRho, kMu, 9.81);
  const double weight = (2720 - kRho) * 9.81 * M_PI * std::pow(kD, 3) / 6;
  EXPECT_NEAR(law->coefficient({kD, 1.0, u, kRho, kMu}) * u, weight, 1e-9 * weight);
  EXPECT_NEAR(u, 0.25, 0.01);
}

TEST(Stability, RayleighStepOfAFineGrain) {
  // pi r sqrt(rho / G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu)), worked by hand.
  EXPECT_NEAR(cfddem::rayleigh_step(1e-3, 2720, 1e7, 0.3), 9.03e-5, 0.01e-5);
}

TEST(DragParameters, ALawTakesItsOwnAndRefusesOthers) {
  cfddem::ModelParameters given({{"exponent", 2.5}});
  EXPECT_DOUBLE_EQ(given.number("exponent", 3.65), 2.5);
  EXPECT_DOUBLE_EQ(given.number("correction", 1.0), 1.0);  // the default, recorded as used
  EXPECT_EQ(given.used().size(), 2u);
  EXPECT_NO_THROW(given.check_all_used("drag law x"));
  cfddem::ModelParameters stray({{"exponnent", 2.5}});
  stray.number("exponent", 3.65);
  try {
    stray.check_all_used("drag law x");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no parameter 'exponnent' (its parameters: exponent)"), std::string::npos)
        << e.what();
  }
}

TEST(DragParameters, TheCaseNamesTheLawAndAParameterItDoesNotHave) {
  const auto settling = std::filesystem::path(CFDDEM_SOURCE_DIR) / "cases/validation/settling.yaml";
  const auto c = cfddem::load_case(settling, {"fluid.drag={law: di_felice}"});
  EXPECT_EQ(c.fluid->drag.law, "di_felice");
  try {
    cfddem::load_case(settling, {"fluid.drag={law: di_felice, exponent: 2}"});
    FAIL() << "no exception";
  } catch (const cfddem::CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("fluid.drag"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("drag law di_felice has no parameter 'exponent'"), std::string::npos)
        << e.what();
  }
}

namespace {
// A law with a parameter, registered by this test alone, as a law's own file would.
struct ScaledStokes final : cfddem::DragLaw {
  explicit ScaledStokes(cfddem::ModelParameters& p) : factor(p.number("factor", 2.0)) {}
  double coefficient(const cfddem::DragQuery& q) const override { return factor * 3 * M_PI * q.viscosity * q.diameter; }
  double factor;
};
const cfddem::Registration<cfddem::DragLaws> scaled_stokes{
    cfddem::drag_laws(), "scaled_stokes_for_test",
    [](cfddem::ModelParameters& p) { return std::make_unique<ScaledStokes>(p); }};
}  // namespace

TEST(DragParameters, TheResolvedCaseHoldsEveryParameterTheLawUsed) {
  const auto settling = std::filesystem::path(CFDDEM_SOURCE_DIR) / "cases/validation/settling.yaml";
  // A bare name: the default goes into the resolved case, which reads back the same.
  const auto bare = cfddem::load_case(settling, {"fluid.drag=scaled_stokes_for_test"});
  EXPECT_DOUBLE_EQ(bare.fluid->drag.parameters.at("factor"), 2.0);
  const auto resolved = std::filesystem::temp_directory_path() / "cfddem-drag-resolved.yaml";
  std::ofstream(resolved) << bare.resolved_yaml;
  const auto again = cfddem::load_case(resolved);
  EXPECT_EQ(again.fluid->drag.law, "scaled_stokes_for_test");
  EXPECT_DOUBLE_EQ(again.fluid->drag.parameters.at("factor"), 2.0);
  // A given value is the one the law takes.
  const auto given = cfddem::load_case(settling, {"fluid.drag={law: scaled_stokes_for_test, factor: 5}"});
  const auto law = cfddem::make_drag_law(given.fluid->drag);
  EXPECT_NEAR(law->coefficient({1e-3, 1.0, 0.1, 1000, 1e-3}), 5 * 3 * M_PI * 1e-3 * 1e-3, 1e-15);
  std::filesystem::remove(resolved);
}

// A fixed bed carries the drag as -n grad p (model A), so the bed's drag per volume over
// n is Ergun's pressure gradient at the superficial velocity n u.
TEST(Gidaspow, FixedBedGivesErgunsPressureGradient) {
  const auto law = cfddem::make_drag_law("gidaspow");
  const double n = 0.4, u = 0.05, superficial = n * u;
  const double grains_per_volume = (1 - n) / (M_PI * std::pow(kD, 3) / 6);
  const double gradient = grains_per_volume * law->coefficient({kD, n, u, kRho, kMu}) * u / n;
  const double ergun = 150 * std::pow(1 - n, 2) * kMu * superficial / (std::pow(n, 3) * kD * kD) +
                       1.75 * (1 - n) * kRho * superficial * superficial / (std::pow(n, 3) * kD);
  EXPECT_NEAR(gradient / ergun, 1.0, 1e-9);
}

// Both branches over the porosities and Reynolds numbers of beds and suspensions: Ergun's
// gradient below the switch, Wen and Yu's beta = 3/4 Cd rho_f n (1 - n) |u_r| / d n^-2.65 above.
TEST(Gidaspow, EachBranchIsItsClosedForm) {
  const auto law = cfddem::make_drag_law("gidaspow");
  const double grain = M_PI * std::pow(kD, 3) / 6;
  for (const double n : {0.36, 0.5, 0.7, 0.79, 0.8, 0.9, 0.99})
    for (const double re : {0.01, 1.0, 50.0, 500.0, 2000.0}) {
      const double u = re * kMu / (n * kRho * kD);
      double beta;
      if (n < 0.8) {
        beta = 150 * std::pow(1 - n, 2) * kMu / (n * kD * kD) + 1.75 * (1 - n) * kRho * u / kD;
      } else {
        const double cd = re < 1000 ? 24 / re * (1 + 0.15 * std::pow(re, 0.687)) : 0.44;
        beta = 0.75 * cd * kRho * n * (1 - n) * u / kD * std::pow(n, -2.65);
      }
      EXPECT_NEAR(law->coefficient({kD, n, u, kRho, kMu}) / (beta * grain / (1 - n)), 1.0, 1e-9)
          << "n " << n << ", Re " << re;
    }
}

TEST(Gidaspow, ALoneGrainAtLowReynoldsFeelsStokes) {
  const auto law = cfddem::make_drag_law("gidaspow");
  EXPECT_NEAR(law->coefficient({kD, 1.0, 1e-9, kRho, kMu}) / (3 * M_PI * kMu * kD), 1.0, 1e-4);  // Re = 2e-6
}

TEST(Gidaspow, TakesErgunsConstantsAsParameters) {
  const auto standard = cfddem::make_drag_law("gidaspow");
  const auto macdonald = cfddem::make_drag_law({"gidaspow", {{"viscous_coefficient", 180}, {"inertial_coefficient", 0}}});
  // At vanishing slip only the viscous term is left: the ratio of the constants.
  EXPECT_NEAR(macdonald->coefficient({kD, 0.4, 1e-12, kRho, kMu}) / standard->coefficient({kD, 0.4, 1e-12, kRho, kMu}),
              1.2, 1e-6);
  // Above the switch porosity (0.95 here) Wen and Yu's law does not see Ergun's constants.
  const auto late = cfddem::make_drag_law({"gidaspow", {{"switch_porosity", 0.95}, {"viscous_coefficient", 180}}});
  EXPECT_GT(late->coefficient({kD, 0.9, 0.01, kRho, kMu}), 1.1 * standard->coefficient({kD, 0.9, 0.01, kRho, kMu}));
  expect_error<std::invalid_argument>([] { cfddem::make_drag_law({"gidaspow", {{"switch_porosity", 1.5}}}); },
                                       "drag law gidaspow needs viscous_coefficient > 0, inertial_coefficient >= 0, "
                                       "switch_porosity in (0, 1]");
}
