// The virtual camera's gimbal of section 7 of the seed paper: "head rotation angles ... are
// used to compute voltages U, which are transmitted to virtual camera's electric motors.
// Computation of U is performed by means of PD controllers, taking into account virtual
// camera's orientation sensor readings". Plain C++: no FMI here.
//
// Three gimbal rings, yaw outermost, then pitch, then roll (ICD.md's R_head = Rz(yaw) Ry(pitch)
// Rx(roll)), each turned by its own DC motor through a gear. All quantities are reflected to
// the ring's axis: with gear ratio N and motor constants k_t, k_e, J_m, b_m,
//   K_t = N k_t,  K_e = N k_e,  J = J_ring + N^2 J_m,  b = b_ring + N^2 b_m.
//
// Motor (armature voltage balance with the inductance dropped, torque balance on the axis):
//   U = R i + K_e theta'                      (M1)
//   J theta'' = K_t i - b theta'              (M2)
//   => J theta'' = K_t (U - K_e theta') / R - b theta'.
// The inductance is dropped because the electrical time constant L/R (about 0.2 mH / 4 Ohm =
// 50 us for a motor of this size) is some 4000 times shorter than the mechanical one
// J R / (K_t K_e) = 0.2 s and 600 times shorter than the closed loop's 1/omega_n = 33 ms: the
// current follows the voltage instantly on every time scale the loop has.
//
// Controller, fed by the ring's own orientation sensor (theta_s, theta'_s = theta, theta'):
//   U = clip(K_p (theta_d - theta_s) - K_d theta'_s, -U_max, U_max)   (C1)
// Derivative on the measurement, not on the error: a step of the head angle does not kick
// the voltage with an impulse. The PD is analog (continuous in time): it is evaluated at every
// integrator stage, so the closed loop is an ODE, not a sampled system.
//
// Unsaturated, (M1), (M2) and (C1) give the second-order closed loop
//   J theta'' + (b + K_t K_e / R + K_t K_d / R) theta' + (K_t K_p / R) theta
//       = (K_t K_p / R) theta_d                                          (CL)
// with
//   omega_n = sqrt(K_t K_p / (R J))
//   zeta    = (b + K_t (K_e + K_d) / R) / (2 sqrt(J K_t K_p / R))
//           = (b R + K_t (K_e + K_d)) / (2 sqrt(R J K_t K_p)).
// The defaults below give omega_n = sqrt(0.2 * 36 / (4 * 2e-3)) = 30 rad/s and
// zeta = (1e-3 * 4 + 0.2 * (0.2 + 1.7)) / (2 sqrt(4 * 2e-3 * 0.2 * 36)) = 0.384 / 0.48 = 0.8:
// 1.5 % overshoot, 10-90 % rise in 82 ms, 2 % settling in 0.125 s; a steady head turn is
// followed 2 zeta / omega_n = 53 ms behind (the velocity error of (CL)), short enough not to
// make the view swim. Back-EMF alone already damps (K_t K_e / R = 0.01 N m s of the 0.096
// needed); K_d supplies the rest.
//
// Joint limits are hard stops: when an angle passes +-limit it is clamped there and its rate
// set to zero (a perfectly inelastic stop); the motor may then push against it (stall current
// U_max / R) or drive it away.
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
