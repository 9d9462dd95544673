// The variables several components share, declared once: the panel's readings (world/panel.h)
// and a hand's blocks of coordinates q[1..21] (world/hand.h). Every component that has them
// declares them here, so that their names, units and descriptions are the same wherever they
// appear (docs/interfaces.md), as body_interface.h does for the two bodies.
#pragma once

#include <string>

#include "component.h"
#include "world/hand_model.h"
#include "world/panel.h"

namespace lifeline::world_interface {

// The eight readings in world::Reading's order, bound to `at` (world::reading_refs): inputs
// starting at 0, or outputs without feedthrough.
void declare_panel_readings(sdk::Ports& p, sdk::Causality causality, const world::ReadingRefs& at);

// A hand's blocks of coordinates: its coordinates q and rates, and the desired ones of (7).
enum class HandBlock { q, q_dot, qd, qd_dot };

// The name of coordinate k (0-based) of a hand's block: "left.qd[7]" for k = 6.
std::string hand_variable(world::Side side, HandBlock block, int k);

// Coordinate k of a hand's block as an input starting at `start`, or as an output without
// feedthrough.
void declare_hand_input(sdk::Ports& p, world::Side side, HandBlock block, int k, double& v,
                        double start);
void declare_hand_output(sdk::Ports& p, world::Side side, HandBlock block, int k, double& v);

}  // namespace lifeline::world_interface
