// The drill's arrest written out as a plain loop, for the relay-switching test and the
// reference benchmark: a 10 deg/s two-axis tumble, attitude hold (13) engaged by a 0.2 s press
// at t = 0, and the master's loop by hand: at every tick t_k sense the body's state, command,
// commit, and step the body to t_k+1 with the command held (zero-order hold).
#pragma once

#include <cmath>
#include <numbers>

#include "body_dynamics.h"
#include "panel_logic.h"

namespace lifeline::testing {

// m = 270 kg, I = (80, 90, 25) kg m^2, rolling and pitching at 10 deg/s, as the drill.
inline body_dynamics::Parameters tumbling_body() {
  const double deg = std::numbers::pi / 180.0;
  body_dynamics::Parameters body;
  body.omega0 = {10.0 * deg, 10.0 * deg, 0.0};
  body.q0 = body_dynamics::Quat(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, -1, 2).normalized()));
  return body;
}

// `ticks` ticks of `tick` seconds; observe(k, commands, sensed state) before each step,
// step_body(state, inputs, t_k) steps. Returns the state at the end.
template <class StepBody, class Observe>
body_dynamics::State run_attitude_hold(const body_dynamics::Parameters& body, long ticks,
                                       double tick, StepBody&& step_body, Observe&& observe) {
  const panel_logic::Parameters ctrl;  // T = 2 N m per axis, eps = 0.5 deg/s
  const long press_ticks = std::lround(0.2 / tick);
  panel_logic::State cs;
  body_dynamics::State x = body_dynamics::initial_state(body);
  for (long k = 0; k < ticks; ++k) {
    panel_logic::Inputs u;
    u.pwr_switch = 1.0;  // ROT mode, joystick neutral
    u.aah_button = k < press_ticks ? 1.0 : 0.0;
    u.r = x.r;
    u.v = x.v;
    u.q = x.q;
    u.omega = x.omega;
    const panel_logic::Commands c = panel_logic::commands(ctrl, cs, u);
    panel_logic::commit(ctrl, cs, u);
    observe(k, c, x);
    step_body(x, body_dynamics::Inputs{c.force, c.torque}, static_cast<double>(k) * tick);
  }
  return x;
}

}  // namespace lifeline::testing
