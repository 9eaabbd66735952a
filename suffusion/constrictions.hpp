// The coarse skeleton's pores and the throats between them: a Delaunay tetrahedralisation
// of the skeleton's centres, each tetrahedron a pore and each face a throat, whose
// constriction is the largest circle in the face's plane that touches its three spheres.
// A fine of diameter d passes a throat whose constriction is at least d wide; the pores it
// can reach so are a cluster, and a fine leaves only if its cluster reaches the outlet.
#pragma once

#include <memory>
#include <vector>

#include "cfddem/case/case.hpp"

namespace cfddem::suffusion {

struct Sphere {
  Vec3 centre;
  double radius;
};

// The diameter [m] of the largest circle in the plane of the three centres that touches
// the three spheres from outside (0 where they overlap so much that none fits).
double constriction_diameter(const Sphere& a, const Sphere& b, const Sphere& c);

struct Throat {
  double diameter;  // of its constriction [m]
  Vec3 centroid;    // of its three centres [m]
};

class SkeletonPores {
 public:
  // `skeleton`: the coarse grains inside `walls`. Those within `mirror_depth` of a wall are
  // mirrored across it, so that the pores along the walls are pores too (a wall is a
  // mirror to the throats beside it); pores with a grain mirrored across `outlet` reach
  // beyond it, where the fines leave.
  SkeletonPores(const std::vector<Sphere>& skeleton, const Box& walls, Face outlet, double mirror_depth);
  ~SkeletonPores();
  SkeletonPores(const SkeletonPores&) = delete;
  SkeletonPores& operator=(const SkeletonPores&) = delete;

  // The throats between two pores, with their centroid inside the walls.
  const std::vector<Throat>& throats() const { return throats_; }
  // For each point, whether the pore that holds it is joined to the outlet through
  // throats at least `diameter` wide (false for a point in no pore).
  std::vector<bool> joined_to_outlet(const std::vector<Vec3>& points, double diameter) const;

 private:
  struct Triangulation;
  struct Link {
    int a, b;  // pores
    double diameter;
  };
  std::unique_ptr<Triangulation> triangulation_;  // CGAL's, kept out of this header
  std::vector<Throat> throats_;
  std::vector<Link> links_;      // every face between two pores, in or beyond the walls
  std::vector<bool> at_outlet_;  // per pore
};

}  // namespace cfddem::suffusion
