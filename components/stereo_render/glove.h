// The two gloved hands as skinned meshes that follow the hand's bodies (world/hand.h): the shapes
// come from its parameter table (eva_glove_hand) and the frames from its HandModel, so what is
// drawn is what hand_dynamics collides. The palm is a rounded box (with a short cuff at the wrist),
// each phalanx a capsule of the table's length and radius; vertices within about a radius of a
// joint blend between the two bodies it joins (linear-blend skinning), the rest move rigidly with
// their own.
//
// Bones: 16 per hand. Bone 0 is the palm (body kPalm), bone 1 + 3 f + p is phalanx p of finger f
// (body finger_body(f, p)). The bind pose is q = 0, the mesh in CCS there.
#pragma once

#include <array>
#include <vector>

#include "mesh.h"
#include "world/hand.h"
#include "world/kinematics.h"

namespace lifeline::stereo_render {

inline constexpr int kBones = 1 + world::kFingerDof;

// The hand body that bone b follows.
constexpr int bone_body(int bone) {
  return bone == 0 ? world::kPalm
                   : world::finger_body((bone - 1) / world::kPhalangesPerFinger,
                                        (bone - 1) % world::kPhalangesPerFinger);
}

// The glove at the bind pose (q = 0), in CCS, with its skinning weights (each vertex's weights
// non-negative, summing to 1, at most 4 bones). The palm's rounded edges and the cuff take
// `segments` as rounded_box and cylinder do; the phalanges, a fifth of the palm across, half as
// many around (at least 8).
// Counter-clockwise outward faces on both hands: the left hand's frames are mirrored but
// right-handed (world/hand.h), so no face flips.
SkinnedMesh build_glove(const world::HandModel& model, const world::HandParameters& params,
                        int segments);

struct Glove {
  SkinnedMesh mesh;
  world::HandKinematics bind;  // forward_kinematics at q = 0, for bone_matrices
};

// The project's glove for one hand: build_glove(make_hand(side), eva_glove_hand(), segments).
Glove make_glove(world::Side side, int segments);

// Per bone: the posed body's CCS transform times the inverse of the bound one's, so that a
// bind-pose vertex v is drawn at sum_b w_b M_b v. Both data after forward_kinematics. Allocates
// nothing (every frame).
using BoneMatrices = std::array<Mat4f, kBones>;
void bone_matrices(const world::HandModel& model, const world::HandKinematics& posed,
                   const world::HandKinematics& bind, BoneMatrices& out);

// The CPU reference of the vertex shader's skinning: every vertex's position, posed.
void skin(const SkinnedMesh& mesh, const BoneMatrices& m, std::vector<Vec3f>& positions);

}  // namespace lifeline::stereo_render
