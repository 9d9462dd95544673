// Closed-form solutions of (8) and (9) that do not come from the model, shared by the tests of
// the fast integrators (body_dynamics_test.cpp) and of the CVODE reference (reference_test.cpp):
// the axisymmetric torque-free body, the general torque-free body (Jacobi elliptic functions by
// the AGM, written here independently of the standard library's), the Clohessy-Wiltshire
// relative motion with and without constant thrust, and attitude comparison.
#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

namespace lifeline::oracles {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kEps = std::numeric_limits<double>::epsilon();

// Rotation angle between two attitudes, 2 atan2(|vec|, |w|) of qa^-1 (x) qb: insensitive to the
// q = -q ambiguity and well conditioned near zero (unlike 2 acos |w|).
inline double attitude_error(const Quat& a, const Quat& b) {
  const Quat d = a.conjugate() * b.normalized();
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

inline Quat about_axis(double angle, const Vec3& axis) {
  return Quat(Eigen::AngleAxisd(angle, axis.normalized()));
}

// ---- Torque-free axisymmetric body -----------------------------------------------------------
// I1 = I2 = Ip: (9) gives w3' = 0, w1' = -W w2, w2' = W w1 with W = (I3 - Ip) w3 / Ip, so
// w1 + i w2 = w_perp e^{i W t} (negative W for a prolate body). Attitude: the body rate splits
// as omega = (|H| / Ip) h_b - W e3, so R(t) = rot(|H| t / Ip about h_wcs) R0 rot(-W t about e3),
// i.e. q(t) = qA (x) q0 (x) qB.
class Axisymmetric {
 public:
  Axisymmetric(const Vec3& inertia, const Vec3& omega0, const Quat& q0)
      : ip_(inertia.x()),
        w0_(omega0),
        q0_(q0),
        big_w_((inertia.z() - inertia.x()) * omega0.z() / inertia.x()),
        h_wcs_(q0 * inertia.cwiseProduct(omega0)) {}

  Vec3 omega(double t) const {
    const double c = std::cos(big_w_ * t);
    const double s = std::sin(big_w_ * t);
    return {c * w0_.x() - s * w0_.y(), s * w0_.x() + c * w0_.y(), w0_.z()};
  }
  Quat q(double t) const {
    return about_axis(h_wcs_.norm() / ip_ * t, h_wcs_) * q0_ *
           about_axis(-big_w_ * t, Vec3::UnitZ());
  }
  double precession_rate() const { return big_w_; }  // W, rad/s
  const Vec3& h_wcs() const { return h_wcs_; }

 private:
  double ip_;
  Vec3 w0_;
  Quat q0_;
  double big_w_;
  Vec3 h_wcs_;
};

// ---- Jacobi elliptic functions -----------------------------------------------------------------
// Amplitude am(u | m), m = k^2 < 1, by the descending Landen transformation, i.e. the
// arithmetic-geometric mean of Abramowitz & Stegun 16.4.3: a0 = 1, b0 = sqrt(1 - m), c0 = sqrt(m),
// iterate to c_N ~ 0, phi_N = 2^N a_N u, phi_{n-1} = (phi_n + asin(c_n / a_n sin phi_n)) / 2.
struct Agm {
  std::array<double, 32> a{}, c{};
  int n = 0;
};

inline Agm agm(double m) {
  Agm r;
  r.a[0] = 1.0;
  r.c[0] = std::sqrt(m);
  double b = std::sqrt(1.0 - m);
  while (std::abs(r.c[r.n]) > kEps * r.a[r.n] && r.n < 31) {
    const double a = r.a[r.n];
    r.a[r.n + 1] = 0.5 * (a + b);
    r.c[r.n + 1] = 0.5 * (a - b);
    b = std::sqrt(a * b);
    ++r.n;
  }
  return r;
}

inline double jacobi_am(double u, double m) {
  const Agm g = agm(m);
  double phi = std::ldexp(g.a[g.n] * u, g.n);
  for (int i = g.n; i > 0; --i) phi = 0.5 * (phi + std::asin(g.c[i] / g.a[i] * std::sin(phi)));
  return phi;
}

struct SnCnDn {
  double sn, cn, dn;
};

inline SnCnDn jacobi(double u, double k) {
  const double phi = jacobi_am(u, k * k);
  const double sn = std::sin(phi);
  return {sn, std::cos(phi), std::sqrt(1.0 - k * k * sn * sn)};  // dn as REFERENCE 4.3 says
}

// F(phi | k) for phi in (-pi, pi]: std::ellint_1 on [0, pi/2] and F(pi - x) = 2K - F(x).
inline double ellint_f(double phi, double k) {
  const double a = std::abs(phi);
  const double f = a <= 0.5 * kPi ? std::ellint_1(k, a)
                                  : 2.0 * std::comp_ellint_1(k) - std::ellint_1(k, kPi - a);
  return std::copysign(f, phi);
}

// Torque-free motion of a body with I1 < I2 < I3 (Landau & Lifshitz, Mechanics section 37; the
// REFERENCE 4.3 formulas): omega = (A1 cn tau, A2 sn tau, A3 dn tau), tau = lambda t + tau0, for
// H^2 > 2 T I2. For H^2 < 2 T I2 the same formulas hold after relabelling (1, 2, 3) -> (3, 2, 1)
// with omega_2 negated: with (wa, wb, wc) = (w3, -w2, w1), (Ia, Ib, Ic) = (I3, I2, I1), each line
// of (9) keeps its form, e.g. Ia wa' = (I1 - I2) w1 w2 = (Ib - Ic) wb wc. A1, A2 > 0; the sign of
// A3 is that of the (never vanishing) third component; lambda, with its sign, follows from the
// first line of (9): -I1 A1 lambda sn dn = (I2 - I3) A2 A3 sn dn; tau0 puts (cn, sn) at omega0.
class TorqueFree {
 public:
  TorqueFree(const Vec3& inertia, const Vec3& omega0) {
    const double t2 = inertia.cwiseProduct(omega0).dot(omega0);  // 2T
    const double h2 = inertia.cwiseProduct(omega0).squaredNorm();
    swapped_ = h2 < t2 * inertia.y();
    const Vec3 i = swapped_ ? Vec3(inertia.z(), inertia.y(), inertia.x()) : inertia;
    const Vec3 w = relabel(omega0);
    a_.x() = std::sqrt((t2 * i.z() - h2) / (i.x() * (i.z() - i.x())));
    a_.y() = std::sqrt((t2 * i.z() - h2) / (i.y() * (i.z() - i.y())));
    a_.z() = std::copysign(std::sqrt((h2 - t2 * i.x()) / (i.z() * (i.z() - i.x()))), w.z());
    k_ = std::sqrt((i.y() - i.x()) * (t2 * i.z() - h2) / ((i.z() - i.y()) * (h2 - t2 * i.x())));
    lambda_ = (i.z() - i.y()) * a_.y() * a_.z() / (i.x() * a_.x());
    lambda_formula_ = std::sqrt((i.z() - i.y()) * (h2 - t2 * i.x()) / (i.x() * i.y() * i.z()));
    tau0_ = ellint_f(std::atan2(w.y() / a_.y(), w.x() / a_.x()), k_);
  }

  Vec3 omega(double t) const {
    const SnCnDn j = jacobi(lambda_ * t + tau0_, k_);
    return relabel(Vec3(a_.x() * j.cn, a_.y() * j.sn, a_.z() * j.dn));
  }
  double k() const { return k_; }
  double lambda() const { return lambda_; }
  double lambda_formula() const { return lambda_formula_; }
  double tau0() const { return tau0_; }
  const Vec3& amplitudes() const { return a_; }
  double quarter() const { return std::comp_ellint_1(k_); }  // K(k)
  double period() const { return 4.0 * quarter() / std::abs(lambda_); }
  // Where omega_2 = A2 sn(lambda t + tau0) vanishes: the argument is 2 j K (the flips), and
  // where omega_1 = A1 cn vanishes (omega_2 peaks): the argument is (2 j + 1) K.
  double flip_time(int j) const { return (2.0 * j * quarter() - tau0_) / lambda_; }
  double peak_time(int j) const { return ((2.0 * j + 1.0) * quarter() - tau0_) / lambda_; }

 private:
  Vec3 relabel(const Vec3& w) const { return swapped_ ? Vec3(w.z(), -w.y(), w.x()) : w; }
  bool swapped_ = false;
  Vec3 a_;
  double k_ = 0, lambda_ = 0, lambda_formula_ = 0, tau0_ = 0;
};

// ---- Clohessy-Wiltshire ----------------------------------------------------------------------
// Single pushes from the origin (x radial, y along-track, z cross-track).
struct CwCase {
  const char* label;
  Vec3 v0;
  std::function<Vec3(double)> r;  // closed form
  std::function<Vec3(double)> v;
  std::function<Vec3(double)> a;
};

inline std::vector<CwCase> cw_cases(double n, double v0) {
  return {
      {"radial", Vec3(v0, 0, 0),
       [=](double t) {
         return Vec3(v0 / n * std::sin(n * t), 2.0 * v0 / n * (std::cos(n * t) - 1.0), 0.0);
       },
       [=](double t) { return Vec3(v0 * std::cos(n * t), -2.0 * v0 * std::sin(n * t), 0.0); },
       [=](double t) {
         return Vec3(-v0 * n * std::sin(n * t), -2.0 * v0 * n * std::cos(n * t), 0.0);
       }},
      {"along-track", Vec3(0, v0, 0),
       [=](double t) {
         return Vec3(2.0 * v0 / n * (1.0 - std::cos(n * t)),
                     4.0 * v0 / n * std::sin(n * t) - 3.0 * v0 * t, 0.0);
       },
       [=](double t) {
         return Vec3(2.0 * v0 * std::sin(n * t), 4.0 * v0 * std::cos(n * t) - 3.0 * v0, 0.0);
       },
       [=](double t) {
         return Vec3(2.0 * v0 * n * std::cos(n * t), -4.0 * v0 * n * std::sin(n * t), 0.0);
       }},
      // z'' = -n^2 z: a harmonic oscillator.
      {"cross-track", Vec3(0, 0, v0),
       [=](double t) { return Vec3(0.0, 0.0, v0 / n * std::sin(n * t)); },
       [=](double t) { return Vec3(0.0, 0.0, v0 * std::cos(n * t)); },
       [=](double t) { return Vec3(0.0, 0.0, -v0 * n * std::sin(n * t)); }},
  };
}

struct PositionVelocity {
  Vec3 r, v;
};

// The general solution of x'' = 3 n^2 x + 2 n y' + a_x, y'' = -2 n x' + a_y, z'' = -n^2 z + a_z
// for any (r0, v0) and a constant acceleration a in WCS: the CW state-transition matrix plus the
// particular solution from rest, e.g. for a_y: x = 2 a_y / n^2 (n t - sin n t),
// y = a_y (4 / n^2 (1 - cos n t) - 3/2 t^2). n = 0 is free space: r0 + v0 t + a t^2 / 2.
inline PositionVelocity cw_state(double n, const Vec3& r0, const Vec3& v0, const Vec3& a,
                                 double t) {
  if (n == 0.0) return {r0 + v0 * t + 0.5 * a * t * t, v0 + a * t};
  const double s = std::sin(n * t);
  const double c = std::cos(n * t);
  const double nt = n * t;
  const double n2 = n * n;
  PositionVelocity out;
  out.r.x() = (4.0 - 3.0 * c) * r0.x() + s / n * v0.x() + 2.0 / n * (1.0 - c) * v0.y() +
              a.x() / n2 * (1.0 - c) + 2.0 * a.y() / n2 * (nt - s);
  out.r.y() = 6.0 * (s - nt) * r0.x() + r0.y() - 2.0 / n * (1.0 - c) * v0.x() +
              (4.0 * s - 3.0 * nt) / n * v0.y() + 2.0 * a.x() / n2 * (s - nt) +
              a.y() * (4.0 / n2 * (1.0 - c) - 1.5 * t * t);
  out.r.z() = c * r0.z() + s / n * v0.z() + a.z() / n2 * (1.0 - c);
  out.v.x() = 3.0 * n * s * r0.x() + c * v0.x() + 2.0 * s * v0.y() + a.x() / n * s +
              2.0 * a.y() / n * (1.0 - c);
  out.v.y() = -6.0 * n * (1.0 - c) * r0.x() - 2.0 * s * v0.x() + (4.0 * c - 3.0) * v0.y() +
              2.0 * a.x() / n * (c - 1.0) + a.y() * (4.0 / n * s - 3.0 * t);
  out.v.z() = -n * s * r0.z() + c * v0.z() + a.z() / n * s;
  return out;
}

}  // namespace lifeline::oracles
