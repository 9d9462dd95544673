// One description of a hand in a pressurised EVA glove: link lengths, capsule radii, masses and
// joint limits, in one table (eva_glove_hand), the tree built from it (build_hand) and the
// capsules it collides with. hand_dynamics simulates it, the devices aim it (inverse
// kinematics), the renderer draws it; never copy its numbers.
//
// Frames. The hand frame HCS has its origin O_h at the wrist centre; at theta = phi = psi = 0
// its axes are those of CCS (x forward out of the chest, y right, z toward the feet). The
// right hand then points its fingers along +x with the palm facing +z and the thumb on the -y
// side. Each phalanx's frame sits at its proximal joint, x along the phalanx; a positive bend
// angle alpha curls the phalanx toward the palm (axis -y). The left hand is the mirror image
// in the x-z plane, with the same meaning of every coordinate (docs/interfaces.md: r_h in CCS,
// the same theta, phi, psi; a positive alpha still flexes).
#pragma once

#include <array>
#include <string>

#include "world/hand_model.h"

namespace lifeline::world {

struct PhalanxParameters {
  const char* name;
  double length;       // m, joint to next joint (to the fingertip for a distal phalanx)
  double radius;       // m, of the gloved capsule
  double mass;         // kg, finger tissue and bone plus the glove around it
  double lower_limit;  // rad
  double upper_limit;  // rad
};

struct FingerParameters {
  const char* name;
  Vec3 base;     // m, proximal joint centre in the palm frame (right hand)
  double splay;  // rad, about the palm's z: + turns the finger toward +y (right hand)
  double roll;   // rad, about the finger's own x after splay (turns the thumb into opposition)
  std::array<PhalanxParameters, kPhalangesPerFinger> phalanges;
};

struct HandParameters {
  // The palm as a box from the wrist centre to the knuckles, gloved.
  double palm_length;     // m, along x
  double palm_width;      // m, along y
  double palm_thickness;  // m, along z
  double palm_mass;       // kg
  Vec3 palm_com;          // m, palm frame (right hand); also the box's centre
  // kg m^2 on each of theta, phi, psi. The z-x-y chain loses a degree of freedom at
  // phi = +-90 deg (the theta and psi axes align and M(q) becomes singular, d_theta -> 0 in
  // ABA); this inertia keeps M positive definite there.
  double wrist_armature;
  std::array<FingerParameters, kFingerCount> fingers;  // thumb, index, middle, ring, little
};

// The project's hand (right-handed numbers; build_hand mirrors them for the left hand).
const HandParameters& eva_glove_hand();

// The tree of one hand. Phalanges are solid cylinders of the table's radius, length and mass
// (centre of mass at mid-length); the palm a solid box. Throws std::invalid_argument for a
// table that does not make a valid tree.
HandModel build_hand(const HandParameters& p, Side side);

// build_hand(eva_glove_hand(), side).
HandModel make_hand(Side side);

// Where a hand waits before the trainee's glove takes over: 15 cm forward, 20 cm to its side,
// 5 cm below the chest origin, the hand level, every finger joint bent 0.1 rad. Clear of the
// panel; the hand_dynamics inputs and the devices' targets start here.
JointVector neutral_pose(Side side);

// The collision shapes of a hand: capsules fixed in bodies (two across the palm, one per
// phalanx), from the parameter table. What is drawn is what collides.
struct HandCapsule {
  int body;
  Vec3 a, b;  // in the body's frame
  double radius;
};
inline constexpr int kHandCapsules = 2 + kFingerDof;
std::array<HandCapsule, kHandCapsules> hand_capsules(const HandParameters& p);

// How stiffly a simulated hand follows its targets q_d: k_p of (7) per coordinate (N/m on r_h,
// N m/rad on the angles). Strong enough to press the panel: 5 N of press for a target 1.7 mm
// inside a surface. hand_dynamics drives the hands with it (damped critically for each joint's
// inertia); the devices plan a grasp's squeeze through it as a force, K^-1 J^T F.
JointVector tracking_stiffness();

// Hand coordinate i (0-based) in words, for the interface: "r_h.x in CCS", "theta about z",
// "index_middle bend".
std::string coordinate_meaning(int i);
// Its unit, m or rad; and its rate's, m/s or rad/s.
inline const char* coordinate_unit(int i) {
  return i < 3 ? "m" : "rad";
}
inline const char* rate_unit(int i) {
  return i < 3 ? "m/s" : "rad/s";
}

}  // namespace lifeline::world
