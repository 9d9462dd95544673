#include "cosmonaut.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "primitives.h"

namespace lifeline::stereo_render {
namespace {

constexpr float kTwoPi = 2.0f * std::numbers::pi_v<float>;

const Vec3f kSuitWhite = kSuitColor;
const Vec3f kJointGrey(0.6f, 0.6f, 0.6f);
const Vec3f kJetpackGrey(0.5f, 0.5f, 0.52f);
const Vec3f kNozzleDark(0.15f, 0.15f, 0.16f);

// Estimates, LCS, m. The centre of mass lies behind the chest: the suit's backpack and SAFER
// carry much of the flying mass. The torso (the hard upper torso) spans chest and back from
// the shoulders (z = -0.27) to the waist. CCS's origin is on the chest's face, so the hands
// wait 15 cm in front of it (neutral_pose); the eye point is 18 cm above the shoulder line and
// 3 cm in front of the chest's face (the head in the helmet's bubble), so that it sees the
// chest and the knees rather than only the shoulders' top.
const Vec3f kTorsoCenter(-0.08f, 0.0f, -0.08f);
const Vec3f kTorsoHalf(0.15f, 0.22f, 0.19f);
constexpr float kTorsoRounding = 0.06f;
const Vec3f kEyePoint(0.10f, 0.0f, -0.45f);
const Vec3f kChestOrigin(0.07f, 0.0f, -0.15f);
// The shoulder bearings (LCS) and the shoulder joints just outside them; the elbow's pole.
constexpr float kBearingX = -0.08f, kBearingY = 0.2375f, kBearingZ = -0.19f;
constexpr double kShoulderY = 0.27;
const Eigen::Vector3d kElbowPole(-0.3, 0.5, 1.0);  // right arm; the left mirrors y

// SAFER: the propulsion module under the backpack and a tower on each side of it, 25 cm deep,
// 66 cm across the towers, the towers 53 cm tall and centred on the centre of mass in z.
constexpr float kSaferBack = -0.46f, kSaferFront = -0.21f;
constexpr float kTowerY = 0.295f, kTowerHalfY = 0.035f, kTowerHalfZ = 0.265f;
constexpr float kClusterZ = kTowerHalfZ - 0.03f;        // the x-jets' height, from the end
constexpr float kJetRear = -0.39f, kJetFront = -0.28f;  // the paired jets' x
constexpr float kNozzleRadius = 0.011f, kNozzleLength = 0.022f;
constexpr float kNozzleOut = 0.016f;  // exit beyond the tower's face; the apex 6 mm inside

Eigen::Affine3f translation(const Vec3f& t) {
  return Eigen::Affine3f(Eigen::Translation3f(t));
}

// Ring around z in the plane z = 0: centre-line radius `major`, tube radius `minor`.
Mesh torus(float major, float minor, int segments, const Vec3f& color) {
  Mesh m;
  const int around = std::max(3, segments), tube = std::max(6, segments / 2);
  for (int i = 0; i <= around; ++i) {
    const float u = kTwoPi * static_cast<float>(i) / static_cast<float>(around);
    for (int j = 0; j <= tube; ++j) {
      const float v = kTwoPi * static_cast<float>(j) / static_cast<float>(tube);
      const Vec3f n(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
      const Vec3f p = major * Vec3f(std::cos(u), std::sin(u), 0.0f) + minor * n;
      m.vertices.push_back(
          {{p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()}, {color.x(), color.y(), color.z()}});
    }
  }
  // d p / d u x d p / d v points outward, so (u, v) order is counter-clockwise from outside.
  const auto stride = static_cast<std::uint32_t>(tube + 1);
  for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(around); ++i)
    for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(tube); ++j) {
      const std::uint32_t a = i * stride + j, b = a + stride;
      m.indices.insert(m.indices.end(), {a, b, b + 1, a, b + 1, a + 1});
    }
  return m;
}

// A capped cylinder of `length` centred at `center` along `axis`.
Mesh disc(const Vec3f& center, const Vec3f& axis, float radius, float length, int segments,
          const Vec3f& color) {
  const Vec3f d = 0.5f * length * axis.normalized();
  return transformed(cylinder(radius, length, segments, color), along(center - d, center + d));
}

Mesh limb(const Vec3f& a, const Vec3f& b, float radius, int segments, const Vec3f& color) {
  return transformed(capsule(radius, (b - a).norm(), segments, color), along(a, b));
}

Mesh part_box(const Vec3f& center, const Vec3f& half, float rounding, int segments,
              const Vec3f& color) {
  return transformed(rounded_box(half, rounding, segments, color), translation(center));
}

std::array<Thruster, 24> make_thrusters() {
  std::array<Thruster, 24> t{};
  for (int c = 0; c < 4; ++c) {
    const float side = (c % 2 == 0) ? -1.0f : 1.0f;  // left tower -y, right +y
    const float end = (c < 2) ? -1.0f : 1.0f;        // upper -z, lower +z
    const float y = side * kTowerY, z = end * kClusterZ;
    const float y_out = side * (kTowerY + kTowerHalfY + kNozzleOut);
    const float z_out = end * (kTowerHalfZ + kNozzleOut);
    Thruster* k = &t[static_cast<std::size_t>(6 * c)];
    k[0] = {Vec3f(kSaferBack - kNozzleOut, y, z), -Vec3f::UnitX()};
    k[1] = {Vec3f(kSaferFront + kNozzleOut, y, z), Vec3f::UnitX()};
    k[2] = {Vec3f(kJetRear, y_out, z), side * Vec3f::UnitY()};
    k[3] = {Vec3f(kJetFront, y_out, z), side * Vec3f::UnitY()};
    k[4] = {Vec3f(kJetRear, y, z_out), end * Vec3f::UnitZ()};
    k[5] = {Vec3f(kJetFront, y, z_out), end * Vec3f::UnitZ()};
  }
  return t;
}

// |command| / full, clipped; a zero (or unset) full scale fires fully on any command.
float level(float command, float full) {
  const float a = std::abs(command);
  if (!(a > 0.0f)) return 0.0f;  // zero, or not a number: nothing to draw
  return full > 0.0f ? std::min(1.0f, a / full) : 1.0f;
}

}  // namespace

