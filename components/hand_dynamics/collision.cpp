// Capsule-capsule and capsule-box distances in closed form, with two-point contacts for a
// capsule lying flat. The geometry of each case and why it is exact: docs/hands.md, "Collision".
#include "collision.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace lifeline::hand_dynamics {
namespace {

// Flat enough for two points: about 1.1 degrees, so that a phalanx set down on a face by a
// controller gets both ends even when it is not exactly square to it.
constexpr double kFlatSine = 0.02;
// Two points closer than this fraction of the first capsule's size (length + radius) are as
// good as one, and would only give the solver two nearly equal rows.
constexpr double kMinSpread = 1e-3;
// Lengths below this fraction of the pair's size count as zero (degenerate segments, touching).
constexpr double kTiny = 1e-12;
// Faces whose penetration differs by less than this fraction of the pair's size are tied.
constexpr double kTie = 1e-9;
// sin^2 of the angle below which two segments are parallel for Ericson's solution.
constexpr double kParallelSq = 1e-20;

double clamp01(double x) {
  return std::clamp(x, 0.0, 1.0);
}

// A unit vector normal to v (any, if v is zero): crossed with the axis it is least along.
Vec3 any_perpendicular(const Vec3& v) {
  Eigen::Index k = 0;
  v.cwiseAbs().minCoeff(&k);
  const Vec3 n = v.cross(Vec3::Unit(k));
  const double length = n.norm();
  return length > 0.0 ? Vec3(n / length) : Vec3(Vec3::UnitZ());
}

// The axes touch, so no direction is closest. Crossing axes separate fastest along their
// common normal; parallel or degenerate ones go along any normal to the longer. Chosen for the
// pair in a fixed order (by coordinates) and negated for the other, so that swapping the
// shapes flips it, as it does every other normal.
Vec3 touching_normal(const Capsule& first, const Capsule& second) {
  const auto key = [](const Capsule& c) {
    return std::array{c.a.x(), c.a.y(), c.a.z(), c.b.x(), c.b.y(), c.b.z(), c.radius};
  };
  const bool swapped = key(second) < key(first);
  const Capsule& p = swapped ? second : first;
  const Capsule& q = swapped ? first : second;
  const Vec3 d1 = p.b - p.a, d2 = q.b - q.a;
  const Vec3 cross = d1.cross(d2);
  const double cross_norm = cross.norm();
  const double a = d1.squaredNorm(), e = d2.squaredNorm();
  const Vec3 n = cross_norm > kFlatSine * std::sqrt(a * e) ? Vec3(cross / cross_norm)
                                                           : any_perpendicular(a >= e ? d1 : d2);
  return swapped ? Vec3(-n) : n;
}

struct CapsulePair {
  Vec3 on_first, on_second;  // closest points of the axes
  double axis_distance;
  Vec3 normal;  // from second to first
};

CapsulePair closest_axes(const Capsule& first, const Capsule& second) {
  const Vec3 d1 = first.b - first.a, d2 = second.b - second.a, r = first.a - second.a;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const double size_sq = std::max({a, e, r.squaredNorm()});
  const double tiny_sq = kTiny * kTiny * size_sq;
  double s = 0.0, t = 0.0;
  if (a <= tiny_sq && e <= tiny_sq) {
    // Two points.
  } else if (a <= tiny_sq) {
    t = clamp01(f / e);
  } else {
    const double c = d1.dot(r);
    if (e <= tiny_sq) {
      s = clamp01(-c / a);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      // Parallel: every s on the overlap is as close; s = 0 and the clamps below find one.
      s = denom > kParallelSq * a * e ? clamp01((b * f - c * e) / denom) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = clamp01(-c / a);
      } else if (t > 1.0) {
        t = 1.0;
        s = clamp01((b - c) / a);
      }
    }
  }
  CapsulePair p;
  p.on_first = first.a + s * d1;
  p.on_second = second.a + t * d2;
  const Vec3 delta = p.on_first - p.on_second;
  p.axis_distance = delta.norm();
  p.normal = p.axis_distance > kTiny * std::sqrt(size_sq) ? Vec3(delta / p.axis_distance)
                                                          : touching_normal(first, second);
  return p;
}

// The closest points of a segment p(t) = a + t d and the box [-h, h], all in the box's frame.
struct SegmentBox {
  double signed_distance;  // of the segment: negative when it is inside
  Vec3 point;              // on the box surface
  Vec3 normal;             // unit, outward
  int face_axis;           // normal = +-e_face_axis, or -1 (closest to an edge or a vertex)
};

double squared_excess(const Vec3& p, const Vec3& h) {
  return (p.cwiseAbs() - h).cwiseMax(0.0).squaredNorm();
}

Vec3 clamp_to_box(const Vec3& p, const Vec3& h) {
  return p.cwiseMax(-h).cwiseMin(h);
}

