// Raw device quantities to the paper's coordinates and back (mapping.h): (M1), (M2) and the
// Euler-angle extractions with their gimbal-lock and continuity rules.
#include "mapping.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "world/hand.h"

namespace lifeline::tracker {

namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
// cos of the middle angle below which the outer two are taken as turning about one axis. Above
// it the outer angle comes from entries of size cos, good to eps / cos (1e-4 rad here, the split
// between the two outer angles, which moves no mass); below it assuming cos = 0 misplaces the
// rotation by about cos, under 1e-12.
constexpr double kGimbalLock = 1e-12;

Mat3 rot_x(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix();
}
Mat3 rot_y(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix();
}
Mat3 rot_z(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
}

// R(q) of a quaternion w, x, y, z, normalised here so that a slightly drifted tracker sample
// still gives a rotation; a zero (or non-finite) quaternion counts as the identity.
Mat3 rotation(const std::array<double, 4>& q) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(n > 0.0) || !std::isfinite(n)) return Mat3::Identity();
  return Eigen::Quaterniond(q[0] / n, q[1] / n, q[2] / n, q[3] / n).toRotationMatrix();
}

// The unit quaternion of R, w >= 0 (one of the two signs, so that round trips compare).
std::array<double, 4> quaternion(const Mat3& r) {
  Eigen::Quaterniond q(r);
  q.normalize();
  const double s = q.w() < 0.0 ? -1.0 : 1.0;
  return {s * q.w(), s * q.x(), s * q.y(), s * q.z()};
}

Vec3 vec(const std::array<double, 3>& a) {
  return Vec3(a[0], a[1], a[2]);
}

struct Angles {
  double a, b, c;  // outer, middle, inner: (theta, phi, psi) or (yaw, pitch, roll)
};

// x + 2 pi k nearest to ref.
double unwrap(double x, double ref) {
  return x + kTwoPi * std::round((ref - x) / kTwoPi);
}

// Of the two branches of the same rotation, (a, b, c) and (a + pi, pi - b, c + pi), each
// unwrapped, the one nearest `previous`; the principal branch without one.
Angles nearest(const Angles& principal, const Angles* previous) {
  if (!previous) return principal;
  const Angles p = *previous;
  const Angles first{unwrap(principal.a, p.a), unwrap(principal.b, p.b), unwrap(principal.c, p.c)};
  const Angles second{unwrap(principal.a + kPi, p.a), unwrap(kPi - principal.b, p.b),
                      unwrap(principal.c + kPi, p.c)};
  const auto distance = [&p](const Angles& x) {
    return (x.a - p.a) * (x.a - p.a) + (x.b - p.b) * (x.b - p.b) + (x.c - p.c) * (x.c - p.c);
  };
  return distance(second) < distance(first) ? second : first;
}

// R = Rz(a) Rx(b) Ry(c), the hand's order (docs/interfaces.md q[4..6]). With
//   R = [ca cc - sa sb sc, -sa cb, ca sc + sa sb cc;
//        sa cc + ca sb sc,  ca cb, sa sc - ca sb cc;
//        -cb sc,            sb,    cb cc           ],
// a comes from the middle column; b and c then from Rz(-a) R = Rx(b) Ry(c), whose entries
// give them well conditioned whatever a is, so the result reproduces R even next to the lock.
// At the lock (cb = 0, sb = s = +-1) the first column is (cos(a + s c), sin(a + s c), 0).
Angles zxy_angles(const Mat3& r, const Angles* previous) {
  if (std::hypot(r(0, 1), r(1, 1)) > kGimbalLock) {
    const double a = std::atan2(-r(0, 1), r(1, 1));
    const Mat3 rest = rot_z(-a) * r;  // [cc, 0, sc; sb sc, cb, -sb cc; -cb sc, sb, cb cc]
    return nearest({a, std::atan2(rest(2, 1), rest(1, 1)), std::atan2(rest(0, 2), rest(0, 0))},
                   previous);
  }
  const double s = r(2, 1) >= 0.0 ? 1.0 : -1.0;
  const double c = previous ? previous->c : 0.0;
  const double a = std::atan2(r(1, 0), r(0, 0)) - s * c;
  return nearest({a, s * kPi / 2, c}, previous);
}

// R = Rz(a) Ry(b) Rx(c), the head's order (docs/interfaces.md head.*). The first column is
// (ca cb, sa cb, -sb); Rz(-a) R = Ry(b) Rx(c) = [cb, sb sc, sb cc; 0, cc, -sc; -sb, cb sc,
// cb cc]. At the lock (cb = 0, sb = s) the middle column is (-sin(a - s c), cos(a - s c), 0).
Angles zyx_angles(const Mat3& r, const Angles* previous) {
  if (std::hypot(r(0, 0), r(1, 0)) > kGimbalLock) {
    const double a = std::atan2(r(1, 0), r(0, 0));
    const Mat3 rest = rot_z(-a) * r;
    return nearest({a, std::atan2(-rest(2, 0), rest(0, 0)), std::atan2(-rest(1, 2), rest(1, 1))},
                   previous);
  }
  const double s = r(2, 0) <= 0.0 ? 1.0 : -1.0;
  const double c = previous ? previous->c : 0.0;
  const double a = std::atan2(-r(0, 1), r(1, 1)) + s * c;
  return nearest({a, s * kPi / 2, c}, previous);
}

