// hand_dynamics: narrow-phase collision (collision.h) against answers found independently of
// it. Distances by sampling the first axis ever more finely, with the distance from a point to
// a segment or a box in closed form (that distance is convex along the axis, so the bracket
// around the best sample keeps the minimum), and a dense grid that must never come closer.
// Contacts against those distances (depth, a point on each surface, the normal as the
// distance's gradient by central differences); the order of a capsule pair; rigid motions;
// two points for a capsule lying flat; margins; degenerate shapes; no allocation.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "allocation_counter.h"
#include "collision.h"
#include "random_hand.h"

namespace hd = lifeline::hand_dynamics;
using hd::Box, hd::Capsule, hd::ContactPoint, hd::Mat3, hd::Vec3;
using lifeline::testing::allocation_count;
using lifeline::world::testing::random_unit;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDegree = std::numbers::pi / 180.0;

// The references.

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double length_sq = d.squaredNorm();
  const double t = length_sq > 0.0 ? std::clamp((p - a).dot(d) / length_sq, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

double point_box_signed_distance(const Vec3& p, const Box& box) {
  const Vec3 local = box.rotation.transpose() * (p - box.center);
  const Vec3 outside = (local.cwiseAbs() - box.half).cwiseMax(0.0);
  if (outside.squaredNorm() > 0.0) return outside.norm();
  return -(box.half - local.cwiseAbs()).minCoeff();
}

Vec3 axis_point(const Capsule& c, double s) {
  return c.a + s * (c.b - c.a);
}

// The minimum over [0, 1] of a convex f: 17 samples, then 17 between the best one's
// neighbours, and so on (the bracket shrinks 8-fold a round; 24 rounds pass rounding).
template <class F>
double sampled_minimum(const F& f) {
  double lo = 0.0, hi = 1.0, best = kInf;
  for (int round = 0; round < 24; ++round) {
    const double step = (hi - lo) / 16.0;
    double round_best = kInf, at = lo;
    for (int k = 0; k <= 16; ++k) {
      const double s = lo + k * step;
      const double v = f(s);
      if (v < round_best) {
        round_best = v;
        at = s;
      }
    }
    best = std::min(best, round_best);
    lo = std::max(0.0, at - step);
    hi = std::min(1.0, at + step);
  }
  return best;
}

double sampled_distance(const Capsule& first, const Capsule& second) {
  return sampled_minimum([&](double s) {
           return point_segment_distance(axis_point(first, s), second.a, second.b);
         }) -
         first.radius - second.radius;
}

double sampled_distance(const Capsule& first, const Box& second) {
  return sampled_minimum(
             [&](double s) { return point_box_signed_distance(axis_point(first, s), second); }) -
         first.radius;
}

// Dense grids of both axes, or of the axis: no sample may come closer than the distance.
double grid_distance(const Capsule& first, const Capsule& second, int n) {
  double best = kInf;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const double d =
          (axis_point(first, double(i) / n) - axis_point(second, double(j) / n)).norm();
      best = std::min(best, d);
    }
  }
  return best - first.radius - second.radius;
}

double grid_distance(const Capsule& first, const Box& second, int n) {
  double best = kInf;
  for (int i = 0; i <= n; ++i) {
    best = std::min(best, point_box_signed_distance(axis_point(first, double(i) / n), second));
  }
  return best - first.radius;
}

// Random shapes, of size about 1.

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Vec3 random_point(std::mt19937& rng, double scale) {
  Vec3 p;
  for (double& x : p) x = uniform(rng, -scale, scale);
  return p;
}

Mat3 random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q;
  q.coeffs() << n(rng), n(rng), n(rng), n(rng);
  return q.normalized().toRotationMatrix();
}

// One in ten a point (a sphere), one in ten of radius zero (a segment).
Capsule random_capsule(std::mt19937& rng) {
  Capsule c;
  c.a = random_point(rng, 1.0);
  const double length = uniform(rng, 0.0, 1.0) < 0.1 ? 0.0 : uniform(rng, 0.0, 1.5);
  c.b = c.a + length * random_unit(rng);
  c.radius = uniform(rng, 0.0, 1.0) < 0.1 ? 0.0 : uniform(rng, 0.0, 0.3);
  return c;
}

