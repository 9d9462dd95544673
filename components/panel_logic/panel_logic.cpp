// The jetpack's hand controller: Table 1 (manual), the relay with dead zone (13) (attitude
// hold) and the velocity relay (14) (automatic return) of section 5 of the seed paper.
#include "panel_logic.h"

#include <array>
#include <cmath>
#include <string>

#include "parameter_checks.h"

namespace lifeline::panel_logic {

namespace {

// Toggles and buttons are continuous readings in [0, 1] (docs/interfaces.md); one threshold for all
// so a hand model and a script agree on what "on" and "pressed" mean.
constexpr double kOnLevel = 0.5;

bool is_on(double level) {
  return level > kOnLevel;
}

// A joystick axis as the sign Table 1 reads: "+" beyond +threshold, "-" beyond -threshold,
// "o" inside. NaN reads as neutral (no comparison holds), so a broken sensor fires nothing.
int axis_sign(double deflection, double threshold) {
  if (deflection > threshold) return 1;
  if (deflection < -threshold) return -1;
  return 0;
}

// magnitude * sign for sign in {-1, 0, 1}, with a plain +0 for 0 (no -0 in the outputs).
double signed_level(double magnitude, int sign) {
  if (sign > 0) return magnitude;
  if (sign < 0) return -magnitude;
  return 0.0;
}

// Relay with dead zone, (13) and (14): -1 above +band, +1 below -band, 0 inside.
// The sign convention is that of (13): the output opposes the measured quantity.
int relay_opposing(double x, double band) {
  if (x > band) return -1;
  if (x < -band) return 1;
  return 0;
}

// The one latch transition, shared by commands() (which must see a press at the instant it
// happens: direct feedthrough) and commit() (which stores it). Acting on the press edge, not
// the level, makes a button held over many steps toggle once.
State transition(const State& s, const Inputs& u) {
  const bool aah_down = is_on(u.aah_button);
  const bool rtrn_down = is_on(u.rtrn_button);
  State next = s;
  // Button levels are tracked even while unpowered, so a button held down across power-on
  // is not taken for a fresh press.
  next.aah_button_was_down = aah_down;
  next.rtrn_button_was_down = rtrn_down;
  if (!is_on(u.pwr_switch)) {
    // Power off drops both automatic modes; presses while off are ignored.
    next.aah_engaged = false;
    next.rtrn_engaged = false;
    return next;
  }
  const bool aah_pressed = aah_down && !s.aah_button_was_down;
  const bool rtrn_pressed = rtrn_down && !s.rtrn_button_was_down;
  // Each press toggles its own latch, then the coupling is enforced. When both are pressed
  // at the same instant, engaging return wins over dropping attitude hold.
  next.aah_engaged = s.aah_engaged != aah_pressed;
  next.rtrn_engaged = s.rtrn_engaged != rtrn_pressed;
  if (rtrn_pressed && next.rtrn_engaged) {
    next.aah_engaged = true;  // return holds attitude
  } else if (aah_pressed && !next.aah_engaged) {
    next.rtrn_engaged = false;  // return needs attitude hold
  }
  // Disengaging return (RTRN press while returning) leaves attitude hold as it was.
  return next;
}

}  // namespace

void validate(const Parameters& p) {
  // Finite first, then > 0: "thrust must be finite, got inf".
  const auto positive = [](const std::string& name, double x) {
    sdk::require_finite(name, x);
    sdk::require_positive(name, x);
  };
  positive("thrust", p.thrust);
  for (int i = 0; i < 3; ++i) positive(std::string("torque_max.") + sdk::kXyz[i], p.torque_max[i]);
  positive("aah.deadband", p.aah_deadband);
  sdk::require_finite_xyz("rtrn.target", p.rtrn_target);
  positive("rtrn.speed", p.rtrn_speed);
  positive("rtrn.radius", p.rtrn_radius);
  positive("rtrn.tolerance", p.rtrn_tolerance);
  // A threshold of 0 would read sensor noise as a deflection; 1 or more could never be reached.
  sdk::require_in_open_interval("joy.threshold", p.joy_threshold, 0.0, 1.0);
}

Commands commands(const Parameters& p, const State& s, const Inputs& u) {
  Commands c;
  c.powered = is_on(u.pwr_switch);
  // MODE is reported as the switch stands, powered or not: it is a reading, not an action.
  c.mode = is_on(u.mode_switch) ? Mode::tran : Mode::rot;
  if (!c.powered) return c;  // no thrust, nothing active

  const State next = transition(s, u);
  c.rtrn_active = next.rtrn_engaged;
  c.aah_active = next.aah_engaged || next.rtrn_engaged;  // return holds attitude

  // Manual commands, Table 1 as printed. Y and Rot act in both modes: F_Y = F sgn(Y),
  // tau_X = T_X sgn(Rot). A deflected axis claims the output axis it maps to, so an
  // automatic mode still acts on the others.
  const double th = p.joy_threshold;
  const int sx = axis_sign(u.joy_x, th);
  const int sy = axis_sign(u.joy_y, th);
  const int sz = axis_sign(u.joy_z, th);
  const int srot = axis_sign(u.joy_rot, th);
  std::array<bool, 3> force_manual{false, sy != 0, false};
  std::array<bool, 3> torque_manual{srot != 0, false, false};
  c.force.y() = signed_level(p.thrust, sy);
  c.torque.x() = signed_level(p.torque_max.x(), srot);
  if (c.mode == Mode::rot) {
    // ROT: X- -> tau_Z = +T_Z, X+ -> tau_Z = -T_Z; Z- -> tau_Y = +T_Y, Z+ -> tau_Y = -T_Y.
    c.torque.z() = signed_level(p.torque_max.z(), -sx);
    c.torque.y() = signed_level(p.torque_max.y(), -sz);
    torque_manual[2] = sx != 0;
    torque_manual[1] = sz != 0;
  } else {
    // TRAN: X+- -> F_X = +-F, Z+- -> F_Z = +-F.
    c.force.x() = signed_level(p.thrust, sx);
    c.force.z() = signed_level(p.thrust, sz);
    force_manual[0] = sx != 0;
    force_manual[2] = sz != 0;
  }

  if (c.aah_active) {
    // Attitude hold, (13) on each body axis: damp omega with the full torque outside the
    // dead zone, coast inside it (the dead zone bounds the switching).
    for (int i = 0; i < 3; ++i) {
      if (!torque_manual[i]) {
        c.torque[i] = signed_level(p.torque_max[i], relay_opposing(u.omega[i], p.aah_deadband));
      }
    }
  }

  if (c.rtrn_active) {
    // Automatic return. Desired velocity: v_r toward the target outside the radius l, as in
    // the paper; inside l a ramp v_r (r_d - r) / l instead of the paper's 0. The ramp is
    // continuous at l and vanishes at r_d, so the relay keeps pulling the body in and it
    // stays inside l; with v_d = 0 inside l, a residual drift up to chi is left uncorrected
    // and eventually carries the body back out.
    const Vec3 to_target = p.rtrn_target - u.r;
    const double dist = to_target.norm();
    const Vec3 v_d = dist > p.rtrn_radius ? Vec3(p.rtrn_speed / dist * to_target)
                                          : Vec3(p.rtrn_speed / p.rtrn_radius * to_target);
    // e_v = R(q)^-1 (v_d - v): thrusters fire along LCS axes.
    const Vec3 e_v = u.q.normalized().conjugate() * (v_d - u.v);
    for (int i = 0; i < 3; ++i) {
      if (!force_manual[i]) {
        // (14) as printed gives F = -F for e_v > chi, which accelerates the body against the
        // velocity error and makes it grow (m dv/dt = R f). The converging law is the
        // opposite sign: thrust along the error, F = +F for e_v > chi, -F for e_v < -chi.
        c.force[i] = signed_level(p.thrust, -relay_opposing(e_v[i], p.rtrn_tolerance));
      }
    }
  }

  for (int i = 0; i < 3; ++i) {
    if (c.force[i] != 0) c.thrusters_on += 4;
    if (c.torque[i] != 0) c.thrusters_on += 2;
  }
  return c;
}

void commit(const Parameters& /*p*/, State& s, const Inputs& u) {
  s = transition(s, u);
}

}  // namespace lifeline::panel_logic
