// The trainee's eyes: where they are and what each one sees. Plain geometry, no OpenGL.
//
// Stereo as a head-mounted display does it: two parallel view axes (no toe-in, which would
// give vertical parallax), the eyes ipd apart along the head's y axis, and an asymmetric
// off-axis frustum per eye given by the tangents of its half-angles (OpenXR's XrFovf); the
// right eye's frustum is the left one's mirror image.
//
// Head angles (docs/interfaces.md camera.yaw/pitch/roll) turn the head relative to the torso (LCS
// axes): R_head = Rz(yaw) Ry(pitch) Rx(roll). With LCS z toward the feet, + yaw looks right,
// + pitch looks up, + roll tips the right ear down.
//
// Eye coordinates are OpenGL's: x right, y up, looking along -z.
#pragma once

#include <Eigen/Geometry>

namespace lifeline::stereo_render {

using Vec3d = Eigen::Vector3d;
using Mat3d = Eigen::Matrix3d;
using Mat4d = Eigen::Matrix4d;

enum class Eye { left = 0, right = 1 };

// Tangents of the half-angles of the left eye's field of view.
struct FieldOfView {
  double outward = 0.964926;  // to the left (Rift CV1, docs/sources.md §5)
  double inward = 0.715264;   // to the right, toward the nose
  double down = 1.110925;
  double up = 0.889498;
};

// One eye's frustum as tangents (all positive): x/depth runs from -left to +right, y/depth
// from -down to +up.
struct Frustum {
  double left, right, down, up;
};

Frustum eye_frustum(const FieldOfView& fov, Eye eye);

// Reverse-Z perspective with the far plane at infinity, for glClipControl(GL_LOWER_LEFT,
// GL_ZERO_TO_ONE) and a floating-point depth buffer: depth = near / distance, 1 at the near
// plane and 0 at infinity, so one buffer resolves both a glove 5 cm away and the Earth's limb
// 2300 km away.
Mat4d projection(const Frustum& f, double near);

// The head's rotation relative to the torso (see above).
Mat3d head_rotation(double yaw, double pitch, double roll);

// From head axes (x forward, y right, z down) to OpenGL eye axes (x right, y up, z back).
Mat3d gl_from_head();

struct EyePose {
  Vec3d position;  // WCS, m
  Mat3d rotation;  // OpenGL eye axes -> WCS
};

// Where each eye is: the body at (r, R) in WCS, the midpoint between the eyes at `eye_point`
// in LCS, the head turned by `head` (head_rotation), the eyes +-ipd/2 along the head's y.
EyePose eye_pose(const Vec3d& r, const Mat3d& R, const Vec3d& eye_point, const Mat3d& head,
                 double ipd, Eye eye);

// The view matrix of an eye whose origin is moved to `origin` (WCS): rendering relative to a
// nearby origin keeps float coordinates small.
Mat4d view_matrix(const EyePose& eye, const Vec3d& origin);

}  // namespace lifeline::stereo_render
