// The skeleton's throats against closed forms: touching equal spheres in a close-packed
// triangle pass (2/sqrt(3) - 1) D, in a square (sqrt(2) - 1) D; a circle wedged between
// three unequal spheres is found whatever their radii; and a fine reaches the outlet of
// a simple cubic skeleton only if it is narrower than the square faces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "constrictions.hpp"

namespace {

using cfddem::Box;
using cfddem::Face;
using cfddem::Vec3;
using cfddem::suffusion::constriction_diameter;
using cfddem::suffusion::SkeletonPores;
using cfddem::suffusion::Sphere;

constexpr double kD = 0.012;  // a coarse grain [m]

TEST(Constrictions, ACloseTriangleOfTouchingSpheresPassesItsClosedForm) {
  const double r = kD / 2;
  const Sphere a{{0, 0, 0}, r}, b{{kD, 0, 0}, r}, c{{kD / 2, kD * std::sqrt(3.0) / 2, 0}, r};
  EXPECT_NEAR(constriction_diameter(a, b, c), (2 / std::sqrt(3.0) - 1) * kD, 1e-6 * kD);
}

TEST(Constrictions, HalfASquareOfTouchingSpheresPassesItsClosedForm) {
  const double r = kD / 2;
  // Tilted out of every axis plane: the face's own plane is found.
  const Sphere a{{0, 0, 0}, r}, b{{kD, 0, 0}, r}, c{{kD, kD / std::sqrt(2.0), kD / std::sqrt(2.0)}, r};
  EXPECT_NEAR(constriction_diameter(a, b, c), (std::sqrt(2.0) - 1) * kD, 1e-6 * kD);
}

TEST(Constrictions, TheCircleBetweenThreeUnequalSpheresTouchesThemAll) {
  const double gap = 0.001;  // the circle's radius
  std::vector<Sphere> s;
  const double radii[] = {0.006, 0.002, 0.004};
  for (int i = 0; i < 3; ++i) {
    const double angle = 2 * M_PI * i / 3 + 0.3 * i * i, reach = gap + radii[i];
    s.push_back({{0.01 + reach * std::cos(angle), -0.02 + reach * std::sin(angle), 0.005}, radii[i]});
  }
  EXPECT_NEAR(constriction_diameter(s[0], s[1], s[2]), 2 * gap, 1e-9);
  // Pressed into one another, they leave no gap.
  EXPECT_EQ(constriction_diameter({{0, 0, 0}, 0.01}, {{0.012, 0, 0}, 0.01}, {{0.006, 0.009, 0}, 0.01}), 0.0);
}

// `cells` lattice cells of side a per axis, `basis` the points of one cell, in a box that
// touches the outer grains.
std::vector<Sphere> lattice(int cells, double a, const std::vector<Vec3>& basis, Box& walls) {
  std::vector<Sphere> out;
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j)
      for (int k = 0; k < cells; ++k)
        for (const auto& b : basis)
          out.push_back({{(i + b[0]) * a + kD / 2, (j + b[1]) * a + kD / 2, (k + b[2]) * a + kD / 2}, kD / 2});
  double high = 0;
  for (const auto& s : out) high = std::max(high, s.centre[0]);
  walls = {{0, 0, 0}, {high + kD / 2, high + kD / 2, high + kD / 2}};
  return out;
}

double narrowest(const SkeletonPores& pores) {
  double d = INFINITY;
  for (const auto& t : pores.throats()) d = std::min(d, t.diameter);
  return d;
}

TEST(Constrictions, AFaceCentredCubicSkeletonsNarrowestThroatIsItsCloseTriangle) {
  Box walls;
  const double a = kD * std::sqrt(2.0);  // touching along the face diagonals
  const auto skeleton = lattice(3, a, {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}}, walls);
  const SkeletonPores pores(skeleton, walls, Face::ZMin, kD);
  ASSERT_GT(pores.throats().size(), 100u);
  EXPECT_NEAR(narrowest(pores), (2 / std::sqrt(3.0) - 1) * kD, 1e-6 * kD);
}

TEST(Constrictions, ASimpleCubicSkeletonLetsThroughOnlyFinesNarrowerThanItsSquares) {
  Box walls;
  const auto skeleton = lattice(4, kD, {{0, 0, 0}}, walls);
  const SkeletonPores pores(skeleton, walls, Face::ZMin, kD);
  const double square = (std::sqrt(2.0) - 1) * kD;
  EXPECT_NEAR(narrowest(pores), square, 1e-6 * kD);
  // Fines at the centres of the cubes of the second layer up, which no square face of
  // the skeleton lets out unless they are narrower than it.
  std::vector<Vec3> fines;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) fines.push_back({(i + 1) * kD, (j + 1) * kD, 2 * kD});
  for (bool passes : pores.joined_to_outlet(fines, 0.98 * square)) EXPECT_TRUE(passes);
  for (bool passes : pores.joined_to_outlet(fines, 1.02 * square)) EXPECT_FALSE(passes);
}

}  // namespace
