// The joint-space mass matrix M(q) of (1) by the composite-rigid-body algorithm, armature on
// the diagonal. An independent check of forward_dynamics and of the Delassus matrix, and the
// kinetic energy 1/2 qd^T M qd in tests; not on the per-step path (which never forms M).
#pragma once

#include "hand_data.h"

namespace lifeline::hand_dynamics {

JointMatrix mass_matrix(const HandModel& model, const JointVector& q);

}  // namespace lifeline::hand_dynamics
