#include "camera_rig.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "parameter_checks.h"
#include "substeps.h"

namespace lifeline::camera_rig {
namespace {

// One axis's (theta, theta') and its derivative.
struct AxisState {
  double theta = 0.0;
  double rate = 0.0;
};

AxisState derivative(const Parameters& p, double desired, const AxisState& x) {
  const double U = voltage(p, desired, x.theta, x.rate);
  return {x.rate, acceleration(p, U, x.rate)};
}

AxisState offset(const AxisState& x, const AxisState& d, double h) {
  return {x.theta + h * d.theta, x.rate + h * d.rate};
}

// Classical RK4 on (theta, theta') of one axis, the PD (C1) evaluated at every stage. The clip
// of (C1) makes the right-hand side only Lipschitz where U meets U_max, which costs the order
// locally in that one sub-step, not the stability.
void rk4_step(const Parameters& p, double desired, AxisState& x, double h) {
  const AxisState k1 = derivative(p, desired, x);
  const AxisState k2 = derivative(p, desired, offset(x, k1, 0.5 * h));
  const AxisState k3 = derivative(p, desired, offset(x, k2, 0.5 * h));
  const AxisState k4 = derivative(p, desired, offset(x, k3, h));
  const double w = h / 6.0;
  x.theta += w * (k1.theta + 2.0 * k2.theta + 2.0 * k3.theta + k4.theta);
  x.rate += w * (k1.rate + 2.0 * k2.rate + 2.0 * k3.rate + k4.rate);
}

// The hard stop: a perfectly inelastic contact, so the ring rests at the limit. Applied once per
// sub-step, so an overshoot past the stop is at most one sub-step's travel before it is undone;
// a ring resting there and driven outward is put back each sub-step, driven inward it leaves.
void apply_stop(double limit, AxisState& x) {
  if (x.theta > limit) {
    x.theta = limit;
    x.rate = 0.0;
  } else if (x.theta < -limit) {
    x.theta = -limit;
    x.rate = 0.0;
  }
}

}  // namespace

void validate(const Parameters& p) {
  using sdk::require_non_negative_finite;
  using sdk::require_positive_finite;
  require_positive_finite("R", p.R);
  require_positive_finite("K_t", p.K_t);
  require_positive_finite("K_e", p.K_e);
  require_positive_finite("J", p.J);
  require_non_negative_finite("b", p.b);
  // K_p > 0 is what makes (CL) a position loop at all; K_d >= 0 keeps zeta at least that of
  // the motor's own damping.
  require_positive_finite("K_p", p.K_p);
  require_non_negative_finite("K_d", p.K_d);
  require_positive_finite("U_max", p.U_max);
  for (int i = 0; i < kAxisCount; ++i) {
    const std::string name = std::string("limit.") + kAxisNames[i];
    require_positive_finite(name, p.limit[i]);
    // Beyond pi a ring could pass its own stop from the other side: no mechanical meaning.
    if (p.limit[i] > std::numbers::pi) sdk::reject_parameter(name, "at most pi", p.limit[i]);
  }
  require_positive_finite("max_step", p.max_step);
}

double natural_frequency(const Parameters& p) {
  return std::sqrt(p.K_t * p.K_p / (p.R * p.J));
}

double damping_ratio(const Parameters& p) {
  return (p.b * p.R + p.K_t * (p.K_e + p.K_d)) / (2.0 * std::sqrt(p.R * p.J * p.K_t * p.K_p));
}

State initial_state(const Parameters& p) {
  validate(p);
  return State{};
}

double voltage(const Parameters& p, double desired, double theta, double rate) {
  const double error = std::isfinite(desired) ? desired - theta : 0.0;
  return std::clamp(p.K_p * error - p.K_d * rate, -p.U_max, p.U_max);  // (C1)
}

PerAxis voltages(const Parameters& p, const State& s, const Inputs& u) {
  PerAxis U{};
  for (int i = 0; i < kAxisCount; ++i) U[i] = voltage(p, u.desired[i], s.theta[i], s.rate[i]);
  return U;
}

double acceleration(const Parameters& p, double U, double rate) {
  const double current = (U - p.K_e * rate) / p.R;  // (M1), L neglected
  return (p.K_t * current - p.b * rate) / p.J;      // (M2)
}

std::int64_t substep_count(const Parameters& p, double h) {
  return sdk::substep_count(h, p.max_step);
}

void step(const Parameters& p, State& s, const Inputs& u, double h) {
  const sdk::Substeps n = sdk::equal_substeps(h, p.max_step);
  // The axes do not couple: each ring's motor acts on its own axis, and (M2) neglects the
  // gyroscopic and centripetal torques of the outer rings' motion on the inner ones (of order
  // J omega_1 omega_2: 0.05 N m at 5 rad/s on both, only in fast turns, against the 0.6 N m the
  // motors have, and rejected by the loop like any disturbance).
  for (int i = 0; i < kAxisCount; ++i) {
    AxisState x{s.theta[i], s.rate[i]};
    sdk::for_each_substep(n, [&](std::int64_t, double dt) {
      rk4_step(p, u.desired[i], x, dt);
      apply_stop(p.limit[i], x);
    });
    s.theta[i] = x.theta;
    s.rate[i] = x.rate;
  }
}

}  // namespace lifeline::camera_rig
