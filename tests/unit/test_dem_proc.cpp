// dem_proc as a real process (real LIGGGHTS, shared memory and ZeroMQ), driven through
// the protocol the coupler speaks.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <zmq.hpp>

#include "cfddem/case/case.hpp"
#include "cfddem/wire/channel.hpp"
#include "cfddem/wire/segment.hpp"
#include "child_process.hpp"
#include "expect_error.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
namespace protocol = cfddem::protocol;

namespace {

constexpr double kDt = 1e-5, kG = 9.81;
constexpr double kMass = 2720 * M_PI * 0.002 * 0.002 * 0.002 / 6;

class DemProc : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = fs::temp_directory_path() / fmt::format("cfddem-dem-proc-{}-{}", name, ::getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "dem");
    // The settling scene: one grain at rest, fluid forces on in its only stage.
    const auto c = cfddem::load_case(fs::path(CFDDEM_SOURCE_DIR) / "cases/validation/settling.yaml", overrides());
    std::ofstream(dir_ / "case.yaml") << c.resolved_yaml;
    segment_name_ = fmt::format("cfddem-test-dem-{}", ::getpid());
    segment_ = std::make_unique<cfddem::Segment>(cfddem::Segment::create(segment_name_, c.segment_slots()));
    const std::string endpoint = "ipc://" + (dir_ / "dem.ipc").string();
    client_ = std::make_unique<cfddem::Client>(ctx_, "dem_proc", endpoint);
    process_ = std::make_unique<cfddem::ChildProcess>(
        "dem_proc", CFDDEM_DEM_PROC,
        std::vector<std::string>{"--case", (dir_ / "case.yaml").string(), "--endpoint", endpoint, "--segment",
                                 segment_name_, "--workdir", (dir_ / "dem").string()},
        dir_ / "dem_proc.log");
    begin(0);
  }

  // Begins stage `index` with its DEM settings as the coupler plans them (at a branch's
  // `pressure`).
  protocol::Reply begin(int index, double pressure = 0) {
    const cfddem::Case c = cfddem::load_case(dir_ / "case.yaml");
    const auto& dem = c.stages.at(index).dem;
    return call(protocol::Request::begin_stage(
        index, {}, cfddem::dem_settings(pressure > 0 ? cfddem::stage_dem_at(dem, c.dem, pressure) : dem)));
  }

  void TearDown() override {
    if (process_) {
      try {
        call(protocol::Request::shutdown());
      } catch (...) {
      }
      process_->stop(5);
    }
    process_.reset();
    client_.reset();
    segment_.reset();
    cfddem::Segment::remove(segment_name_);
    fs::remove_all(dir_);
  }

  virtual std::vector<std::string> overrides() const { return {}; }

  protocol::Reply call(protocol::Request r) {
    return client_->call(r, 60s, [this] { process_->check_alive(); });
  }

  // `steps` DEM steps of `dt` each (the fluid's duration, which dem_proc does not take).
  protocol::Reply advance(std::int64_t steps, double dt = kDt) {
    return call(protocol::Request::advance(steps, static_cast<double>(steps) * dt));
  }

  double vz() const { return segment_->slots().velocity[2]; }
  double z() const { return segment_->slots().position[2]; }
  void fluid_force(double fz, double drag, double fluid_vz) {
    auto& s = segment_->slots();
    s.force_explicit[2] = fz;
    s.drag_coefficient[0] = drag;
    s.fluid_velocity[2] = fluid_vz;
  }

  fs::path dir_;
  std::string segment_name_;
  zmq::context_t ctx_;
  std::unique_ptr<cfddem::Segment> segment_;
  std::unique_ptr<cfddem::Client> client_;
  std::unique_ptr<cfddem::ChildProcess> process_;
};

}  // namespace

TEST_F(DemProc, PublishesTheParticleBeforeTheFirstInterval) {
  EXPECT_EQ(segment_->slots().alive[0], 1);
  EXPECT_NEAR(z(), 0.14, 1e-12);
  EXPECT_NEAR(segment_->slots().radius[0], 0.001, 1e-12);
}

