// stereo_render's suit and jetpack: closed outward parts, the eye point outside all of them and
// seeing the chest, the knees and the towers, the panel and the waiting hands clear of the suit,
// and the thruster table: which jets a command fires, and that their forces and couples do what
// the command asks.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "cosmonaut.h"
#include "glove.h"
#include "world/hand.h"
#include "world/kinematics.h"
#include "world/panel.h"

namespace world = lifeline::world;
namespace sr = lifeline::stereo_render;
using Vec3d = Eigen::Vector3d;
using sr::Vec3f;

namespace {

constexpr int kSegments = 24;
constexpr float kThrust = 14.24f;   // docs/interfaces.md: F = 4 f
constexpr float kTorqueMax = 2.0f;  // docs/interfaces.md: T

Vec3d position(const sr::Vertex& v) {
  return Vec3d(v.position[0], v.position[1], v.position[2]);
}

// The generalised winding number of a mesh about p: 1 inside a closed outward surface, 0
// outside (the solid angles of its triangles, Van Oosterom and Strackee 1983).
double winding_number(const sr::Mesh& m, const Vec3d& p) {
  double total = 0.0;
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const Vec3d a = position(m.vertices[m.indices[t]]) - p;
    const Vec3d b = position(m.vertices[m.indices[t + 1]]) - p;
    const Vec3d c = position(m.vertices[m.indices[t + 2]]) - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    total += 2.0 * std::atan2(a.dot(b.cross(c)),
                              la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la);
  }
  return total / (4.0 * std::numbers::pi);
}

