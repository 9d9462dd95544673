#include "stereo_camera.h"

namespace lifeline::stereo_render {

Frustum eye_frustum(const FieldOfView& fov, Eye eye) {
  if (eye == Eye::left) return {fov.outward, fov.inward, fov.down, fov.up};
  return {fov.inward, fov.outward, fov.down, fov.up};
}

Mat4d projection(const Frustum& f, double near) {
  // x_ndc = (2 x / d - (R - L)) / (L + R) at depth d = -z, so x = R d maps to 1 and x = -L d
  // to -1; the same for y.
  const double w = f.left + f.right, h = f.down + f.up;
  Mat4d p = Mat4d::Zero();
  p(0, 0) = 2.0 / w;
  p(0, 2) = (f.right - f.left) / w;
  p(1, 1) = 2.0 / h;
  p(1, 2) = (f.up - f.down) / h;
  p(2, 3) = near;
  p(3, 2) = -1.0;
  return p;
}

Mat3d head_rotation(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Vec3d::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3d::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3d::UnitX()))
      .toRotationMatrix();
}

Mat3d gl_from_head() {
  Mat3d m;
  m << 0, 1, 0,  // x_gl = y_head (right)
      0, 0, -1,  // y_gl = -z_head (up)
      -1, 0, 0;  // z_gl = -x_head (back)
  return m;
}

EyePose eye_pose(const Vec3d& r, const Mat3d& R, const Vec3d& eye_point, const Mat3d& head,
                 double ipd, Eye eye) {
  const double side = eye == Eye::left ? -0.5 : 0.5;
  const Vec3d in_lcs = eye_point + head * Vec3d(0.0, side * ipd, 0.0);
  return {r + R * in_lcs, R * head * gl_from_head().transpose()};
}

Mat4d view_matrix(const EyePose& eye, const Vec3d& origin) {
  Mat4d v = Mat4d::Identity();
  v.topLeftCorner<3, 3>() = eye.rotation.transpose();
  v.topRightCorner<3, 1>() = -eye.rotation.transpose() * (eye.position - origin);
  return v;
}

}  // namespace lifeline::stereo_render
