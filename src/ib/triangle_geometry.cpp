#include "ib/triangle_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace hibmpm {

namespace {
constexpr double kFeatureTol = 1e-9;  // barycentric weight counted as zero
constexpr double kRayTol = 1e-10;     // relative distance of the ray to an edge counted as "on it"

TrianglePoint make_point(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, double u, double v, double w) {
  TrianglePoint r;
  r.point = u * a + v * b + w * c;
  r.weights = {u, v, w};
  int nonzero = 0, zero_at = -1, one_at = -1;
  for (int q = 0; q < 3; ++q) {
    if (r.weights[q] > kFeatureTol) {
      ++nonzero;
      one_at = q;
    } else {
      zero_at = q;
    }
  }
  if (nonzero == 3) {
    r.feature = TriFeature::face;
    r.local = -1;
  } else if (nonzero == 2) {
    r.feature = TriFeature::edge;
    r.local = zero_at;
  } else {
    r.feature = TriFeature::vertex;
    r.local = one_at >= 0 ? one_at : 0;
  }
  r.distance2 = (p - r.point).squaredNorm();
  return r;
}

double cross2(double ax, double ay, double bx, double by) {
  return ax * by - ay * bx;
}
}  // namespace

TrianglePoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return make_point(p, a, b, c, 1, 0, 0);
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return make_point(p, a, b, c, 0, 1, 0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return make_point(p, a, b, c, 1 - v, v, 0);
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return make_point(p, a, b, c, 0, 0, 1);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return make_point(p, a, b, c, 1 - w, 0, w);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return make_point(p, a, b, c, 0, 1 - w, w);
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return make_point(p, a, b, c, 1 - v - w, v, w);
}

RayHit axis_ray_triangle(const Vec3& p, int axis, int sign, const Vec3& a, const Vec3& b, const Vec3& c,
                         double on_surface) {
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const double Au = a[u] - p[u], Av = a[v] - p[v], Bu = b[u] - p[u], Bv = b[v] - p[v], Cu = c[u] - p[u],
               Cv = c[v] - p[v];
  // Edge functions: e_ab > 0 when P is left of A->B (P at the origin of the 2D frame).
  const double e_ab = cross2(Bu - Au, Bv - Av, -Au, -Av);
  const double e_bc = cross2(Cu - Bu, Cv - Bv, -Bu, -Bv);
  const double e_ca = cross2(Au - Cu, Av - Cv, -Cu, -Cv);
  const double ra = std::hypot(Au, Av), rb = std::hypot(Bu, Bv), rc = std::hypot(Cu, Cv);
  const double t_ab = kRayTol * std::hypot(Bu - Au, Bv - Av) * (ra + rb);
  const double t_bc = kRayTol * std::hypot(Cu - Bu, Cv - Bv) * (rb + rc);
  const double t_ca = kRayTol * std::hypot(Au - Cu, Av - Cv) * (rc + ra);
  const bool pos = e_ab > t_ab || e_bc > t_bc || e_ca > t_ca;
  const bool neg = e_ab < -t_ab || e_bc < -t_bc || e_ca < -t_ca;
  if (pos && neg) return RayHit::miss;
  const double sum = e_ab + e_bc + e_ca;  // twice the projected signed area
  const double ext = std::max({ra, rb, rc});
  double along;  // signed distance along the ray to the triangle's plane at the hit
  if (std::abs(sum) <= kRayTol * ext * ext) {
    // Triangle (nearly) parallel to the ray: degenerate unless it lies behind the origin.
    const double far = std::max({sign * (a[axis] - p[axis]), sign * (b[axis] - p[axis]), sign * (c[axis] - p[axis])});
    return far < -on_surface ? RayHit::miss : RayHit::degenerate;
  }
  const double wa = e_bc / sum, wb = e_ca / sum, wc = e_ab / sum;
  along = sign * (wa * a[axis] + wb * b[axis] + wc * c[axis] - p[axis]);
  const bool strict = (e_ab > t_ab && e_bc > t_bc && e_ca > t_ca) || (e_ab < -t_ab && e_bc < -t_bc && e_ca < -t_ca);
  if (along < -on_surface) return RayHit::miss;
  if (!strict || along <= on_surface) return RayHit::degenerate;
  return RayHit::hit;
}

bool segment_meets_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const double len = std::max({(b - a).norm(), (c - a).norm(), (c - b).norm(), (q - p).norm()});
  const double tol = 1e-12 * n.norm() * len;
  const double sp = n.dot(p - a), sq = n.dot(q - a);
  if ((sp > tol && sq > tol) || (sp < -tol && sq < -tol)) return false;
  const double close = 1e-18 * len * len;  // squared distance counted as touching
  if (std::abs(sp) <= tol && std::abs(sq) <= tol) {
    // Coplanar: an end point inside the triangle, or the segment crossing one of its edges.
    if (closest_point_on_triangle(p, a, b, c).distance2 <= close) return true;
    if (closest_point_on_triangle(q, a, b, c).distance2 <= close) return true;
    int d = 0;  // drop the dominant normal axis
    for (int k = 1; k < 3; ++k)
      if (std::abs(n[k]) > std::abs(n[d])) d = k;
    const int u = (d + 1) % 3, v = (d + 2) % 3;
    auto orient = [&](const Vec3& o, const Vec3& x, const Vec3& y) {
      return cross2(x[u] - o[u], x[v] - o[v], y[u] - o[u], y[v] - o[v]);
    };
    const Vec3* tri[3] = {&a, &b, &c};
    for (int e = 0; e < 3; ++e) {
      const Vec3& s0 = *tri[e];
      const Vec3& s1 = *tri[(e + 1) % 3];
      const double o1 = orient(p, q, s0), o2 = orient(p, q, s1), o3 = orient(s0, s1, p), o4 = orient(s0, s1, q);
      if (((o1 <= 0 && o2 >= 0) || (o1 >= 0 && o2 <= 0)) && ((o3 <= 0 && o4 >= 0) || (o3 >= 0 && o4 <= 0))) return true;
    }
    return false;
  }
  const double s = sp / (sp - sq);
  const Vec3 x = p + std::clamp(s, 0.0, 1.0) * (q - p);
  return closest_point_on_triangle(x, a, b, c).distance2 <= close;
}

namespace {
// Six times the signed volume of the tetrahedron (a, b, c, d).
double orient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return (b - a).cross(c - a).dot(d - a);
}
}  // namespace

bool segment_crosses_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c, double eps) {
  const double dp = orient(a, b, c, p), dq = orient(a, b, c, q);
  if (!((dp > eps && dq < -eps) || (dp < -eps && dq > eps))) return false;
  const double s1 = orient(p, q, a, b), s2 = orient(p, q, b, c), s3 = orient(p, q, c, a);
  return (s1 > eps && s2 > eps && s3 > eps) || (s1 < -eps && s2 < -eps && s3 < -eps);
}

}  // namespace hibmpm