struct Bounds {
  Vec3d lo = Vec3d::Constant(INFINITY), hi = Vec3d::Constant(-INFINITY);
  void add(const Vec3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  bool overlaps(const Bounds& o) const {
    return (lo.array() <= o.hi.array()).all() && (o.lo.array() <= hi.array()).all();
  }
};

Bounds bounds(const sr::Mesh& m) {
  Bounds b;
  for (const sr::Vertex& v : m.vertices) b.add(position(v));
  return b;
}

// The nearest hit of the ray o + t d (t > 0) with any triangle (Moller and Trumbore), t in
// units of |d|.
double first_hit(const std::vector<sr::CosmonautPart>& parts, const Vec3d& o, const Vec3d& d) {
  double nearest = INFINITY;
  for (const sr::CosmonautPart& part : parts) {
    const sr::Mesh& m = part.mesh;
    for (std::size_t t = 0; t < m.indices.size(); t += 3) {
      const Vec3d a = position(m.vertices[m.indices[t]]);
      const Vec3d e1 = position(m.vertices[m.indices[t + 1]]) - a;
      const Vec3d e2 = position(m.vertices[m.indices[t + 2]]) - a;
      const Vec3d h = d.cross(e2);
      const double det = e1.dot(h);
      if (std::abs(det) < 1e-14) continue;
      const Vec3d s = o - a;
      const double u = s.dot(h) / det;
      if (u < 0 || u > 1) continue;
      const Vec3d q = s.cross(e1);
      const double v = d.dot(q) / det;
      if (v < 0 || u + v > 1) continue;
      const double hit = e2.dot(q) / det;
      if (hit > 1e-9) nearest = std::min(nearest, hit);
    }
  }
  return nearest;
}

const sr::CosmonautPart& part(const std::vector<sr::CosmonautPart>& parts, const std::string& n) {
  for (const sr::CosmonautPart& p : parts)
    if (n == p.name) return p;
  ADD_FAILURE() << "no part " << n;
  return parts.front();
}

TEST(RoundedBox, IsClosedOutwardAndWithinItsBox) {
  const Vec3f half(0.3f, 0.2f, 0.1f);
  const sr::Mesh m = sr::rounded_box(half, 0.05f, 16, Vec3f(1, 1, 1));
  EXPECT_NEAR(winding_number(m, Vec3d::Zero()), 1.0, 1e-9);
  EXPECT_NEAR(winding_number(m, Vec3d(0.27, 0.17, 0.07)), 1.0, 1e-9);  // in a rounded corner
  EXPECT_NEAR(winding_number(m, Vec3d(0.31, 0.0, 0.0)), 0.0, 1e-9);
  EXPECT_NEAR(winding_number(m, Vec3d(0.299, 0.199, 0.099)), 0.0, 1e-9);  // a cut corner
  const Bounds b = bounds(m);
  EXPECT_LT((b.hi - half.cast<double>()).norm(), 1e-6);
  EXPECT_LT((b.lo + half.cast<double>()).norm(), 1e-6);
  for (const sr::Vertex& v : m.vertices)
    EXPECT_GT(position(v).dot(Vec3d(v.normal[0], v.normal[1], v.normal[2])), 0.0);
}

TEST(Suit, PartsAreClosedAndWoundOutward) {
  const std::vector<sr::CosmonautPart> parts = sr::suit_and_jetpack_parts(kSegments);
  ASSERT_GE(parts.size(), 10u);
  std::size_t triangles = 0;
  for (const sr::CosmonautPart& p : parts) {
    triangles += p.mesh.triangles();
    // Far away every closed surface winds zero times.
    EXPECT_NEAR(winding_number(p.mesh, Vec3d(5, 3, 2)), 0.0, 1e-9) << p.name;
    for (std::size_t t = 0; t < p.mesh.indices.size(); t += 3) {
      const sr::Vertex& a = p.mesh.vertices[p.mesh.indices[t]];
      const sr::Vertex& b = p.mesh.vertices[p.mesh.indices[t + 1]];
      const sr::Vertex& c = p.mesh.vertices[p.mesh.indices[t + 2]];
      const Vec3d face = (position(b) - position(a)).cross(position(c) - position(a));
      if (face.norm() < 1e-9) continue;  // the poles' degenerate triangles
      Vec3d n = Vec3d::Zero();
      for (const sr::Vertex* x : {&a, &b, &c}) n += Vec3d(x->normal[0], x->normal[1], x->normal[2]);
      ASSERT_GT(face.dot(n), 0.0) << p.name << " triangle " << t / 3;
    }
  }
  EXPECT_EQ(sr::build_suit_and_jetpack(kSegments).triangles(), triangles);
  // Solid where they should be.
  const Bounds torso = bounds(part(parts, "torso").mesh);
  EXPECT_NEAR(winding_number(part(parts, "torso").mesh, 0.5 * (torso.lo + torso.hi)), 1.0, 1e-6);
  const Bounds towers = bounds(part(parts, "safer_towers").mesh);
  EXPECT_NEAR(winding_number(part(parts, "safer_towers").mesh,
                             Vec3d(0.5 * (towers.lo.x() + towers.hi.x()), towers.hi.y() - 0.03, 0)),
              1.0, 1e-6);
}

TEST(Suit, ProportionsAndColours) {
  const Bounds all = bounds(sr::build_suit_and_jetpack(kSegments));
  // From the shoulders' top (the helmet is not drawn) to the boot soles: about 1.5 m, the
  // soles near z = 1.2 m, the body's back at the jetpack's back.
  EXPECT_GT(all.hi.z(), 1.1);
  EXPECT_LT(all.hi.z(), 1.25);
  EXPECT_LT(all.lo.z(), -0.25);
  EXPECT_GT(all.lo.z(), -0.35);
  // SAFER: 66 cm across the towers, 25 cm deep, 53 cm tall towers (docs/sources.md §6).
  const std::vector<sr::CosmonautPart> parts = sr::suit_and_jetpack_parts(kSegments);
  const Bounds towers = bounds(part(parts, "safer_towers").mesh);
  EXPECT_NEAR(towers.hi.y() - towers.lo.y(), 0.66, 0.01);
  EXPECT_NEAR(towers.hi.x() - towers.lo.x(), 0.25, 0.01);
  EXPECT_NEAR(towers.hi.z() - towers.lo.z(), 0.53, 0.01);
  EXPECT_LT(towers.hi.x(), 0.0);  // on the back
  const sr::Vertex& torso = part(parts, "torso").mesh.vertices.front();
  EXPECT_FLOAT_EQ(torso.color[0], 0.9f);
  EXPECT_FLOAT_EQ(torso.color[2], 0.88f);
  const sr::Vertex& tower = part(parts, "safer_towers").mesh.vertices.front();
  EXPECT_FLOAT_EQ(tower.color[0], 0.5f);
  EXPECT_FLOAT_EQ(tower.color[2], 0.52f);
  EXPECT_LT(part(parts, "nozzles").mesh.vertices.front().color[0], 0.3f);
  EXPECT_LT(part(parts, "leg_bearings").mesh.vertices.front().color[0], 0.8f);
}

TEST(Suit, EyePointIsOutsideEveryPart) {
  const Vec3d eye = sr::eye_point().cast<double>();
  EXPECT_GT(eye.x(), 0.0);
  EXPECT_LT(eye.z(), sr::chest_origin().z());  // above the chest
  for (const sr::CosmonautPart& p : sr::suit_and_jetpack_parts(kSegments))
    EXPECT_NEAR(winding_number(p.mesh, eye), 0.0, 1e-6) << p.name;
}

TEST(Suit, EyePointSeesTheChestTheLegsAndTheTowers) {
  // The area of the triangles of each that face the eye and that the ray from the eye to
  // their centroid reaches before anything else.
  const std::vector<sr::CosmonautPart> parts = sr::suit_and_jetpack_parts(kSegments);
  const Vec3d eye = sr::eye_point().cast<double>();
  const auto visible = [&](const char* name, auto&& select) {
    const sr::Mesh& m = part(parts, name).mesh;
    double area = 0.0;
    for (std::size_t t = 0; t < m.indices.size(); t += 3) {
      const Vec3d a = position(m.vertices[m.indices[t]]);
      const Vec3d b = position(m.vertices[m.indices[t + 1]]);
      const Vec3d c = position(m.vertices[m.indices[t + 2]]);
      const Vec3d centroid = (a + b + c) / 3.0;
      if (!select(centroid) || (b - a).cross(c - a).dot(eye - centroid) <= 0.0) continue;
      if (first_hit(parts, eye, centroid - eye) > 1.0 - 1e-6)
        area += 0.5 * (b - a).cross(c - a).norm();
    }
    return area;
  };
  EXPECT_GE(visible("torso", [](const Vec3d& p) { return p.x() > 0.0 && p.z() > -0.2; }), 0.05)
      << "the chest's front";
  for (double side : {-1.0, 1.0}) {
    const auto on_side = [side](const Vec3d& p) { return p.y() * side > 0; };
    EXPECT_GE(visible("legs", on_side), 0.03) << "side " << side;
    EXPECT_GE(visible("safer_towers", on_side), 0.005) << "side " << side;
  }
}

TEST(Suit, PanelHousingAndWaitingHandsAreClearOfTheSuit) {
  // The housing is given in CCS; in LCS it lies chest_origin() further.
  const world::Box& housing = world::safer_hand_controller().housing;
  const Vec3d chest = sr::chest_origin().cast<double>();
  Bounds box;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3d s((corner & 1) ? 1 : -1, (corner & 2) ? 1 : -1, (corner & 4) ? 1 : -1);
    box.add(chest + housing.center + housing.rotation * s.cwiseProduct(housing.half));
  }
  const std::vector<sr::CosmonautPart> parts = sr::suit_and_jetpack_parts(kSegments);
  for (const sr::CosmonautPart& p : parts) EXPECT_FALSE(bounds(p.mesh).overlaps(box)) << p.name;
  // In front of the lower torso, below the chest.
  const Bounds torso = bounds(part(parts, "torso").mesh);
  EXPECT_GT(box.lo.x(), torso.hi.x());
  EXPECT_GT(box.lo.z(), chest.z());
  // CCS's origin is on the chest's face.
  EXPECT_NEAR(chest.x(), torso.hi.x(), 1e-6);
  EXPECT_GT(chest.z(), torso.lo.z());
  EXPECT_LT(chest.z(), torso.hi.z());