// A second capsule for `first`: anywhere, parallel to it, crossing it, or on its line.
Capsule random_partner(const Capsule& first, int kind, std::mt19937& rng) {
  Capsule c = random_capsule(rng);
  const Vec3 d = first.b - first.a;
  switch (kind % 4) {
    case 1:
      c.a = first.a + random_point(rng, 0.5) + uniform(rng, -0.5, 0.5) * d;
      c.b = c.a + uniform(rng, -1.5, 1.5) * d;
      break;
    case 2: {
      const Vec3 p = axis_point(first, uniform(rng, 0.0, 1.0));
      const Vec3 u = random_unit(rng);
      c.a = p - uniform(rng, 0.0, 1.0) * u;
      c.b = p + uniform(rng, 0.0, 1.0) * u;
      break;
    }
    case 3:
      c.a = axis_point(first, uniform(rng, -1.0, 2.0));
      c.b = axis_point(first, uniform(rng, -1.0, 2.0));
      break;
    default:
      break;
  }
  return c;
}

std::array<Capsule, 2> random_pair(int kind, std::mt19937& rng) {
  const Capsule first = random_capsule(rng);
  return {first, random_partner(first, kind, rng)};
}

Box random_box(std::mt19937& rng) {
  Box box{random_point(rng, 0.3), random_rotation(rng), Vec3::Zero()};
  for (double& h : box.half) h = uniform(rng, 0.02, 0.8);
  return box;
}

// A capsule for `box`: anywhere (often through it), or parallel to one of its axes.
Capsule random_capsule_for(const Box& box, int kind, std::mt19937& rng) {
  Capsule c = random_capsule(rng);
  if (kind % 3 == 1) c.b = c.a + uniform(rng, 0.0, 1.5) * box.rotation.col(kind % 9 / 3);
  return c;
}

void expect_finite(const ContactPoint& c) {
  EXPECT_TRUE(c.point.allFinite());
  EXPECT_TRUE(c.normal.allFinite());
  EXPECT_TRUE(std::isfinite(c.depth));
  EXPECT_NEAR(c.normal.norm(), 1.0, 1e-12);
}

Capsule moved(Capsule c, const Vec3& by) {
  c.a += by;
  c.b += by;
  return c;
}

// The gradient of distance(first moved by x, second) at x = 0, by central differences.
template <class Shape>
Vec3 distance_gradient(const Capsule& first, const Shape& second) {
  constexpr double kStep = 1e-6;
  Vec3 g;
  for (int k = 0; k < 3; ++k) {
    const Vec3 e = kStep * Vec3::Unit(k);
    g[k] = (hd::distance(moved(first, e), second) - hd::distance(moved(first, -e), second)) /
           (2.0 * kStep);
  }
  return g;
}