// A glove reading in the glove's range; a NaN (a dropped sensor) reads as straight.
double clip_flex(double f) {
  if (!(f > 0.0)) return 0.0;
  return f < 1.0 ? f : 1.0;
}

MappingParameters make_figure2_mapping() {
  MappingParameters m;
  // Ry(20 deg): the controller's x turned from the hand's x toward -z, off the back of the hand.
  const double half_tilt = 0.5 * 20.0 * kPi / 180.0;
  const ControllerMount right{{0.04, 0.0, -0.05},
                              {std::cos(half_tilt), 0.0, std::sin(half_tilt), 0.0}};
  m.mount[0] = mirrored(right);
  m.mount[1] = right;
  // The table's limits, read rather than copied, so that a change there carries over (M2).
  const auto& hand = world::eva_glove_hand();
  for (int f = 0; f < world::kFingerCount; ++f) {
    for (int k = 0; k < world::kPhalangesPerFinger; ++k) {
      const auto& phalanx = hand.fingers[f].phalanges[k];
      const int j = f * world::kPhalangesPerFinger + k;
      m.flex_lower[j] = phalanx.lower_limit;
      m.flex_upper[j] = phalanx.upper_limit;
    }
  }
  return m;
}

}  // namespace

ControllerMount mirrored(const ControllerMount& mount) {
  // M R M turns by the same angle about -M axis (an axial vector): (w, x, y, z) -> (w, -x, y, -z).
  const auto& t = mount.translation;
  const auto& q = mount.rotation;
  return {{t[0], -t[1], t[2]}, {q[0], -q[1], q[2], -q[3]}};
}

const MappingParameters& figure2_mapping() {
  static const MappingParameters m = make_figure2_mapping();
  return m;
}

OperatorPose to_operator_pose(const DeviceReadings& d, const MappingParameters& m,
                              const OperatorPose* previous) {
  OperatorPose pose;
  for (int side = 0; side < 2; ++side) {
    const ControllerPose& ctrl = d.controller[side];
    const ControllerMount& mount = m.mount[side];
    // (M1)
    const Mat3 r_hand = rotation(ctrl.orientation) * rotation(mount.rotation).transpose();
    const Vec3 r_h = vec(ctrl.position) - r_hand * vec(mount.translation);
    auto& q = pose.qd[side];
    for (int i = 0; i < 3; ++i) q[i] = r_h[i];
    Angles prev;
    if (previous) prev = {previous->qd[side][3], previous->qd[side][4], previous->qd[side][5]};
    const Angles w = zxy_angles(r_hand, previous ? &prev : nullptr);
    q[3] = w.a;
    q[4] = w.b;
    q[5] = w.c;
    // (M2)
    for (int j = 0; j < kGloveJoints; ++j) {
      const double f = clip_flex(d.flex[side][j]);
      q[6 + j] = m.flex_lower[j] + f * (m.flex_upper[j] - m.flex_lower[j]);
    }
  }
  Angles prev_head;
  if (previous) prev_head = {previous->head[0], previous->head[1], previous->head[2]};
  const Angles h = zyx_angles(rotation(d.headset), previous ? &prev_head : nullptr);
  pose.head = {h.a, h.b, h.c};
  return pose;
}

DeviceReadings to_device_readings(const OperatorPose& p, const MappingParameters& m) {
  DeviceReadings d;
  for (int side = 0; side < 2; ++side) {
    const auto& q = p.qd[side];
    const ControllerMount& mount = m.mount[side];
    // (M1) solved for the controller: R_ctrl = R_hand R_offset, p_ctrl = r_h + R_hand t_offset.
    const Mat3 r_hand = rot_z(q[3]) * rot_x(q[4]) * rot_y(q[5]);
    const Vec3 position = Vec3(q[0], q[1], q[2]) + r_hand * vec(mount.translation);
    ControllerPose& ctrl = d.controller[side];
    for (int i = 0; i < 3; ++i) ctrl.position[i] = position[i];
    ctrl.orientation = quaternion(r_hand * rotation(mount.rotation));
    // (M2) solved for f.
    for (int j = 0; j < kGloveJoints; ++j) {
      const double span = m.flex_upper[j] - m.flex_lower[j];
      d.flex[side][j] =
          span != 0.0 ? std::clamp((q[6 + j] - m.flex_lower[j]) / span, 0.0, 1.0) : 0.0;
    }
  }
  d.headset = quaternion(rot_z(p.head[0]) * rot_y(p.head[1]) * rot_x(p.head[2]));
  return d;
}

}  // namespace lifeline::tracker
