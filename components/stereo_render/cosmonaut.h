// What belongs to the cosmonaut, apart from the gloves (glove.h): the suit and the SAFER
// jetpack as one static mesh in LCS (docs/interfaces.md: origin at the centre of mass, x forward
// out of the chest, y right, z toward the feet), the eye point and the chest frame's origin, and
// the 24 thrusters with the jets a force and torque command fires.
//
// Sizes (docs/sources.md §6 where known, estimates otherwise): a suited cosmonaut about 1.8 m from
// the boot soles to the helmet's top, legs in the neutral posture of weightlessness (hips bent
// about 35 degrees, knees about 50), so that the eye point sees the chest and the knees; SAFER's
// envelope 25 cm deep and 66 cm wide, its two side towers 53 cm tall on either side of the
// backpack.
#pragma once

#include <array>
#include <vector>

#include "mesh.h"

namespace lifeline::stereo_render {

// One closed piece of the suit or jetpack (some are unions of disjoint closed pieces, e.g.
// both legs' boots), named for tests and tools.
struct CosmonautPart {
  const char* name;
  Mesh mesh;
};

// The pieces of build_suit_and_jetpack, in LCS. Names: "torso", "backpack", "neck_ring",
// "shoulder_bearings", "waist_bearing", "lower_torso", "legs", "leg_bearings", "boots",
// "safer_body", "safer_towers", "nozzles". The helmet is left out: the eye point is inside it.
std::vector<CosmonautPart> suit_and_jetpack_parts(int segments);
// All of suit_and_jetpack_parts in one mesh (one draw call).
Mesh build_suit_and_jetpack(int segments);

// The midpoint between the eyes, LCS (the head looking straight ahead): 18 cm above the
// shoulders' top, 3 cm in front of the chest's face.
Vec3f eye_point();
// The origin of CCS (the chest frame the hands and the panel are given in), LCS: on the chest's
// front face, 12 cm below the shoulders' top. CCS's axes are LCS's.
Vec3f chest_origin();

// The suit's arms, posed to reach the gloves: the upper arm from the shoulder joint (just
// outside the shoulder bearing) to the elbow, the forearm from the elbow toward the wrist,
// ending at its cuff. The elbow comes from two-bone inverse kinematics: of the circle of
// elbows that join the two lengths, the one nearest the pole (down, outward and back, as a
// relaxed arm hangs); a wrist out of reach straightens the arm toward it. CCS, m.
inline const Vec3f kSuitColor(0.9f, 0.9f, 0.88f);  // the suit's white
inline constexpr double kUpperArmLength = 0.30, kForearmLength = 0.28;
inline constexpr double kUpperArmRadius = 0.065, kForearmRadius = 0.055;
struct ArmPose {
  Eigen::Vector3d shoulder, elbow, cuff;  // cuff: the forearm's end, short of the wrist
};
// `right`: the right arm (+y); `wrist`: the hand's wrist centre r_h (docs/interfaces.md, CCS).
ArmPose arm_pose(bool right, const Eigen::Vector3d& wrist);

// A SAFER thruster in LCS: the centre of its nozzle's exit and the unit direction its jet goes;
// the force on the body is -direction.
struct Thruster {
  Vec3f position;
  Vec3f direction;
};

// The 24 thrusters: 4 clusters of 6, at the upper (-z, toward the head) and lower (+z) ends of
// the left (-y) and right (+y) towers. Index 6 c + k; clusters c = 0 upper left, 1 upper right,
// 2 lower left, 3 lower right; in each cluster the jets k =
//   0: aft (-x), on the tower's back face                              (pushes +x)
//   1: forward (+x), on its front face                                 (pushes -x)
//   2: outboard (-y on the left tower, +y on the right), rear          (pushes inboard)
//   3: outboard, front
//   4: out of the tower's end (up, -z, at the upper end; down, +z, at the lower end), rear
//   5: out of the end, front
// The layout is symmetric in y and the towers are centred on the centre of mass in z (the
// clusters' aft and forward jets at z = -+z_c), so each couple below has no net force and no
// torque about the other two axes, and the x translations no torque at all.
const std::array<Thruster, 24>& safer_thrusters();

// How strongly each jet fires (0..1) for a total force (N, LCS) and torque (N m, LCS), the way
// SAFER mixes them, for drawing plumes. Per axis and sign (jet indices):
//   force +x:   the 4 aft jets                                0, 6, 12, 18
//   force -x:   the 4 forward jets                            1, 7, 13, 19
//   force +y:   the left tower's 4 outboard jets              2, 3, 14, 15
//   force -y:   the right tower's 4 outboard jets             8, 9, 20, 21
//   force +z:   the upper clusters' 4 up jets                 4, 5, 10, 11
//   force -z:   the lower clusters' 4 down jets               16, 17, 22, 23
//   torque +x:  upper right up, lower left down (rear)        10, 16
//   torque -x:  upper left up, lower right down (rear)        4, 22
//   torque +y:  lower left aft, upper left forward            12, 1
//   torque -y:  upper right aft, lower right forward          6, 19
//   torque +z:  upper left aft, upper right forward           0, 7
//   torque -z:  lower right aft, lower left forward           18, 13
// The couples' arms: the towers' spacing in y (0.59 m) for roll and yaw, the clusters' in z
// (0.47 m) for pitch. A translation fires its 4 jets at |force| / thrust (thrust: the axis
// total of 4 jets), a rotation its couple at |torque| / torque_max; a jet asked by several axes
// adds them; every level is clipped to 1. SAFER's priorities (rotation before translation, one
// translation axis at a time) belong to the control logic, which has shaped the command.
std::array<float, 24> thruster_levels(const Vec3f& force, const Vec3f& torque, float thrust,
                                      float torque_max);

// A box centred at the origin with the given half sizes whose edges and corners are rounded
// with `rounding` (< every half size), in segments / 6 steps per quarter turn (at least 2).
// Closed, outward normals. Also the palm of the gloves.
Mesh rounded_box(const Vec3f& half, float rounding, int segments, const Vec3f& color);
// The mesh stretched by s along each axis (s > 0), normals kept normal to the surface: ovals
// from the round primitives.
Mesh scaled(Mesh mesh, const Vec3f& s);

}  // namespace lifeline::stereo_render
