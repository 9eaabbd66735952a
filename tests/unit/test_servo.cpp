#include <cmath>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "cfddem/models/servo.hpp"

namespace {

// A wall against a model specimen whose force grows with the wall's inward travel as
// k x^p (p = 1: linear springs, p = 1.5: Hertzian contacts), once past first contact.
// `swell` [m per update] is the specimen expanding towards the wall, as a dilating
// specimen does in shear.
struct ModelSpecimen {
  double stiffness, exponent, gap, swell = 0;
  double force(double x, int update) const {
    const double travel = x + swell * update - gap;
    return travel > 0 ? stiffness * std::pow(travel, exponent) : 0.0;
  }
};

// Runs the servo for `updates` intervals; returns the stresses it produced.
std::vector<double> drive(const ModelSpecimen& m, double target, int updates,
                          const std::map<std::string, double>& parameters = {}) {
  const double area = 1e-3, interval = 1e-4;
  auto servo = cfddem::make_servo("adaptive", {target, 0.05, 0.5}, parameters);
  std::vector<double> stress;
  double x = 0;
  for (int i = 0; i < updates; ++i) {
    const double f = m.force(x, i);
    stress.push_back(f / area);
    x += servo->velocity({f, x, area}, interval) * interval;
  }
  return stress;
}

}  // namespace

TEST(AdaptiveServo, ReachesAndHoldsTheTargetOnSoftAndStiffSpecimens) {
  for (double exponent : {1.0, 1.5})
    for (double stiffness : {1e4, 1e6, 1e8}) {
      const auto stress = drive({stiffness, exponent, 1e-4}, 2e4, 4000);
      for (std::size_t i = stress.size() - 100; i < stress.size(); ++i)
        ASSERT_NEAR(stress[i], 2e4, 200) << "k = " << stiffness << ", p = " << exponent << ", update " << i
                                         << ", stress before: " << stress[i - 1];
    }
}

TEST(AdaptiveServo, HoldsTheTargetWhileTheSpecimenSwells) {
  for (double stiffness : {1e5, 1e7}) {
    // Swelling by 1e-8 m per update: a proportional servo alone would lag by 1e-8 k / A.
    const auto stress = drive({stiffness, 1.0, 1e-4, 1e-8}, 2e4, 6000);
    for (std::size_t i = stress.size() - 2000; i < stress.size(); ++i)
      ASSERT_NEAR(stress[i], 2e4, 100) << "k = " << stiffness << ", update " << i;
  }
}

// A stiff specimen that swells faster than the servo can follow (each interval's swelling
// is 20 times the target's stress), then stops and goes 100 times softer, as a stiff
// granular specimen does past its peak, still carrying a tenth of the target on the wall:
// the outward speed the servo learnt is no longer needed, and the stress must come back.
// (When the stiffness it learnt fell, that speed grew a hundredfold with it, and the wall
// left at its speed limit for good.)
TEST(AdaptiveServo, ForgetsASteadySpeedOnceTheSpecimenStopsPushing) {
  const double area = 1e-3, interval = 1e-4, target = 2e4, floor = 0.1 * target * area;
  auto servo = cfddem::make_servo("adaptive", {target, 0.05, 0.5});
  const double stiff = 1e10, swell = 4e-8;  // [N/m], [m per update]
  const int settle = 1000, dilation = 4000;
  double x = 0, x_stop = 0, f_stop = 0;
  for (int i = 0; i < dilation + 3000; ++i) {
    double f;
    if (i < dilation) {
      const double travel = x + swell * std::max(0, i - settle) - 1e-4;
      f = travel > 0 ? stiff * travel : 0.0;
      x_stop = x;
      f_stop = f;
    } else {
      f = std::max(floor, f_stop + stiff / 100 * (x - x_stop));
    }
    if (i == dilation - 1) ASSERT_GT(f / area, 10 * target) << "the dilation overloads the wall";
    if (i > dilation + 1000) ASSERT_NEAR(f / area, target, 0.01 * target) << "update " << i;
    x += servo->velocity({f, x, area}, interval) * interval;
  }
}

TEST(AdaptiveServo, ApproachesAtTheSpeedLimitBeforeContact) {
  auto servo = cfddem::make_servo("adaptive", {1e4, 0.05, 0.5});
  EXPECT_DOUBLE_EQ(servo->velocity({0.0, 0.0, 1e-3}, 1e-4), 0.05);
}

TEST(AdaptiveServo, BacksOffWhenOverloaded) {
  auto servo = cfddem::make_servo("adaptive", {1e4, 0.05, 0.5});
  EXPECT_LT(servo->velocity({100.0, 0.0, 1e-3}, 1e-4), 0.0);  // 1e5 Pa against 1e4 wanted
}

// Without its integral (integral_share 0) the servo is proportional only and lags a
// swelling specimen by the stress that makes the swelling speed, v k dt / (gain A) with
// the stiffness it learnt (200 Pa at the true one); with it, it holds the target.
TEST(AdaptiveServo, TakesItsOwnParameters) {
  const ModelSpecimen swelling{1e7, 1.0, 1e-4, 1e-8};
  EXPECT_GT(drive(swelling, 2e4, 6000, {{"integral_share", 0.0}}).back() - 2e4, 100);
  EXPECT_LT(std::abs(drive(swelling, 2e4, 6000).back() - 2e4), 5);
  std::map<std::string, double> used;
  cfddem::make_servo("adaptive", {2e4, 0.05, 0.5}, {{"smoothing", 0.5}}, &used);
  EXPECT_EQ(used, (std::map<std::string, double>{{"integral_share", 1.0}, {"learning_error", 0.05}, {"smoothing", 0.5}}));
  try {
    cfddem::make_servo("adaptive", {2e4, 0.05, 0.5}, {{"smothing", 0.5}});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("servo controller adaptive has no parameter 'smothing' (its parameters: "
                                         "integral_share, learning_error, smoothing)"),
              std::string::npos)
        << e.what();
  }
}

TEST(ServoRegistry, UnknownNameListsTheValidOnes) {
  try {
    cfddem::make_servo("pid_typo", {1e4, 0.05, 0.5});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("adaptive"), std::string::npos) << e.what();
  }
}
