// The virtual camera's gimbal of section 7 of the seed paper: three rings (yaw, pitch, roll),
// each a DC motor (M1), (M2) under an analog PD on its own sensor (C1), giving the closed loop
// (CL) with omega_n = 30 rad/s, zeta = 0.8 by default. The derivation and the choice of
// constants: docs/operator.md, "The camera rig's equations". Plain C++: no FMI here.
#pragma once

#include <array>
#include <cstdint>
#include <numbers>

namespace lifeline::camera_rig {

// Ring order, outermost first: the order of the ICD's rotation product.
enum Axis : int { kYaw = 0, kPitch = 1, kRoll = 2 };
inline constexpr int kAxisCount = 3;
inline constexpr const char* kAxisNames[kAxisCount] = {"yaw", "pitch", "roll"};

using PerAxis = std::array<double, kAxisCount>;  // indexed by Axis

inline constexpr double kDeg = std::numbers::pi / 180.0;

// One set of motor, gear and controller constants shared by the three axes: identical motors
// and gears on every ring, and one J for all (the camera payload's inertia dominates, the
// differences between the rings are neglected), so that one gain pair gives every axis the
// same omega_n and zeta. Only the limits differ per axis.
// Defaults: a 12 V coreless motor (k_t = k_e = 10 mN m/A, R = 4 Ohm, J_m = 1 g cm^2) through a
// 20:1 gear onto a ring carrying a stereo camera of 2e-3 kg m^2 (0.5 kg at 6 cm); stall torque
// at the axis K_t U_max / R = 0.6 N m, no-load speed U_max / K_e = 60 rad/s.
struct Parameters {
  double R = 4.0;       // Ohm, armature resistance
  double K_t = 0.2;     // N m/A, torque constant at the axis (N k_t)
  double K_e = 0.2;     // V s/rad, back-EMF constant at the axis (N k_e; = K_t in SI)
  double J = 2.0e-3;    // kg m^2, ring + payload + reflected rotor inertia about the axis
  double b = 1.0e-3;    // N m s/rad, viscous friction at the axis (bearings, gear)
  double K_p = 36.0;    // V/rad, proportional gain of (C1)
  double K_d = 1.7;     // V s/rad, derivative gain of (C1)
  double U_max = 12.0;  // V, supply: |U| is clipped to this
  PerAxis limit{170.0 * kDeg, 80.0 * kDeg, 60.0 * kDeg};  // rad, stops at +-limit
  double max_step = 1e-3;  // s: a macro-step is cut into equal RK4 sub-steps <= this
};

// Throws std::invalid_argument naming the offending parameter.
void validate(const Parameters& p);

// The closed loop (CL) in closed form, for the unsaturated small-signal regime.
double natural_frequency(const Parameters& p);  // rad/s, omega_n
double damping_ratio(const Parameters& p);      // zeta

// What the rig remembers: each ring's angle and rate, as its sensors read them.
struct State {
  PerAxis theta{};  // rad, relative to the torso (ICD camera.*)
  PerAxis rate{};   // rad/s
};

// The desired angles, held over a step (zero-order hold of the devices' head.*).
struct Inputs {
  PerAxis desired{};  // rad, theta_d (ICD head.*)
};

State initial_state(const Parameters& p);  // validates p; all rings at 0, at rest

// (C1) for one axis. A non-finite desired angle (a tracker that lost the headset) holds the
// ring where it is (error taken as 0, the rate still damped) rather than poisoning the state.
double voltage(const Parameters& p, double desired, double theta, double rate);
// (C1) for the three axes at the state s: the voltages being applied now.
PerAxis voltages(const Parameters& p, const State& s, const Inputs& u);

// theta'' of (M1)-(M2) for the armature voltage U at the rate theta'.
double acceleration(const Parameters& p, double U, double rate);

// Advances s from t to t + h (h > 0) with the inputs held: equal RK4 sub-steps of at most
// p.max_step, the stops applied after each. Allocates nothing.
void step(const Parameters& p, State& s, const Inputs& u, double h);

// Number of equal sub-steps step() cuts h into: ceil(h / p.max_step), a ratio within a
// relative 1e-9 above an integer not adding one; 0 (step does nothing) when h is not positive
// and finite.
std::int64_t substep_count(const Parameters& p, double h);

}  // namespace lifeline::camera_rig
