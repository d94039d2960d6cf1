// Particle-facet contact (docs/model.md section 3.2) as pure kernels: the closest point of a triangle to a
// sphere centre, the geometric contact, the rule that keeps one contact per smooth surface patch,
// and the contact law (Eq. 4-7 with the interface material).
//
// The one-contact rule (select_facet_contacts). A sphere near a shared edge, a shared vertex or a
// quad's centre node touches several facets at once; each facet, on its own, reports its closest
// point with the feature it lies on (face interior, edge or vertex). Summing them all would count a
// flat surface two to eight times; keeping only face-interior contacts would leave a hole at a
// convex rib edge. Rule: order a particle's touching contacts by the key
//   (distance to the closest point, then face before edge before vertex, then facet id);
// contact j is dropped when another touching contact i has a smaller key and either
//   (a) j's closest point lies on an edge or vertex that facet i also has, or
//   (b) facets i and j share a vertex and their outward normals differ by less than the smoothing
//       angle (default 30 deg): they are one smooth patch; unless j's closest point lies on a sharp
//       edge or corner (a touching facet with that feature meets j at more than the smoothing
//       angle): then it is a contact of its own. A grain sitting in a geogrid aperture rests on the
//       top edges of the four ribs around it; their top facets are coplanar and share the
//       junction corners, but each rib's edge carries its own contact.
// Why it gives one continuous contact:
//   - On a flat or gently bent patch, rule (b) keeps only the point of the patch nearest to the
//     centre: any other touching facet has a smooth neighbour nearer to the centre (the one across
//     the edge or vertex that faces the centre). The nearest distance is continuous in the
//     position, and on a shared edge both facets give the same point, normal and nodal split, so
//     nothing jumps when the sphere slides across an edge, a quad edge or a centre node. At a
//     gentle concave kink (a sagging grid) the kept facet switches where both are equally near:
//     the size of the force is continuous, its direction turns by the kink angle, the faceted
//     surface's own normal jump.
//   - At a sharp convex edge or corner (a rib's top edge, a junction corner), the facets meeting
//     there all report the same point on the feature and rule (a) keeps one of them; while the
//     centre still projects onto one face, that face's contact (nearer by construction: the point
//     of the feature belongs to it) drops the neighbours' edge and vertex contacts.
//   - At a sharp concave edge (an aperture corner between two rib sides), each face keeps its own
//     face contact: a sphere in a corner is pushed by both walls. The second face starts touching
//     from zero overlap as long as the overlap dn < r (1 - cos(smoothing angle)) (13 % of r at
//     30 deg, far above DEM overlaps), so no step appears there either.
//   - Only a contact later in a strict total order can be dropped, so the first touching contact
//     in key order always survives: never none.
// Facets are one-sided: a centre behind a facet's plane (inside the body, or seen through a thin
// rib from the other side) does not touch it.
#pragma once
#include <cstdint>

#include "coupling/interface_facets.hpp"
#include "dem/contact_law.hpp"
#include "dem/wall.hpp"

namespace fedem {

// Where on a triangle the closest point lies; boundary ties go to the lower-dimensional feature.
enum class FacetFeature : std::uint8_t { face, edge_ab, edge_bc, edge_ca, vertex_a, vertex_b, vertex_c };

inline int feature_dimension(FacetFeature f) {
  return f == FacetFeature::face ? 2 : (f <= FacetFeature::edge_ca ? 1 : 0);
}

inline const char *feature_kind(FacetFeature f) {
  const int d = feature_dimension(f);
  return d == 2 ? "face" : (d == 1 ? "edge" : "vertex");
}

struct ClosestPoint {
  Vec3 point;   // m
  double w[3];  // barycentric coordinates of point (weights of a, b, c; sum 1)
  FacetFeature feature;
};

// Closest point of triangle t to p by Voronoi regions (Ericson, Real-Time Collision Detection,
// 5.1.5), with its barycentric coordinates.
inline ClosestPoint closest_point_on_triangle(Vec3 p, const Triangle &t) {
  const Vec3 ab = t.b - t.a, ac = t.c - t.a, ap = p - t.a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return {t.a, {1, 0, 0}, FacetFeature::vertex_a};
  const Vec3 bp = p - t.b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return {t.b, {0, 1, 0}, FacetFeature::vertex_b};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double s = d1 / (d1 - d3);
    return {t.a + s * ab, {1 - s, s, 0}, FacetFeature::edge_ab};
  }
  const Vec3 cp = p - t.c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return {t.c, {0, 0, 1}, FacetFeature::vertex_c};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double s = d2 / (d2 - d6);
    return {t.a + s * ac, {1 - s, 0, s}, FacetFeature::edge_ca};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const double s = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {t.b + s * (t.c - t.b), {0, 1 - s, s}, FacetFeature::edge_bc};
  }
  const double inv = 1.0 / (va + vb + vc);
  const double v = vb * inv, w = vc * inv;
  return {t.a + v * ab + w * ac, {1 - v - w, v, w}, FacetFeature::face};
}

// A touching particle-facet pair before selection.
struct FacetTouch {
  std::uint32_t facet;  // local facet index in InterfaceFacets
  ClosestPoint cp;
  Vec3 n;             // unit normal from the particle centre towards the contact point
  Vec3 facet_normal;  // outward unit normal of the facet
  double dist;        // centre to closest point, m (< r)
};

