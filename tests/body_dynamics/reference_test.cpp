// body_reference: the CVODE integrator of (8) and (9) against the fast integrators' closed
// forms (oracles.h), then what the integrator itself promises. The error bounds are sums of
// CVODE's own local-error targets, never fitted: docs/verification.md, "How the reference's
// tests bound its error".
#include "body_reference.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "body_dynamics.h"
#include "oracles.h"
#include "thrown.h"

// ---- Allocation counter over malloc itself -------------------------------------------------
// CVODE is C: it allocates with malloc, not operator new. The executable's malloc/calloc/realloc
// interpose on every shared library's (exported with default visibility, the build hiding
// everything else) and forward to glibc's own. Not under AddressSanitizer, which owns malloc.
#if defined(__SANITIZE_ADDRESS__)
#define LIFELINE_COUNT_MALLOC 0
#else
#define LIFELINE_COUNT_MALLOC 1
#endif

namespace {
std::atomic<long> g_mallocs{0};
}  // namespace

#if LIFELINE_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
[[gnu::visibility("default")]] void* malloc(std::size_t n) noexcept {
  ++g_mallocs;
  return __libc_malloc(n);
}
[[gnu::visibility("default")]] void* calloc(std::size_t n, std::size_t size) noexcept {
  ++g_mallocs;
  return __libc_calloc(n, size);
}
[[gnu::visibility("default")]] void* realloc(void* p, std::size_t n) noexcept {
  ++g_mallocs;
  return __libc_realloc(p, n);
}
}
#endif

