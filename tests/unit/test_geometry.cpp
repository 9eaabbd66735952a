#include <cmath>

#include <gtest/gtest.h>

#include "cfddem/case/geometry.hpp"

using cfddem::sphere_fraction_between;
using cfddem::sphere_fraction_inside;

TEST(Geometry, SlabFractionsOfASphere) {
  EXPECT_DOUBLE_EQ(sphere_fraction_between(0, 1, -2, 2), 1.0);
  EXPECT_DOUBLE_EQ(sphere_fraction_between(0, 1, 0, 2), 0.5);
  EXPECT_DOUBLE_EQ(sphere_fraction_between(5, 1, -2, 2), 0.0);
  // A cap of height h = 0.5 of a unit sphere: pi h^2 (3 - h) / 3 over 4 pi / 3.
  EXPECT_NEAR(sphere_fraction_between(0, 1, 0.5, 3), 0.5 * 0.5 * 2.5 / 4, 1e-12);
}

TEST(Geometry, FractionInsideABox) {
  const cfddem::Box box{{0, 0, 0}, {1, 1, 1}};
  EXPECT_DOUBLE_EQ(sphere_fraction_inside({0.5, 0.5, 0.5}, 0.2, box), 1.0);
  EXPECT_DOUBLE_EQ(sphere_fraction_inside({0.0, 0.5, 0.5}, 0.2, box), 0.5);   // on a face
  EXPECT_DOUBLE_EQ(sphere_fraction_inside({0.0, 0.0, 0.5}, 0.2, box), 0.25);  // on an edge
  EXPECT_DOUBLE_EQ(sphere_fraction_inside({2.0, 0.5, 0.5}, 0.2, box), 0.0);
}
