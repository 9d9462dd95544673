// Narrow-phase collision for the only primitives the hands need: capsules (phalanges, palm,
// joystick shaft) against capsules and boxes (switches, buttons, housing). A few dozen pairs a
// step, so closed-form code of our own instead of FCL/libccd: it allocates nothing, has no
// iteration counts or tolerances that change the answer from one call to the next, and is
// deterministic (the same inputs give the same bits).
//
// Distances are those of the segments (capsule axes) less the radii: the signed distance of a
// capsule pair is |closest points of the axes| - r1 - r2, and of a capsule and a box the signed
// distance of the axis to the box (negative inside: minus the distance to the nearest face)
// less the radius.
#pragma once

#include "spatial.h"
#include "world/shapes.h"

namespace lifeline::hand_dynamics {

using world::Box;
using world::Capsule;

struct ContactPoint {
  Vec3 point;    // on the surface of the second shape (the obstacle)
  Vec3 normal;   // unit, from the second shape toward the first (pushes the first out)
  double depth;  // penetration (> 0) or minus the gap (< 0)
};

inline constexpr int kMaxPairContacts = 2;

// Contacts where the shapes' separation (-depth) is below `margin` (>= 0: speculative contacts
// for a gap that may close within a step); returns how many were written to out (0..2). A
// capsule lying flat on a box face or along another capsule (within about 1 degree) gives two
// points, the ends of the overlap, that share one normal and so let it rest without rocking;
// otherwise one, the closest points, with depth = -distance.
int collide(const Capsule& first, const Capsule& second, double margin,
            ContactPoint out[kMaxPairContacts]);
int collide(const Capsule& first, const Box& second, double margin,
            ContactPoint out[kMaxPairContacts]);

// Closest distance (negative when penetrating): the reference for tests and for reading.
double distance(const Capsule& first, const Capsule& second);
double distance(const Capsule& first, const Box& second);

}  // namespace lifeline::hand_dynamics
