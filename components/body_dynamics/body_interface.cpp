#include "body_interface.h"

#include <string>

#include "vector_names.h"

namespace lifeline::body_dynamics {

using sdk::kWxyz;
using sdk::kXyz;
using sdk::wxyz_part;

void declare_body_interface(sdk::Ports& p, BodyData& b,
                            const std::function<void(sdk::Ports&)>& extra_parameters) {
  using sdk::Feedthrough;
  const Parameters d;
  for (int i = 0; i < 3; ++i)
    p.input(std::string("force.") + kXyz[i], b.inputs.force[i], 0.0, "N", "total thrust in LCS");
  for (int i = 0; i < 3; ++i)
    p.input(std::string("torque.") + kXyz[i], b.inputs.torque[i], 0.0, "N.m",
            "total thruster torque in LCS");
  p.parameter("mass", b.params.mass, d.mass, "kg", "total mass m of (8)");
  for (int i = 0; i < 3; ++i)
    p.parameter(std::string("inertia.") + kXyz[i], b.params.inertia[i], d.inertia[i], "kg.m2",
                "principal moment of inertia of (9)");
  for (int i = 0; i < 3; ++i)
    p.parameter(std::string("r0.") + kXyz[i], b.params.r0[i], 0.0, "m", "initial position in WCS");
  for (int i = 0; i < 3; ++i)
    p.parameter(std::string("v0.") + kXyz[i], b.params.v0[i], 0.0, "m/s",
                "initial velocity in WCS");
  for (int i = 0; i < 4; ++i)
    p.parameter(std::string("q0.") + kWxyz[i], wxyz_part(b.params.q0, i), i == 0 ? 1.0 : 0.0, "",
                "initial attitude LCS -> WCS (normalised)");
  for (int i = 0; i < 3; ++i)
    p.parameter(std::string("omega0.") + kXyz[i], b.params.omega0[i], 0.0, "rad/s",
                "initial body rates in LCS");
  p.parameter("orbit.n", b.params.orbit_n, 0.0, "rad/s",
              "mean motion: 0 = free space (the paper), 0.00113 = ISS (Clohessy-Wiltshire)");
  if (extra_parameters) extra_parameters(p);

  for (int i = 0; i < 3; ++i)
    p.output(std::string("r.") + kXyz[i], b.state.r[i], "m", "position in WCS", Feedthrough::none);
  for (int i = 0; i < 3; ++i)
    p.output(std::string("v.") + kXyz[i], b.state.v[i], "m/s", "velocity in WCS",
             Feedthrough::none);
  for (int i = 0; i < 4; ++i)
    p.output(std::string("q.") + kWxyz[i], wxyz_part(b.state.q, i), "",
             "attitude, unit quaternion LCS -> WCS", Feedthrough::none);
  for (int i = 0; i < 3; ++i)
    p.output(std::string("omega.") + kXyz[i], b.state.omega[i], "rad/s", "angular velocity in LCS",
             Feedthrough::none);
  p.output("energy", b.energy, "J", "kinetic energy, translational + rotational",
           Feedthrough::none);
  for (int i = 0; i < 3; ++i)
    p.output(std::string("h.") + kXyz[i], b.momentum[i], "N.m.s", "angular momentum in WCS",
             Feedthrough::none);
}

void update_body_outputs(BodyData& b) {
  b.energy = kinetic_energy(b.params, b.state);
  b.momentum = angular_momentum_wcs(b.params, b.state);
}

}  // namespace lifeline::body_dynamics
