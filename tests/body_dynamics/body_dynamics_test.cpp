// body_dynamics: (8) and (9) with both integrators against answers that do not come from the
// model: closed forms of constant thrust, spin, constant torque, Clohessy-Wiltshire, the
// axisymmetric and the general (Jacobi elliptic) torque-free body; invariants over an hour and
// the observed orders of convergence; sub-stepping; validation; no allocation in step().
// The closed forms themselves are in oracles.h (shared with the CVODE reference's tests).
#include "body_dynamics.h"
#include "allocation_counter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <new>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "oracles.h"
#include "thrown.h"

namespace bd = lifeline::body_dynamics;
using bd::Integrator;
using bd::Quat;
using bd::Vec3;

using lifeline::testing::allocation_count;

namespace {

using namespace lifeline::oracles;

constexpr double kIssN = 0.00113;  // rad/s, the ISS mean motion (REFERENCE section 7)
constexpr std::array<Integrator, 2> kIntegrators = {Integrator::semi_implicit_euler,
                                                    Integrator::rk4};

const char* name(Integrator i) {
  return i == Integrator::rk4 ? "rk4" : "semi_implicit_euler";
}

// n macro-steps of h from the initial state.
bd::State run(const bd::Parameters& p, const bd::Inputs& u, double h, long n) {
  bd::State s = bd::initial_state(p);
  for (long i = 0; i < n; ++i) bd::step(p, s, u, h);
  return s;
}

long steps(double t, double h) {
  return std::lround(t / h);
}

// Least-squares slope of log e against log h: the observed order of convergence.
double loglog_slope(const std::vector<double>& h, const std::vector<double>& e) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(h.size());
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double x = std::log(h[i]);
    const double y = std::log(e[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

bd::Parameters free_body(const Vec3& inertia, const Vec3& omega0, Integrator integrator,
                         double max_step) {
  bd::Parameters p;
  p.inertia = inertia;
  p.omega0 = omega0;
  p.integrator = integrator;
  p.max_step = max_step;
  return p;
}

// ---- 1. Constant thrust in free space, no rotation ----------------------------------------

TEST(ConstantThrust, MatchesTheParabolaWithTheFirstOrderTermOfSemiImplicitEulerExact) {
  for (Integrator integrator : kIntegrators) {
    SCOPED_TRACE(name(integrator));
    bd::Parameters p;
    p.integrator = integrator;
    p.r0 = Vec3(1.0, -2.0, 3.0);
    p.v0 = Vec3(0.1, 0.05, -0.2);
    const bd::Inputs u{Vec3(14.24, -7.12, 3.56), Vec3::Zero()};
    const Vec3 a = u.force / p.mass;  // q0 = identity: LCS = WCS
    const double h = 1e-3;
    const double t = 60.0;
    const bd::State s = run(p, u, h, steps(t, h));
    const Vec3 r_exact = p.r0 + p.v0 * t + 0.5 * a * t * t;
    const Vec3 v_exact = p.v0 + a * t;
    // Rounding: about one ulp of |r| per step, summed over the steps.
    const double n = t / h;
    const double round_r = 4.0 * n * kEps * r_exact.norm();
    EXPECT_LT((s.v - v_exact).norm(), 4.0 * n * kEps * v_exact.norm());
    if (integrator == Integrator::rk4) {
      EXPECT_LT((s.r - r_exact).norm(), round_r);  // a quadratic is integrated exactly
    } else {
      // r_N = r0 + h sum_{k=1..N} v_k = r0 + v0 t + a h^2 N (N + 1) / 2: the O(h) term 1/2 a h t.
      const Vec3 first_order = 0.5 * a * h * t;
      EXPECT_LT((s.r - r_exact - first_order).norm(), round_r);
      EXPECT_GT((s.r - r_exact).norm(), 0.5 * first_order.norm());  // and it is really there
    }
    EXPECT_EQ(s.q.coeffs(), Quat::Identity().coeffs());  // no torque, no rate: no turn at all
    EXPECT_EQ(s.omega, Vec3::Zero());
  }
}

// ---- 2. R(q): thrust along body axes with the attitude turned, spinning, torque -----------

TEST(ThrustDirection, FollowsTheAttitudeLcsToWcs) {
  // 90 deg about z, written out by hand: body x -> WCS +y, body y -> WCS -x, body z -> WCS z.
  const double c = std::sqrt(0.5);
  const std::array<std::pair<Vec3, Vec3>, 3> cases = {{{Vec3::UnitX(), Vec3::UnitY()},
                                                       {Vec3::UnitY(), -Vec3::UnitX()},
                                                       {Vec3::UnitZ(), Vec3::UnitZ()}}};
  for (Integrator integrator : kIntegrators) {
    for (const auto& [body, wcs] : cases) {
      SCOPED_TRACE(name(integrator));
      bd::Parameters p;
      p.integrator = integrator;
      p.q0 = Quat(c, 0.0, 0.0, c);
      const double f = 14.24;
      const double t = 1.0;
      const bd::State s = run(p, bd::Inputs{f * body, Vec3::Zero()}, 0.01, steps(t, 0.01));
      const Vec3 v_expected = (f / p.mass) * t * wcs;
      EXPECT_LT((s.v - v_expected).norm(), 1e-14) << s.v.transpose();
      EXPECT_GT(s.r.dot(wcs), 0.0);
    }
  }
}

TEST(ThrustDirection, SpinningBodyThrustingAlongItsXAxisTracesTheClosedForm) {
  // omega = w e_z constant, no torque: q(t) = rotation w t about z, a = (F/m)(cos wt, sin wt, 0),
  // v = (F/(m w))(sin wt, 1 - cos wt, 0), r = (F/(m w^2))(1 - cos wt, wt - sin wt, 0).
  const double w = 0.4;
  const double F = 14.24;
  const double h = 1e-3;
  const double t = 20.0;
  for (Integrator integrator : kIntegrators) {
    SCOPED_TRACE(name(integrator));
    bd::Parameters p;
    p.integrator = integrator;
    p.omega0 = Vec3(0.0, 0.0, w);
    const bd::State s = run(p, bd::Inputs{Vec3(F, 0.0, 0.0), Vec3::Zero()}, h, steps(t, h));
    const double a = F / p.mass;
    const double wt = w * t;
    const Vec3 v_exact = a / w * Vec3(std::sin(wt), 1.0 - std::cos(wt), 0.0);
    const Vec3 r_exact = a / (w * w) * Vec3(1.0 - std::cos(wt), wt - std::sin(wt), 0.0);
    EXPECT_LT(attitude_error(s.q, about_axis(wt, Vec3::UnitZ())), 1e-12);
    if (integrator == Integrator::rk4) {
      // Local error of RK4 ~ h^5 |a| w^4 / 120 per step, so t h^4 |a| w^4 bounds it in v
      // (with room to spare), and t times that in r; plus rounding.
      const double trunc = t * std::pow(h, 4) * a * std::pow(w, 4);
      EXPECT_LT((s.v - v_exact).norm(), trunc + 1e-13);
      EXPECT_LT((s.r - r_exact).norm(), t * trunc + 1e-12);
    } else {
      // The left Riemann sum for v and the right one for r leave, to first order,
      // dv = -(h/2)(a(t) - a(0)) and dr = (h/2) a(0) t, exactly as for constant thrust.
      const Vec3 a0(a, 0.0, 0.0);
      const Vec3 at = a * Vec3(std::cos(wt), std::sin(wt), 0.0);
      const Vec3 dv = s.v - v_exact;
      const Vec3 dr = s.r - r_exact;
      const Vec3 dv1 = -0.5 * h * (at - a0);
      const Vec3 dr1 = 0.5 * h * t * a0;
      // The remainders are O(h^2): |a'| = a w, integrated over t.
      EXPECT_LT((dv - dv1).norm(), h * h * a * w * (1.0 + w * t)) << dv.transpose();
      EXPECT_LT((dr - dr1).norm(), h * h * a * (1.0 + w * t) * t) << dr.transpose();
      EXPECT_GT(dr.norm(), 0.5 * dr1.norm());
    }
  }
}

TEST(ConstantTorque, TurnsAboutTheBodyAxisByHalfAlphaTSquared) {
  // From rest, torque about body z: omega_z = alpha t, angle 1/2 alpha t^2 about the *body* z,
  // i.e. q(t) = q0 (x) rot_z(angle). q0 turns body z away from WCS z, so a left multiplication
  // (rotation about the WCS z axis) would fail.
  const double h = 1e-3;
  const double t = 10.0;
  const long n = steps(t, h);
  for (Integrator integrator : kIntegrators) {
    SCOPED_TRACE(name(integrator));
    bd::Parameters p;
    p.integrator = integrator;
    p.q0 = about_axis(kPi / 2.0, Vec3::UnitX());
    const bd::Inputs u{Vec3::Zero(), Vec3(0.0, 0.0, 2.0)};
    const double alpha = 2.0 / p.inertia.z();
    const bd::State s = run(p, u, h, n);
    EXPECT_NEAR(s.omega.z(), alpha * t, 4.0 * n * kEps * alpha * t);  // linear: exact
    EXPECT_EQ(s.omega.x(), 0.0);
    EXPECT_EQ(s.omega.y(), 0.0);
    // SIE: the exponential map with omega_k = alpha h k turns by h sum_{k=1..N} omega_k
    // = 1/2 alpha t^2 + 1/2 alpha h t exactly. RK4's truncation, ~ t h^4 omega^5 / 120 ~ 3e-14
    // here, is below the rounding allowance.
    const double angle =
        0.5 * alpha * t * t + (integrator == Integrator::rk4 ? 0.0 : 0.5 * alpha * h * t);
    const Quat expected = p.q0 * about_axis(angle, Vec3::UnitZ());
    const double tol = 10.0 * n * kEps * (1.0 + angle);
    EXPECT_LT(attitude_error(s.q, expected), tol);
    EXPECT_GT(attitude_error(s.q, about_axis(angle, Vec3::UnitZ()) * p.q0), 0.1);
  }
}

// ---- 3. Clohessy-Wiltshire -------------------------------------------------------------------

TEST(ClohessyWiltshire, PushesFollowTheClosedForms) {
  const double n = kIssN;
  const double v0 = 0.3;
  const double h = 1e-3;
  for (const CwCase& c : cw_cases(n, v0)) {
    for (Integrator integrator : kIntegrators) {
      SCOPED_TRACE(std::string(c.label) + " " + name(integrator));
      bd::Parameters p;
      p.orbit_n = n;
      p.integrator = integrator;
      p.v0 = c.v0;
      bd::State s = bd::initial_state(p);
      long i = 0;
      double max_dr = 0.0, max_dv = 0.0;
      for (double t : {60.0, 300.0}) {
        for (; i < steps(t, h); ++i) {
          bd::step(p, s, bd::Inputs{}, h);
          max_dr = std::max(max_dr, (s.r - c.r((i + 1) * h)).norm());
          max_dv = std::max(max_dv, (s.v - c.v((i + 1) * h)).norm());
        }
        const Vec3 dr = s.r - c.r(t);
        const Vec3 dv = s.v - c.v(t);
        std::printf("[ measured ] CW %-11s %-19s %3.0f s: |dr| = %.2e m, |dv| = %.2e m/s\n",
                    c.label, name(integrator), t, dr.norm(), dv.norm());
        // Rounding: an ulp per step, summed.
        const double round_r = i * kEps * c.r(t).norm();
        const double round_v = i * kEps * v0 * 4.0;
        if (integrator == Integrator::rk4) {
          // Truncation ~ n t (n h)^4 / 120 relative, ~1e-25 at n h ~ 1e-6: only rounding is left.
          EXPECT_LT(dr.norm(), std::max(1e-9, round_r));
          EXPECT_LT(dv.norm(), round_v);
        } else {
          // First order. For an acceleration a(t) given in time the left Riemann sum for v and
          // the right one for r leave dv1 = -(h/2)(a(t) - a(0)) and dr1 = (h/2) t a(0) (see the
          // spinning-thrust test). Here a also depends on the state: the errors feed back
          // through the CW terms, |da| <= 3 n^2 |dr| + 2 n |dv| =: C, adding at most C t to dv
          // and C t^2 / 2 to dr.
          const Vec3 dr1 = 0.5 * h * t * c.a(0.0);
          const Vec3 dv1 = -0.5 * h * (c.a(t) - c.a(0.0));
          const double feedback = 3.0 * n * n * max_dr + 2.0 * n * max_dv;
          EXPECT_LT((dr - dr1).norm(), 0.5 * feedback * t * t + round_r);
          EXPECT_LT((dv - dv1).norm(), feedback * t + round_v);
        }
      }
    }
  }
}

TEST(ClohessyWiltshire, ReferenceTableFollowsFromTheClosedForm) {
  // REFERENCE section 7: 0.3 m/s radial -> y = -1.2 m at 60 s; along-track -> x = 1.2 m at 60 s.
  // The numbers are computed; the literals are only a coarse sanity check of the table.
  const auto cases = cw_cases(kIssN, 0.3);
  EXPECT_NEAR(cases[0].r(60.0).x(), 18.0, 0.05);
  EXPECT_NEAR(cases[0].r(60.0).y(), -1.2, 0.05);
  EXPECT_NEAR(cases[1].r(60.0).x(), 1.2, 0.05);
  EXPECT_NEAR(cases[1].r(60.0).y(), 17.9, 0.05);
  EXPECT_NEAR(cases[0].r(300.0).y(), -30.2, 0.05);
  EXPECT_NEAR(cases[1].r(300.0).y(), 83.1, 0.05);
  // And the simulation gives the same drift: free space would give none.
  bd::Parameters p;
  p.orbit_n = kIssN;
  p.v0 = Vec3(0.3, 0.0, 0.0);
  const bd::State s = run(p, bd::Inputs{}, 0.1, 600);
  EXPECT_NEAR(s.r.y(), cases[0].r(60.0).y(), 1e-6);
  p.orbit_n = 0.0;
  EXPECT_EQ(run(p, bd::Inputs{}, 0.1, 600).r.y(), 0.0);
}

TEST(ClohessyWiltshire, ThrustAddsToTheOrbitalTerms) {
  // From rest at the origin, thrust a along x (q0 = identity). y'' = -2n x' gives y' = -2n x,
  // then x'' = 3n^2 x - 4n^2 x + a = -n^2 x + a: x = a/n^2 (1 - cos nt), y = 2a/n^2 (sin nt - nt).
  const double n = kIssN;
  bd::Parameters p;
  p.orbit_n = n;
  const bd::Inputs u{Vec3(3.56, 0.0, 0.0), Vec3::Zero()};
  const double a = 3.56 / p.mass;
  const double t = 120.0;
  const bd::State s = run(p, u, 0.01, steps(t, 0.01));
  const Vec3 r_exact(a / (n * n) * (1.0 - std::cos(n * t)),
                     2.0 * a / (n * n) * (std::sin(n * t) - n * t), 0.0);
  EXPECT_LT((s.r - r_exact).norm(), 1e-9);
}

// ---- 4. Torque-free axisymmetric body ----------------------------------------------------

TEST(TorqueFree, AxisymmetricBodyPrecessesAtOmegaFromEulersEquations) {
  // The closed form (Axisymmetric in oracles.h): w1 + i w2 = w_perp e^{i W t}, W = (I3 - Ip)
  // w3 / Ip (negative here: the body is prolate), q(t) = rot(|H| t / Ip about h_wcs) q0
  // rot(-W t about e3).
  const Vec3 inertia(55.0, 55.0, 15.0);
  const Vec3 w0(0.1, 0.0, 0.5);
  const double h = 1e-3;
  const double t = 60.0;
  const long n = steps(t, h);
  const Quat q0 = about_axis(0.7, Vec3(1.0, -2.0, 0.5));
  const Axisymmetric exact(inertia, w0, q0);
  const double big_w = exact.precession_rate();
  for (Integrator integrator : kIntegrators) {
    SCOPED_TRACE(name(integrator));
    bd::Parameters p = free_body(inertia, w0, integrator, h);
    p.q0 = q0;
    const bd::State s = run(p, bd::Inputs{}, h, n);
    const std::complex<double> z0(w0.x(), w0.y());
    const std::complex<double> z_exact(exact.omega(t).x(), exact.omega(t).y());
    const std::complex<double> z(s.omega.x(), s.omega.y());
    const Quat q_exact = exact.q(t);
    const double err_w = std::abs(z - z_exact);
    const double err_q = attitude_error(s.q, q_exact);
    std::printf("[ measured ] axisymmetric %-19s 60 s: |d omega| = %.2e rad/s, attitude %.2e rad\n",
                name(integrator), err_w, err_q);
    EXPECT_EQ(s.omega.z(), w0.z());  // (9) with I_x = I_y: exactly constant
    const double rounding = 10.0 * n * kEps;
    if (integrator == Integrator::rk4) {
      // Per step the phase of e^{i W h} is off by (W h)^5 / 120: over n steps t W (W h)^4 / 120.
      const double trunc = t * std::abs(big_w) * std::pow(big_w * h, 4) / 120.0;
      EXPECT_LT(err_w, std::abs(z0) * (trunc + rounding));
      EXPECT_LT(err_q, rounding);
    } else {
      // The update is exactly z <- (1 + i W h) z: compare with that discrete solution to rounding,
      // and with the closed form through its amplitude error (1 + W^2 h^2)^{n/2} - 1 ~ W^2 h t / 2.
      const std::complex<double> z_discrete =
          z0 * std::pow(std::complex<double>(1.0, big_w * h), static_cast<double>(n));
      EXPECT_LT(std::abs(z - z_discrete), std::abs(z0) * rounding);
      const double amplitude =
          std::abs(z0) * (std::pow(1.0 + big_w * big_w * h * h, 0.5 * n) - 1.0);
      EXPECT_NEAR(err_w, amplitude, 0.01 * amplitude);
      // Attitude: first order. The attitude error grows at most as fast as the rate error,
      // |d omega(s)| ~ w_perp W^2 h s / 2 from above, which integrates to w_perp W^2 h t^2 / 4;
      // on top, per step the exponential map uses omega_{k+1} instead of the mean rate over the
      // step, an angle of at most h^2 |omega'| / 2, i.e. h t |omega'| / 2 in all.
      const double w_dot = std::abs(big_w) * std::abs(z0);
      const double bound = 0.25 * std::abs(z0) * big_w * big_w * h * t * t + 0.5 * h * t * w_dot;
      EXPECT_LT(err_q, bound);
      EXPECT_GT(err_q, 0.1 * bound);  // first order is really there: not a looser bound
      std::printf("[ measured ] axisymmetric semi_implicit_euler attitude bound %.2e rad\n", bound);
    }
  }
}

// ---- 5. Torque-free asymmetric body: the intermediate-axis flip ----------------------------

TEST(JacobiHelper, IsConsistentWithTheStandardLibrarysEllipticIntegrals) {
  const double k = 0.99;
  const Agm g = agm(k * k);
  EXPECT_NEAR(kPi / (2.0 * g.a[g.n]), std::comp_ellint_1(k), 1e-13);  // K = pi / (2 AGM)
  for (double phi : {0.1, 0.7, 1.2, 1.5}) {
    EXPECT_NEAR(jacobi_am(std::ellint_1(k, phi), k * k), phi, 1e-13);  // am inverts F
  }
  const SnCnDn j = jacobi(std::comp_ellint_1(k), k);
  EXPECT_NEAR(j.sn, 1.0, 1e-13);
  EXPECT_NEAR(j.cn, 0.0, 1e-7);  // cn near K is ~ sqrt(1 - sn): only ~half the digits
  EXPECT_NEAR(jacobi(0.3, 0.0).sn, std::sin(0.3), 1e-15);           // m = 0: circular functions
  EXPECT_NEAR(jacobi(0.3, 1.0 - 1e-15).sn, std::tanh(0.3), 1e-12);  // m -> 1: hyperbolic
}

TEST(TorqueFree, IntermediateAxisFlipsWithTheJacobiPeriod) {
  const Vec3 inertia(1.0, 2.0, 3.0);
  const Vec3 w0(0.01, 1.0, 0.01);
  const TorqueFree exact(inertia, w0);
  // Published figures (REFERENCE 4.3), as a cross-check of the computed closed form.
  EXPECT_NEAR(exact.k() * exact.k(), 0.99980006, 1e-8);
  EXPECT_NEAR(exact.quarter(), 5.645273, 1e-6);
  EXPECT_NEAR(exact.period(), 39.105734, 1e-5);
  EXPECT_NEAR(exact.amplitudes().y(), 1.000050, 1e-6);
  EXPECT_NEAR(exact.lambda(), exact.lambda_formula(), 1e-14);
  EXPECT_LT((exact.omega(0.0) - w0).norm(), 1e-13);
  const double T = exact.period();
  // omega_2 = A2 sn(lambda t + tau0) vanishes where the argument is 2 j K.
  const std::array<double, 4> zeros = {exact.flip_time(1), exact.flip_time(2), exact.flip_time(3),
                                       exact.flip_time(4)};
  // omega_1 = A1 cn vanishes, and omega_2 = A2 sn peaks, where the argument is K: at t_peak.
  // The flips of omega_2 come a quarter and three quarters of a period later.
  // (Not at T/4 and 3T/4 from t = 0: near the separatrix cn decays slowly, so omega_1 = 0.01
  // leaves the argument tau0 about 0.66 short of K.)
  const double t_peak = exact.peak_time(0);
  EXPECT_GT(t_peak, 0.0);  // omega_2 is still growing at t = 0 (omega_1 omega_3 > 0)

  const double h = 1e-3;
  const bd::Parameters p = free_body(inertia, w0, Integrator::rk4, h);
  bd::State s = bd::initial_state(p);
  std::vector<double> crossings;  // omega_2 through zero
  std::vector<double> peaks;      // omega_1 through zero
  double max_err = 0.0;
  const long n = steps(2.0 * T + 1.0, h);
  for (long i = 1; i <= n; ++i) {
    const double w1_before = s.omega.x();
    const double w2_before = s.omega.y();
    bd::step(p, s, bd::Inputs{}, h);
    const double t = i * h;
    if ((w2_before > 0.0) != (s.omega.y() > 0.0)) {
      // sn is linear through its zeros (sn'' = 0 there), so interpolation is accurate to O(h^3).
      crossings.push_back(t - h * s.omega.y() / (s.omega.y() - w2_before));
    }
    if ((w1_before > 0.0) != (s.omega.x() > 0.0)) {
      peaks.push_back(t - h * s.omega.x() / (s.omega.x() - w1_before));  // cn, too, is linear
    }
    if (i % 100 == 0) max_err = std::max(max_err, (s.omega - exact.omega(t)).norm());
  }
  std::printf("[ measured ] intermediate axis rk4 1 ms, 0..%.0f s: max |d omega| = %.2e rad/s\n",
              2.0 * T + 1.0, max_err);
  EXPECT_LT(max_err, 1e-9);
  ASSERT_EQ(crossings.size(), zeros.size());
  ASSERT_FALSE(peaks.empty());
  EXPECT_NEAR(peaks[0], t_peak, 1e-7);
  EXPECT_NEAR(crossings[0] - peaks[0], T / 4.0, 1e-7);
  EXPECT_NEAR(crossings[1] - peaks[0], 3.0 * T / 4.0, 1e-7);
  for (std::size_t j = 0; j < zeros.size(); ++j) {
    std::printf("[ measured ] flip %zu at %.9f s, closed form %.9f s\n", j + 1, crossings[j],
                zeros[j]);
    EXPECT_NEAR(crossings[j], zeros[j], 1e-7);
  }
  EXPECT_NEAR(crossings[1] - crossings[0], T / 2.0, 1e-7);  // a flip every half period
  EXPECT_NEAR(crossings[2] - crossings[0], T, 1e-7);
}

// ---- 6. Invariants over an hour and observed orders ---------------------------------------

constexpr std::array<double, 4> kSteps = {1e-3, 2e-3, 5e-3, 10e-3};

// Torque-free (9) written here in vector form, I w' = (I w) x w, independently of the model's
// component form.
Vec3 euler_rhs(const Vec3& inertia, const Vec3& w) {
  return inertia.cwiseProduct(w).cross(w).cwiseQuotient(inertia);
}

TEST(TorqueFree, InvariantsOverAnHour) {
  // The default cosmonaut in a gentle generic tumble (all three rates, about 6 deg/s).
  const Vec3 inertia(80.0, 90.0, 25.0);
  const Vec3 w0(0.05, -0.03, 0.08);
  const double t = 3600.0;
  const std::vector<double> hs(kSteps.begin(), kSteps.end());
  for (Integrator integrator : kIntegrators) {
    SCOPED_TRACE(name(integrator));
    std::vector<double> e_energy, e_momentum;
    for (double h : kSteps) {
      bd::Parameters p = free_body(inertia, w0, integrator, h);  // max_step = h: no sub-steps
      p.q0 = about_axis(0.9, Vec3(0.3, -1.0, 2.0));
      bd::State s = bd::initial_state(p);
      const double T0 = bd::kinetic_energy(p, s);
      const Vec3 H0 = bd::angular_momentum_wcs(p, s);
      const long n = steps(t, h);
      double max_q = 0.0;
      double predicted_dT = 0.0;
      for (long i = 0; i < n; ++i) {
        // Explicit Euler in omega: T(w + h w') - T(w) = h w.I w' + h^2/2 w'.I w', and
        // w.I w' = w.((I w) x w) = 0, so the energy grows by exactly h^2/2 w'.I w' per step.
        const Vec3 wd = euler_rhs(inertia, s.omega);
        predicted_dT += 0.5 * h * h * wd.dot(inertia.cwiseProduct(wd));
        bd::step(p, s, bd::Inputs{}, h);
        max_q = std::max(max_q, std::abs(s.q.norm() - 1.0));
      }
      const double dT = bd::kinetic_energy(p, s) - T0;
      const double dH = (bd::angular_momentum_wcs(p, s) - H0).norm() / H0.norm();
      std::printf(
          "[ measured ] 1 h torque-free %-19s h = %4.1f ms: dT/T = %+.2e, |dH|/|H| = %.2e, "
          "max ||q| - 1| = %.1e\n",
          name(integrator), 1e3 * h, dT / T0, dH, max_q);
      // The exponential map and the renormalisation keep |q| = 1 up to rounding (a random walk:
      // sqrt(n) eps ~ 4e-13 after 3.6e6 steps).
      EXPECT_LT(max_q, 1e-12);
      const double rounding = 100.0 * std::sqrt(static_cast<double>(n)) * kEps;
      if (integrator == Integrator::rk4) {
        // RK4's own drift is O(h^5) per unit time here, below rounding for all four steps.
        EXPECT_LT(std::abs(dT) / T0, rounding);
        EXPECT_LT(dH, rounding);
      } else {
        // T is quadratic, so the identity is exact: only rounding separates the two.
        EXPECT_GT(dT, 0.0);
        EXPECT_NEAR(dT, predicted_dT, 1e-8 * predicted_dT + rounding * T0);
      }
      e_energy.push_back(std::abs(dT) / T0);
      e_momentum.push_back(dH);
    }
    if (integrator == Integrator::semi_implicit_euler) {
      const double slope_T = loglog_slope(hs, e_energy);
      const double slope_H = loglog_slope(hs, e_momentum);
      std::printf("[ measured ] semi_implicit_euler 1 h drift orders: energy %.3f, momentum %.3f\n",
                  slope_T, slope_H);
      EXPECT_NEAR(slope_T, 1.0, 0.3);
      EXPECT_NEAR(slope_H, 1.0, 0.3);
    }
  }
}

// The generic asymmetric body of the convergence tests (I1 < I2 < I3, so the Jacobi solution
// applies), with all three rates non-zero. RK4 is run at a few rad/s so that its error at 1 ms
// (~1e-10 after 10 s) stands 100 times above the rounding floor (~1e-12); semi-implicit Euler at
// a third of that, where its error at 10 ms (~0.07 rad/s) is still small against the rates.
const Vec3 kGenericInertia(2.0, 3.0, 4.5);
const Vec3 kFastOmega(1.8, 3.0, 4.2);
const Vec3 kSlowOmega(0.6, 1.0, 1.4);

struct Convergence {
  double omega_slope, attitude_slope;
};

// omega(t) against the closed form and q(t) against RK4 at h_ref, for the four macro-steps
// (max_step = h, so sub-stepping hides nothing).
Convergence observed_order(Integrator integrator, const Vec3& w0, double t, double h_ref) {
  const TorqueFree exact(kGenericInertia, w0);
  const Quat q0 = about_axis(0.4, Vec3(1.0, 2.0, -1.0));
  bd::Parameters pr = free_body(kGenericInertia, w0, Integrator::rk4, h_ref);
  pr.q0 = q0;
  const bd::State ref = run(pr, bd::Inputs{}, h_ref, steps(t, h_ref));
  std::vector<double> hs, e_w, e_q;
  for (double h : kSteps) {
    bd::Parameters p = free_body(kGenericInertia, w0, integrator, h);
    p.q0 = q0;
    const bd::State s = run(p, bd::Inputs{}, h, steps(t, h));
    hs.push_back(h);
    e_w.push_back((s.omega - exact.omega(t)).norm());
    e_q.push_back(attitude_error(s.q, ref.q));
    // At 10 ms and 5 rad/s un-renormalised RK4 would lose |q| by ~3e-12 per step.
    EXPECT_LT(std::abs(s.q.norm() - 1.0), 1e-12);
    std::printf(
        "[ measured ] %-19s %3.0f s h = %4.1f ms: |d omega| = %.3e rad/s, attitude %.3e rad\n",
        name(integrator), t, 1e3 * h, e_w.back(), e_q.back());
  }
  // The reference must be far more accurate than the finest run it judges: 5 % moves the fitted
  // slope by less than 0.02.
  EXPECT_LT((ref.omega - exact.omega(t)).norm(), 0.05 * e_w.front());
  const Convergence c{loglog_slope(hs, e_w), loglog_slope(hs, e_q)};
  std::printf("[ measured ] %-19s observed order: omega %.3f, attitude %.3f\n", name(integrator),
              c.omega_slope, c.attitude_slope);
  return c;
}

TEST(TorqueFree, Rk4ConvergesAtFourthOrder) {
  // 10 s, five polhode periods. Over much longer horizons RK4's O(h^5) energy error shifts the
  // period and the phase error it causes grows like t^2, which lifts the fitted slope (4.2 over
  // an hour) without saying anything new; the hour is covered by the invariants above.
  const Convergence c = observed_order(Integrator::rk4, kFastOmega, 10.0, 2.5e-4);
  EXPECT_NEAR(c.omega_slope, 4.0, 0.3);
  EXPECT_NEAR(c.attitude_slope, 4.0, 0.3);
}

TEST(TorqueFree, SemiImplicitEulerConvergesAtFirstOrder) {
  // 10 s: explicit Euler in omega pumps energy in at a relative rate ~ h |w'|^2 / |w|^2, which
  // would leave the asymptotic regime at 10 ms within minutes.
  const Convergence c = observed_order(Integrator::semi_implicit_euler, kSlowOmega, 10.0, 1e-4);
  EXPECT_NEAR(c.omega_slope, 1.0, 0.3);
  EXPECT_NEAR(c.attitude_slope, 1.0, 0.3);
}

// ---- 7. Sub-stepping ---------------------------------------------------------------------

bd::Parameters busy_parameters(Integrator integrator) {
  bd::Parameters p;
  p.integrator = integrator;
  p.orbit_n = kIssN;
  p.r0 = Vec3(3.0, -4.0, 1.0);
  p.v0 = Vec3(0.1, 0.2, -0.05);
  p.q0 = about_axis(1.1, Vec3(1.0, 1.0, 0.0));
  p.omega0 = Vec3(0.2, -0.1, 0.3);
  return p;
}
const bd::Inputs kBusyInputs{Vec3(7.12, -3.56, 3.56), Vec3(1.8, -2.0, 0.5)};

void expect_same_state(const bd::State& a, const bd::State& b, double rel) {
  EXPECT_LT((a.r - b.r).norm(), rel * a.r.norm());
  EXPECT_LT((a.v - b.v).norm(), rel * a.v.norm());
  EXPECT_LT((a.q.coeffs() - b.q.coeffs()).norm(), rel);
  EXPECT_LT((a.omega - b.omega).norm(), rel * a.omega.norm());
}

TEST(Step, OneMacroStepEqualsItsSubSteps) {
  for (Integrator integrator : kIntegrators) {
    SCOPED_TRACE(name(integrator));
    bd::Parameters p = busy_parameters(integrator);
    p.max_step = 0.001;
    bd::State once = bd::initial_state(p);
    bd::State tenfold = once;
    bd::step(p, once, kBusyInputs, 0.01);
    for (int i = 0; i < 10; ++i) bd::step(p, tenfold, kBusyInputs, 0.001);
    expect_same_state(once, tenfold, 8.0 * kEps);
    if (integrator == Integrator::rk4) continue;  // its O(h^5) difference is at rounding level
    // And it really cut the step: one first-order step of 0.01 is measurably different.
    bd::Parameters coarse = p;
    coarse.max_step = 0.01;
    bd::State single = bd::initial_state(p);
    bd::step(coarse, single, kBusyInputs, 0.01);
    EXPECT_GT((single.omega - once.omega).norm(), 1e-6 * once.omega.norm());
  }
}

TEST(Step, SubStepCountIsTheCeilingWithoutRoundingArtefacts) {
  bd::Parameters p;
  p.max_step = 0.001;
  EXPECT_EQ(bd::substep_count(p, 0.01), 10);
  EXPECT_EQ(bd::substep_count(p, 0.0105), 11);
  EXPECT_EQ(bd::substep_count(p, 0.001), 1);
  EXPECT_EQ(bd::substep_count(p, 0.0004), 1);
  EXPECT_EQ(bd::substep_count(p, 0.001 * (1.0 + 1e-6)), 2);  // a real excess adds a step
  p.max_step = 0.1;
  ASSERT_GT(0.1 * 3.0 / 0.1, 3.0);  // 0.30000000000000004 / 0.1 lands above 3
  EXPECT_EQ(bd::substep_count(p, 0.1 * 3.0), 3);
  EXPECT_EQ(bd::substep_count(p, 0.0), 0);
  EXPECT_EQ(bd::substep_count(p, -0.1), 0);
  EXPECT_EQ(bd::substep_count(p, std::numeric_limits<double>::quiet_NaN()), 0);
  EXPECT_EQ(bd::substep_count(p, std::numeric_limits<double>::infinity()), 0);

  // Observed through step(): semi-implicit Euler's position error under constant thrust is
  // 1/2 a h_sub t, so 3 sub-steps of 0.1 and 4 of 0.075 are told apart.
  p.integrator = Integrator::semi_implicit_euler;
  const bd::Inputs u{Vec3(27.0, 0.0, 0.0), Vec3::Zero()};
  bd::State s = bd::initial_state(p);
  bd::step(p, s, u, 0.1 * 3.0);
  const double a = 27.0 / p.mass;
  const double t = 0.3;
  EXPECT_NEAR(s.r.x(), 0.5 * a * t * t + 0.5 * a * 0.1 * t, 1e-15);
}

TEST(Step, NonPositiveOrNonFiniteStepChangesNothing) {
  const bd::Parameters p = busy_parameters(Integrator::rk4);
  const bd::State s0 = bd::initial_state(p);
  for (double h : {0.0, -0.01, std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity()}) {
    bd::State s = s0;
    bd::step(p, s, kBusyInputs, h);
    EXPECT_EQ(s.r, s0.r);
    EXPECT_EQ(s.v, s0.v);
    EXPECT_EQ(s.q.coeffs(), s0.q.coeffs());
    EXPECT_EQ(s.omega, s0.omega);
  }
}

TEST(Step, AllocatesNothing) {
  for (Integrator integrator : kIntegrators) {
    const bd::Parameters p = busy_parameters(integrator);
    bd::State s = bd::initial_state(p);
    const long before = allocation_count();
    for (int i = 0; i < 100; ++i) bd::step(p, s, kBusyInputs, 0.01);
    const bd::Derivative d = bd::derivative(p, s, kBusyInputs);
    const double e = bd::kinetic_energy(p, s) + bd::angular_momentum_wcs(p, s).norm();
    const long after = allocation_count();
    EXPECT_EQ(after, before) << name(integrator);
    EXPECT_TRUE(std::isfinite(e + d.v_dot.norm()));
  }
  // The counter does count (so the check above is not vacuous).
  const long before = allocation_count();
  void* probe = ::operator new(16);  // a call, not a new-expression: it cannot be elided
  ::operator delete(probe);
  EXPECT_GT(allocation_count(), before);
}

// ---- Outputs: energy, angular momentum, derivative ---------------------------------------

TEST(Outputs, EnergyAndMomentumByHand) {
  bd::Parameters p;
  p.mass = 200.0;
  p.inertia = Vec3(80.0, 90.0, 25.0);
  bd::State s;
  s.v = Vec3(0.1, 0.0, -0.2);
  s.omega = Vec3(0.5, 0.0, 0.0);
  const double c = std::sqrt(0.5);
  s.q = Quat(c, 0.0, 0.0, c);  // 90 deg about z
  // 1/2 200 (0.01 + 0.04) + 1/2 80 0.25 = 5 + 10.
  EXPECT_NEAR(bd::kinetic_energy(p, s), 15.0, 1e-13);
  // I w = (40, 0, 0) in LCS, body x -> WCS y.
  EXPECT_LT((bd::angular_momentum_wcs(p, s) - Vec3(0.0, 40.0, 0.0)).norm(), 1e-13);
}

TEST(Outputs, DerivativeIsEquationsEightAndNine) {
  bd::Parameters p;
  p.mass = 100.0;
  p.inertia = Vec3(10.0, 20.0, 25.0);
  p.orbit_n = 0.001;
  bd::State s;
  s.r = Vec3(10.0, 20.0, 30.0);
  s.v = Vec3(0.1, 0.2, 0.3);
  s.omega = Vec3(1.0, 2.0, 3.0);
  const bd::Inputs u{Vec3(1.0, 2.0, 3.0), Vec3(4.0, 5.0, 6.0)};
  const bd::Derivative d = bd::derivative(p, s, u);
  EXPECT_EQ(d.r_dot, s.v);
  // f / m + CW: (3e-6 10 + 2e-3 0.2, -2e-3 0.1, -1e-6 30) added to (0.01, 0.02, 0.03).
  EXPECT_LT((d.v_dot - Vec3(0.01 + 3e-5 + 4e-4, 0.02 - 2e-4, 0.03 - 3e-5)).norm(), 1e-15);
  // (9): I_x w_x' = (I_y - I_z) w_y w_z + tau_x = -5 * 6 + 4, etc.
  EXPECT_LT((d.omega_dot -
             Vec3((-30.0 + 4.0) / 10.0, (15.0 * 3.0 + 5.0) / 20.0, (-10.0 * 2.0 + 6.0) / 25.0))
                .norm(),
            1e-15);
  // q = 1: q' = 1/2 (0, w).
  EXPECT_LT((d.q_dot.coeffs() - Eigen::Vector4d(0.5, 1.0, 1.5, 0.0)).norm(), 1e-15);
}

// ---- 8. Validation -----------------------------------------------------------------------

std::string rejection(const bd::Parameters& p) {
  return lifeline::testing::message_of<std::invalid_argument>([&] { bd::validate(p); }, "");
}

TEST(Validate, AcceptsTheDefaultsAndAFlatBody) {
  EXPECT_NO_THROW(bd::validate(bd::Parameters{}));
  bd::Parameters p;
  p.inertia = Vec3(0.1, 0.7, 0.8);  // a plate: I_z = I_x + I_y, but 0.1 + 0.7 < 0.8 in doubles
  ASSERT_LT(p.inertia.x() + p.inertia.y(), p.inertia.z());
  EXPECT_NO_THROW(bd::validate(p));
  p.q0 = Quat(1e-200, 0.0, 0.0, 0.0);  // tiny but not zero: normalisable
  EXPECT_NO_THROW(bd::validate(p));
  EXPECT_NEAR(bd::initial_state(p).q.w(), 1.0, kEps);
}

TEST(Validate, RejectsEachBadParameterByName) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    std::function<void(bd::Parameters&)> spoil;
    std::string name;
  };
  const std::vector<Case> cases = {
      {[](bd::Parameters& p) { p.mass = 0.0; }, "mass must be positive and finite, got 0"},
      {[](bd::Parameters& p) { p.mass = -1.0; }, "mass must be positive and finite, got -1"},
      {[&](bd::Parameters& p) { p.mass = nan; }, "mass must"},
      {[&](bd::Parameters& p) { p.mass = inf; }, "mass must"},
      {[](bd::Parameters& p) { p.inertia.x() = 0.0; }, "inertia.x must be positive"},
      {[](bd::Parameters& p) { p.inertia.y() = -3.0; }, "inertia.y must be positive"},
      {[&](bd::Parameters& p) { p.inertia.z() = nan; }, "inertia.z must be positive"},
      {[&](bd::Parameters& p) { p.inertia.z() = inf; }, "inertia.z must be positive"},
      {[](bd::Parameters& p) { p.inertia = Vec3(200.0, 90.0, 25.0); }, "inertia.x must be at most"},
      {[](bd::Parameters& p) { p.inertia = Vec3(80.0, 110.0, 25.0); }, "inertia.y must be at most"},
      {[](bd::Parameters& p) { p.inertia = Vec3(10.0, 15.0, 30.0); },
       "inertia.z must be at most inertia.x + inertia.y"},
      {[&](bd::Parameters& p) { p.r0.x() = nan; }, "r0.x must be finite"},
      {[&](bd::Parameters& p) { p.v0.y() = inf; }, "v0.y must be finite"},
      {[&](bd::Parameters& p) { p.omega0.z() = -inf; }, "omega0.z must be finite"},
      {[&](bd::Parameters& p) { p.q0.w() = nan; }, "q0.w must be finite"},
      {[&](bd::Parameters& p) { p.q0.y() = inf; }, "q0.y must be finite"},
      {[](bd::Parameters& p) { p.q0 = Quat(0.0, 0.0, 0.0, 0.0); }, "q0 must be non-zero"},
      {[](bd::Parameters& p) { p.orbit_n = -1e-3; }, "orbit.n must be non-negative"},
      {[&](bd::Parameters& p) { p.orbit_n = nan; }, "orbit.n must be non-negative"},
      {[&](bd::Parameters& p) { p.orbit_n = inf; }, "orbit.n must be non-negative"},
      {[](bd::Parameters& p) { p.max_step = 0.0; }, "max_step must be positive"},
      {[](bd::Parameters& p) { p.max_step = -1e-3; }, "max_step must be positive"},
      {[&](bd::Parameters& p) { p.max_step = nan; }, "max_step must be positive"},
      {[](bd::Parameters& p) { p.integrator = static_cast<Integrator>(7); }, "integrator must"},
  };
  for (const Case& c : cases) {
    bd::Parameters p;
    c.spoil(p);
    EXPECT_THAT(rejection(p), ::testing::StartsWith(c.name));
    EXPECT_THROW(bd::initial_state(p), std::invalid_argument) << c.name;
  }
}

TEST(Validate, ParsesTheIntegratorNames) {
  EXPECT_EQ(bd::parse_integrator("semi_implicit_euler"), Integrator::semi_implicit_euler);
  EXPECT_EQ(bd::parse_integrator("rk4"), Integrator::rk4);
  for (const char* bad : {"RK4", "euler", ""}) {
    try {
      bd::parse_integrator(bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(
          std::string(e.what()),
          std::string("integrator must be 'semi_implicit_euler' or 'rk4', got '") + bad + "'");
    }
  }
}

TEST(InitialState, NormalisesQ0AndKeepsItsSign) {
  bd::Parameters p;
  p.q0 = Quat(-2.0, 0.0, 0.0, 2.0);
  p.r0 = Vec3(1.0, 2.0, 3.0);
  p.v0 = Vec3(-1.0, 0.5, 0.0);
  p.omega0 = Vec3(0.1, 0.2, 0.3);
  const bd::State s = bd::initial_state(p);
  EXPECT_NEAR(s.q.w(), -std::sqrt(0.5), kEps);
  EXPECT_NEAR(s.q.z(), std::sqrt(0.5), kEps);
  EXPECT_EQ(s.r, p.r0);
  EXPECT_EQ(s.v, p.v0);
  EXPECT_EQ(s.omega, p.omega0);
}

}  // namespace