TEST_F(DemProc, ExplicitForceActsAtEveryStep) {
  fluid_force(2 * kMass * kG, 0, 0);  // twice the weight upwards: net acceleration +g
  advance(1000);
  // Velocity Verlet: the first half-kick of an interval still uses the force of the
  // step before it (here the weight alone), so the new force acts for N - 1/2 steps.
  EXPECT_NEAR(vz(), kG * 999 * kDt, 1e-6 * kG * 1000 * kDt);
}

TEST_F(DemProc, ImplicitDragRelaxesTowardsTheFluidVelocity) {
  const double tau = 2e-3, fluid_vz = 0.1;
  fluid_force(kMass * kG, kMass / tau, fluid_vz);  // weight balanced, drag K (u_f - v)
  advance(200);
  EXPECT_NEAR(vz(), fluid_vz * (1 - std::exp(-1.0)), 5e-3 * fluid_vz);
  advance(2000);
  EXPECT_NEAR(vz(), fluid_vz, 1e-4 * fluid_vz);
}

// The grain starts just above the floor and barely bounces.
class DemProcOnFloor : public DemProc {
  std::vector<std::string> overrides() const override {
    return {"dem.particles[0].positions=[[0.015, 0.015, 0.0011]]", "dem.contact.restitution=0.1"};
  }
};

TEST_F(DemProcOnFloor, MovingFloorCarriesTheGrainAndFeelsItsWeight) {
  advance(5000);
  EXPECT_NEAR(z(), 0.001, 2e-5);
  // The roof moves too, and is then changed alone: each wall keeps its own velocity.
  call(protocol::Request::set_wall_motion({{"z_min", {0.0, 0.0, 0.1}}, {"z_max", {0.0, 0.0, -0.3}}}));
  call(protocol::Request::set_wall_motion({{"z_max", {0.0, 0.0, -0.2}}}));
  const auto reply = advance(5000);
  EXPECT_NEAR(reply.values.at("wall_position.z_max"), 0.15 - 0.2 * 5000 * kDt, 1e-9);
  EXPECT_NEAR(reply.values.at("wall_position.x_min"), 0.0, 1e-12);
  EXPECT_NEAR(vz(), 0.1, 0.01);
  EXPECT_NEAR(z(), 0.001 + 0.1 * 5000 * kDt, 2e-4);
  EXPECT_NEAR(std::abs(reply.values.at("wall_force.z_min.z")), kMass * kG, 0.01 * kMass * kG);
  EXPECT_NEAR(reply.values.at("wall_position.z_min"), 0.1 * 5000 * kDt, 1e-9);
  // Thrown up at 0.1 m/s, it lands on the stopped floor; the halt rides on the advance it
  // applies to, as the coupler sends it.
  call(protocol::Request::advance(20000, 20000 * kDt, {{"z_min", {0.0, 0.0, 0.0}}}));
  EXPECT_NEAR(z(), 0.001 + 0.1 * 5000 * kDt, 2e-5);
  EXPECT_NEAR(vz(), 0.0, 1e-3);
  expect_error<std::runtime_error>([&] { call(protocol::Request::set_wall_motion({{"roof", {0.0, 0.0, 1.0}}})); },
                                   "no wall named 'roof' (walls: x_min x_max y_min y_max z_min z_max)");
}

// Grains softer than LIGGGHTS's own floor for SI units (5e6 Pa), which dem_proc lifts.
class DemProcOnSoftFloor : public DemProc {
  std::vector<std::string> overrides() const override {
    return {"dem.particles[0].positions=[[0.015, 0.015, 0.0011]]", "dem.contact.restitution=0.1",
            "dem.contact.youngs_modulus=1.0e6"};
  }
};

