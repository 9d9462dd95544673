// stereo_render's gloves against hand_dynamics: skinning weights, bone matrices, rigid parts
// following their bodies' forward kinematics, the fingertip where the kinematics puts it, the
// mesh covering the collision capsules, the left glove as the right one's mirror image, and
// faces wound outward on both hands.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "allocation_counter.h"
#include "glove.h"
#include "world/hand.h"
#include "world/kinematics.h"

namespace world = lifeline::world;
namespace sr = lifeline::stereo_render;
using sr::Vec3f;
using world::Side;

namespace {

constexpr int kSegments = 24;

struct Bounds {
  Vec3f lo = Vec3f::Constant(INFINITY), hi = Vec3f::Constant(-INFINITY);
  void add(const Vec3f& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
};

Vec3f position(const sr::SkinnedVertex& v) {
  return Vec3f(v.position[0], v.position[1], v.position[2]);
}

Bounds bounds(const sr::SkinnedMesh& mesh) {
  Bounds b;
  for (const sr::SkinnedVertex& v : mesh.vertices) b.add(position(v));
  return b;
}

// The single bone a vertex follows, or -1 where it blends.
int rigid_bone(const sr::SkinnedVertex& v) {
  for (int k = 0; k < 4; ++k)
    if (v.weights[k] == 1.0f) return v.bones[k];
  return -1;
}

// A configuration anywhere in the workspace: base within 0.3 m and any angles, fingers within
// their limits.
world::JointVector random_pose(const world::HandModel& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  world::JointVector q;
  for (int i = 0; i < world::kDof; ++i) {
    const world::Body& b = model.body(i);
    if (i < 3)
      q[i] = 0.3 * (2.0 * u(rng) - 1.0);
    else if (i < world::kBaseDof)
      q[i] = std::numbers::pi * (2.0 * u(rng) - 1.0);
    else
      q[i] = b.lower_limit + u(rng) * (b.upper_limit - b.lower_limit);
  }
  return q;
}

world::HandKinematics posed_at(const world::HandModel& model, const world::JointVector& q) {
  world::HandKinematics d;
  d.q = q;
  world::forward_kinematics(model, d);
  return d;
}

TEST(Glove, BonesMapToTheHandsBodies) {
  EXPECT_EQ(sr::kBones, 16);
  EXPECT_EQ(sr::bone_body(0), world::kPalm);
  for (int f = 0; f < world::kFingerCount; ++f)
    for (int p = 0; p < world::kPhalangesPerFinger; ++p)
      EXPECT_EQ(sr::bone_body(1 + 3 * f + p), world::finger_body(f, p));
}

TEST(Glove, WeightsAreNonNegativeAndSumToOne) {
  for (Side side : {Side::left, Side::right}) {
    const sr::Glove g = sr::make_glove(side, kSegments);
    ASSERT_FALSE(g.mesh.vertices.empty());
    int blended = 0;
    for (const sr::SkinnedVertex& v : g.mesh.vertices) {
      float sum = 0.0f;
      int used = 0;
      for (int k = 0; k < 4; ++k) {
        EXPECT_GE(v.weights[k], 0.0f);
        EXPECT_LT(v.bones[k], sr::kBones);
        sum += v.weights[k];
        used += v.weights[k] > 0.0f;
      }
      EXPECT_NEAR(sum, 1.0f, 1e-6f);
      blended += used > 1;
    }
    // Every joint of every finger blends some vertices.
    EXPECT_GT(blended, 15 * kSegments);
    for (std::uint32_t i : g.mesh.indices) ASSERT_LT(i, g.mesh.vertices.size());
  }
}

TEST(Glove, BlendingIsSmoothAcrossEachJoint) {
  // Along the index finger's middle phalanx at q = 0 (its axis is the body's x), the weight of
  // the middle bone rises from the proximal joint and falls toward the distal one without steps.
  const sr::Glove g = sr::make_glove(Side::right, 48);
  const int body = world::finger_body(1, 1), bone = 1 + 3 * 1 + 1;
  const world::Mat3 r = world::body_rotation(g.bind, body);
  const world::Vec3 o = world::body_origin(g.bind, body);
  std::vector<std::pair<double, float>> samples;  // (s along the axis, own weight)
  for (const sr::SkinnedVertex& v : g.mesh.vertices) {
    bool mine = false;
    float own = 0.0f;
    for (int k = 0; k < 4; ++k) {
      if (v.weights[k] > 0 && v.bones[k] == bone) own = v.weights[k];
      mine |= v.weights[k] > 0 && v.bones[k] == bone;
    }
    if (!mine) continue;
    const world::Vec3 local = r.transpose() * (position(v).cast<double>() - o);
    samples.push_back({local.x(), own});
  }
  std::sort(samples.begin(), samples.end());
  ASSERT_GT(samples.size(), 10u);
  // The blends' widths are the radii beyond each joint: the middle's and the distal's.
  const auto& index = world::eva_glove_hand().fingers[1].phalanges;
  const double radius = std::min(index[1].radius, index[2].radius);
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const double ds = samples[i].first - samples[i - 1].first;
    // A smooth profile over a width of 2 radii changes at most 1.5 / (2 r) per metre.
    EXPECT_LE(std::abs(samples[i].second - samples[i - 1].second), 0.75 * ds / radius + 1e-4);
  }
}

TEST(Glove, BoneMatricesAreTheIdentityAtTheBindPose) {
  for (Side side : {Side::left, Side::right}) {
    const world::HandModel model = world::make_hand(side);
    const sr::Glove g = sr::make_glove(side, kSegments);
    const world::HandKinematics posed = posed_at(model, world::JointVector::Zero());
    sr::BoneMatrices m;
    sr::bone_matrices(model, posed, g.bind, m);
    for (const sr::Mat4f& b : m) EXPECT_LT((b - sr::Mat4f::Identity()).norm(), 1e-6f);
    std::vector<Vec3f> skinned;
    sr::skin(g.mesh, m, skinned);
    ASSERT_EQ(skinned.size(), g.mesh.vertices.size());
    for (std::size_t i = 0; i < skinned.size(); ++i)
      EXPECT_LT((skinned[i] - position(g.mesh.vertices[i])).norm(), 1e-6f);
  }
}

TEST(Glove, BoneMatricesAllocateNothing) {
  const world::HandModel model = world::make_hand(Side::right);
  const sr::Glove g = sr::make_glove(Side::right, kSegments);
  std::mt19937 rng(3);
  const world::HandKinematics posed = posed_at(model, random_pose(model, rng));
  sr::BoneMatrices m;
  const long before = lifeline::testing::allocation_count();
  for (int i = 0; i < 10; ++i) sr::bone_matrices(model, posed, g.bind, m);
  EXPECT_EQ(lifeline::testing::allocation_count() - before, 0);
}

// The glove's vertices at a pose, skinned on the CPU as the vertex shader does.
std::vector<Vec3f> skinned_at(const world::HandModel& model, const sr::Glove& g,
                              const world::HandKinematics& posed) {
  sr::BoneMatrices m;
  sr::bone_matrices(model, posed, g.bind, m);
  std::vector<Vec3f> skinned;
  sr::skin(g.mesh, m, skinned);
  return skinned;
}

// check(model, glove, pose, skinned vertices) at five random poses of each hand.
template <class Check>
void at_random_poses(unsigned seed, Check check) {
  std::mt19937 rng(seed);
  for (Side side : {Side::left, Side::right}) {
    const world::HandModel model = world::make_hand(side);
    const sr::Glove g = sr::make_glove(side, kSegments);
    for (int trial = 0; trial < 5; ++trial) {
      const world::HandKinematics posed = posed_at(model, random_pose(model, rng));
      check(model, g, posed, skinned_at(model, g, posed));
    }
  }
}

TEST(Glove, RigidVerticesFollowTheirBodysKinematics) {
  at_random_poses(
      20240611, [](const world::HandModel&, const sr::Glove& g, const world::HandKinematics& posed,
                   const std::vector<Vec3f>& skinned) {
        std::array<int, sr::kBones> rigid_count{};
        for (std::size_t i = 0; i < skinned.size(); ++i) {
          const int bone = rigid_bone(g.mesh.vertices[i]);
          if (bone < 0) continue;
          ++rigid_count[bone];
          const int body = sr::bone_body(bone);
          // Where the body's own frame carries the bind-pose point.
          const world::Vec3 local =
              world::body_rotation(g.bind, body).transpose() *
              (position(g.mesh.vertices[i]).cast<double>() - world::body_origin(g.bind, body));
          const world::Vec3 expected = world::body_point(posed, body, local);
          ASSERT_LT((skinned[i].cast<double>() - expected).norm(), 1e-5)
              << "vertex " << i << " of bone " << bone;
        }
        // Every body has a rigid part (the palm, and each phalanx between its joints).
        for (int b = 0; b < sr::kBones; ++b) EXPECT_GT(rigid_count[b], 0) << "bone " << b;
      });
}

TEST(Glove, IndexFingertipIsWhereTheKinematicsPutsIt) {
  const world::HandParameters& p = world::eva_glove_hand();
  const world::PhalanxParameters& distal = p.fingers[1].phalanges[2];
  const int body = world::finger_body(1, 2), bone = 1 + 3 * 1 + 2;
  at_random_poses(7, [&](const world::HandModel&, const sr::Glove& g,
                         const world::HandKinematics& posed, const std::vector<Vec3f>& skinned) {
    // The skinned fingertip: the index finger's vertex farthest from its distal joint.
    const world::Vec3 joint = world::body_origin(posed, body);
    double farthest = -1.0;
    world::Vec3 tip_vertex = world::Vec3::Zero();
    for (std::size_t i = 0; i < skinned.size(); ++i) {
      const sr::SkinnedVertex& v = g.mesh.vertices[i];
      bool on_index = false;
      for (int k = 0; k < 4; ++k) on_index |= v.weights[k] > 0 && v.bones[k] == bone;
      if (!on_index) continue;
      const double d = (skinned[i].cast<double>() - joint).norm();
      if (d > farthest) {
        farthest = d;
        tip_vertex = skinned[i].cast<double>();
      }
    }
    const world::Vec3 tip = world::body_point(posed, body, world::Vec3(distal.length, 0, 0));
    EXPECT_LE((tip_vertex - tip).norm(), distal.radius + 1e-5);
    EXPECT_NEAR(farthest, distal.length + distal.radius, 1e-5);
  });
}

TEST(Glove, FingertipsAreDarker) {
  const sr::Glove g = sr::make_glove(Side::right, kSegments);
  const world::HandParameters& p = world::eva_glove_hand();
  for (int f = 0; f < world::kFingerCount; ++f) {
    const int body = world::finger_body(f, 2), bone = 1 + 3 * f + 2;
    const world::Vec3 tip =
        world::body_point(g.bind, body, world::Vec3(p.fingers[f].phalanges[2].length, 0, 0));
    float darkest_near_tip = 1.0f;
    for (const sr::SkinnedVertex& v : g.mesh.vertices)
      if (rigid_bone(v) == bone &&
          (position(v).cast<double>() - tip).norm() < 1.01 * p.fingers[f].phalanges[2].radius)
        darkest_near_tip = std::min(darkest_near_tip, v.color[0]);
    EXPECT_LT(darkest_near_tip, 0.7f) << "finger " << f;
  }
  // The rest of the glove is its white-grey.
  int white = 0;
  for (const sr::SkinnedVertex& v : g.mesh.vertices) white += std::abs(v.color[0] - 0.82f) < 1e-6f;
  EXPECT_GT(white, static_cast<int>(g.mesh.vertices.size()) / 2);
}

TEST(Glove, CoversEveryCollisionCapsuleAtTheBindPose) {
  const world::HandParameters& p = world::eva_glove_hand();
  constexpr int segments = 32;
  for (Side side : {Side::left, Side::right}) {
    const sr::Glove g = sr::make_glove(side, segments);
    const Bounds mesh = bounds(g.mesh);
    for (const world::HandCapsule& c : world::hand_capsules(p)) {
      const world::Vec3 a = world::body_point(g.bind, c.body, c.a);
      const world::Vec3 b = world::body_point(g.bind, c.body, c.b);
      // A polyhedron inscribed in a capsule falls short of it by at most r (1 - cos(step)),
      // step the angle between rings: the phalanges take segments / 2 around (glove.h).
      const double step = 2.0 * std::numbers::pi / (segments / 2);
      const double slack = c.radius * (1.0 - std::cos(step)) + 1e-6;
      const world::Vec3 lo = a.cwiseMin(b).array() - c.radius,
                        hi = a.cwiseMax(b).array() + c.radius;
      for (int k = 0; k < 3; ++k) {
        EXPECT_LE(mesh.lo[k], lo[k] + slack) << "body " << c.body << " axis " << k;
        EXPECT_GE(mesh.hi[k], hi[k] - slack) << "body " << c.body << " axis " << k;
      }
    }
  }
}

TEST(Glove, LeftIsTheMirrorImageOfTheRight) {
  const sr::Glove left = sr::make_glove(Side::left, kSegments);
  const sr::Glove right = sr::make_glove(Side::right, kSegments);
  EXPECT_EQ(left.mesh.vertices.size(), right.mesh.vertices.size());
  EXPECT_EQ(left.mesh.triangles(), right.mesh.triangles());
  const Bounds l = bounds(left.mesh), r = bounds(right.mesh);
  EXPECT_NEAR(l.lo.x(), r.lo.x(), 1e-5f);
  EXPECT_NEAR(l.hi.x(), r.hi.x(), 1e-5f);
  EXPECT_NEAR(l.lo.y(), -r.hi.y(), 1e-5f);
  EXPECT_NEAR(l.hi.y(), -r.lo.y(), 1e-5f);
  EXPECT_NEAR(l.lo.z(), r.lo.z(), 1e-5f);
  EXPECT_NEAR(l.hi.z(), r.hi.z(), 1e-5f);
  // The thumb is on the -y side of the right hand and on the +y side of the left.
  const auto thumb_y = [](const sr::Glove& g) {
    return world::body_point(g.bind, world::finger_body(0, 2), world::Vec3::Zero()).y();
  };
  EXPECT_LT(thumb_y(right), 0.0);
  EXPECT_GT(thumb_y(left), 0.0);
}

TEST(Glove, FacesAreWoundOutwardOnBothHands) {
  for (Side side : {Side::left, Side::right}) {
    const sr::Glove g = sr::make_glove(side, kSegments);
    const auto& v = g.mesh.vertices;
    int faces = 0;
    for (std::size_t t = 0; t < g.mesh.indices.size(); t += 3) {
      const sr::SkinnedVertex &a = v[g.mesh.indices[t]], &b = v[g.mesh.indices[t + 1]],
                              &c = v[g.mesh.indices[t + 2]];
      const Vec3f face = (position(b) - position(a)).cross(position(c) - position(a));
      if (face.norm() < 1e-8f) continue;  // the poles' degenerate triangles
      Vec3f n = Vec3f::Zero();
      for (const sr::SkinnedVertex* x : {&a, &b, &c})
        n += Vec3f(x->normal[0], x->normal[1], x->normal[2]);
      ASSERT_GT(face.dot(n), 0.0f)
          << (side == Side::left ? "left" : "right") << " triangle " << t / 3;
      ++faces;
    }
    EXPECT_GT(faces, 1000);
    // Outward faces enclose a positive volume, the parts' summed (each closed): of the order of
    // the palm box's and the phalanx capsules' (the cuff adds some, overlaps take some).
    double volume = 0.0;
    for (std::size_t t = 0; t < g.mesh.indices.size(); t += 3)
      volume += position(v[g.mesh.indices[t]])
                    .cast<double>()
                    .dot(position(v[g.mesh.indices[t + 1]])
                             .cast<double>()
                             .cross(position(v[g.mesh.indices[t + 2]]).cast<double>())) /
                6.0;
    const world::HandParameters& p = world::eva_glove_hand();
    double solids = p.palm_length * p.palm_width * p.palm_thickness;
    for (const world::FingerParameters& f : p.fingers)
      for (const world::PhalanxParameters& ph : f.phalanges)
        solids += std::numbers::pi * ph.radius * ph.radius * (ph.length + 4.0 / 3.0 * ph.radius);
    EXPECT_GT(volume, 0.5 * solids) << (side == Side::left ? "left" : "right");
    EXPECT_LT(volume, 1.5 * solids) << (side == Side::left ? "left" : "right");
  }
}

}  // namespace
