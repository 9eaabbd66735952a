#include <cmath>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "particle_map.hpp"

using cfddem::cfd::ParticleMap;
using cfddem::cfd::StructuredGrid;

namespace {

// One particle in a small slot array, as the DEM side would write it.
struct OneParticle {
  double radius, position[3], velocity[3]{}, force[3]{}, drag{}, fluid[3]{};
  std::int32_t type = 1;
  std::uint8_t alive = 1;
  cfddem::protocol::SlotArrays slots() {
    return {&radius, position, velocity, force, &drag, fluid, &type, &alive};
  }
};

double total(const ParticleMap& m) {
  double s = 0;
  for (auto* sh = m.begin(0); sh != m.end(0); ++sh) s += sh->fraction;
  return s;
}

const StructuredGrid kGrid{{0, 0, 0}, {0.001, 0.001, 0.001}, {10, 10, 10}};

}  // namespace

TEST(ParticleMap, ParticleLargerThanACellSpreadsOverTheCellsItOverlaps) {
  OneParticle p{0.0015, {0.005, 0.005, 0.005}};  // 3 mm sphere in 1 mm cells
  ParticleMap m;
  m.build(p.slots(), 1, kGrid);
  EXPECT_EQ(m.end(0) - m.begin(0), 4 * 4 * 4);
  EXPECT_NEAR(total(m), 1.0, 1e-12);
  const auto solid = m.solid_volume(p.slots(), kGrid.count());
  EXPECT_NEAR(std::accumulate(solid.begin(), solid.end(), 0.0), 4.0 / 3.0 * M_PI * std::pow(0.0015, 3), 1e-15);
}

TEST(ParticleMap, SharesChangeSmoothlyAsTheParticleMoves) {
  OneParticle p{0.0004, {0.00499, 0.0055, 0.0055}};  // about to cross the face at x = 5 mm
  ParticleMap m;
  m.build(p.slots(), 1, kGrid);
  const auto before = m.solid_volume(p.slots(), kGrid.count());
  p.position[0] += 2e-5;
  m.build(p.slots(), 1, kGrid);
  const auto after = m.solid_volume(p.slots(), kGrid.count());
  const double volume = 4.0 / 3.0 * M_PI * std::pow(0.0004, 3);
  double largest_change = 0;
  for (std::size_t c = 0; c < before.size(); ++c) largest_change = std::max(largest_change, std::abs(after[c] - before[c]));
  // A 20 um step moves at most about 20 um / 0.8 mm * 1.5 of the volume across the face.
  EXPECT_GT(largest_change, 0);
  EXPECT_LT(largest_change, 0.05 * volume);
}

TEST(ParticleMap, PartBehindTheDomainFaceIsDropped) {
  OneParticle p{0.0005, {0.0, 0.0055, 0.0055}};  // centred on the x = 0 face
  ParticleMap m;
  m.build(p.slots(), 1, kGrid);
  EXPECT_NEAR(total(m), 0.5, 1e-12);
}

TEST(ParticleMap, HolesAreSkipped) {
  OneParticle p{0.0005, {0.005, 0.005, 0.005}};
  p.alive = 0;
  ParticleMap m;
  m.build(p.slots(), 1, kGrid);
  EXPECT_TRUE(m.particles().empty());
}
