#include "body_dynamics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "number_text.h"
#include "parameter_checks.h"
#include "substeps.h"

namespace lifeline::body_dynamics {
namespace {

// Slack on the triangle inequality so that a flat body computed as I_z = I_x + I_y in another
// order of operations is not rejected for a rounding error.
constexpr double kTriangleSlack = 1e-12;

using common::number_text;

// The principal moments of a real mass distribution: each is at most the sum of the other two.
void require_triangle(const Vec3& inertia, int i, const char* name, const char* others) {
  const double a = inertia[i];
  const double b = inertia[(i + 1) % 3];
  const double c = inertia[(i + 2) % 3];
  if (a - (b + c) > kTriangleSlack * (a + b + c)) {
    throw std::invalid_argument(std::string(name) + " must be at most " + others +
                                " (triangle inequality of principal moments), got " +
                                number_text(a) + " > " + number_text(b) + " + " + number_text(c));
  }
}

// Euler's equations (9) in LCS, solved for omega_dot. Written as in the paper, with the
// differences of the moments, so that an axisymmetric body (I_x = I_y) keeps omega_z exactly.
Vec3 angular_acceleration(const Vec3& I, const Vec3& w, const Vec3& tau) {
  return {((I.y() - I.z()) * w.y() * w.z() + tau.x()) / I.x(),
          ((I.z() - I.x()) * w.x() * w.z() + tau.y()) / I.y(),
          ((I.x() - I.y()) * w.x() * w.y() + tau.z()) / I.z()};
}

// Clohessy-Wiltshire terms of the station's orbital frame (x radial, y along-track, z
// cross-track): tidal 3 n^2 x and -n^2 z, Coriolis +-2 n v. Zero in free space (n = 0).
Vec3 cw_acceleration(double n, const Vec3& r, const Vec3& v) {
  return {3.0 * n * n * r.x() + 2.0 * n * v.y(), -2.0 * n * v.x(), -n * n * r.z()};
}

// exp(h omega / 2) as a unit quaternion: rotation by |omega| h about omega. sin(half) / rate has
// no cancellation however small the rate, so only rate = 0 needs the limit h / 2.
Quat rotation_increment(const Vec3& omega, double h) {
  const double rate = omega.norm();
  const double half = 0.5 * h * rate;
  const double k = rate > 0.0 ? std::sin(half) / rate : 0.5 * h;
  return Quat(std::cos(half), k * omega.x(), k * omega.y(), k * omega.z());
}

// The paper's semi-implicit Euler: the rates v and omega first, from the current state; then r
// from the new v and q by the exponential map of the new omega, which keeps |q| = 1 up to rounding
// without an extra normalisation. Symplectic for (r, v); for the rotation the rate update is
// explicit Euler on (9), which is not: torque-free, T grows by exactly h^2/2 w'.I w' per step
// (first order, measured in the tests; RK4 is the accurate choice). With CW the Coriolis terms are
// taken explicitly from the current v like the rest of the acceleration: this keeps the scheme
// first order and costs a spurious growth of the Coriolis rotation of (1 + 4 n^2 h^2)^(1/2) per
// step, i.e. a relative 2 n^2 h per second (2.6e-9 /s for the ISS at h = 1 ms): negligible next
// to the O(h) error of the scheme itself.
void semi_implicit_euler_step(const Parameters& p, State& s, const Inputs& u, double h) {
  const Derivative d = derivative(p, s, u);
  s.v += h * d.v_dot;          // (8)
  s.omega += h * d.omega_dot;  // (9)
  s.r += h * s.v;
  s.q = s.q * rotation_increment(s.omega, h);
}

State offset(const State& s, const Derivative& d, double h) {
  State out;
  out.r = s.r + h * d.r_dot;
  out.v = s.v + h * d.v_dot;
  out.q.coeffs() = s.q.coeffs() + h * d.q_dot.coeffs();
  out.omega = s.omega + h * d.omega_dot;
  return out;
}

// Classical RK4 on (r, v, q, omega) with the quaternion as four plain coefficients; the stages
// leave |q| = 1 by O(h^2), harmless since derivative() rotates with the normalised q, and q is
// renormalised once at the end of the step so the drift cannot accumulate.
void rk4_step(const Parameters& p, State& s, const Inputs& u, double h) {
  const Derivative k1 = derivative(p, s, u);
  const Derivative k2 = derivative(p, offset(s, k1, 0.5 * h), u);
  const Derivative k3 = derivative(p, offset(s, k2, 0.5 * h), u);
  const Derivative k4 = derivative(p, offset(s, k3, h), u);
  const double w = h / 6.0;
  s.r += w * (k1.r_dot + 2.0 * k2.r_dot + 2.0 * k3.r_dot + k4.r_dot);
  s.v += w * (k1.v_dot + 2.0 * k2.v_dot + 2.0 * k3.v_dot + k4.v_dot);
  s.q.coeffs() += w * (k1.q_dot.coeffs() + 2.0 * k2.q_dot.coeffs() + 2.0 * k3.q_dot.coeffs() +
                       k4.q_dot.coeffs());
  s.q.normalize();
  s.omega += w * (k1.omega_dot + 2.0 * k2.omega_dot + 2.0 * k3.omega_dot + k4.omega_dot);
}

}  // namespace

Integrator parse_integrator(const std::string& name) {
  if (name == "semi_implicit_euler") return Integrator::semi_implicit_euler;
  if (name == "rk4") return Integrator::rk4;
  throw std::invalid_argument("integrator must be 'semi_implicit_euler' or 'rk4', got '" + name +
                              "'");
}

void validate(const Parameters& p) {
  sdk::require_positive_finite("mass", p.mass);
  for (int i = 0; i < 3; ++i)
    sdk::require_positive_finite(std::string("inertia.") + sdk::kXyz[i], p.inertia[i]);
  require_triangle(p.inertia, 0, "inertia.x", "inertia.y + inertia.z");
  require_triangle(p.inertia, 1, "inertia.y", "inertia.z + inertia.x");
  require_triangle(p.inertia, 2, "inertia.z", "inertia.x + inertia.y");
  sdk::require_finite_xyz("r0", p.r0);
  sdk::require_finite_xyz("v0", p.v0);
  static constexpr const char* kQuatNames[] = {"q0.x", "q0.y", "q0.z", "q0.w"};  // coeffs order
  for (int i = 0; i < 4; ++i) sdk::require_finite(kQuatNames[i], p.q0.coeffs()[i]);
  // stableNorm: a tiny but non-zero q0 (1e-200) must not underflow to "zero".
  if (!(p.q0.coeffs().stableNorm() > 0.0)) {
    throw std::invalid_argument("q0 must be non-zero (it is normalised), got (0, 0, 0, 0)");
  }
  sdk::require_finite_xyz("omega0", p.omega0);
  sdk::require_non_negative_finite("orbit.n", p.orbit_n);
  if (p.integrator != Integrator::semi_implicit_euler && p.integrator != Integrator::rk4) {
    throw std::invalid_argument("integrator must be 'semi_implicit_euler' or 'rk4'");
  }
  sdk::require_positive_finite("max_step", p.max_step);
}

State initial_state(const Parameters& p) {
  validate(p);
  State s;
  s.r = p.r0;
  s.v = p.v0;
  // Unit length, sign as given (q and -q are the same attitude; the caller's choice is kept).
  s.q.coeffs() = p.q0.coeffs() / p.q0.coeffs().stableNorm();
  s.omega = p.omega0;
  return s;
}

std::int64_t substep_count(const Parameters& p, double h) {
  return sdk::substep_count(h, p.max_step);
}

void step(const Parameters& p, State& s, const Inputs& u, double h) {
  const sdk::Substeps n = sdk::equal_substeps(h, p.max_step);
  if (p.integrator == Integrator::rk4)
    sdk::for_each_substep(n, [&](std::int64_t, double dt) { rk4_step(p, s, u, dt); });
  else
    sdk::for_each_substep(n,
                          [&](std::int64_t, double dt) { semi_implicit_euler_step(p, s, u, dt); });
}

Derivative derivative(const Parameters& p, const State& s, const Inputs& u) {
  Derivative d;
  d.r_dot = s.v;
  d.v_dot = s.q.normalized() * u.force / p.mass;  // (8): m dv/dt = R(q) f, f in LCS
  if (p.orbit_n > 0.0) d.v_dot += cw_acceleration(p.orbit_n, s.r, s.v);
  // q' = 1/2 q (x) (0, omega): omega is in LCS, so it multiplies on the right (Hamilton, LCS->WCS).
  const Quat w(0.0, s.omega.x(), s.omega.y(), s.omega.z());
  d.q_dot.coeffs() = 0.5 * (s.q * w).coeffs();
  d.omega_dot = angular_acceleration(p.inertia, s.omega, u.torque);  // (9)
  return d;
}

double kinetic_energy(const Parameters& p, const State& s) {
  return 0.5 * p.mass * s.v.squaredNorm() + 0.5 * p.inertia.cwiseProduct(s.omega).dot(s.omega);
}

Vec3 angular_momentum_wcs(const Parameters& p, const State& s) {
  return s.q.normalized() * p.inertia.cwiseProduct(s.omega);
}

}  // namespace lifeline::body_dynamics
