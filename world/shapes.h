// The shapes the hands and the panel are made of, for colliding (hand_dynamics) and drawing
// (stereo_render) alike: capsules (phalanges, palm, levers, the joystick's grip) and boxes
// (the housing, the buttons' caps).
#pragma once

#include "world/spatial.h"

namespace lifeline::world {

struct Capsule {
  Vec3 a, b;  // the segment a-b, all in one frame
  double radius;
};

struct Box {
  Vec3 center;
  Mat3 rotation;  // columns: the box axes (orthonormal)
  Vec3 half;      // half extents along those axes
};

}  // namespace lifeline::world