TEST(CapsuleCapsule, DistanceMatchesSampling) {
  std::mt19937 rng(31);
  double worst = 0.0;
  for (int trial = 0; trial < 400; ++trial) {
    const auto [first, second] = random_pair(trial, rng);
    const double d = hd::distance(first, second);
    ASSERT_TRUE(std::isfinite(d)) << trial;
    worst = std::max(worst, std::abs(d - sampled_distance(first, second)));
    if (trial % 4 == 0) {
      EXPECT_GE(grid_distance(first, second, 100), d - 1e-12) << trial;
    }
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(CapsuleBox, DistanceMatchesSampling) {
  std::mt19937 rng(32);
  double worst = 0.0;
  int inside = 0, outside = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Box box = random_box(rng);
    const Capsule c = random_capsule_for(box, trial, rng);
    const double d = hd::distance(c, box);
    ASSERT_TRUE(std::isfinite(d)) << trial;
    const double expected = sampled_distance(c, box);
    (expected + c.radius < 0.0 ? inside : outside) += 1;
    worst = std::max(worst, std::abs(d - expected));
    EXPECT_GE(grid_distance(c, box, 1000), d - 1e-12) << trial;
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(inside, 50);  // axes into the box: the deep case is exercised
  EXPECT_GT(outside, 50);
}

// The contacts of a pair within an infinite margin: finite, on the second's surface (where
// from_second(point) is zero). One contact is the closest points: depth = -distance, and
// point - depth normal within the first's radius of its axis, on its surface when the axes are
// apart or the axis is outside the box. Two are as deep within kFlatSine (0.02) of the first's
// length, and no deeper than the closest points unless `deeper` allows. Returns how many.
template <class Shape, class FromSurface>
int check_contacts(const Capsule& first, const Shape& second, double second_radius,
                   const FromSurface& from_second, double deeper) {
  ContactPoint out[hd::kMaxPairContacts];
  const int n = hd::collide(first, second, kInf, out);
  EXPECT_GE(n, 1);
  const double d = hd::distance(first, second);
  double deepest = -kInf;
  for (int k = 0; k < n; ++k) {
    expect_finite(out[k]);
    EXPECT_NEAR(from_second(out[k].point), 0.0, 1e-12);
    deepest = std::max(deepest, out[k].depth);
  }
  const double slack = 0.02 * (first.b - first.a).norm() + 1e-12;
  if (n == 2) {
    EXPECT_LE(deepest, -d + deeper * slack + 1e-12);
    EXPECT_GE(deepest, -d - slack);
  } else if (n == 1) {
    const ContactPoint& c = out[0];
    EXPECT_NEAR(c.depth, -d, 1e-12);
    const double from_axis = point_segment_distance(c.point - c.depth * c.normal, first.a, first.b);
    if (d + first.radius + second_radius > 1e-6) {
      EXPECT_NEAR(from_axis, first.radius, 1e-12);
    } else {
      EXPECT_LE(from_axis, first.radius + 1e-12);
    }
  }
  return n;
}

// Against a box, an axis inside it and tilted from a face by less than kFlatSine has one end
// deeper than the closest points, by up to kFlatSine times its length (the two contacts' depths
// are along the face's normal).
TEST(Collision, ContactIsTheClosestPoints) {
  std::mt19937 rng(33);
  int single_capsule = 0, single_box = 0;
  for (int trial = 0; trial < 400; ++trial) {
    SCOPED_TRACE(trial);
    const auto [first, second] = random_pair(trial, rng);
    const auto from_second = [&](const Vec3& p) {
      return point_segment_distance(p, second.a, second.b) - second.radius;
    };
    single_capsule += check_contacts(first, second, second.radius, from_second, 0.0) == 1;

    const Box box = random_box(rng);
    const Capsule c = random_capsule_for(box, trial, rng);
    const auto from_box = [&](const Vec3& p) { return point_box_signed_distance(p, box); };
    single_box += check_contacts(c, box, 0.0, from_box, 1.0) == 1;
  }
  EXPECT_GT(single_capsule, 150);
  EXPECT_GT(single_box, 250);
}

// Swapping a capsule pair flips the normal; the depth stays and the point moves to the other
// surface.
TEST(CapsuleCapsule, SwappingTheOrderFlipsTheNormal) {
  std::mt19937 rng(35);
  int compared = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const auto [first, second] = random_pair(trial, rng);
    ContactPoint ab[hd::kMaxPairContacts], ba[hd::kMaxPairContacts];
    EXPECT_NEAR(hd::distance(first, second), hd::distance(second, first), 1e-12);
    if (hd::collide(first, second, kInf, ab) != 1 || hd::collide(second, first, kInf, ba) != 1)
      continue;
    ++compared;
    EXPECT_NEAR(ab[0].depth, ba[0].depth, 1e-12);
    EXPECT_LT((ab[0].normal + ba[0].normal).norm(), 1e-9) << trial;
    EXPECT_LT((ab[0].point - ab[0].depth * ab[0].normal - ba[0].point).norm(), 1e-9) << trial;
  }
  EXPECT_GT(compared, 150);
}

// Moving and turning both shapes together moves and turns the contacts with them; scaling
// both (to the hand's centimetres, say) scales the lengths.
TEST(Collision, InvariantUnderRigidMotionsAndScale) {
  std::mt19937 rng(36);
  for (int trial = 0; trial < 200; ++trial) {
    const double scale = trial % 2 ? 0.02 : 1.0;
    const Mat3 q = random_rotation(rng);
    const Vec3 t = random_point(rng, 3.0 * scale);
    const auto move = [&](const Capsule& c) {
      return Capsule{scale * q * c.a + t, scale * q * c.b + t, scale * c.radius};
    };
    const auto expect_moved = [&](const ContactPoint& c, const ContactPoint& m) {
      EXPECT_NEAR(m.depth, scale * c.depth, 1e-12 * scale);
      EXPECT_LT((m.normal - q * c.normal).norm(), 1e-9);
      EXPECT_LT((m.point - (scale * q * c.point + t)).norm(), 1e-9 * scale);
    };
    ContactPoint out[hd::kMaxPairContacts], moved_out[hd::kMaxPairContacts];

    const Capsule first = random_capsule(rng);
    const Capsule second = random_capsule(rng);
    const int n = hd::collide(first, second, kInf, out);
    ASSERT_EQ(hd::collide(move(first), move(second), kInf, moved_out), n);
    for (int k = 0; k < n; ++k) expect_moved(out[k], moved_out[k]);
    EXPECT_NEAR(hd::distance(move(first), move(second)), scale * hd::distance(first, second),
                1e-12 * scale);

    const Box box = random_box(rng);
    const Capsule c = random_capsule(rng);
    const Box moved_box{scale * q * box.center + t, q * box.rotation, scale * box.half};
    const int m = hd::collide(c, box, kInf, out);
    ASSERT_EQ(hd::collide(move(c), moved_box, kInf, moved_out), m);
    for (int k = 0; k < m; ++k) expect_moved(out[k], moved_out[k]);
    EXPECT_NEAR(hd::distance(move(c), moved_box), scale * hd::distance(c, box), 1e-12 * scale);
  }
}

// Where the distance is differentiable the normal is its gradient with respect to moving the
// first shape: capsules with their axes apart, capsules with the axis outside a box, and axes
// whose deepest point is an end inside the box, nearest to one face, pointing out through it.
TEST(Collision, NormalIsTheGradientOfTheDistance) {
  std::mt19937 rng(37);
  ContactPoint out[hd::kMaxPairContacts];
  int capsules = 0, outside = 0, deep = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Capsule first = random_capsule(rng);
    const Capsule second = random_capsule(rng);
    const double axes = hd::distance(first, second) + first.radius + second.radius;
    if (axes > 0.05 && hd::collide(first, second, kInf, out) == 1) {
      ++capsules;
      EXPECT_LT((distance_gradient(first, second) - out[0].normal).norm(), 1e-6) << trial;
    }

    const Box box = random_box(rng);
    const Capsule c = random_capsule(rng);
    if (hd::distance(c, box) + c.radius > 0.05 && hd::collide(c, box, kInf, out) == 1) {
      ++outside;
      EXPECT_LT((distance_gradient(c, box) - out[0].normal).norm(), 1e-6) << trial;
    }

    // The end a, inside and nearest the face (i, sign), the axis leaving through that side.
    const int i = trial % 3;
    const double sign = trial % 2 ? 1.0 : -1.0;
    Vec3 local;
    for (int j = 0; j < 3; ++j) local[j] = uniform(rng, -0.5, 0.5) * box.half[j];
    local[i] = sign * (box.half[i] - uniform(rng, 0.05, 0.45) * box.half.minCoeff());
    Vec3 direction = random_unit(rng);
    const Vec3 face_normal = sign * box.rotation.col(i);
    if (direction.dot(face_normal) < 0.2) direction = (direction + 2.0 * face_normal).normalized();
    Capsule inner{box.center + box.rotation * local, Vec3::Zero(), 0.05};
    inner.b = inner.a + uniform(rng, 0.1, 1.0) * direction;
    if (hd::collide(inner, box, kInf, out) == 1) {
      ++deep;
      EXPECT_LT((out[0].normal - face_normal).norm(), 1e-12) << trial;
      EXPECT_LT((distance_gradient(inner, box) - out[0].normal).norm(), 1e-6) << trial;
    }
  }
  EXPECT_GT(capsules, 200);
  EXPECT_GT(outside, 100);
  EXPECT_GT(deep, 250);
}

