// The body_dynamics interface of docs/interfaces.md, declared once for every body component: the
// fast body (fmu.cpp: RK4 or semi-implicit Euler) and the CVODE reference (reference_fmu.cpp) bind
// the same inputs, parameters and outputs with the same names, units and descriptions, so a
// scenario swaps one for the other without touching a connection.
#pragma once

#include <functional>

#include "body_dynamics.h"
#include "component.h"

namespace lifeline::body_dynamics {

// What the ICD variables are bound to: the model's data as plain members.
struct BodyData {
  Parameters params;
  State state;
  Inputs inputs;
  double energy = 0;             // output "energy"
  Vec3 momentum = Vec3::Zero();  // outputs "h.*"
};

// Declares, in this order: the inputs force.*, torque.*; the parameters mass, inertia.*, r0.*,
// v0.*, q0.*, omega0.*, orbit.n; then whatever extra_parameters declares (a component's own
// parameters, e.g. the integrator choice, so that they sit with the others); then the outputs
// r.*, v.*, q.*, omega.*, energy, h.*. A component appends its own outputs after this.
void declare_body_interface(sdk::Ports& p, BodyData& d,
                            const std::function<void(sdk::Ports&)>& extra_parameters = {});

// The derived outputs energy and h.* from the state (update_outputs of both components).
void update_body_outputs(BodyData& d);

}  // namespace lifeline::body_dynamics