// min over t in [0, 1] of g(t), exactly (see the top of the file); t_min receives the argument.
double min_squared_distance(const Vec3& a, const Vec3& d, const Vec3& h, double& t_min) {
  std::array<double, 8> knots{};
  int n = 0;
  knots[n++] = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) continue;
    for (double side : {-1.0, 1.0}) {
      const double t = (side * h[i] - a[i]) / d[i];
      if (!(t > 0.0 && t < 1.0)) continue;
      // Insertion keeps the knots sorted (at most eight of them).
      int k = n++;
      for (; knots[k - 1] > t; --k) knots[k] = knots[k - 1];
      knots[k] = t;
    }
  }
  knots[n++] = 1.0;
  t_min = 0.0;
  double best = squared_excess(a, h);
  for (int k = 0; k + 1 < n; ++k) {
    const double t0 = knots[k], t1 = knots[k + 1];
    const double mid = 0.5 * (t0 + t1);
    // On this piece g(t) = sum over the axes outside their slab of (a_i + t d_i -+ h_i)^2.
    double slope = 0.0, curvature = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double p = a[i] + mid * d[i];
      if (p > h[i]) {
        slope += (a[i] - h[i]) * d[i];
        curvature += d[i] * d[i];
      } else if (p < -h[i]) {
        slope += (a[i] + h[i]) * d[i];
        curvature += d[i] * d[i];
      }
    }
    const double t = curvature > 0.0 ? std::clamp(-slope / curvature, t0, t1) : t0;
    const double g = squared_excess(a + t * d, h);
    if (g < best) {
      best = g;
      t_min = t;
    }
  }
  return best;
}

// m(p) = max over the faces of (+-p_i - h_i); face k = 2 i + (1 for the + face).
double face_line(const Vec3& p, const Vec3& h, int k) {
  return (k % 2 ? p[k / 2] : -p[k / 2]) - h[k / 2];
}

double face_excess(const Vec3& p, const Vec3& h) {
  double m = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < 6; ++k) m = std::max(m, face_line(p, h, k));
  return m;
}

// min over t in [0, 1] of m(a + t d), exactly (see the top of the file).
double min_face_excess(const Vec3& a, const Vec3& d, const Vec3& h, double& t_min) {
  t_min = 0.0;
  double best = face_excess(a, h);
  const auto consider = [&](double t) {
    const double m = face_excess(a + t * d, h);
    if (m < best) {
      best = m;
      t_min = t;
    }
  };
  consider(1.0);
  for (int k = 0; k < 6; ++k) {
    for (int l = k + 1; l < 6; ++l) {
      // Face k's line is face_line(a, h, k) + t slope_k, slope_k = +-d_i.
      const double slope_k = k % 2 ? d[k / 2] : -d[k / 2];
      const double slope_l = l % 2 ? d[l / 2] : -d[l / 2];
      if (slope_k == slope_l) continue;
      const double t = (face_line(a, h, l) - face_line(a, h, k)) / (slope_k - slope_l);
      if (t > 0.0 && t < 1.0) consider(t);
    }
  }
  return best;
}

// The face of least penetration at p, where m(p) = m. The minimum of m is often where two faces
// tie (an axis through the box, in at one face and out at another); of the faces within
// rounding of m, the one the axis is most nearly parallel to: pushing along its normal takes
// the most of the axis out with the deepest point. A fixed rule also keeps the choice the same
// when the shapes are moved or turned together.
int least_penetrated_face(const Vec3& p, const Vec3& d, const Vec3& h, double m, double tie) {
  int face = -1;
  for (int k = 0; k < 6; ++k) {
    if (face_line(p, h, k) < m - tie) continue;
    if (face < 0 || std::abs(d[k / 2]) < std::abs(d[face / 2])) face = k;
  }
  return face;
}

SegmentBox segment_box(const Vec3& a, const Vec3& d, const Vec3& h) {
  const double size =
      std::max({h.maxCoeff(), a.cwiseAbs().maxCoeff(), (a + d).cwiseAbs().maxCoeff()});
  const double tiny = kTiny * size;
  double t = 0.0;
  const double g = min_squared_distance(a, d, h, t);
  if (g > tiny * tiny) {
    const Vec3 p = a + t * d;
    const Vec3 q = clamp_to_box(p, h);
    const Vec3 delta = p - q;
    const double dist = delta.norm();
    int outside = 0, axis = -1;
    for (int i = 0; i < 3; ++i) {
      if (delta[i] != 0.0) {
        ++outside;
        axis = i;
      }
    }
    return {dist, q, delta / dist, outside == 1 ? axis : -1};
  }
  // Touching or inside: the face of least penetration at the deepest point.
  const double m = min_face_excess(a, d, h, t);
  const int face = least_penetrated_face(a + t * d, d, h, m, kTie * size);
  const int i = face / 2;
  const double sign = face % 2 ? 1.0 : -1.0;
  Vec3 q = clamp_to_box(a + t * d, h);
  q[i] = sign * h[i];
  return {m < 0.0 ? m : std::sqrt(g), q, sign * Vec3::Unit(i), i};
}