// A capsule lying on a face, over it, touching it, sunk into it, or with its axis inside the
// box: two contacts at the ends of the part over the face, with the face's normal and equal
// depths, -distance. Tilted by 0.5 degree each end has its own depth; by 10 degrees, or with
// the raised end beyond the margin, it is one contact.
TEST(CapsuleBox, LyingFlatOnAFaceGivesTwoEqualContacts) {
  std::mt19937 rng(38);
  for (int trial = 0; trial < 20; ++trial) {
    Box box = random_box(rng);
    box.half = Vec3(0.4, 0.3, 0.1);
    const Vec3 x = box.rotation.col(0), y = box.rotation.col(1), z = box.rotation.col(2);
    const Vec3 face = box.center + 0.1 * z;
    constexpr double kRadius = 0.1;
    ContactPoint out[hd::kMaxPairContacts];
    for (double gap : {0.02, 0.0, -0.03, -0.15}) {
      const Vec3 above = face + (kRadius + gap) * z + 0.1 * y;
      // Over the face from x = -0.2 to 0.2, and from 0.1 to 0.9 (past its edge at 0.4).
      for (const auto& [from, to, end] : {std::array{-0.2, 0.2, 0.2}, std::array{0.1, 0.9, 0.4}}) {
        const Capsule c{above + from * x, above + to * x, kRadius};
        EXPECT_NEAR(hd::distance(c, box), gap, 1e-12);
        ASSERT_EQ(hd::collide(c, box, 0.05, out), 2) << gap;
        const Vec3 on_face[2] = {face + 0.1 * y + from * x, face + 0.1 * y + end * x};
        for (int k = 0; k < 2; ++k) {
          EXPECT_NEAR(out[k].depth, -gap, 1e-12);
          EXPECT_LT((out[k].normal - z).norm(), 1e-12);
          EXPECT_LT((out[k].point - on_face[k]).norm(), 1e-12);
        }
      }
    }
    // Tilted, the raised end b by L sin(tilt).
    const Vec3 start = face + kRadius * z - 0.2 * x;
    for (double tilt : {0.5 * kDegree, 10.0 * kDegree}) {
      const Vec3 along = std::cos(tilt) * x + std::sin(tilt) * z;
      const Capsule c{start, start + 0.4 * along, kRadius};
      const int n = hd::collide(c, box, 0.05, out);
      EXPECT_EQ(n, tilt < kDegree ? 2 : 1);
      EXPECT_NEAR(out[0].depth, -hd::distance(c, box), 1e-12);
      EXPECT_NEAR(out[0].depth, 0.0, 1e-12);
      if (n == 2) {
        EXPECT_NEAR(out[1].depth, kRadius - point_box_signed_distance(c.b, box), 1e-12);
        EXPECT_NEAR(out[1].depth, -0.4 * std::sin(tilt), 1e-12);
        EXPECT_LT((out[1].normal - z).norm(), 1e-12);
        // A margin the raised end does not reach: only the closest points.
        EXPECT_EQ(hd::collide(c, box, 0.001, out), 1);
        EXPECT_NEAR(out[0].depth, 0.0, 1e-12);
      }
    }
  }
}

