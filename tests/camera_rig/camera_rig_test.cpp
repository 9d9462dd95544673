// camera_rig: each axis's small-step response against the closed-form second-order solution
// of (CL) (pointwise, rise time, overshoot, settling), voltage saturation on a large step, the
// hard stops, independence from the macro-step, no allocation per step, and validation.
// omega_n and zeta are derived here from the ODE's coefficients, not from the model's
// natural_frequency() / damping_ratio(), which are checked against them.
#include "camera_rig.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "allocation_counter.h"

namespace cr = lifeline::camera_rig;

namespace {

using cr::kAxisCount;
using cr::kDeg;

// (CL) as J theta'' + c theta' + k theta = k theta_d, written out from (M1), (M2), (C1).
struct SecondOrder {
  double omega_n = 0.0;
  double zeta = 0.0;
};

SecondOrder closed_loop(const cr::Parameters& p) {
  const double c = p.b + p.K_t * p.K_e / p.R + p.K_t * p.K_d / p.R;  // N m s/rad
  const double k = p.K_t * p.K_p / p.R;                              // N m/rad
  return {std::sqrt(k / p.J), c / (2.0 * std::sqrt(k * p.J))};
}

// The underdamped unit-step response of (CL) from rest at 0.
double unit_step(const SecondOrder& s, double t) {
  const double root = std::sqrt(1.0 - s.zeta * s.zeta);
  const double wd = s.omega_n * root;
  return 1.0 -
         std::exp(-s.zeta * s.omega_n * t) * (std::cos(wd * t) + s.zeta / root * std::sin(wd * t));
}

// Root of f on [a, b] where f(a) and f(b) differ in sign.
double bisect(const std::function<double(double)>& f, double a, double b) {
  const bool fa_negative = f(a) < 0.0;
  for (int i = 0; i < 200 && b - a > 1e-13; ++i) {
    const double m = 0.5 * (a + b);
    ((f(m) < 0.0) == fa_negative ? a : b) = m;
  }
  return 0.5 * (a + b);
}

// The closed forms the simulation is checked against.
struct Figures {
  double rise = 0.0;       // s, 10 % to 90 %
  double overshoot = 0.0;  // fraction of the step
  double settling = 0.0;   // s, last time outside +-2 %
};

Figures analytic_figures(const SecondOrder& s) {
  const double root = std::sqrt(1.0 - s.zeta * s.zeta);
  const double t_peak = std::numbers::pi / (s.omega_n * root);  // monotonic rise before it
  auto crossing = [&](double level) {
    return bisect([&](double t) { return unit_step(s, t) - level; }, 0.0, t_peak);
  };
  Figures f;
  f.rise = crossing(0.9) - crossing(0.1);
  f.overshoot = std::exp(-std::numbers::pi * s.zeta / root);
  // |y - 1| <= e^(-zeta omega_n t) / root: past this envelope time the response is inside the
  // band for good; walk back from it to the last exit and refine.
  const double t_env = std::log(1.0 / (0.02 * root)) / (s.zeta * s.omega_n);
  auto outside = [&](double t) { return std::abs(unit_step(s, t) - 1.0) - 0.02; };
  double t = t_env;
  const double dt = 1e-5;
  while (t > 0.0 && outside(t) < 0.0) t -= dt;
  f.settling = bisect(outside, t, t + dt);
  return f;
}

// A sampled response of one axis.
struct Trace {
  std::vector<double> t, theta, U;
};

// Level crossing by linear interpolation between samples, searching from index `from`.
double crossing_time(const Trace& tr, double level, std::size_t from = 1) {
  for (std::size_t i = std::max<std::size_t>(from, 1); i < tr.t.size(); ++i) {
    if ((tr.theta[i - 1] - level) * (tr.theta[i] - level) <= 0.0 && tr.theta[i] != level) {
      const double a = (level - tr.theta[i - 1]) / (tr.theta[i] - tr.theta[i - 1]);
      return tr.t[i - 1] + a * (tr.t[i] - tr.t[i - 1]);
    }
    if (tr.theta[i] == level) return tr.t[i];
  }
  return std::numeric_limits<double>::quiet_NaN();
}

Figures measured_figures(const Trace& tr, double step) {
  Figures f;
  f.rise = crossing_time(tr, 0.9 * step) - crossing_time(tr, 0.1 * step);
  f.overshoot = *std::max_element(tr.theta.begin(), tr.theta.end()) / step - 1.0;
  std::size_t last_out = 0;
  for (std::size_t i = 0; i < tr.t.size(); ++i)
    if (std::abs(tr.theta[i] - step) > 0.02 * step) last_out = i;
  const double band = tr.theta[last_out] > step ? 1.02 * step : 0.98 * step;
  f.settling = crossing_time(tr, band, last_out + 1);
  return f;
}

// Steps the rig from rest with the inputs held, recording axis `axis` every h until t_end.
Trace run(const cr::Parameters& p, const cr::Inputs& u, int axis, double h, double t_end,
          cr::State* end = nullptr) {
  cr::State s = cr::initial_state(p);
  Trace tr;
  const auto n = static_cast<long>(std::llround(t_end / h));
  for (long k = 0; k <= n; ++k) {
    if (k > 0) cr::step(p, s, u, h);
    tr.t.push_back(static_cast<double>(k) * h);
    tr.theta.push_back(s.theta[axis]);
    tr.U.push_back(cr::voltages(p, s, u)[axis]);
  }
  if (end) *end = s;
  return tr;
}

// A second, lightly damped design (zeta = 0.5) where the overshoot is large and the 2 % settling
// time is set by the first undershoot, not by the rise: a sharper test of the same formulas.
cr::Parameters light_damping() {
  cr::Parameters p;
  p.K_d = 0.98;  // c = 1e-3 + 0.01 + 0.2 * 0.98 / 4 = 0.06 = 2 * 0.5 * 2e-3 * 30
  return p;
}

TEST(ClosedLoop, DefaultsAreTheDocumentedDesign) {
  const cr::Parameters p;
  const SecondOrder s = closed_loop(p);
  EXPECT_NEAR(s.omega_n, 30.0, 1e-12);
  EXPECT_NEAR(s.zeta, 0.8, 1e-12);
  EXPECT_NEAR(cr::natural_frequency(p), s.omega_n, 1e-12);
  EXPECT_NEAR(cr::damping_ratio(p), s.zeta, 1e-12);
  const SecondOrder l = closed_loop(light_damping());
  EXPECT_NEAR(l.omega_n, 30.0, 1e-12);
  EXPECT_NEAR(l.zeta, 0.5, 1e-12);
  EXPECT_NEAR(cr::damping_ratio(light_damping()), l.zeta, 1e-12);
  // The inductance argument of the header: L/R well under the mechanical time constant.
  const double tau_mech = p.J * p.R / (p.K_t * p.K_e);
  EXPECT_NEAR(tau_mech, 0.2, 1e-12);
}

struct StepCase {
  const char* name;
  cr::Parameters params;
  int axis;
};

class SmallStep : public ::testing::TestWithParam<StepCase> {};

// A 0.1 rad step: K_p 0.1 = 3.6 V, far from U_max, so (CL) holds exactly.
TEST_P(SmallStep, MatchesTheClosedFormResponse) {
  const StepCase& c = GetParam();
  const cr::Parameters& p = c.params;
  const SecondOrder s = closed_loop(p);
  constexpr double kStep = 0.1;
  constexpr double kSample = 1e-4;  // s: fine enough for the peak and the crossings
  cr::Inputs u;
  u.desired[c.axis] = kStep;
  cr::State end;
  const Trace tr = run(p, u, c.axis, kSample, 0.6, &end);

  double worst = 0.0, worst_U = 0.0;
  for (std::size_t i = 0; i < tr.t.size(); ++i) {
    worst = std::max(worst, std::abs(tr.theta[i] - kStep * unit_step(s, tr.t[i])));
    worst_U = std::max(worst_U, std::abs(tr.U[i]));
  }
  // RK4 at 0.1 ms (omega_n h = 3e-3) is exact to far below this, so it can be tight: leaving b
  // out (1 % of the damping) would show as 5e-4 rad, a 0.1 % error in any coefficient as 1e-5.
  EXPECT_LT(worst, 1e-7) << "largest |theta - closed form| over 0.6 s";
  // The same at the default sub-step, as a master at 100 Hz would run it: 1 ms RK4 sub-steps.
  const Trace coarse = run(p, u, c.axis, 1e-2, 0.6);
  double worst_coarse = 0.0;
  for (std::size_t i = 0; i < coarse.t.size(); ++i)
    worst_coarse =
        std::max(worst_coarse, std::abs(coarse.theta[i] - kStep * unit_step(s, coarse.t[i])));
  EXPECT_LT(worst_coarse, 1e-6) << "largest |theta - closed form| in 10 ms macro-steps";
  EXPECT_LT(worst_U, p.U_max);                 // unsaturated throughout
  EXPECT_NEAR(worst_U, p.K_p * kStep, 1e-12);  // the first instant: the rings at rest at 0

  // The other rings are not disturbed.
  for (int j = 0; j < kAxisCount; ++j) {
    if (j == c.axis) continue;
    EXPECT_EQ(end.theta[j], 0.0);
    EXPECT_EQ(end.rate[j], 0.0);
  }

  const Figures a = analytic_figures(s);
  const Figures m = measured_figures(tr, kStep);
  std::printf("[ %s %s ] max |theta - closed form| %.2g rad (0.1 ms steps), %.2g rad (10 ms)\n",
              c.name, cr::kAxisNames[c.axis], worst, worst_coarse);
  std::printf(
      "[ %s %s ] omega_n %.4g rad/s zeta %.4g: rise %.6f s (closed form %.6f, "
      "textbook (1 - 0.4167 z + 2.917 z^2)/w_n %.6f), overshoot %.6f %% (e^(-pi z/sqrt(1-z^2)) "
      "%.6f %%), 2 %% settling %.6f s (closed form %.6f, envelope bound %.6f, 4/(z w_n) "
      "%.6f)\n",
      c.name, cr::kAxisNames[c.axis], s.omega_n, s.zeta, m.rise, a.rise,
      (1.0 - 0.4167 * s.zeta + 2.917 * s.zeta * s.zeta) / s.omega_n, 100.0 * m.overshoot,
      100.0 * a.overshoot, m.settling, a.settling,
      std::log(1.0 / (0.02 * std::sqrt(1.0 - s.zeta * s.zeta))) / (s.zeta * s.omega_n),
      4.0 / (s.zeta * s.omega_n));
  EXPECT_NEAR(m.rise, a.rise, 1e-6);
  EXPECT_NEAR(m.overshoot, a.overshoot, 1e-6);
  EXPECT_NEAR(m.settling, a.settling, 1e-6);
}

std::vector<StepCase> step_cases() {
  std::vector<StepCase> cases;
  for (int axis = 0; axis < kAxisCount; ++axis) {
    cases.push_back({"default", cr::Parameters{}, axis});
    cases.push_back({"light", light_damping(), axis});
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(EachAxis, SmallStep, ::testing::ValuesIn(step_cases()),
                         [](const ::testing::TestParamInfo<StepCase>& param) {
                           return std::string(param.param.name) + "_" +
                                  cr::kAxisNames[param.param.axis];
                         });

// A 1 rad step asks for K_p 1 = 36 V: the supply clips it to 12 V for the first 40 ms, so the
// ring accelerates at most at K_t U_max / (R J) = 300 rad/s^2 and lags the linear response of
// (CL) all the way to its peak; then (CL) takes over and it settles without steady-state error.
// (Not a smaller overshoot: the derivative on the rate brakes the faster-arriving ring as hard.)
TEST(LargeStep, SaturatesTheVoltageAndIsSlowerThanLinear) {
  const cr::Parameters p;
  const SecondOrder s = closed_loop(p);
  constexpr double kStep = 1.0;  // the saturated peak, 1.014 rad, is inside roll's 1.047 rad stop
  const double t_peak = std::numbers::pi / (s.omega_n * std::sqrt(1.0 - s.zeta * s.zeta));
  // The fastest the ring can turn on U_max: J theta'' = 0 in (M1)-(M2).
  const double top_speed = p.K_t * p.U_max / (p.R * p.b + p.K_t * p.K_e);
  for (int axis = 0; axis < kAxisCount; ++axis) {
    SCOPED_TRACE(cr::kAxisNames[axis]);
    cr::Inputs u;
    u.desired[axis] = kStep;
    cr::State end;
    const Trace tr = run(p, u, axis, 1e-3, 1.5, &end);
    Trace linear;
    double largest_U = 0.0;
    long saturated = 0;
    for (std::size_t i = 0; i < tr.t.size(); ++i) {
      linear.t.push_back(tr.t[i]);
      linear.theta.push_back(kStep * unit_step(s, tr.t[i]));
      largest_U = std::max(largest_U, std::abs(tr.U[i]));
      if (std::abs(tr.U[i]) == p.U_max) ++saturated;
      if (tr.t[i] > 0.0 && tr.t[i] <= t_peak) {
        EXPECT_LT(tr.theta[i], linear.theta[i]) << "at t = " << tr.t[i];
      }
    }
    EXPECT_EQ(largest_U, p.U_max);
    EXPECT_GT(saturated, 20);  // ms: more than an instant
    const double lag10 = crossing_time(tr, 0.1) - crossing_time(linear, 0.1);
    const double lag50 = crossing_time(tr, 0.5) - crossing_time(linear, 0.5);
    const double lag90 = crossing_time(tr, 0.9) - crossing_time(linear, 0.9);
    std::printf(
        "[ large %s ] 1 rad: %ld ms at U_max; 10 / 50 / 90 %% reached %.4f / %.4f / "
        "%.4f s later than linear (linear at %.4f / %.4f / %.4f s)\n",
        cr::kAxisNames[axis], saturated, lag10, lag50, lag90, crossing_time(linear, 0.1),
        crossing_time(linear, 0.5), crossing_time(linear, 0.9));
    EXPECT_GT(lag10, 5e-3);
    EXPECT_GT(lag50, 5e-3);
    EXPECT_GT(lag90, 5e-3);
    EXPECT_NEAR(end.theta[axis], kStep, 1e-6);
    EXPECT_LT(std::abs(end.rate[axis]), 1e-5);
    cr::State probe = cr::initial_state(p);
    for (int k = 0; k < 1500; ++k) {
      cr::step(p, probe, u, 1e-3);
      ASSERT_LT(std::abs(probe.rate[axis]), top_speed);
      ASSERT_LE(std::abs(cr::voltages(p, probe, u)[axis]), p.U_max);
    }
  }
}

// Commanded past a stop, each ring comes to rest exactly on it and stays, pushing with U_max;
// commanded back, it leaves the stop and returns. Both sides.
TEST(Stops, HoldAndRelease) {
  const cr::Parameters p;
  EXPECT_DOUBLE_EQ(p.limit[cr::kYaw], 170.0 * kDeg);
  EXPECT_DOUBLE_EQ(p.limit[cr::kPitch], 80.0 * kDeg);
  EXPECT_DOUBLE_EQ(p.limit[cr::kRoll], 60.0 * kDeg);
  for (int axis = 0; axis < kAxisCount; ++axis) {
    for (double side : {1.0, -1.0}) {
      SCOPED_TRACE(std::string(cr::kAxisNames[axis]) + (side > 0 ? " +" : " -"));
      const double limit = p.limit[axis];
      cr::State s = cr::initial_state(p);
      cr::Inputs u;
      u.desired[axis] = side * (limit + 0.5);
      for (int k = 0; k < 200; ++k) {  // 2 s in 10 ms steps
        cr::step(p, s, u, 0.01);
        ASSERT_LE(std::abs(s.theta[axis]), limit);
      }
      EXPECT_EQ(s.theta[axis], side * limit);
      EXPECT_EQ(s.rate[axis], 0.0);
      EXPECT_EQ(cr::voltages(p, s, u)[axis], side * p.U_max);  // stalled against the stop
      u.desired[axis] = 0.0;
      cr::step(p, s, u, 0.01);
      EXPECT_LT(std::abs(s.theta[axis]), limit);
      for (int k = 0; k < 200; ++k) cr::step(p, s, u, 0.01);
      EXPECT_NEAR(s.theta[axis], 0.0, 1e-6);
    }
  }
}

// The same run in macro-steps of 0.5, 1, 2.5, 8 and 10 ms (sub-steps of 0.5, 1, 0.83, 1 and
// 1 ms) agrees on a common 40 ms grid: a small step, a saturating one and one into a stop.
TEST(MacroStep, DoesNotChangeTheResult) {
  const cr::Parameters p;
  cr::Inputs u;
  u.desired = {0.1, -0.9, 1.3};  // roll's stop at 1.047 rad
  const std::vector<double> macro = {1e-3, 5e-4, 2.5e-3, 8e-3, 1e-2};
  constexpr double kGrid = 0.04;
  constexpr int kPoints = 20;  // 0.8 s
  std::vector<std::vector<cr::State>> runs;
  for (double h : macro) {
    cr::State s = cr::initial_state(p);
    std::vector<cr::State> at;
    const auto per_point = std::llround(kGrid / h);
    for (int g = 0; g < kPoints; ++g) {
      for (long long k = 0; k < per_point; ++k) cr::step(p, s, u, h);
      at.push_back(s);
    }
    runs.push_back(at);
  }
  double worst = 0.0;
  for (std::size_t r = 1; r < runs.size(); ++r)
    for (int g = 0; g < kPoints; ++g)
      for (int i = 0; i < kAxisCount; ++i)
        worst = std::max(worst, std::abs(runs[r][g].theta[i] - runs[0][g].theta[i]));
  std::printf("[ macro-step ] largest difference from the 1 ms run: %.3g rad\n", worst);
  // The stop and the clip are kinks that RK4 crosses at first order in the sub-step; 1e-5 rad
  // (2e-3 deg) is that sub-step error, and far below anything the eye sees.
  EXPECT_LT(worst, 1e-5);
  // Same sub-step, same numbers: 1 ms and 10 ms macro-steps both integrate in 1 ms sub-steps.
  for (int g = 0; g < kPoints; ++g)
    for (int i = 0; i < kAxisCount; ++i)
      EXPECT_NEAR(runs[4][g].theta[i], runs[0][g].theta[i], 1e-12);
}

TEST(Step, AllocatesNothing) {
  const cr::Parameters p;
  cr::State s = cr::initial_state(p);
  cr::Inputs u;
  u.desired = {0.5, -2.0, 0.05};  // saturating, into a stop, linear
  cr::step(p, s, u, 0.01);
  const auto before = lifeline::testing::allocation_count();
  double sum = 0.0;
  for (int k = 0; k < 500; ++k) {
    cr::step(p, s, u, 0.01);
    sum += cr::voltages(p, s, u)[0];
  }
  EXPECT_EQ(lifeline::testing::allocation_count(), before);
  EXPECT_TRUE(std::isfinite(sum));
}

// A tracker that drops out (NaN head angle) stops the ring where it is instead of poisoning it.
TEST(Inputs, NonFiniteDesiredHoldsTheRing) {
  const cr::Parameters p;
  cr::State s = cr::initial_state(p);
  cr::Inputs u;
  u.desired[cr::kPitch] = 0.3;
  for (int k = 0; k < 5; ++k) cr::step(p, s, u, 0.01);  // moving
  ASSERT_GT(s.rate[cr::kPitch], 0.1);
  u.desired[cr::kPitch] = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 100; ++k) cr::step(p, s, u, 0.01);
  EXPECT_TRUE(std::isfinite(s.theta[cr::kPitch]));
  EXPECT_LT(std::abs(s.rate[cr::kPitch]), 1e-6);  // damped to rest
  EXPECT_TRUE(std::isfinite(cr::voltages(p, s, u)[cr::kPitch]));
}

TEST(Step, SubstepCount) {
  cr::Parameters p;
  EXPECT_EQ(cr::substep_count(p, 1e-3), 1);
  EXPECT_EQ(cr::substep_count(p, 1e-2), 10);
  EXPECT_EQ(cr::substep_count(p, 2.5e-3), 3);
  EXPECT_EQ(cr::substep_count(p, 1e-4), 1);
  EXPECT_EQ(cr::substep_count(p, 0.0), 0);
  EXPECT_EQ(cr::substep_count(p, -1.0), 0);
  EXPECT_EQ(cr::substep_count(p, std::numeric_limits<double>::quiet_NaN()), 0);
  p.max_step = 0.1;
  EXPECT_EQ(cr::substep_count(p, 0.3), 3);  // 0.3 / 0.1 = 3.0000000000000004
}

TEST(Validate, NamesTheBadParameter) {
  auto message = [](const cr::Parameters& p) -> std::string {
    try {
      cr::validate(p);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message(cr::Parameters{}), "");
  struct Bad {
    const char* name;
    std::function<void(cr::Parameters&)> spoil;
  };
  const std::vector<Bad> bad = {
      {"R", [](cr::Parameters& p) { p.R = 0.0; }},
      {"K_t", [](cr::Parameters& p) { p.K_t = -1.0; }},
      {"K_e", [](cr::Parameters& p) { p.K_e = std::nan(""); }},
      {"J", [](cr::Parameters& p) { p.J = 0.0; }},
      {"b", [](cr::Parameters& p) { p.b = -1e-3; }},
      {"K_p", [](cr::Parameters& p) { p.K_p = 0.0; }},
      {"K_d", [](cr::Parameters& p) { p.K_d = -0.1; }},
      {"U_max", [](cr::Parameters& p) { p.U_max = std::numeric_limits<double>::infinity(); }},
      {"limit.yaw", [](cr::Parameters& p) { p.limit[cr::kYaw] = 4.0; }},
      {"limit.roll", [](cr::Parameters& p) { p.limit[cr::kRoll] = 0.0; }},
      {"max_step", [](cr::Parameters& p) { p.max_step = 0.0; }},
  };
  for (const Bad& b : bad) {
    cr::Parameters p;
    b.spoil(p);
    EXPECT_EQ(message(p).rfind(std::string(b.name) + " must be", 0), 0u)
        << b.name << ": " << message(p);
    EXPECT_THROW(cr::initial_state(p), std::invalid_argument);
  }
  EXPECT_EQ(message(cr::Parameters{.b = 0.0, .K_d = 0.0}), "");  // zero friction, P only: fine
}

}  // namespace