Mesh rounded_box(const Vec3f& half, float rounding, int segments, const Vec3f& color) {
  const Vec3f inner = half - Vec3f::Constant(rounding);
  // Along each face's edge directions: the rounded band at either end, sampled at equal angles
  // (each face carries half of a quarter turn, 45 degrees), and one flat span between. The
  // bands are narrow, so a third fewer steps than a full round part keeps them as smooth.
  const int band = std::max(1, segments / 12);
  auto samples = [&](float h, float in) {
    std::vector<float> s;
    for (int k = 0; k <= band; ++k)
      s.push_back(-in - rounding * std::tan(0.25f * std::numbers::pi_v<float> *
                                            static_cast<float>(band - k) / band));
    for (int k = band; k >= 0; --k)
      s.push_back(in + rounding * std::tan(0.25f * std::numbers::pi_v<float> *
                                           static_cast<float>(band - k) / band));
    s.front() = -h;
    s.back() = h;
    return s;
  };
  Mesh m;
  for (int axis = 0; axis < 3; ++axis)
    for (float sign : {-1.0f, 1.0f}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const std::vector<float> su = samples(half[u], inner[u]), sv = samples(half[v], inner[v]);
      const auto base = static_cast<std::uint32_t>(m.vertices.size());
      for (float cv : sv)
        for (float cu : su) {
          // The point on the sharp box's face, pulled onto the rounded surface: nearest point
          // of the inner box plus `rounding` along the way out. Shared edges map alike.
          Vec3f p;
          p[axis] = sign * half[axis];
          p[u] = cu;
          p[v] = cv;
          const Vec3f q = p.cwiseMax(-inner).cwiseMin(inner);
          const Vec3f n = (p - q).normalized();
          const Vec3f r = q + rounding * n;
          m.vertices.push_back(
              {{r.x(), r.y(), r.z()}, {n.x(), n.y(), n.z()}, {color.x(), color.y(), color.z()}});
        }
      const auto nu = static_cast<std::uint32_t>(su.size()),
                 nv = static_cast<std::uint32_t>(sv.size());
      for (std::uint32_t j = 0; j + 1 < nv; ++j)
        for (std::uint32_t i = 0; i + 1 < nu; ++i) {
          const std::uint32_t a = base + j * nu + i, b = a + 1, c = b + nu, d = a + nu;
          // (u, v, n) is right-handed: counter-clockwise seen along +n, reversed on -n.
          if (sign > 0)
            m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
          else
            m.indices.insert(m.indices.end(), {a, c, b, a, d, c});
        }
    }
  return m;
}