// Capsules side by side, parallel or anti-parallel: two contacts at the ends of the overlap,
// as seen on the second's axis, with equal depths, -distance. End to end on one line: one.
TEST(CapsuleCapsule, LyingAlongAnotherGivesTwoEqualContacts) {
  std::mt19937 rng(39);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec3 origin = random_point(rng, 1.0);
    const Vec3 u = random_unit(rng);
    const Vec3 v = u.cross(random_unit(rng)).normalized();
    const Capsule second{origin, origin + u, 0.1};
    ContactPoint out[hd::kMaxPairContacts];
    for (double gap : {0.03, 0.0, -0.05}) {
      const Vec3 side = origin + (0.15 + gap) * v;
      for (const auto& [from, to, lo, hi] :
           {std::array{0.4, 1.6, 0.4, 1.0}, std::array{1.6, 0.4, 0.4, 1.0},
            std::array{0.2, 0.7, 0.2, 0.7}, std::array{-0.5, 1.5, 0.0, 1.0}}) {
        const Capsule first{side + from * u, side + to * u, 0.05};
        EXPECT_NEAR(hd::distance(first, second), gap, 1e-12);
        ASSERT_EQ(hd::collide(first, second, 0.05, out), 2);
        for (int k = 0; k < 2; ++k) {
          EXPECT_NEAR(out[k].depth, -gap, 1e-12);
          EXPECT_LT((out[k].normal - v).norm(), 1e-9);
          EXPECT_LT((out[k].point - (origin + (k ? hi : lo) * u + 0.1 * v)).norm(), 1e-12);
        }
      }
    }
    const Capsule beyond{origin + 1.1 * u, origin + 2.0 * u, 0.1};
    ASSERT_EQ(hd::collide(beyond, second, 0.05, out), 1);
    EXPECT_NEAR(out[0].depth, 0.1, 1e-12);
    EXPECT_LT((out[0].normal - u).norm(), 1e-12);
  }
}