// At rest on the floor the grain's weight is the Hertz force of its overlap with the
// wall (the wall of the same material): m g = 4/3 E* sqrt(R) d^(3/2), E* = E / (2 (1 - nu^2)).
TEST_F(DemProcOnSoftFloor, AGrainSofterThanLiggghtsFloorRestsAtItsHertzOverlap) {
  advance(20000);
  const double e_star = 1.0e6 / (2 * (1 - 0.3 * 0.3)), radius = 0.001;
  const double overlap = std::pow(3 * kMass * kG / (4 * e_star * std::sqrt(radius)), 2.0 / 3.0);
  EXPECT_NEAR(radius - z(), overlap, 0.02 * overlap);
  EXPECT_NEAR(vz(), 0.0, 1e-4);
}

TEST_F(DemProc, RestartContinuesWhereTheRunWas) {
  advance(500);
  const std::string restart = (dir_ / "dem" / "state.restart").string();
  call(protocol::Request::write_restart(restart));
  advance(500);
  const double z_continued = z(), v_continued = vz();
  call(protocol::Request::read_restart(restart));
  EXPECT_EQ(segment_->header().dem_step, 500u);
  begin(0);
  advance(500);
  EXPECT_NEAR(z(), z_continued, 1e-9);
  EXPECT_NEAR(vz(), v_continued, 1e-9);
}

