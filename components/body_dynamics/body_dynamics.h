// The cosmonaut, suit and jetpack as one rigid body: Newton's law (8) in the station frame
// WCS and Euler's equations (9) in the body frame LCS, attitude as a unit quaternion
// (Hamilton, scalar first, LCS -> WCS). With orbit_n > 0 the Clohessy-Wiltshire terms of the
// station's local orbital frame are added to (8). Plain C++: no FMI here.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Geometry>

namespace lifeline::body_dynamics {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

enum class Integrator {
  semi_implicit_euler,  // the paper's scheme: v, omega first, then r and q from the new rates
  rk4,                  // classical Runge-Kutta on (r, v, q, omega), q renormalised after each step
};

// Parses "semi_implicit_euler" or "rk4"; throws std::invalid_argument naming the value.
Integrator parse_integrator(const std::string& name);

// Immutable during a run (MuJoCo's mjModel).
struct Parameters {
  double mass = 270.0;             // kg, m of (8)
  Vec3 inertia{80.0, 90.0, 25.0};  // kg m^2, principal moments I_x, I_y, I_z of (9)
  Vec3 r0 = Vec3::Zero();          // m, WCS
  Vec3 v0 = Vec3::Zero();          // m/s, WCS
  Quat q0 = Quat::Identity();      // LCS -> WCS; normalised by initial_state
  Vec3 omega0 = Vec3::Zero();      // rad/s, LCS
  double orbit_n = 0.0;            // rad/s, mean motion; 0 = free space as in the paper
  Integrator integrator = Integrator::rk4;
  double max_step = 1e-3;  // s: a macro-step is cut into equal sub-steps <= this
};

// Throws std::invalid_argument with the name of the offending parameter (for example
// "mass must be positive and finite, got -1").
void validate(const Parameters& p);

// Mutable (MuJoCo's mjData).
struct State {
  Vec3 r = Vec3::Zero();      // m, WCS
  Vec3 v = Vec3::Zero();      // m/s, WCS
  Quat q = Quat::Identity();  // LCS -> WCS
  Vec3 omega = Vec3::Zero();  // rad/s, LCS
};

// Thrust held constant over a step (zero-order hold of the controller's commands).
struct Inputs {
  Vec3 force = Vec3::Zero();   // N, LCS
  Vec3 torque = Vec3::Zero();  // N m, LCS
};

State initial_state(const Parameters& p);  // validates p

// Advances s from t to t + h (h > 0) with the inputs held; sub-steps of at most p.max_step.
// Allocates nothing.
void step(const Parameters& p, State& s, const Inputs& u, double h);

// Number of equal sub-steps step() cuts h into: ceil(h / p.max_step), where a ratio within a
// relative 1e-9 above an integer (rounding, as in 0.3 / 0.1) does not add a step. 0 (step does
// nothing) when h is not positive and finite.
std::int64_t substep_count(const Parameters& p, double h);

// The right-hand side of (8), (9) and the attitude kinematics q' = 1/2 q (x) (0, omega), plus
// the Clohessy-Wiltshire terms when p.orbit_n > 0. q_dot holds the four coefficients of dq/dt
// (not a rotation). Both integrators evaluate exactly this; exposed for tests and for reference
// integrators (CVODE).
struct Derivative {
  Vec3 r_dot = Vec3::Zero();       // m/s, WCS
  Vec3 v_dot = Vec3::Zero();       // m/s^2, WCS
  Quat q_dot{0.0, 0.0, 0.0, 0.0};  // 1/s
  Vec3 omega_dot = Vec3::Zero();   // rad/s^2, LCS
};
Derivative derivative(const Parameters& p, const State& s, const Inputs& u);

double kinetic_energy(const Parameters& p, const State& s);      // J
Vec3 angular_momentum_wcs(const Parameters& p, const State& s);  // N m s, R (I omega)

}  // namespace lifeline::body_dynamics