// Contacts exist exactly where the separation is below the margin.
TEST(Collision, MarginSelectsSpeculativeContacts) {
  std::mt19937 rng(40);
  ContactPoint out[hd::kMaxPairContacts];
  for (int trial = 0; trial < 100; ++trial) {
    const Capsule first = random_capsule(rng);
    const Capsule second = random_capsule(rng);
    const double d = hd::distance(first, second);
    EXPECT_EQ(hd::collide(first, second, std::max(0.0, d - 1e-9), out) > 0, d < 0.0) << d;
    EXPECT_GE(hd::collide(first, second, std::max(0.0, d + 1e-9), out), 1);

    const Box box = random_box(rng);
    const Capsule c = random_capsule(rng);
    const double e = hd::distance(c, box);
    EXPECT_EQ(hd::collide(c, box, std::max(0.0, e - 1e-9), out) > 0, e < 0.0) << e;
    EXPECT_GE(hd::collide(c, box, std::max(0.0, e + 1e-9), out), 1);
  }
}

// Points, segments of radius zero, coincident and crossing axes, boxes of no size: finite
// answers, unit normals, and the known distances.
TEST(Collision, DegenerateShapesGiveFiniteAnswers) {
  const Vec3 p(0.3, -0.2, 0.1);
  const Vec3 u = Vec3(1.0, 2.0, -0.5).normalized();
  const Vec3 w = Vec3(-0.4, 0.1, 0.9).normalized();
  struct Pair {
    Capsule first, second;
    double distance;
  };
  const Pair pairs[] = {
      {{p, p, 0.1}, {p, p, 0.2}, -0.3},                     // spheres at one point
      {{p, p, 0.0}, {p, p, 0.0}, 0.0},                      // points at one point
      {{p, p, 0.1}, {p + 0.5 * w, p + 0.5 * w, 0.1}, 0.3},  // spheres apart
      {{p + 0.5 * w, p + 0.5 * w, 0.1},
       {p - u, p + u, 0.1},
       (0.5 * w - 0.5 * w.dot(u) * u).norm() - 0.2},             // sphere, capsule
      {{p - u, p + u, 0.1}, {p - u, p + u, 0.2}, -0.3},          // coincident
      {{p - u, p + u, 0.1}, {p + u, p - u, 0.2}, -0.3},          // coincident, reversed
      {{p - u, p + 0.5 * u, 0.1}, {p, p + 2.0 * u, 0.0}, -0.1},  // on one line, overlapping
      {{p - u, p + u, 0.1}, {p - w, p + w, 0.2}, -0.3},          // crossing
      {{p, p + u, 0.0}, {p + u, p + u + w, 0.0}, 0.0},           // chained at an end
      {{p - u, p + u, 0.0},
       {p - u + 0.2 * w, p + u + 0.2 * w, 0.0},
       0.2 * std::sqrt(1.0 - u.dot(w) * u.dot(w))},
      {{p, p + 1e-14 * u, 0.1}, {p - w, p + w, 0.1}, -0.2},  // almost a point, on the axis
  };
  ContactPoint out[hd::kMaxPairContacts];
  for (const Pair& pair : pairs) {
    for (bool swapped : {false, true}) {
      const Capsule& first = swapped ? pair.second : pair.first;
      const Capsule& second = swapped ? pair.first : pair.second;
      EXPECT_NEAR(hd::distance(first, second), pair.distance, 1e-12);
      const int n = hd::collide(first, second, 1.0, out);
      ASSERT_GE(n, 1);
      for (int k = 0; k < n; ++k) expect_finite(out[k]);
      EXPECT_NEAR(std::max(out[0].depth, out[n - 1].depth), -pair.distance, 1e-12);
    }
  }

  const Box cube{p, Mat3::Identity(), Vec3(0.2, 0.2, 0.2)};
  const Box dot{p, Mat3::Identity(), Vec3::Zero()};
  const Box plate{p, Mat3::Identity(), Vec3(0.3, 0.2, 0.0)};
  const Box slab{p, Mat3::Identity(), Vec3(0.3, 0.2, 0.5)};
  const Vec3 x = Vec3::UnitX(), y = Vec3::UnitY(), z = Vec3::UnitZ();
  struct BoxPair {
    Capsule capsule;
    const Box& box;
    double distance;
  };
  const BoxPair box_pairs[] = {
      {{p, p, 0.1}, cube, -0.3},                              // a sphere at the centre
      {{p, p, 0.0}, cube, -0.2},                              // a point at the centre
      {{p + 0.5 * z, p + 0.5 * z, 0.1}, cube, 0.2},           // a sphere over a face
      {{p - u, p + u, 0.1}, dot, -0.1},                       // through a point-sized box
      {{p + u, p + 2.0 * u, 0.1}, dot, 0.9},                  // pointing at it
      {{p - x, p + x, 0.05}, plate, -0.05},                   // in the plane of a plate
      {{p - x + 0.2 * y, p + x + 0.2 * y, 0.0}, plate, 0.0},  // along its edge
      {{p - z, p + z, 0.1}, slab, -0.3},                      // through the centre, along an axis
      {{p + Vec3(0.2, 0.2, -1.0), p + Vec3(0.2, 0.2, 1.0), 0.1}, cube, -0.1},  // along an edge
      {{p + Vec3(0.2, 0.2, 0.2), p + Vec3(0.2, 0.2, 0.2), 0.0}, cube, 0.0},    // at a vertex
  };
  for (const BoxPair& pair : box_pairs) {
    EXPECT_NEAR(hd::distance(pair.capsule, pair.box), pair.distance, 1e-12);
    const int n = hd::collide(pair.capsule, pair.box, 1.0, out);
    ASSERT_GE(n, 1);
    for (int k = 0; k < n; ++k) expect_finite(out[k]);
    EXPECT_NEAR(std::max(out[0].depth, out[n - 1].depth), -pair.distance, 1e-12);
  }
}

