// The kinematic tree of one hand (MuJoCo's mjModel: immutable during a run). One body per
// joint, so body i moves with joint coordinate q[i]; bodies are in topological order (a parent
// before its children), the order of the hand coordinates q[1..21] (docs/interfaces.md): the
// base chain x, y, z (prismatic, r_h in CCS), theta about z, phi about x, psi about y
// (revolute, the paper's order, section 3), then thumb, index, middle, ring and little finger,
// three hinged phalanges each from proximal to distal. Bodies 0 to 4 are the massless links of
// the base chain; body 5 is the palm.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include "world/spatial.h"

namespace lifeline::world {

inline constexpr int kBaseDof = 6;  // r_h and (theta, phi, psi)
inline constexpr int kFingerCount = 5;
inline constexpr int kPhalangesPerFinger = 3;
inline constexpr int kFingerDof = kFingerCount * kPhalangesPerFinger;  // K of the paper
inline constexpr int kDof = kBaseDof + kFingerDof;                     // N = K + 6
inline constexpr int kPalm = kBaseDof - 1;                             // the psi body
inline constexpr int kTorso = -1;  // parent of body 0: the chest frame CCS, fixed

// Body index of phalanx `phalanx` (0 = proximal) of finger `finger` (0 = thumb ... 4 = little).
constexpr int finger_body(int finger, int phalanx) {
  return kBaseDof + kPhalangesPerFinger * finger + phalanx;
}

using JointVector = Eigen::Matrix<double, kDof, 1>;
using JointMatrix = Eigen::Matrix<double, kDof, kDof>;

enum class JointType { prismatic, revolute };
enum class Side { left, right };

inline constexpr double kNoLimit = std::numeric_limits<double>::infinity();

struct Body {
  const char* name = "";  // static storage: the parameter table's literals
  int parent = kTorso;
  JointType joint = JointType::revolute;
  Vec3 axis = Vec3::UnitZ();  // unit, in this body's frame (the joint frame)
  // Xtree: from the parent's frame to this joint's frame at q = 0.
  SpatialTransform placement;
  double mass = 0.0;                      // kg
  Vec3 com = Vec3::Zero();                // m, in this body's frame
  Mat3 inertia_about_com = Mat3::Zero();  // kg m^2, about com, in this body's frame
  // Rotor-like inertia on the joint coordinate itself (MuJoCo's armature): kg m^2 for a
  // revolute joint, kg for a prismatic one. Adds to M's diagonal and to ABA's d_i.
  double armature = 0.0;
  double lower_limit = -kNoLimit;  // m or rad; +-infinity: no limit on that side
  double upper_limit = kNoLimit;
};

// Validated and with the derived quantities precomputed; throws std::invalid_argument naming
// the body and the field that is wrong.
class HandModel {
 public:
  HandModel(Side side, const std::array<Body, kDof>& bodies);

  Side side() const { return side_; }
  const Body& body(int i) const { return bodies_[i]; }
  int parent(int i) const { return bodies_[i].parent; }
  // S_i, the joint's motion subspace in the body's frame: [axis; 0] or [0; axis].
  const Vec6& motion_subspace(int i) const { return motion_subspace_[i]; }
  const Mat6& spatial_inertia(int i) const { return spatial_inertia_[i]; }
  // True when body a is body b or one of its ancestors, i.e. joint a moves body b.
  bool supports(int a, int b) const { return (ancestors_[b] >> a) & 1u; }
  bool has_lower_limit(int i) const { return bodies_[i].lower_limit > -kNoLimit; }
  bool has_upper_limit(int i) const { return bodies_[i].upper_limit < kNoLimit; }

 private:
  Side side_;
  std::array<Body, kDof> bodies_;
  std::array<Vec6, kDof> motion_subspace_;
  std::array<Mat6, kDof> spatial_inertia_;
  std::array<std::uint32_t, kDof> ancestors_;  // bit a set: body a supports this body
};

// XJ(q): the joint's own motion, from the joint frame to the body frame.
SpatialTransform joint_transform(const Body& body, double q);

}  // namespace lifeline::world