// Geometric contact of a sphere (centre x, radius r) with triangle t: true when the centre is in
// front of the facet (outer side of its plane) and closer than r to it.
inline bool sphere_touches_triangle(Vec3 x, double r, const Triangle &t, std::uint32_t facet,
                                    FacetTouch &out) {
  const Vec3 nf = cross(t.b - t.a, t.c - t.a);
  const double area2 = norm(nf);
  if (!(area2 > 0)) return false;  // degenerate (collapsed) facet: no direction to push along
  const Vec3 unit_nf = (1.0 / area2) * nf;
  if (dot(x - t.a, unit_nf) <= 0) return false;
  const ClosestPoint cp = closest_point_on_triangle(x, t);
  const Vec3 d = cp.point - x;
  const double dist2 = norm2(d);
  if (dist2 >= r * r) return false;
  const double dist = std::sqrt(dist2);  // > 0: the centre is strictly in front of the plane
  out = {facet, cp, (1.0 / dist) * d, unit_nf, dist};
  return true;
}

// Whether the edge or vertex `feature` of facet (ids of its vertices `of`) is also an edge or a
// vertex of the facet with vertex ids `in`.
inline bool facet_has_feature(const FacetVertexIds &in, const FacetVertexIds &of, FacetFeature feature) {
  auto has = [&in](std::int64_t v) { return in.v[0] == v || in.v[1] == v || in.v[2] == v; };
  switch (feature) {
    case FacetFeature::face:
      return false;
    case FacetFeature::edge_ab:
      return has(of.v[0]) && has(of.v[1]);
    case FacetFeature::edge_bc:
      return has(of.v[1]) && has(of.v[2]);
    case FacetFeature::edge_ca:
      return has(of.v[2]) && has(of.v[0]);
    case FacetFeature::vertex_a:
      return has(of.v[0]);
    case FacetFeature::vertex_b:
      return has(of.v[1]);
    case FacetFeature::vertex_c:
      return has(of.v[2]);
  }
  return false;
}

inline bool share_vertex(const FacetVertexIds &p, const FacetVertexIds &q) {
  for (std::int64_t a : p.v)
    for (std::int64_t b : q.v)
      if (a == b) return true;
  return false;
}

// The one-contact rule of the header: sets keep[k] to 1 or 0 for the touching contacts of ONE particle.
// ids[k] are the vertex ids of touch[k]'s facet and gid[k] its global facet id (the tie-break, so
// that every rank holding the same facets keeps the same one). cos_smooth = cos(smoothing angle).
// O(n^2) in the handful of facets one particle touches.
inline void select_facet_contacts(const FacetTouch *touch, const FacetVertexIds *ids, const std::int64_t *gid,
                                  int n, double cos_smooth, char *keep) {
  auto precedes = [&](int i, int j) {
    if (touch[i].dist != touch[j].dist) return touch[i].dist < touch[j].dist;
    const int di = feature_dimension(touch[i].cp.feature), dj = feature_dimension(touch[j].cp.feature);
    if (di != dj) return di > dj;
    return gid[i] < gid[j];
  };
  for (int j = 0; j < n; ++j) {
    // A point on a sharp edge or corner (another touching facet meets j there at an angle beyond
    // the smoothing angle) is a genuine contact with that feature, not an echo of a nearer point of
    // the same smooth patch: rule (b) does not apply to it, only rule (a).
    bool sharp = false;
    if (feature_dimension(touch[j].cp.feature) < 2)
      for (int k = 0; k < n && !sharp; ++k)
        sharp = k != j && dot(touch[k].facet_normal, touch[j].facet_normal) < cos_smooth &&
                facet_has_feature(ids[k], ids[j], touch[j].cp.feature);
    keep[j] = 1;
    for (int i = 0; i < n && keep[j] != 0; ++i) {
      if (i == j || !precedes(i, j)) continue;
      const bool on_shared_feature = facet_has_feature(ids[i], ids[j], touch[j].cp.feature);
      const bool smooth_neighbours = !sharp && share_vertex(ids[i], ids[j]) &&
                                     dot(touch[i].facet_normal, touch[j].facet_normal) >= cos_smooth;
      if (on_shared_feature || smooth_neighbours) keep[j] = 0;
    }
  }
}

// Contact law at a kept facet contact (Eq. 4-7): the particle is A, the facet B; Eq. 5 with the
// particle's radius on the facet side ([ours], as for walls), no rolling resistance at facets
// ([ours]). m = as_given(interface material). surface_velocity is the facet's
// velocity at the contact point (m/s). Returns the force and torque on the particle; the facet gets
// -out.force at touch.cp.point.
inline void sphere_facet_force(const PairMaterial &m, const FacetTouch &touch, Vec3 v, Vec3 w, double r,
                               Vec3 surface_velocity, double dt, Vec3 &ft_history, WallForce &out) {
  sphere_surface(m, touch.n, r - touch.dist, v, w, r, surface_velocity, dt, ft_history, out);
}

// The interface material of docs/model.md section 3.2 (E = 38 MPa, KT/KN = 0.25, friction 0.42); no
// rolling resistance at facets, so beta_r and eta_r are unused.
inline Material interface_material() {
  Material m;
  m.young = 38e6;
  m.kt_kn = 0.25;
  m.friction = 0.42;
  m.rolling_beta = 0;
  return m;
}

}  // namespace fedem
