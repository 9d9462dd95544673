// The frames and inertias the world is described in, in Featherstone's spatial conventions
// (Rigid Body Dynamics Algorithms, 2008; spatial_v2): motion vectors are [angular; linear] =
// [w; v], force vectors are [moment; force] = [n; f], both in the coordinates of one frame and
// referred to its origin. A Plucker transform from frame A to frame B is X = [E 0; -E rx E],
// with E the rotation of A coordinates into B coordinates and r the origin of B in A
// coordinates; forces transform by X* = X^-T. Header-only, small and fixed-size.
#pragma once

#include <Eigen/Geometry>

namespace lifeline::world {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// [a]x, so that skew(a) * b = a x b.
inline Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

inline Vec6 spatial(const Vec3& top, const Vec3& bottom) {
  Vec6 s;
  s << top, bottom;
  return s;
}

// Plucker transform from frame A to frame B, stored as (E, r) rather than as a 6x6 matrix.
struct SpatialTransform {
  Mat3 rotation = Mat3::Identity();  // E: A coordinates -> B coordinates
  Vec3 origin = Vec3::Zero();        // r: B's origin in A coordinates

  // X m: a motion vector given in A, expressed in B.
  Vec6 apply_motion(const Vec6& m) const {
    const Vec3 w = m.head<3>();
    return spatial(rotation * w, rotation * (m.tail<3>() - origin.cross(w)));
  }
  // X* f: a force vector given in A, expressed in B.
  Vec6 apply_force(const Vec6& f) const {
    const Vec3 force = f.tail<3>();
    return spatial(rotation * (f.head<3>() - origin.cross(force)), rotation * force);
  }
  // X^-1 m: a motion vector given in B, expressed in A.
  Vec6 inverse_motion(const Vec6& m) const {
    const Vec3 w = rotation.transpose() * m.head<3>();
    return spatial(w, rotation.transpose() * m.tail<3>() + origin.cross(w));
  }
  // X^T f = (X*)^-1 f: a force vector given in B, expressed in A. This is how the recursions
  // pass forces from a body to its parent.
  Vec6 transpose_force(const Vec6& f) const {
    const Vec3 force = rotation.transpose() * f.tail<3>();
    return spatial(rotation.transpose() * f.head<3>() + origin.cross(force), force);
  }
  Mat6 matrix() const {
    Mat6 x;
    x << rotation, Mat3::Zero(), -rotation * skew(origin), rotation;
    return x;
  }
  // (B -> C) * (A -> B) = (A -> C).
  SpatialTransform operator*(const SpatialTransform& a_to_b) const {
    return {rotation * a_to_b.rotation, a_to_b.origin + a_to_b.rotation.transpose() * origin};
  }
};

// The spatial inertia of a rigid body in its own frame: mass m, centre of mass c and rotational
// inertia about the centre of mass Ic, all in that frame: [Ic + m cx cx^T, m cx; m cx^T, m 1].
inline Mat6 rigid_body_inertia(double mass, const Vec3& com, const Mat3& inertia_about_com) {
  const Mat3 c = skew(com);
  Mat6 inertia;
  inertia << inertia_about_com + mass * c * c.transpose(), mass * c, mass * c.transpose(),
      mass * Mat3::Identity();
  return inertia;
}

// Rotation matrix (active) by angle about a unit axis.
inline Mat3 rotation_about(const Vec3& unit_axis, double angle) {
  return Eigen::AngleAxisd(angle, unit_axis).toRotationMatrix();
}

}  // namespace lifeline::world
