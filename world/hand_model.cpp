#include "world/hand_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "number_text.h"

namespace lifeline::world {
namespace {

// Slack for quantities that are exact in the table but pass through a few roundings (a unit
// axis after a mirror, a rotation built from angles).
constexpr double kUnitTolerance = 1e-9;

using common::number_text;

[[noreturn]] void reject(const Body& b, int i, const std::string& what) {
  throw std::invalid_argument("body " + std::to_string(i) + " '" + b.name + "': " + what);
}

void validate(const Body& b, int i) {
  if (b.parent < kTorso || b.parent >= i) {
    reject(b, i,
           "parent must be a body before it (or the torso, -1), got " + std::to_string(b.parent));
  }
  if (!b.axis.allFinite() || std::abs(b.axis.norm() - 1.0) > kUnitTolerance) {
    reject(b, i, "axis must be a finite unit vector, norm is " + number_text(b.axis.norm()));
  }
  const Mat3& e = b.placement.rotation;
  if (!e.allFinite() || !b.placement.origin.allFinite() ||
      (e.transpose() * e - Mat3::Identity()).cwiseAbs().maxCoeff() > kUnitTolerance ||
      e.determinant() < 0.0) {
    reject(b, i, "placement must be a finite proper rotation and a finite origin");
  }
  if (!(std::isfinite(b.mass) && b.mass >= 0.0)) {
    reject(b, i, "mass must be finite and non-negative, got " + number_text(b.mass));
  }
  if (!b.com.allFinite()) reject(b, i, "com must be finite");
  const Mat3& inertia = b.inertia_about_com;
  if (!inertia.allFinite() || (inertia - inertia.transpose()).cwiseAbs().maxCoeff() >
                                  kUnitTolerance * inertia.cwiseAbs().maxCoeff()) {
    reject(b, i, "inertia_about_com must be finite and symmetric");
  }
  // A real mass distribution: principal moments non-negative, each at most the sum of the
  // other two.
  const Vec3 moments = Eigen::SelfAdjointEigenSolver<Mat3>(inertia).eigenvalues();
  const double scale = moments.cwiseAbs().maxCoeff();
  if (moments.minCoeff() < -kUnitTolerance * scale ||
      moments.maxCoeff() - (moments.sum() - moments.maxCoeff()) > kUnitTolerance * scale) {
    reject(b, i,
           "inertia_about_com must have non-negative principal moments obeying the triangle "
           "inequality");
  }
  if (!(std::isfinite(b.armature) && b.armature >= 0.0)) {
    reject(b, i, "armature must be finite and non-negative, got " + number_text(b.armature));
  }
  if (std::isnan(b.lower_limit) || std::isnan(b.upper_limit) || b.lower_limit > b.upper_limit) {
    reject(b, i,
           "lower_limit must not exceed upper_limit, got " + number_text(b.lower_limit) + " > " +
               number_text(b.upper_limit));
  }
}

}  // namespace

HandModel::HandModel(Side side, const std::array<Body, kDof>& bodies)
    : side_(side), bodies_(bodies) {
  for (int i = 0; i < kDof; ++i) {
    const Body& b = bodies_[i];
    validate(b, i);
    motion_subspace_[i] = b.joint == JointType::revolute ? spatial(b.axis, Vec3::Zero())
                                                         : spatial(Vec3::Zero(), b.axis);
    spatial_inertia_[i] = rigid_body_inertia(b.mass, b.com, b.inertia_about_com);
    ancestors_[i] = (b.parent == kTorso ? 0u : ancestors_[b.parent]) | (1u << i);
  }
}

SpatialTransform joint_transform(const Body& body, double q) {
  SpatialTransform x;
  if (body.joint == JointType::revolute) {
    // The body turns by +q about the axis, so coordinates turn by -q: E = R(axis, q)^T.
    x.rotation = rotation_about(body.axis, q).transpose();
  } else {
    x.origin = q * body.axis;
  }
  return x;
}

}  // namespace lifeline::world
