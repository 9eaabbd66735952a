#include "constrictions.hpp"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

namespace cfddem::suffusion {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
// A vertex's sphere, and whether it is a mirror image across the outlet.
struct VertexInfo {
  Sphere sphere;
  bool beyond_outlet;
};
using Vertex = CGAL::Triangulation_vertex_base_with_info_3<VertexInfo, Kernel>;
using Cell = CGAL::Triangulation_cell_base_with_info_3<int, Kernel>;  // the pore's index
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, CGAL::Triangulation_data_structure_3<Vertex, Cell>>;

Vec3 minus(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Each grain, and its mirror across each wall it is within `depth` of.
std::vector<std::pair<Delaunay::Point, VertexInfo>> mirrored(const std::vector<Sphere>& skeleton, const Box& walls,
                                                             Face outlet, double depth) {
  std::vector<std::pair<Delaunay::Point, VertexInfo>> out;
  auto add = [&](const Sphere& s, bool beyond) {
    out.push_back({{s.centre[0], s.centre[1], s.centre[2]}, {s, beyond}});
  };
  for (const auto& s : skeleton) {
    add(s, false);
    for (Face f : kFaces) {
      const int axis = face_axis(f);
      const double level = face_is_max(f) ? walls.max[axis] : walls.min[axis];
      if (std::abs(s.centre[axis] - level) > depth) continue;
      Sphere image = s;
      image.centre[axis] = 2 * level - s.centre[axis];
      add(image, f == outlet);
    }
  }
  return out;
}

}  // namespace

double constriction_diameter(const Sphere& a, const Sphere& b, const Sphere& c) {
  // The plane's own coordinates: a at the origin, b on the first axis.
  const Vec3 ab = minus(b.centre, a.centre), ac = minus(c.centre, a.centre);
  const double length = std::sqrt(dot(ab, ab));
  if (!(length > 0)) return 0;
  const Vec3 e1{ab[0] / length, ab[1] / length, ab[2] / length};
  const double x3 = dot(ac, e1);
  const double y3 = std::sqrt(std::max(0.0, dot(ac, ac) - x3 * x3));
  if (!(y3 > 1e-12 * length)) return 0;  // three centres on a line: no plane
  // |p - p_i| = r + r_i for the three: two linear equations give p = P + Q r, the first
  // a quadratic in r.
  const double u2 = length * length - (b.radius * b.radius - a.radius * a.radius);
  const double u3 = x3 * x3 + y3 * y3 - (c.radius * c.radius - a.radius * a.radius);
  const double v2 = -2 * (b.radius - a.radius), v3 = -2 * (c.radius - a.radius);
  // [2 L, 0; 2 x3, 2 y3] p = u + v r
  const double px = u2 / (2 * length), qx = v2 / (2 * length);
  const double py = (u3 - 2 * x3 * px) / (2 * y3), qy = (v3 - 2 * x3 * qx) / (2 * y3);
  const double qa = qx * qx + qy * qy - 1, qb = 2 * (px * qx + py * qy - a.radius),
               qc = px * px + py * py - a.radius * a.radius;
  double r = -1;
  if (std::abs(qa) < 1e-12) {
    if (qb != 0) r = -qc / qb;
  } else {
    const double disc = qb * qb - 4 * qa * qc;
    if (disc >= 0) {
      const double s = std::sqrt(disc), r1 = (-qb - s) / (2 * qa), r2 = (-qb + s) / (2 * qa);
      // The circle in the gap between the three is the smallest that touches them all.
      for (double root : {r1, r2})
        if (root >= 0 && (r < 0 || root < r)) r = root;
    }
  }
  return r > 0 ? 2 * r : 0.0;
}

struct SkeletonPores::Triangulation {
  Delaunay delaunay;
};

SkeletonPores::SkeletonPores(const std::vector<Sphere>& skeleton, const Box& walls, Face outlet, double mirror_depth)
    : triangulation_(std::make_unique<Triangulation>()) {
  auto points = mirrored(skeleton, walls, outlet, mirror_depth);
  Delaunay& dt = triangulation_->delaunay;
  dt.insert(points.begin(), points.end());
  if (dt.dimension() < 3) return;
  int pores = 0;
  for (auto cell = dt.finite_cells_begin(); cell != dt.finite_cells_end(); ++cell) {
    cell->info() = pores++;
    bool beyond = false;
    for (int i = 0; i < 4; ++i) beyond = beyond || cell->vertex(i)->info().beyond_outlet;
    at_outlet_.push_back(beyond);
  }
  for (auto cell = dt.all_cells_begin(); cell != dt.all_cells_end(); ++cell)
    if (dt.is_infinite(cell)) cell->info() = -1;
  for (auto facet = dt.finite_facets_begin(); facet != dt.finite_facets_end(); ++facet) {
    const auto& [cell, opposite] = *facet;
    const auto other = cell->neighbor(opposite);
    if (dt.is_infinite(cell) || dt.is_infinite(other)) continue;
    std::vector<Sphere> three;
    for (int i = 0; i < 4; ++i)
      if (i != opposite) three.push_back(cell->vertex(i)->info().sphere);
    // In one order whatever the face's orientation and CGAL's (randomised) insertion
    // order, so that a resumed run measures the same throats to the bit.
    std::sort(three.begin(), three.end(), [](const Sphere& a, const Sphere& b) { return a.centre < b.centre; });
    const double d = constriction_diameter(three[0], three[1], three[2]);
    links_.push_back({cell->info(), other->info(), d});
    Vec3 centroid{};
    for (const auto& s : three)
      for (int a = 0; a < 3; ++a) centroid[a] += s.centre[a] / 3;
    if (walls.contains(centroid)) throats_.push_back({d, centroid});
  }
}

SkeletonPores::~SkeletonPores() = default;

std::vector<bool> SkeletonPores::joined_to_outlet(const std::vector<Vec3>& points, double diameter) const {
  std::vector<bool> out(points.size(), false);
  if (at_outlet_.empty()) return out;
  // The pores' clusters through throats at least `diameter` wide (union-find).
  std::vector<int> parent(at_outlet_.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int p) {
    while (parent[p] != p) p = parent[p] = parent[parent[p]];
    return p;
  };
  for (const auto& link : links_)
    if (link.diameter >= diameter) parent[root(link.a)] = root(link.b);
  std::vector<bool> reaches(at_outlet_.size(), false);
  for (std::size_t p = 0; p < at_outlet_.size(); ++p)
    if (at_outlet_[p]) reaches[root(static_cast<int>(p))] = true;
  const Delaunay& dt = triangulation_->delaunay;
  Delaunay::Cell_handle hint;
  for (std::size_t k = 0; k < points.size(); ++k) {
    hint = dt.locate({points[k][0], points[k][1], points[k][2]}, hint);
    if (!dt.is_infinite(hint)) out[k] = reaches[root(hint->info())];
  }
  return out;
}

}  // namespace cfddem::suffusion