// A sphere (an axis of length zero) against a box is the point's signed distance less the
// radius, inside and out.
TEST(CapsuleBox, SphereIsThePointDistance) {
  std::mt19937 rng(41);
  for (int trial = 0; trial < 200; ++trial) {
    const Box box = random_box(rng);
    const Vec3 c = random_point(rng, 1.0);
    EXPECT_NEAR(hd::distance(Capsule{c, c, 0.1}, box), point_box_signed_distance(c, box) - 0.1,
                1e-14);
  }
}

TEST(Collision, AllocatesNothing) {
  std::mt19937 rng(42);
  std::vector<Capsule> capsules;
  std::vector<Box> boxes;
  for (int i = 0; i < 100; ++i) {
    capsules.push_back(random_capsule(rng));
    boxes.push_back(random_box(rng));
  }
  ContactPoint out[hd::kMaxPairContacts];
  int found = 0;
  double sum = 0.0;
  const long before = allocation_count();
  for (int i = 0; i + 1 < 100; ++i) {
    found += hd::collide(capsules[i], capsules[i + 1], 0.1, out);
    found += hd::collide(capsules[i], boxes[i], 0.1, out);
    sum += hd::distance(capsules[i], capsules[i + 1]) + hd::distance(capsules[i], boxes[i]);
  }
  EXPECT_EQ(allocation_count() - before, 0);
  EXPECT_GT(found, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
