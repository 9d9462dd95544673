// How the panel's elements resist the fingers (world/panel.h's table): a spring toward rest,
// or toward the nearer end for a toggle's detent, a preload on the buttons, viscous damping.
// The stops are constraint rows of the scene (scene.h), not forces.
#pragma once

#include "world/panel.h"

namespace lifeline::hand_dynamics {

using world::ElementParameters;
using world::PanelParameters;
using world::PanelVector;

// The element's generalized force (spring, detent, preload, damping) at q, qd.
PanelVector panel_forces(const PanelParameters& p, const PanelVector& q, const PanelVector& qd);
// d(force)/dq per coordinate: the stiffness an implicit step uses.
PanelVector panel_stiffness(const PanelParameters& p, const PanelVector& q);

}  // namespace lifeline::hand_dynamics