// Normals by the inverse transpose, 1 / s, renormalised.
Mesh scaled(Mesh mesh, const Vec3f& s) {
  for (Vertex& v : mesh.vertices) {
    const Vec3f n = Vec3f(v.normal[0] / s[0], v.normal[1] / s[1], v.normal[2] / s[2]).normalized();
    for (int i = 0; i < 3; ++i) {
      v.position[i] *= s[i];
      v.normal[i] = n[i];
    }
  }
  return mesh;
}

std::vector<CosmonautPart> suit_and_jetpack_parts(int segments) {
  std::vector<CosmonautPart> parts;
  const int n = std::max(8, segments);

  parts.push_back({"torso", part_box(kTorsoCenter, kTorsoHalf, kTorsoRounding, n, kSuitWhite)});
  parts.push_back({"backpack", part_box(Vec3f(-0.33f, 0.0f, -0.11f), Vec3f(0.10f, 0.21f, 0.16f),
                                        0.04f, n, kSuitWhite)});
  // The helmet's neck ring on the torso's top, below the eyes: seen at the bottom of the view.
  parts.push_back({"neck_ring", transformed(torus(0.11f, 0.018f, n, kJointGrey),
                                            translation(Vec3f(-0.08f, 0.0f, -0.285f)))});
  {
    Mesh m;
    for (float y : {-1.0f, 1.0f})
      m.append(disc(Vec3f(kBearingX, y * kBearingY, kBearingZ), Vec3f::UnitY(), 0.075f, 0.035f, n,
                    kJointGrey));
    parts.push_back({"shoulder_bearings", std::move(m)});
  }
  // An oval bearing: the waist is wider than deep.
  parts.push_back({"waist_bearing", transformed(scaled(cylinder(1.0f, 1.0f, n, kJointGrey),
                                                       Vec3f(0.145f, 0.205f, 0.03f)),
                                                translation(Vec3f(-0.075f, 0.0f, 0.095f)))});
  parts.push_back({"lower_torso", part_box(Vec3f(-0.075f, 0.0f, 0.20f), Vec3f(0.135f, 0.19f, 0.09f),
                                           0.06f, n, kSuitWhite)});

  // Legs in the neutral posture: thighs forward and down, shins back toward the boots.
  Mesh legs, bearings, boots;
  for (float y : {-1.0f, 1.0f}) {
    const Vec3f hip(-0.06f, y * 0.10f, 0.27f), knee(0.16f, y * 0.12f, 0.60f),
        ankle(0.02f, y * 0.13f, 1.04f);
    const Vec3f thigh = (knee - hip).normalized(), shin = (ankle - knee).normalized();
    legs.append(limb(hip, knee, 0.085f, n, kSuitWhite));
    legs.append(limb(knee, ankle, 0.075f, n, kSuitWhite));
    bearings.append(disc(hip + 0.05f * thigh, thigh, 0.09f, 0.03f, n, kJointGrey));
    bearings.append(disc(knee, (thigh + shin).normalized(), 0.088f, 0.04f, n, kJointGrey));
    bearings.append(disc(ankle - 0.03f * shin, shin, 0.08f, 0.025f, n, kJointGrey));
    boots.append(part_box(Vec3f(0.03f, y * 0.13f, 1.115f), Vec3f(0.14f, 0.07f, 0.06f), 0.035f, n,
                          kSuitWhite));
  }
  parts.push_back({"legs", std::move(legs)});
  parts.push_back({"leg_bearings", std::move(bearings)});
  parts.push_back({"boots", std::move(boots)});

  const float mid_x = 0.5f * (kSaferBack + kSaferFront), half_x = 0.5f * (kSaferFront - kSaferBack);
  parts.push_back({"safer_body",
                   part_box(Vec3f(mid_x, 0.0f, 0.15f), Vec3f(half_x, kTowerY - kTowerHalfY, 0.08f),
                            0.02f, n, kJetpackGrey)});
  {
    Mesh m;
    for (float y : {-1.0f, 1.0f})
      m.append(part_box(Vec3f(mid_x, y * kTowerY, 0.0f), Vec3f(half_x, kTowerHalfY, kTowerHalfZ),
                        0.015f, n, kJetpackGrey));
    parts.push_back({"safer_towers", std::move(m)});
  }
  {
    // Cones with the wide end at the exit, narrowing into the tower.
    Mesh m;
    const int around = std::max(6, n / 3);
    for (const Thruster& t : safer_thrusters())
      m.append(transformed(cone(kNozzleRadius, kNozzleLength, around, kNozzleDark),
                           along(t.position, t.position - kNozzleLength * t.direction)));
    parts.push_back({"nozzles", std::move(m)});
  }
  return parts;
}