  // The hands where they wait (world/hand.h's neutral pose) touch nothing of the suit.
  for (world::Side side : {world::Side::left, world::Side::right}) {
    const world::HandModel model = world::make_hand(side);
    const sr::Glove g = sr::make_glove(side, kSegments);
    world::HandKinematics posed;
    posed.q = world::neutral_pose(side);
    world::forward_kinematics(model, posed);
    sr::BoneMatrices m;
    sr::bone_matrices(model, posed, g.bind, m);
    std::vector<Vec3f> skinned;
    sr::skin(g.mesh, m, skinned);
    Bounds hand;
    for (const Vec3f& p : skinned) hand.add(chest + p.cast<double>());
    for (const sr::CosmonautPart& p : parts) EXPECT_FALSE(bounds(p.mesh).overlaps(hand)) << p.name;
  }
}

// ---- thrusters

std::vector<int> firing(const std::array<float, 24>& levels) {
  std::vector<int> f;
  for (int i = 0; i < 24; ++i)
    if (levels[i] > 0.0f) f.push_back(i);
  return f;
}

TEST(Thrusters, SitOnTheTowersPointingAlongTheAxes) {
  const std::vector<sr::CosmonautPart> parts = sr::suit_and_jetpack_parts(kSegments);
  const Bounds towers = bounds(part(parts, "safer_towers").mesh);
  std::array<int, 6> per_direction{};  // +x, -x, +y, -y, +z, -z
  for (const sr::Thruster& t : sr::safer_thrusters()) {
    EXPECT_NEAR(t.direction.norm(), 1.0f, 1e-6f);
    EXPECT_NEAR(t.direction.cwiseAbs().maxCoeff(), 1.0f, 1e-6f);  // along one axis
    int axis = 0;
    t.direction.cwiseAbs().maxCoeff(&axis);
    ++per_direction[2 * axis + (t.direction[axis] < 0)];
    const Vec3d p = t.position.cast<double>();
    // Just outside a tower's face, jet pointing away from it.
    EXPECT_TRUE((p.array() > towers.lo.array() - 0.03).all() &&
                (p.array() < towers.hi.array() + 0.03).all());
    const Vec3d inward = p - 0.02 * t.direction.cast<double>();
    EXPECT_NEAR(winding_number(part(parts, "safer_towers").mesh, inward), 1.0, 1e-6);
    EXPECT_NEAR(winding_number(part(parts, "safer_towers").mesh, p), 0.0, 1e-6);
  }
  for (int n : per_direction) EXPECT_EQ(n, 4);
  // Two towers, upper and lower clusters of 6.
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < 6; ++k) {
      const sr::Thruster& t = sr::safer_thrusters()[6 * c + k];
      EXPECT_EQ(t.position.y() > 0, c % 2 == 1);
      EXPECT_EQ(t.position.z() > 0, c >= 2);
    }
}

