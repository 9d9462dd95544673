// The motion algebra of the recursions (ABA, RNEA, CRBA), on world's spatial vectors
// (world/spatial.h): crm(v) and crf(v) = -crm(v)^T, the motion and force cross products, and
// an inertia carried from a child's frame to its parent's. Header-only, inlined into the
// recursions.
#pragma once

#include "world/spatial.h"

namespace lifeline::hand_dynamics {

using world::Mat3;
using world::Mat6;
using world::rigid_body_inertia;
using world::rotation_about;
using world::skew;
using world::spatial;
using world::SpatialTransform;
using world::Vec3;
using world::Vec6;

// crm(v) m: the rate of change of motion vector m in a frame moving with velocity v.
inline Vec6 cross_motion(const Vec6& v, const Vec6& m) {
  const Vec3 w = v.head<3>();
  return spatial(w.cross(m.head<3>()), w.cross(m.tail<3>()) + v.tail<3>().cross(m.head<3>()));
}

// crf(v) f = -crm(v)^T f: the same for a force vector (gives the gyroscopic term v x* I v).
inline Vec6 cross_force(const Vec6& v, const Vec6& f) {
  const Vec3 w = v.head<3>();
  return spatial(w.cross(f.head<3>()) + v.tail<3>().cross(f.tail<3>()), w.cross(f.tail<3>()));
}

// X^T I X: an inertia given in B (a child's articulated inertia), expressed in A.
inline Mat6 transpose_inertia(const SpatialTransform& x, const Mat6& inertia) {
  const Mat6 m = x.matrix();
  return m.transpose() * inertia * m;
}

}  // namespace lifeline::hand_dynamics