Mesh build_suit_and_jetpack(int segments) {
  Mesh all;
  for (const CosmonautPart& p : suit_and_jetpack_parts(segments)) all.append(p.mesh);
  return all;
}

ArmPose arm_pose(bool right, const Eigen::Vector3d& wrist) {
  using V = Eigen::Vector3d;
  const double side = right ? 1.0 : -1.0;
  const V shoulder = V(kBearingX, side * kShoulderY, kBearingZ) - kChestOrigin.cast<double>();
  const V pole = V(kElbowPole.x(), side * kElbowPole.y(), kElbowPole.z()).normalized();
  const double l1 = kUpperArmLength, l2 = kForearmLength;
  V to_wrist = wrist - shoulder;
  double d = to_wrist.norm();
  const V u = d > 1e-9 ? V(to_wrist / d) : pole;
  // Within [|l1 - l2|, l1 + l2] a triangle exists; outside it the arm points at the wrist.
  d = std::clamp(d, std::abs(l1 - l2) + 1e-6, l1 + l2 - 1e-6);
  const double along = (l1 * l1 - l2 * l2 + d * d) / (2 * d);
  const double across = std::sqrt(std::max(0.0, l1 * l1 - along * along));
  V v = pole - pole.dot(u) * u;  // the pole's part across the shoulder-wrist line
  if (v.norm() < 1e-9) v = u.unitOrthogonal();
  v.normalize();
  const V elbow = shoulder + along * u + across * v;
  // The cuff: the forearm's rounded end just reaches the wrist, so it does not cover the palm.
  const V forearm = (shoulder + d * u - elbow).normalized();
  const V cuff = elbow + (l2 - kForearmRadius) * forearm;
  return {shoulder, elbow, cuff};
}

Vec3f eye_point() {
  return kEyePoint;
}

Vec3f chest_origin() {
  return kChestOrigin;
}

const std::array<Thruster, 24>& safer_thrusters() {
  static const std::array<Thruster, 24> thrusters = make_thrusters();
  return thrusters;
}

std::array<float, 24> thruster_levels(const Vec3f& force, const Vec3f& torque, float thrust,
                                      float torque_max) {
  std::array<float, 24> out{};
  auto fire = [&](int cluster, int jet, float l) {
    float& o = out[static_cast<std::size_t>(6 * cluster + jet)];
    o = std::min(1.0f, o + l);
  };
  // Translations: 4 jets pointing against the force.
  if (const float l = level(force.x(), thrust); l > 0)
    for (int c = 0; c < 4; ++c) fire(c, force.x() > 0 ? 0 : 1, l);
  if (const float l = level(force.y(), thrust); l > 0)
    for (int c : force.y() > 0 ? std::array{0, 2} : std::array{1, 3})
      for (int k : {2, 3}) fire(c, k, l);
  if (const float l = level(force.z(), thrust); l > 0)
    for (int c : force.z() > 0 ? std::array{0, 1} : std::array{2, 3})
      for (int k : {4, 5}) fire(c, k, l);
  // Rotations: a couple of 2 jets (the table in cosmonaut.h).
  if (const float l = level(torque.x(), torque_max); l > 0) {
    fire(torque.x() > 0 ? 1 : 0, 4, l);
    fire(torque.x() > 0 ? 2 : 3, 4, l);
  }
  if (const float l = level(torque.y(), torque_max); l > 0) {
    if (torque.y() > 0) {
      fire(2, 0, l);
      fire(0, 1, l);
    } else {
      fire(1, 0, l);
      fire(3, 1, l);
    }
  }
  if (const float l = level(torque.z(), torque_max); l > 0) {
    if (torque.z() > 0) {
      fire(0, 0, l);
      fire(1, 1, l);
    } else {
      fire(3, 0, l);
      fire(2, 1, l);
    }
  }
  return out;
}

}  // namespace lifeline::stereo_render