TEST(Thrusters, NoCommandFiresNothing) {
  for (float v : {0.0f, -0.0f}) {
    const std::array<float, 24> l =
        sr::thruster_levels(Vec3f::Constant(v), Vec3f::Constant(v), kThrust, kTorqueMax);
    EXPECT_TRUE(firing(l).empty());
  }
}

TEST(Thrusters, TranslationFiresFourJetsAgainstTheForce) {
  const auto& thrusters = sr::safer_thrusters();
  for (int axis = 0; axis < 3; ++axis)
    for (float sign : {-1.0f, 1.0f})
      for (float fraction : {1.0f, 0.5f}) {
        const Vec3f force = sign * fraction * kThrust * Vec3f::Unit(axis);
        const std::array<float, 24> l =
            sr::thruster_levels(force, Vec3f::Zero(), kThrust, kTorqueMax);
        const std::vector<int> on = firing(l);
        ASSERT_EQ(on.size(), 4u) << "axis " << axis << " sign " << sign;
        Vec3f total = Vec3f::Zero();
        for (int i : on) {
          EXPECT_FLOAT_EQ(l[i], fraction);
          EXPECT_NEAR(thrusters[i].direction.dot(force.normalized()), -1.0f, 1e-6f);
          total += -thrusters[i].direction * (kThrust / 4) * l[i];
        }
        EXPECT_LT((total - force).norm(), 1e-4f);
      }
  // Along x the four jets pass around the centre of mass: no torque.
  Vec3f torque = Vec3f::Zero();
  const std::array<float, 24> l =
      sr::thruster_levels(Vec3f(kThrust, 0, 0), Vec3f::Zero(), kThrust, kTorqueMax);
  for (int i : firing(l)) torque += thrusters[i].position.cross(-thrusters[i].direction);
  EXPECT_LT(torque.norm(), 1e-5f);
}

TEST(Thrusters, RotationFiresACoupleOfTwoJets) {
  const auto& thrusters = sr::safer_thrusters();
  const float jet = kThrust / 4;
  for (int axis = 0; axis < 3; ++axis)
    for (float sign : {-1.0f, 1.0f}) {
      const Vec3f command = sign * kTorqueMax * Vec3f::Unit(axis);
      const std::array<float, 24> l =
          sr::thruster_levels(Vec3f::Zero(), command, kThrust, kTorqueMax);
      const std::vector<int> on = firing(l);
      ASSERT_EQ(on.size(), 2u) << "axis " << axis << " sign " << sign;
      Vec3f force = Vec3f::Zero(), torque = Vec3f::Zero();
      for (int i : on) {
        EXPECT_FLOAT_EQ(l[i], 1.0f);
        const Vec3f f = -thrusters[i].direction * jet * l[i];
        force += f;
        torque += thrusters[i].position.cross(f);
      }
      EXPECT_LT(force.norm(), 1e-5f) << "a couple: no net force";
      EXPECT_GT(torque[axis] * sign, 0.0f) << "axis " << axis << " sign " << sign;
      // About that axis only, with an arm of 0.4 to 0.7 m (docs/sources.md §6: 0.5-0.65 m).
      for (int other = 0; other < 3; ++other) {
        if (other != axis) {
          EXPECT_LT(std::abs(torque[other]), 1e-5f);
        }
      }
      EXPECT_GT(std::abs(torque[axis]), 0.4f * jet);
      EXPECT_LT(std::abs(torque[axis]), 0.7f * jet);
    }
}