TEST_F(DemProc, LiggghtsErrorReachesTheCouplerWithItsOwnMessage) {
  const auto garbage = dir_ / "garbage.restart";
  std::ofstream(garbage) << "this is not a restart file";
  try {
    call(protocol::Request::read_restart(garbage.string()));
    FAIL() << "dem_proc survived a corrupt restart file";
  } catch (const cfddem::ChildFailure& e) {
    // LIGGGHTS aborts; its own "ERROR ..." line is in the tail the coupler shows.
    EXPECT_NE(std::string(e.what()).find("ERROR"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("dem_proc"), std::string::npos) << e.what();
    process_.reset();
  }
}

TEST_F(DemProcOnFloor, RestartKeepsTheWallsWhereTheyWere) {
  call(protocol::Request::set_wall_motion({{"z_max", {0.0, 0.0, -0.2}}, {"x_min", {0.05, 0.0, 0.0}}}));
  advance(5000);
  call(protocol::Request::set_wall_motion({{"z_max", {0.0, 0.0, 0.0}}, {"x_min", {0.0, 0.0, 0.0}}}));
  const auto before = advance(100);
  const std::string restart = (dir_ / "dem" / "walls.restart").string();
  call(protocol::Request::write_restart(restart));
  const auto after = call(protocol::Request::read_restart(restart));
  for (const char* f : {"x_min", "x_max", "z_min", "z_max"})
    EXPECT_NEAR(after.values.at(fmt::format("wall_position.{}", f)), before.values.at(fmt::format("wall_position.{}", f)), 1e-12) << f;
  EXPECT_NEAR(after.values.at("wall_position.z_max"), 0.15 - 0.2 * 5000 * kDt, 1e-9);
}

// Three stages on one grain resting on the floor: the case's soft contacts, then 8 times
// stiffer at half the step, then the same with 100 times the inertia.
class DemProcStageSettings : public DemProc {
  std::vector<std::string> overrides() const override {
    return {"dem.particles[0].positions=[[0.015, 0.015, 0.0011]]", "dem.contact.restitution=0.1",
            "stages=[{name: soft, duration: 0.2, fluid: false},"
            " {name: stiff, duration: 0.2, fluid: false, dem: {youngs_modulus: 8.0e7, timestep: 5.0e-6}},"
            " {name: heavy, duration: 0.2, fluid: false,"
            "  dem: {youngs_modulus: 8.0e7, timestep: 5.0e-6, density_scale: 100}}]"};
  }
};

// The Hertz overlap of the weight follows the stage's E as E^(-2/3); the floor carries
// the grain's weight whatever E and the inertia, and the clock runs at each stage's step.
TEST_F(DemProcStageSettings, AStageTakesItsOwnStiffnessStepAndInertia) {
  const auto rest = [&](int stage, std::int64_t steps, double dt) {
    begin(stage);
    return advance(steps, dt);
  };
  const double weight = kMass * kG, radius = 0.001;
  const auto soft = rest(0, 20000, kDt);
  const double soft_overlap = radius - z();
  const double e_star = 1.0e7 / (2 * (1 - 0.3 * 0.3));
  EXPECT_NEAR(soft_overlap, std::pow(3 * weight / (4 * e_star * std::sqrt(radius)), 2.0 / 3.0), 0.02 * soft_overlap);
  EXPECT_NEAR(soft.values.at("wall_force.z_min.z"), -weight, 0.01 * weight);

  const auto stiff = rest(1, 40000, 5e-6);
  EXPECT_NEAR((radius - z()) / soft_overlap, std::pow(8.0, -2.0 / 3.0), 0.02);
  EXPECT_NEAR(stiff.values.at("wall_force.z_min.z"), -weight, 0.01 * weight);
  EXPECT_NEAR(stiff.values.at("time"), 0.2 + 40000 * 5e-6, 1e-9);

  const double stiff_overlap = radius - z();
  const auto heavy = rest(2, 40000, 5e-6);
  EXPECT_NEAR(radius - z(), stiff_overlap, 0.02 * stiff_overlap);
  EXPECT_NEAR(heavy.values.at("wall_force.z_min.z"), -weight, 0.01 * weight);
  EXPECT_NEAR(heavy.values.at("mass.grain"), kMass, 1e-9 * kMass);
}

// A checkpoint keeps the clock and the scaled inertia: taken back, the grain still rests.
TEST_F(DemProcStageSettings, ACheckpointKeepsTheClockAndTheInertia) {
  begin(2);
  advance(40000, 5e-6);
  const std::string restart = (dir_ / "dem" / "heavy.restart").string();
  call(protocol::Request::write_restart(restart));
  const double resting = z();
  const auto back = call(protocol::Request::read_restart(restart));
  EXPECT_NEAR(back.values.at("time"), 0.2, 1e-9);
  begin(2);
  const auto after = advance(20000, 5e-6);
  EXPECT_NEAR(after.values.at("time"), 0.3, 1e-9);
  EXPECT_NEAR(z(), resting, 1e-7);
  EXPECT_NEAR(after.values.at("mass.grain"), kMass, 1e-9 * kMass);
}

// A stage run once per confining pressure with its modulus set by a stiffness number:
// 1e7 Pa at 100 kPa, eight times that at 800 kPa.
class DemProcBranchStiffness : public DemProc {
  std::vector<std::string> overrides() const override {
    return {"dem.particles[0].positions=[[0.015, 0.015, 0.0011]]", "dem.contact.restitution=0.1",
            "confining_pressures=[1.0e5, 8.0e5]",
            "stages=[{name: soft, duration: 0.2, fluid: false},"
            " {name: held, duration: 0.2, fluid: false,"
            "  servo: {controller: adaptive, walls: [z_max], target_stress: confining, max_wall_speed: 0.1, gain: 0.5},"
            "  dem: {stiffness_number: 21.544346900318832, rayleigh_fraction: 0.1}}]"};
  }
};

// dem_proc takes the branch's modulus and step: the grain's Hertz overlap under its
// weight goes as E^(-2/3), the clock at the step of 0.1 of each branch's Rayleigh step.
TEST_F(DemProcBranchStiffness, EachBranchTakesTheModulusOfItsOwnPressure) {
  const cfddem::Case c = cfddem::load_case(dir_ / "case.yaml");
  const double weight = kMass * kG, radius = 0.001, e_star = 1.0e7 / (2 * (1 - 0.3 * 0.3));
  std::map<double, double> overlap;
  for (double pressure : {1e5, 8e5}) {
    const auto at = cfddem::stage_dem_at(c.stages[1].dem, c.dem, pressure);
    const double before = begin(1, pressure).values.at("time");
    const auto steps = std::llround(0.2 / at.timestep);
    const auto reply = advance(steps, at.timestep);
    EXPECT_NEAR(reply.values.at("time") - before, steps * at.timestep, 1e-9) << pressure;
    EXPECT_NEAR(reply.values.at("wall_force.z_min.z"), -weight, 0.01 * weight) << pressure;
    overlap[pressure] = radius - z();
  }
  EXPECT_NEAR(overlap[1e5], std::pow(3 * weight / (4 * e_star * std::sqrt(radius)), 2.0 / 3.0), 0.02 * overlap[1e5]);
  EXPECT_NEAR(overlap[8e5] / overlap[1e5], std::pow(8.0, -2.0 / 3.0), 0.02);
}

// A stage that changes only the step: the grain falls from rest at g N dt with the new
// step (LIGGGHTS's integrator takes it, not only dem_proc's clock).
class DemProcStepOnly : public DemProc {
  std::vector<std::string> overrides() const override {
    return {"stages=[{name: fine_step, duration: 0.01, fluid: false},"
            " {name: coarse_step, duration: 0.02, fluid: false, dem: {timestep: 2.0e-5}}]"};
  }
};

TEST_F(DemProcStepOnly, TheIntegratorTakesTheStagesStep) {
  begin(1);
  const auto reply = advance(1000, 2e-5);
  EXPECT_NEAR(vz(), -kG * 1000 * 2e-5, 1e-6);
  EXPECT_NEAR(reply.values.at("time"), 0.02, 1e-12);
}

// Two grains of two groups on the floor, pushed sideways by 1.4 times their weight. The
// floor is of the first group's material, so each grain meets it with the friction of its
// own pair. A sphere pushed at its centre rolls without slipping while the friction it
// needs, 2/7 of the push, is below mu m g, and then moves at 5/7 of F/m; above, it slides
// at F/m - mu g. Coarse-coarse 0.9: it rolls at 1.0 g; coarse-fine 0.2: the fine slides at
// 1.2 g; in a stage at 0.9 for every pair the fine rolls too.
class DemProcPairFriction : public DemProc {
  std::vector<std::string> overrides() const override {
    return {"dem.particles=[{name: coarse, diameter: 0.002, density: 2720, positions: [[0.005, 0.015, 0.0011]]},"
            " {name: fine, diameter: 0.002, density: 2720, positions: [[0.015, 0.015, 0.0011]]}]",
            "dem.contact.restitution=0.1", "dem.contact.friction={coarse-coarse: 0.9, fine-coarse: 0.2, fine-fine: 0.7}",
            "stages=[{name: slide, duration: 1.0}, {name: grip, duration: 1.0, friction: 0.9}]"};
  }

 protected:
  void push(double fx) {
    auto& s = segment_->slots();
    for (int k = 0; k < 2; ++k) s.force_explicit[3 * k] = fx;
  }
  double vx(int slot) const { return segment_->slots().velocity[3 * slot]; }
};

TEST_F(DemProcPairFriction, EachPairSlidesAtItsOwnFriction) {
  const auto held = begin(0).values;
  EXPECT_EQ(held.at("contact.friction.coarse-coarse"), 0.9);
  EXPECT_EQ(held.at("contact.friction.coarse-fine"), 0.2);
  EXPECT_EQ(held.at("contact.friction.fine-fine"), 0.7);
  advance(20000);  // at rest on the floor
  push(1.4 * kMass * kG);
  const double t = 0.02;
  advance(std::llround(t / kDt));
  EXPECT_NEAR(vx(0), 5.0 / 7.0 * 1.4 * kG * t, 0.03 * kG * t) << "the coarse grain rolls";
  EXPECT_NEAR(vx(1), (1.4 - 0.2) * kG * t, 0.03 * kG * t) << "the fine slides";

  EXPECT_EQ(begin(1).values.at("contact.friction.coarse-fine"), 0.9);
  advance(1000);  // the fine's slip is gone within 8 ms at 0.9
  const double before = vx(1);
  advance(std::llround(t / kDt));
  EXPECT_NEAR((vx(1) - before) / t, 5.0 / 7.0 * 1.4 * kG, 0.03 * kG) << "the fine rolls";
}