struct BoxFrameSegment {
  Vec3 a, d;
};

BoxFrameSegment in_box_frame(const Capsule& c, const Box& box) {
  return {box.rotation.transpose() * (c.a - box.center), box.rotation.transpose() * (c.b - c.a)};
}

}  // namespace

double distance(const Capsule& first, const Capsule& second) {
  return closest_axes(first, second).axis_distance - first.radius - second.radius;
}

double distance(const Capsule& first, const Box& second) {
  const BoxFrameSegment s = in_box_frame(first, second);
  return segment_box(s.a, s.d, second.half).signed_distance - first.radius;
}

int collide(const Capsule& first, const Capsule& second, double margin,
            ContactPoint out[kMaxPairContacts]) {
  const CapsulePair c = closest_axes(first, second);
  const double radii = first.radius + second.radius;
  const double depth = radii - c.axis_distance;
  if (-depth >= margin) return 0;
  const Vec3 d1 = first.b - first.a, d2 = second.b - second.a;
  const double l1 = d1.norm(), l2 = d2.norm();
  const double tiny = kTiny * std::max({l1, l2, (first.a - second.a).norm()});
  if (l1 > tiny && l2 > tiny && d1.cross(d2).norm() <= kFlatSine * l1 * l2) {
    // The overlap of the axes, as distances along the second from its a: the first's ends
    // project to x0 and x1 there; the first's point at x is where it projects to x.
    const Vec3 u = d2 / l2;
    const double x0 = (first.a - second.a).dot(u), x1 = (first.b - second.a).dot(u);
    const double lo = std::max(0.0, std::min(x0, x1)), hi = std::min(l2, std::max(x0, x1));
    if (hi - lo > kMinSpread * (l1 + first.radius)) {
      ContactPoint ends[2];
      bool within = true;
      for (int k = 0; k < 2; ++k) {
        const double x = k ? hi : lo;
        const Vec3 on_second = second.a + (x / l2) * d2;
        const Vec3 on_first = first.a + clamp01((x - x0) / (x1 - x0)) * d1;
        const double end_depth = radii - (on_first - on_second).dot(c.normal);
        within = within && -end_depth < margin;
        ends[k] = {on_second + second.radius * c.normal, c.normal, end_depth};
      }
      if (within) {
        out[0] = ends[0];
        out[1] = ends[1];
        return 2;
      }
    }
  }
  out[0] = {c.on_second + second.radius * c.normal, c.normal, depth};
  return 1;
}

int collide(const Capsule& first, const Box& second, double margin,
            ContactPoint out[kMaxPairContacts]) {
  const BoxFrameSegment s = in_box_frame(first, second);
  const Vec3& h = second.half;
  const SegmentBox closest = segment_box(s.a, s.d, h);
  const double depth = first.radius - closest.signed_distance;
  if (-depth >= margin) return 0;
  const Vec3 normal = second.rotation * closest.normal;
  const int i = closest.face_axis;
  const double length = s.d.norm();
  const double size = std::max({h.maxCoeff(), s.a.cwiseAbs().maxCoeff(), length});
  if (i >= 0 && length > kTiny * size && std::abs(s.d[i]) <= kFlatSine * length) {
    // The part of the axis over the face (within its extent along the two other axes).
    double lo = 0.0, hi = 1.0;
    for (int j = 0; j < 3; ++j) {
      if (j == i) continue;
      if (s.d[j] != 0.0) {
        const double t0 = (-h[j] - s.a[j]) / s.d[j], t1 = (h[j] - s.a[j]) / s.d[j];
        lo = std::max(lo, std::min(t0, t1));
        hi = std::min(hi, std::max(t0, t1));
      } else if (std::abs(s.a[j]) > h[j]) {
        hi = -1.0;
      }
    }
    if ((hi - lo) * length > kMinSpread * (length + first.radius)) {
      const double sign = closest.normal[i];
      ContactPoint ends[2];
      bool within = true;
      for (int k = 0; k < 2; ++k) {
        Vec3 q = clamp_to_box(s.a + (k ? hi : lo) * s.d, h);
        const double separation = sign * (s.a[i] + (k ? hi : lo) * s.d[i]) - h[i];
        q[i] = sign * h[i];
        const double end_depth = first.radius - separation;
        within = within && -end_depth < margin;
        ends[k] = {second.center + second.rotation * q, normal, end_depth};
      }
      if (within) {
        out[0] = ends[0];
        out[1] = ends[1];
        return 2;
      }
    }
  }
  out[0] = {second.center + second.rotation * closest.point, normal, depth};
  return 1;
}

}  // namespace lifeline::hand_dynamics