TEST(Thrusters, LevelsScaleWithTheCommandAndClipAtOne) {
  const std::array<float, 24> half =
      sr::thruster_levels(Vec3f::Zero(), Vec3f(0, 0, 0.25f * kTorqueMax), kThrust, kTorqueMax);
  for (int i : firing(half)) EXPECT_FLOAT_EQ(half[i], 0.25f);
  const std::array<float, 24> over =
      sr::thruster_levels(Vec3f(3 * kThrust, -2 * kThrust, kThrust),
                          Vec3f(5 * kTorqueMax, -kTorqueMax, 2 * kTorqueMax), kThrust, kTorqueMax);
  EXPECT_FALSE(firing(over).empty());
  for (float x : over) {
    EXPECT_GE(x, 0.0f);
    EXPECT_LE(x, 1.0f);
  }
  // A jet asked by a translation and a rotation adds them: +x and +y-pitch share the lower
  // left aft jet.
  const std::array<float, 24> both = sr::thruster_levels(
      Vec3f(0.25f * kThrust, 0, 0), Vec3f(0, 0.5f * kTorqueMax, 0), kThrust, kTorqueMax);
  EXPECT_FLOAT_EQ(both[6 * 2 + 0], 0.75f);
  EXPECT_EQ(firing(both).size(), 5u);
}

// ---- The arms ----------------------------------------------------------------------------

// Two-bone inverse kinematics against the triangle it solves: the bones keep their lengths,
// the forearm points at the wrist and ends one forearm radius short of it, and the elbow is
// on the pole's side (below the shoulder-wrist line, as a relaxed arm hangs).
TEST(Arms, ReachTheWristWithBonesOfFixedLength) {
  const Vec3d right_rest = world::neutral_pose(world::Side::right).head<3>();
  const Vec3d grip = world::safer_hand_controller().joy_pivot + Vec3d(-0.09, 0, -0.0445);
  for (const Vec3d& wrist : {right_rest, grip, Vec3d(0.30, 0.25, -0.30), Vec3d(0.1, 0.05, 0.2)}) {
    const sr::ArmPose a = sr::arm_pose(true, wrist);
    EXPECT_NEAR((a.elbow - a.shoulder).norm(), sr::kUpperArmLength, 1e-9);
    EXPECT_NEAR((wrist - a.elbow).norm(), sr::kForearmLength, 1e-9);
    const Vec3d forearm = (wrist - a.elbow).normalized();
    EXPECT_NEAR((a.cuff - a.elbow).dot(forearm), sr::kForearmLength - sr::kForearmRadius, 1e-9);
    EXPECT_NEAR((a.cuff - a.elbow).cross(forearm).norm(), 0.0, 1e-9);
    // Below the line from the shoulder to the wrist (z toward the feet), and outboard of it.
    const Vec3d mid = 0.5 * (a.shoulder + wrist);
    EXPECT_GT(a.elbow.z(), mid.z());
    EXPECT_GT(a.shoulder.y(), 0.2);  // the right shoulder, beside the torso
  }
  // The waiting arm is bent; an arm reaching for a wrist out of reach is straight toward it.
  const sr::ArmPose rest = sr::arm_pose(true, right_rest);
  EXPECT_LT((right_rest - rest.shoulder).norm(), 0.9 * (sr::kUpperArmLength + sr::kForearmLength));
  const Vec3d far(1.5, 0.3, 0.0);
  const sr::ArmPose reach = sr::arm_pose(true, far);
  const Vec3d toward = (far - reach.shoulder).normalized();
  EXPECT_NEAR((reach.elbow - reach.shoulder).normalized().dot(toward), 1.0, 1e-5);
  EXPECT_NEAR((reach.cuff - reach.elbow).normalized().dot(toward), 1.0, 1e-5);
}

TEST(Arms, LeftIsTheMirrorImageOfTheRight) {
  const Vec3d mirror(1, -1, 1);
  const Vec3d right_wrist = world::neutral_pose(world::Side::right).head<3>();
  const sr::ArmPose r = sr::arm_pose(true, right_wrist);
  const sr::ArmPose l = sr::arm_pose(false, right_wrist.cwiseProduct(mirror));
  EXPECT_NEAR((l.shoulder - r.shoulder.cwiseProduct(mirror)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((l.elbow - r.elbow.cwiseProduct(mirror)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((l.cuff - r.cuff.cwiseProduct(mirror)).norm(), 0.0, 1e-12);
}

}  // namespace