namespace {

namespace bd = lifeline::body_dynamics;
using namespace lifeline::oracles;

constexpr double kIssN = 0.00113;  // rad/s
constexpr double kTick = 0.01;     // s, the drills' macro-step

bd::ReferenceParameters reference(const bd::Parameters& body, double rtol = 1e-10) {
  bd::ReferenceParameters p;
  p.body = body;
  p.rtol = rtol;
  p.atol = 1e-3 * rtol;  // the REFERENCE 4.2 ratio; the default pair (1e-10, 1e-12) is 1e-2
  return p;
}

bd::Parameters free_body(const Vec3& inertia, const Vec3& omega0, const Quat& q0) {
  bd::Parameters p;
  p.inertia = inertia;
  p.omega0 = omega0;
  p.q0 = q0;
  return p;
}

// Macro-steps k = 0 .. n-1 of h from the initial state, calling f(k + 1, state) after each.
template <class F>
bd::State run(bd::Reference& ref, const bd::Inputs& u, double h, long n, F&& f) {
  bd::State s = bd::initial_state(ref.parameters().body);
  for (long k = 0; k < n; ++k) {
    ref.step(s, u, static_cast<double>(k) * h, h);
    f(k + 1, s);
  }
  return s;
}

bd::State run(bd::Reference& ref, const bd::Inputs& u, double h, long n) {
  return run(ref, u, h, n, [](long, const bd::State&) {});
}

long steps(double t, double h) {
  return std::lround(t / h);
}

// The local error targets summed over the steps taken so far: N_steps (rtol scale + atol).
double target_sum(const bd::Reference& ref, double scale) {
  const bd::ReferenceParameters& p = ref.parameters();
  return static_cast<double>(ref.totals().steps) * (p.rtol * scale + p.atol);
}

// Torque-free (9) in vector form, I w' = (I w) x w, independently of the model's component form.
Vec3 euler_rhs(const Vec3& inertia, const Vec3& w) {
  return inertia.cwiseProduct(w).cross(w).cwiseQuotient(inertia);
}

// Where the cubic Hermite interpolant of f on [0, h] (values f0, f1 of opposite signs, slopes
// d0, d1) crosses zero, by bisection. Accurate to h^4 |f''''| / 384 / |f'|: ~3e-11 s at 10 ms
// for the flips below, where linear interpolation would be off by ~h^2 |f'''| / |f'| ~ 1e-5 s.
double hermite_zero(double f0, double f1, double d0, double d1, double h) {
  const auto p = [&](double x) {
    const double x2 = x * x, x3 = x2 * x;
    return (2 * x3 - 3 * x2 + 1) * f0 + (x3 - 2 * x2 + x) * h * d0 + (-2 * x3 + 3 * x2) * f1 +
           (x3 - x2) * h * d1;
  };
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((p(mid) > 0.0) == (f0 > 0.0) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) * h;
}

// ---- Oracles: the general CW solution agrees with the single pushes and with (8) ------------

TEST(Oracles, GeneralCwSolutionContainsThePushesAndSolvesTheEquations) {
  const double n = kIssN;
  for (const CwCase& c : cw_cases(n, 0.3)) {
    for (double t : {10.0, 300.0, 3000.0}) {
      const PositionVelocity x = cw_state(n, Vec3::Zero(), c.v0, Vec3::Zero(), t);
      EXPECT_LT((x.r - c.r(t)).norm(), 1e-12 * (1.0 + c.r(t).norm())) << c.label;
      EXPECT_LT((x.v - c.v(t)).norm(), 1e-14) << c.label;
    }
  }
  // Thrust along x from rest: the formula of body_dynamics_test (ThrustAddsToTheOrbitalTerms).
  const double a = 3.56 / 270.0;
  const double t = 120.0;
  const Vec3 r_x(a / (n * n) * (1.0 - std::cos(n * t)),
                 2.0 * a / (n * n) * (std::sin(n * t) - n * t), 0.0);
  EXPECT_LT((cw_state(n, Vec3::Zero(), Vec3::Zero(), Vec3(a, 0, 0), t).r - r_x).norm(), 1e-12);
  // Any start and any thrust: the CW equations hold (central differences of v, O(dt^2)) and
  // v = r' (of r).
  const Vec3 r0(3.0, -4.0, 1.0), v0(0.1, 0.2, -0.05), acc(0.02, -0.03, 0.01);
  const double dt = 1e-2;
  for (double s : {0.0, 50.0, 777.0}) {
    const auto at = [&](double tt) { return cw_state(n, r0, v0, acc, tt); };
    const PositionVelocity x = at(s);
    const Vec3 v_dot = (at(s + dt).v - at(s - dt).v) / (2.0 * dt);
    const Vec3 r_dot = (at(s + dt).r - at(s - dt).r) / (2.0 * dt);
    const Vec3 cw(3.0 * n * n * x.r.x() + 2.0 * n * x.v.y(), -2.0 * n * x.v.x(), -n * n * x.r.z());
    EXPECT_LT((v_dot - (cw + acc)).norm(), 1e-9) << s;
    EXPECT_LT((r_dot - x.v).norm(), 1e-7) << s;
    if (s == 0.0) {
      EXPECT_LT((x.r - r0).norm(), 1e-12);
      EXPECT_LT((x.v - v0).norm(), 1e-15);
    }
  }
  // n = 0 is the parabola.
  const PositionVelocity p = cw_state(0.0, r0, v0, acc, 10.0);
  EXPECT_LT((p.r - (r0 + 10.0 * v0 + 50.0 * acc)).norm(), 1e-14);
}

// ---- 1. Torque-free axisymmetric body: omega and attitude ----------------------------------

TEST(Reference, AxisymmetricBodyPrecessesAsTheClosedForm) {
  const Vec3 inertia(55.0, 55.0, 15.0);
  const Vec3 w0(0.1, 0.0, 0.5);
  const Quat q0 = about_axis(0.7, Vec3(1.0, -2.0, 0.5));
  const Axisymmetric exact(inertia, w0, q0);
  const double rtol = 1e-10;
  const double t_end = 600.0;
  bd::Reference ref(reference(free_body(inertia, w0, q0), rtol));
  double max_w = 0.0, max_q = 0.0;
  const bd::State s =
      run(ref, bd::Inputs{}, kTick, steps(t_end, kTick), [&](long k, const bd::State& x) {
        const double t = static_cast<double>(k) * kTick;
        max_w = std::max(max_w, (x.omega - exact.omega(t)).norm());
        max_q = std::max(max_q, attitude_error(x.q, exact.q(t)));
      });
  const double bound_w = target_sum(ref, w0.norm());
  // The attitude error: its own local errors plus the integral of the rate error.
  const double bound_q = target_sum(ref, 1.0) + t_end * max_w;
  std::printf(
      "[ measured ] axisymmetric CVODE rtol %.0e, %.0f s at 10 ms: max |d omega| = %.2e rad/s "
      "(bound %.1e), max attitude error %.2e rad (bound %.1e); %ld steps, %ld RHS\n",
      rtol, t_end, max_w, bound_w, max_q, bound_q, ref.totals().steps, ref.totals().rhs_evals);
  // (9) with I_x = I_y keeps omega_z constant analytically; CVODE's corrector leaves it within
  // the tolerance (not the fast integrators' exact identity).
  EXPECT_NEAR(s.omega.z(), w0.z(), bound_w);
  EXPECT_LT(max_w, bound_w);
  EXPECT_LT(max_q, bound_q);
}

TEST(Reference, ErrorScalesWithTheTolerance) {
  const Vec3 inertia(55.0, 55.0, 15.0);
  const Vec3 w0(0.1, 0.0, 0.5);
  const Quat q0 = about_axis(0.7, Vec3(1.0, -2.0, 0.5));
  const Axisymmetric exact(inertia, w0, q0);
  const double t_end = 60.0;
  std::vector<double> errors;
  std::vector<long> work;
  for (double rtol : {1e-6, 1e-8, 1e-10, 1e-12}) {
    // One 60 s macro-step, so that error control alone chooses CVODE's steps (with 10 ms
    // communication points the step is capped at 10 ms and the error sits near rounding).
    bd::Reference ref(reference(free_body(inertia, w0, q0), rtol));
    const bd::State s = run(ref, bd::Inputs{}, t_end, 1);
    const double e =
        (s.omega - exact.omega(t_end)).norm() + w0.norm() * attitude_error(s.q, exact.q(t_end));
    std::printf("[ measured ] axisymmetric 60 s, rtol %.0e: error %.2e, %ld steps, %ld RHS\n", rtol,
                e, ref.totals().steps, ref.totals().rhs_evals);
    errors.push_back(e);
    work.push_back(ref.totals().steps);
  }
  // Each factor 100 in rtol buys at least a factor 10 in the error (error ~ rtol^p, p <~ 1 for
  // a variable-order method), and costs more steps; at 1e-12 rounding starts to count, so the
  // last ratio only needs to improve.
  EXPECT_GT(errors[0] / errors[1], 10.0);
  EXPECT_GT(errors[1] / errors[2], 10.0);
  EXPECT_GT(errors[2] / errors[3], 2.0);
  for (std::size_t i = 1; i < work.size(); ++i) EXPECT_GT(work[i], work[i - 1]);
}

// ---- 2. Torque-free asymmetric body: Jacobi elliptic omega(t) and the flip period ------------

TEST(Reference, GeneralBodyFollowsTheJacobiSolution) {
  // A generic fast tumble (the convergence body of body_dynamics_test), all rates non-zero.
  const Vec3 inertia(2.0, 3.0, 4.5);
  const Vec3 w0(1.8, 3.0, 4.2);
  const TorqueFree exact(inertia, w0);
  const double rtol = 1e-10;
  const double t_end = 10.0;  // five polhode periods
  bd::Reference ref(reference(free_body(inertia, w0, Quat::Identity()), rtol));
  double max_w = 0.0;
  run(ref, bd::Inputs{}, kTick, steps(t_end, kTick), [&](long k, const bd::State& x) {
    max_w = std::max(max_w, (x.omega - exact.omega(static_cast<double>(k) * kTick)).norm());
  });
  const double bound = target_sum(ref, w0.norm());
  std::printf(
      "[ measured ] Jacobi body |omega| = %.1f rad/s, CVODE rtol %.0e, %.0f s at 10 ms: max "
      "|d omega| = %.2e rad/s (bound %.1e); %ld steps\n",
      w0.norm(), rtol, t_end, max_w, bound, ref.totals().steps);
  EXPECT_LT(max_w, bound);
}

TEST(Reference, IntermediateAxisFlipsWithTheJacobiPeriod) {
  const Vec3 inertia(1.0, 2.0, 3.0);
  const Vec3 w0(0.01, 1.0, 0.01);
  const TorqueFree exact(inertia, w0);
  // The period from the complete elliptic integral, 4 K(k) / lambda (REFERENCE 4.3).
  ASSERT_NEAR(exact.period(), 39.105734, 1e-5);
  const double T = exact.period();
  // omega_2 = A2 sn(lambda t + tau0) crosses zero with the slope A2 lambda (cn = dn = 1 there):
  // a rate error d omega moves a flip by d omega / |A2 lambda|.
  const double slope = exact.amplitudes().y() * std::abs(exact.lambda());
  std::array<double, 2> worst_flip{};
  int run_index = 0;
  for (double rtol : {1e-10, 1e-12}) {
    SCOPED_TRACE(rtol);
    bd::Reference ref(reference(free_body(inertia, w0, Quat::Identity()), rtol));
    bd::State s = bd::initial_state(ref.parameters().body);
    std::vector<double> flips;
    double max_w = 0.0;
    const long n = steps(2.0 * T + 1.0, kTick);
    for (long i = 1; i <= n; ++i) {
      const Vec3 before = s.omega;
      ref.step(s, bd::Inputs{}, static_cast<double>(i - 1) * kTick, kTick);
      const double t = static_cast<double>(i) * kTick;
      if ((before.y() > 0.0) != (s.omega.y() > 0.0)) {
        flips.push_back(t - kTick +
                        hermite_zero(before.y(), s.omega.y(), euler_rhs(inertia, before).y(),
                                     euler_rhs(inertia, s.omega).y(), kTick));
      }
      max_w = std::max(max_w, (s.omega - exact.omega(t)).norm());
    }
    // The flow amplifies errors near the separatrix (a flip is the escape from an unstable
    // rotation): held to the target sum times 1/k' = 1/sqrt(1 - k^2) ~ 71, the growth of a
    // perturbation along the unstable branch between flips.
    const double amplification = 1.0 / std::sqrt(1.0 - exact.k() * exact.k());
    const double bound_w = target_sum(ref, w0.norm()) * amplification;
    std::printf(
        "[ measured ] intermediate axis CVODE rtol %.0e, 10 ms, 0..%.0f s: max |d omega| = %.2e "
        "rad/s (bound %.1e); %ld steps, %ld RHS\n",
        rtol, 2.0 * T + 1.0, max_w, bound_w, ref.totals().steps, ref.totals().rhs_evals);
    EXPECT_LT(max_w, bound_w);
    ASSERT_EQ(flips.size(), 4u);
    // To first order; twice that for the second-order terms and because max_w is sampled at
    // the macro-step ends, plus the interpolation's 3e-11 s, rounded up.
    const double bound_flip = 2.0 * max_w / slope + 1e-9;
    for (int j = 0; j < 4; ++j) {
      const double err = flips[j] - exact.flip_time(j + 1);
      std::printf("[ measured ]   flip %d at %.9f s, closed form %.9f s (%+.1e s, bound %.1e)\n",
                  j + 1, flips[j], exact.flip_time(j + 1), err, bound_flip);
      EXPECT_LT(std::abs(err), bound_flip);
      worst_flip[run_index] = std::max(worst_flip[run_index], std::abs(err));
    }
    // A flip every half period; a full period between the first and the third.
    EXPECT_NEAR(flips[1] - flips[0], T / 2.0, 2.0 * bound_flip);
    EXPECT_NEAR(flips[2] - flips[0], T, 2.0 * bound_flip);
    EXPECT_NEAR(flips[3] - flips[1], T, 2.0 * bound_flip);
    ++run_index;
  }
  // Both tolerances time the flips at least as well as RK4 at 1 ms does (body_dynamics_test:
  // 1e-7 s). With 10 ms communication points CVODE's steps are capped at 10 ms and it carries
  // its order across them, so both sit near rounding (1e-11 s); the tolerance scaling itself
  // is ErrorScalesWithTheTolerance's subject.
  EXPECT_LT(worst_flip[0], 1e-7);
  EXPECT_LT(worst_flip[1], 1e-7);
}

// ---- 3. Constant thrust: free space and Clohessy-Wiltshire -----------------------------------

TEST(Reference, ConstantThrustFollowsTheClosedFormsInFreeSpaceAndInOrbit) {
  // Turned attitude, no rotation: the thrust is R(q0) f / m in WCS, constant.
  const Quat q0 = about_axis(0.9, Vec3(0.3, -1.0, 2.0));
  const bd::Inputs u{Vec3(14.24, -7.12, 3.56), Vec3::Zero()};
  const double rtol = 1e-10;
  for (double n : {0.0, kIssN}) {
    bd::Parameters p;
    p.q0 = q0;
    p.r0 = Vec3(3.0, -4.0, 1.0);
    p.v0 = Vec3(0.1, 0.2, -0.05);
    p.orbit_n = n;
    const Vec3 a = q0 * u.force / p.mass;
    bd::Reference ref(reference(p, rtol));
    const double t_end = 300.0;
    double max_r = 0.0, max_v = 0.0, max_rel_r = 0.0;
    const bd::State s = run(ref, u, kTick, steps(t_end, kTick), [&](long k, const bd::State& x) {
      const PositionVelocity e = cw_state(n, p.r0, p.v0, a, static_cast<double>(k) * kTick);
      max_r = std::max(max_r, (x.r - e.r).norm());
      max_v = std::max(max_v, (x.v - e.v).norm());
      max_rel_r = std::max(max_rel_r, (x.r - e.r).norm() / e.r.norm());
    });
    const PositionVelocity e = cw_state(n, p.r0, p.v0, a, t_end);
    std::printf(
        "[ measured ] constant thrust %s, CVODE rtol %.0e, %.0f s: |r| = %.1f m, max |dr| = %.2e m "
        "(relative %.1e), max |dv| = %.2e m/s; %ld steps\n",
        n == 0.0 ? "free space" : "CW (ISS)", rtol, t_end, e.r.norm(), max_r, max_rel_r, max_v,
        ref.totals().steps);
    const double bound_v = target_sum(ref, e.v.norm());
    const double bound_r = target_sum(ref, e.r.norm()) + t_end * max_v;
    std::printf("[ measured ]   bounds: |dr| %.1e m, |dv| %.1e m/s\n", bound_r, bound_v);
    EXPECT_LT(max_v, bound_v);
    EXPECT_LT(max_r, bound_r);
    EXPECT_LT(attitude_error(s.q, q0), 1e-15);  // no rate, no torque: the attitude is exact
    EXPECT_EQ(s.omega, Vec3::Zero());
  }
}

TEST(Reference, SpinningBodyThrustingAlongItsXAxisTracesTheClosedForm) {
  // omega = w e_z constant: a = (F/m)(cos wt, sin wt, 0), v = (F/(m w))(sin wt, 1 - cos wt, 0),
  // r = (F/(m w^2))(1 - cos wt, wt - sin wt, 0): the thrust turns with the body, R(q(t)) f.
  const double w = 0.4;
  const double F = 14.24;
  const double rtol = 1e-10;
  bd::Parameters p;
  p.omega0 = Vec3(0.0, 0.0, w);
  bd::Reference ref(reference(p, rtol));
  const double t = 20.0;
  const bd::State s = run(ref, bd::Inputs{Vec3(F, 0.0, 0.0), Vec3::Zero()}, kTick, steps(t, kTick));
  const double a = F / p.mass;
  const double wt = w * t;
  const Vec3 v_exact = a / w * Vec3(std::sin(wt), 1.0 - std::cos(wt), 0.0);
  const Vec3 r_exact = a / (w * w) * Vec3(1.0 - std::cos(wt), wt - std::sin(wt), 0.0);
  const double dr = (s.r - r_exact).norm(), dv = (s.v - v_exact).norm();
  const double dq = attitude_error(s.q, about_axis(wt, Vec3::UnitZ()));
  std::printf(
      "[ measured ] spinning thrust CVODE rtol %.0e, 20 s: |dr| = %.2e m, |dv| = %.2e m/s, "
      "attitude %.2e rad\n",
      rtol, dr, dv, dq);
  // The velocity integrates the thrust direction, i.e. the attitude error times |a|.
  const double bound_q = target_sum(ref, 1.0);
  const double bound_v = target_sum(ref, v_exact.norm()) + t * a * bound_q;
  const double bound_r = target_sum(ref, r_exact.norm()) + t * bound_v;
  std::printf("[ measured ]   bounds: |dr| %.1e m, |dv| %.1e m/s, attitude %.1e rad\n", bound_r,
              bound_v, bound_q);
  EXPECT_LT(dq, bound_q);
  EXPECT_LT(dv, bound_v);
  EXPECT_LT(dr, bound_r);
}

// ---- 4. Invariants over an hour ------------------------------------------------------------

TEST(Reference, InvariantsOverAnHour) {
  // The default cosmonaut in a gentle generic tumble, as the fast integrators' hour.
  const Vec3 inertia(80.0, 90.0, 25.0);
  const Vec3 w0(0.05, -0.03, 0.08);
  const double rtol = 1e-10;
  bd::Parameters body = free_body(inertia, w0, about_axis(0.9, Vec3(0.3, -1.0, 2.0)));
  bd::ReferenceParameters rp = reference(body, rtol);
  rp.atol = 1e-12;  // the FMU's defaults
  bd::Reference ref(rp);
  const bd::State s0 = bd::initial_state(body);
  const double T0 = bd::kinetic_energy(body, s0);
  const Vec3 H0 = bd::angular_momentum_wcs(body, s0);
  const double t_end = 3600.0;
  double max_dT = 0.0, max_dH = 0.0, max_q = 0.0;
  run(ref, bd::Inputs{}, kTick, steps(t_end, kTick), [&](long, const bd::State& x) {
    max_dT = std::max(max_dT, std::abs(bd::kinetic_energy(body, x) - T0) / T0);
    max_dH = std::max(max_dH, (bd::angular_momentum_wcs(body, x) - H0).norm() / H0.norm());
    max_q = std::max(max_q, std::abs(x.q.norm() - 1.0));
  });
  std::printf(
      "[ measured ] 1 h torque-free CVODE rtol %.0e atol %.0e, 10 ms macro-steps: max |dT|/T = "
      "%.2e, max |dH|/|H| = %.2e, max ||q| - 1| = %.1e; %ld steps, %ld RHS (%.1f steps, %.1f RHS "
      "per macro-step)\n",
      rtol, rp.atol, max_dT, max_dH, max_q, ref.totals().steps, ref.totals().rhs_evals,
      static_cast<double>(ref.totals().steps) / 360000.0,
      static_cast<double>(ref.totals().rhs_evals) / 360000.0);
  // Per step the rates move by at most rtol |omega| + atol, so T = 1/2 w.I w by twice that
  // relatively and H by once. The drift is systematic (the order-1 start of every restart is
  // backward Euler, which dissipates: T decreases), so it really grows like the sum.
  const double w_min = w0.cwiseAbs().minCoeff();
  const double per_step = rtol + rp.atol / w_min;
  const double n_steps = static_cast<double>(ref.totals().steps);
  std::printf("[ measured ]   bounds: |dT|/T %.1e, |dH|/|H| %.1e\n", 2.0 * n_steps * per_step,
              n_steps * per_step);
  EXPECT_LT(max_dT, 2.0 * n_steps * per_step);
  EXPECT_LT(max_dH, n_steps * per_step);
  EXPECT_LT(max_q, 4.0 * kEps);  // projected back after every macro-step
}

// ---- 5. Same equations as the fast body ------------------------------------------------------

TEST(Reference, AgreesWithRk4OnABusyCase) {
  // Thrust, torque, CW, all rates: the one right-hand side, derivative(), integrated twice. RK4
  // at 0.1 ms has a truncation error far below 1e-10 here; the two must meet at the tolerance.
  bd::Parameters p;
  p.orbit_n = kIssN;
  p.r0 = Vec3(3.0, -4.0, 1.0);
  p.v0 = Vec3(0.1, 0.2, -0.05);
  p.q0 = about_axis(1.1, Vec3(1.0, 1.0, 0.0));
  p.omega0 = Vec3(0.2, -0.1, 0.3);
  p.integrator = bd::Integrator::rk4;
  p.max_step = 1e-4;
  const bd::Inputs u{Vec3(7.12, -3.56, 3.56), Vec3(1.8, -2.0, 0.5)};
  bd::Reference ref(reference(p, 1e-10));
  bd::State a = bd::initial_state(p);
  bd::State b = a;
  double max_w = 0.0, max_q = 0.0, max_r = 0.0;
  for (long k = 0; k < 1000; ++k) {
    bd::step(p, a, u, kTick);
    ref.step(b, u, static_cast<double>(k) * kTick, kTick);
    max_w = std::max(max_w, (a.omega - b.omega).norm() / a.omega.norm());
    max_q = std::max(max_q, attitude_error(a.q, b.q));
    max_r = std::max(max_r, (a.r - b.r).norm() / a.r.norm());
  }
  // RK4's own error here is ~1e-15: the difference is CVODE's. Relative bounds as elsewhere;
  // the attitude integrates the rate error (over 10 s), the position the attitude's (R(q) f).
  const double n_steps = static_cast<double>(ref.totals().steps);
  const double bound_w = n_steps * (1e-10 + 1e-13 / p.omega0.cwiseAbs().minCoeff());
  const double bound_q = n_steps * 1e-10 + 10.0 * bound_w * a.omega.norm();
  const double bound_r = n_steps * 1e-10 + 10.0 * bound_q;
  std::printf(
      "[ measured ] busy case 10 s, RK4 0.1 ms vs CVODE 1e-10: omega %.1e relative (bound %.1e), "
      "attitude %.1e rad (bound %.1e), r %.1e relative (bound %.1e); %ld steps\n",
      max_w, bound_w, max_q, bound_q, max_r, bound_r, ref.totals().steps);
  EXPECT_LT(max_w, bound_w);
  EXPECT_LT(max_q, bound_q);
  EXPECT_LT(max_r, bound_r);
}

// ---- 6. The integrator's own promises ---------------------------------------------------------

bd::Parameters busy_body() {
  bd::Parameters p;
  p.orbit_n = kIssN;
  p.r0 = Vec3(3.0, -4.0, 1.0);
  p.v0 = Vec3(0.1, 0.2, -0.05);
  p.q0 = about_axis(1.1, Vec3(1.0, 1.0, 0.0));
  p.omega0 = Vec3(0.2, -0.1, 0.3);
  return p;
}

bd::Inputs pattern(long k) {  // thrust switching every few macro-steps
  bd::Inputs u;
  u.force = Vec3(k % 3 == 0 ? 14.24 : 0.0, k % 5 == 0 ? -14.24 : 0.0, 0.0);
  u.torque = Vec3(k % 2 == 0 ? 2.0 : -2.0, 0.0, k % 7 < 3 ? 2.0 : 0.0);
  return u;
}

bool same_bits(const bd::State& a, const bd::State& b) {
  return a.r == b.r && a.v == b.v && a.q.coeffs() == b.q.coeffs() && a.omega == b.omega;
}

TEST(Reference, NothingButTheStateCarriesOverBetweenMacroSteps) {
  // A used integrator and a fresh one, handed the same state at the same time, take the same
  // macro-step bit for bit: no step size, order or history survives CVodeReInit. This is what
  // makes the FMU's saved state (the declared variables) the whole state.
  const bd::ReferenceParameters rp = reference(busy_body());
  bd::Reference used(rp);
  bd::State s = bd::initial_state(rp.body);
  for (long k = 0; k < 200; ++k) used.step(s, pattern(k), static_cast<double>(k) * kTick, kTick);
  bd::Reference fresh(rp);
  bd::State a = s, b = s;
  for (long k = 200; k < 260; ++k) {
    const double tk = static_cast<double>(k) * kTick;
    used.step(a, pattern(k), tk, kTick);
    fresh.step(b, pattern(k), tk, kTick);
    ASSERT_TRUE(same_bits(a, b)) << "macro-step " << k;
  }
  // And moving an integrator moves it whole.
  bd::Reference moved(std::move(fresh));
  bd::State c = s;
  bd::State d = s;
  moved.step(c, pattern(0), 2.6, kTick);
  used.step(d, pattern(0), 2.6, kTick);
  EXPECT_TRUE(same_bits(c, d));
}

TEST(Reference, EndsExactlyOnTheCommunicationPointAndCounts) {
  const bd::ReferenceParameters rp = reference(busy_body());
  bd::Reference ref(rp);
  bd::State s = bd::initial_state(rp.body);
  long steps_sum = 0, rhs_sum = 0;
  for (long k = 0; k < 100; ++k) {
    const bd::CvodeCounters c = ref.step(s, pattern(k), static_cast<double>(k) * kTick, kTick);
    EXPECT_GT(c.steps, 0);
    EXPECT_GE(c.rhs_evals, c.steps);
    steps_sum += c.steps;
    rhs_sum += c.rhs_evals;
  }
  EXPECT_EQ(ref.totals().steps, steps_sum);
  EXPECT_EQ(ref.totals().rhs_evals, rhs_sum);
  // A macro-step is integrated over exactly h, whatever t is (CVODE's clock restarts at 0 each
  // macro-step): constant thrust from rest lands on the parabola at h, bit for bit the same at
  // t = 0 and late in a long run, where fl(t + h) - t would have lost digits of h.
  bd::Parameters p;
  const bd::Inputs u{Vec3(27.0, 0.0, 0.0), Vec3::Zero()};
  bd::Reference at_rest(reference(p));
  bd::State first = bd::initial_state(p);
  at_rest.step(first, u, 0.0, 0.3);
  const double a = 27.0 / 270.0;
  EXPECT_NEAR(first.r.x(), 0.5 * a * 0.09, target_sum(at_rest, 0.5 * a * 0.09));
  EXPECT_NEAR(first.v.x(), a * 0.3, target_sum(at_rest, a * 0.3));
  for (double t0 : {1234.5678, 1e6, 1e9}) {
    bd::State x = bd::initial_state(p);
    at_rest.step(x, u, t0, 0.3);
    EXPECT_TRUE(same_bits(x, first)) << t0;
  }
}

TEST(Reference, NonPositiveOrNonFiniteStepChangesNothing) {
  const bd::ReferenceParameters rp = reference(busy_body());
  bd::Reference ref(rp);
  const bd::State s0 = bd::initial_state(rp.body);
  for (double h : {0.0, -0.01, std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity()}) {
    bd::State s = s0;
    const bd::CvodeCounters c = ref.step(s, pattern(1), 0.0, h);
    EXPECT_TRUE(same_bits(s, s0)) << h;
    EXPECT_EQ(c.steps, 0);
  }
  EXPECT_EQ(ref.totals().steps, 0);
}

TEST(Reference, CvodeFailureThrowsWithTheFlagNameAndLeavesTheStateAlone) {
  bd::ReferenceParameters rp = reference(busy_body());
  rp.max_num_steps = 5;
  bd::Reference ref(rp);
  bd::State s = bd::initial_state(rp.body);
  const bd::State before = s;
  try {
    ref.step(s, pattern(0), 0.0, 100.0);
    ADD_FAILURE() << "100 s in 5 steps at rtol 1e-10 cannot succeed";
  } catch (const std::runtime_error& e) {
    std::printf("[ measured ] CVODE failure message: %s\n", e.what());
    EXPECT_THAT(e.what(), ::testing::HasSubstr("CV_TOO_MUCH_WORK"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("CVode"));
  }
  EXPECT_TRUE(same_bits(s, before));
  // The integrator is still usable: a sane step after the failure succeeds.
  ref.configure(reference(busy_body()));
  EXPECT_GT(ref.step(s, pattern(0), 0.0, kTick).steps, 0);
}

std::string rejection(const bd::ReferenceParameters& p) {
  return lifeline::testing::message_of<std::invalid_argument>([&] { bd::validate(p); }, "valid");
}

TEST(Reference, ValidatesItsParametersByName) {
  EXPECT_EQ(rejection(bd::ReferenceParameters{}), "valid");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    void (*spoil)(bd::ReferenceParameters&, double);
    const char* message;
  };
  const Case cases[] = {
      {[](bd::ReferenceParameters& p, double) { p.rtol = 0.0; }, "rtol must be in (0, 1), got 0"},
      {[](bd::ReferenceParameters& p, double) { p.rtol = 1.0; }, "rtol must be in (0, 1), got 1"},
      {[](bd::ReferenceParameters& p, double x) { p.rtol = x; }, "rtol must be in (0, 1), got nan"},
      {[](bd::ReferenceParameters& p, double) { p.atol = -1e-12; }, "atol must be positive"},
      {[](bd::ReferenceParameters& p, double) { p.atol = 0.0; }, "atol must be positive"},
      {[](bd::ReferenceParameters& p, double) { p.max_num_steps = 0; },
       "max_num_steps must be positive, got 0"},
      {[](bd::ReferenceParameters& p, double) { p.body.mass = -1.0; }, "mass must be positive"},
  };
  for (const Case& c : cases) {
    bd::ReferenceParameters p;
    c.spoil(p, nan);
    EXPECT_THAT(rejection(p), ::testing::StartsWith(c.message));
    EXPECT_THROW(bd::Reference{p}, std::invalid_argument) << c.message;
  }
  // configure() validates too, and a rejected configuration leaves the old one in force.
  bd::Reference ref(bd::ReferenceParameters{});
  bd::ReferenceParameters bad;
  bad.atol = nan;
  EXPECT_THROW(ref.configure(bad), std::invalid_argument);
  EXPECT_EQ(ref.parameters().atol, 1e-12);
}

TEST(Reference, StepAllocatesNothing) {
#if LIFELINE_COUNT_MALLOC
  const long at_start = g_mallocs.load();
  bd::Reference ref(reference(busy_body()));
  // The counter does count: constructing the integrator allocates CVODE's memory with malloc.
  EXPECT_GT(g_mallocs.load(), at_start);
  bd::State s = bd::initial_state(ref.parameters().body);
  ref.step(s, pattern(0), 0.0, kTick);  // warm: nothing lazily allocated on the first step
  const long before = g_mallocs.load();
  for (long k = 1; k < 200; ++k) ref.step(s, pattern(k), static_cast<double>(k) * kTick, kTick);
  ref.configure(reference(busy_body(), 1e-8));
  for (long k = 200; k < 300; ++k) ref.step(s, pattern(k), static_cast<double>(k) * kTick, kTick);
  EXPECT_EQ(g_mallocs.load(), before);
#else
  GTEST_SKIP() << "malloc belongs to the sanitizer in this build";
#endif
}

}  // namespace
