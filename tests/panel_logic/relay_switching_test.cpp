// The relay attitude hold (13) in closed loop with two integrations of the same body, (8) and (9):
// the fast body (body_dynamics, RK4 at 1 ms sub-steps) and the CVODE reference (body_reference,
// rtol 1e-10). A 10 deg/s two-axis tumble is arrested with attitude hold; panel_logic's commands
// are computed from the sensed state every 10 ms macro-step and held over it (zero-order hold),
// as the master does. The switching sequences, (time, torque.x, torque.y, torque.z) at every
// change of command, must be identical over 60 s: same ticks, same torques.
//
// Why identical is the right expectation, and checked rather than assumed: the relay decides on
// the sampled rate omega_i(t_k) against the dead zone +-eps. Two integrations that have taken the
// same decisions so far differ at t_k only by their integration errors, d_k = max_i |omega_i^a -
// omega_i^b|. If d_k is below the margin m_k = min_i ||omega_i| - eps| of that sample, both take
// the same decision at t_k. The test measures both along the run: min_k (m_k - d_k) > 0 proves
// the sequences equal by this argument, independent of luck; it also reports the tightest tick.
// Semi-implicit Euler (first order, an error ~1e3 times larger) is compared the same way, and
// how many of its switches agree is reported.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "attitude_hold_loop.h"
#include "body_dynamics.h"
#include "body_reference.h"
#include "panel_logic.h"

namespace bd = lifeline::body_dynamics;
namespace pl = lifeline::panel_logic;

namespace {

using Vec3 = Eigen::Vector3d;

constexpr double kTick = 0.01;  // s, the control period and macro-step
constexpr long kTicks = 6000;   // 60 s

struct Switch {
  long tick;    // the command holds from t = tick * kTick
  Vec3 torque;  // N m, LCS
  bool operator==(const Switch&) const = default;
};

struct LoopRun {
  std::vector<Switch> switches;
  std::vector<Vec3> omega;  // sensed at every tick, before the command
  double wall_seconds = 0;
};

using lifeline::testing::tumbling_body;

// The loop of the master, written out: sense at t_k, command, commit, step the body to t_k+1;
// every command is checked and every change of torque kept.
template <class StepBody>
LoopRun run_loop(const bd::Parameters& body, StepBody&& step_body) {
  LoopRun out;
  Vec3 held = Vec3::Zero();
  const auto start = std::chrono::steady_clock::now();
  lifeline::testing::run_attitude_hold(body, kTicks, kTick, step_body,
                                       [&](long k, const pl::Commands& c, const bd::State& x) {
                                         EXPECT_TRUE(c.aah_active) << k;
                                         EXPECT_EQ(c.force, Vec3::Zero()) << k;
                                         out.omega.push_back(x.omega);
                                         if (c.torque != held)
                                           out.switches.push_back({k, c.torque});
                                         held = c.torque;
                                       });
  out.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

LoopRun fast_loop(bd::Integrator integrator) {
  bd::Parameters p = tumbling_body();
  p.integrator = integrator;
  p.max_step = 1e-3;
  return run_loop(p, [&](bd::State& x, const bd::Inputs& u, double) { bd::step(p, x, u, kTick); });
}

struct ReferenceRun {
  LoopRun loop;
  bd::CvodeCounters counters;
};

ReferenceRun reference_loop() {
  bd::ReferenceParameters rp;  // rtol 1e-10, atol 1e-12
  rp.body = tumbling_body();
  bd::Reference ref(rp);
  ReferenceRun r;
  r.loop = run_loop(rp.body,
                    [&](bd::State& x, const bd::Inputs& u, double t) { ref.step(x, u, t, kTick); });
  r.counters = ref.totals();
  return r;
}

// The decision margin of a sample: how far each rate is from the relay's thresholds +-eps.
double margin(const Vec3& omega, double eps) {
  double m = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) m = std::min(m, std::abs(std::abs(omega[i]) - eps));
  return m;
}

struct Agreement {
  long common_prefix = 0;    // switches identical from the start
  long exact = 0;            // switches of a found in b at the same tick, same torque
  long within_one_tick = 0;  // ... or one tick earlier or later
  double worst_slack = 0;    // min_k (m_k - d_k) while the commands agree
  long worst_tick = -1;
  double max_difference = 0;  // max_k d_k while the commands agree
};

Agreement compare(const LoopRun& a, const LoopRun& b, double eps) {
  Agreement g;
  while (g.common_prefix < static_cast<long>(std::min(a.switches.size(), b.switches.size())) &&
         a.switches[g.common_prefix] == b.switches[g.common_prefix])
    ++g.common_prefix;
  for (const Switch& s : a.switches) {
    const auto same = [&](long dt) {
      return std::find(b.switches.begin(), b.switches.end(), Switch{s.tick + dt, s.torque}) !=
             b.switches.end();
    };
    if (same(0)) ++g.exact;
    if (same(0) || same(-1) || same(1)) ++g.within_one_tick;
  }
  // Along the common history: up to the first tick where the sequences part.
  const long last = g.common_prefix < static_cast<long>(a.switches.size())
                        ? a.switches[g.common_prefix].tick
                        : kTicks;
  const long last_b = g.common_prefix < static_cast<long>(b.switches.size())
                          ? b.switches[g.common_prefix].tick
                          : kTicks;
  g.worst_slack = std::numeric_limits<double>::infinity();
  for (long k = 0; k < std::min(last, last_b); ++k) {
    const double d = (a.omega[k] - b.omega[k]).cwiseAbs().maxCoeff();
    const double slack = margin(a.omega[k], eps) - d;
    g.max_difference = std::max(g.max_difference, d);
    if (slack < g.worst_slack) {
      g.worst_slack = slack;
      g.worst_tick = k;
    }
  }
  return g;
}

// The tick at which axis i's torque first drops to zero: the end of its arrest burn.
long burn_end(const LoopRun& r, int i) {
  for (const Switch& s : r.switches)
    if (s.tick > 0 && s.torque[i] == 0.0) return s.tick;
  return -1;
}

std::string describe(const Switch& s) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "t = %6.2f s  torque (%+.0f, %+.0f, %+.0f)", s.tick * kTick,
                s.torque.x(), s.torque.y(), s.torque.z());
  return buf;
}

void print_counts(const char* label, const LoopRun& r) {
  std::array<int, 3> per_axis{};
  for (std::size_t j = 0; j < r.switches.size(); ++j) {
    const Vec3 before = j == 0 ? Vec3::Zero() : r.switches[j - 1].torque;
    for (int i = 0; i < 3; ++i) per_axis[i] += r.switches[j].torque[i] != before[i] ? 1 : 0;
  }
  std::printf(
      "[ relay ] %-28s %3zu switching events (per axis x %d, y %d, z %d), last at %.2f s, "
      "final omega (%+.5f, %+.5f, %+.5f) rad/s, %.1f ms wall per simulated s\n",
      label, r.switches.size(), per_axis[0], per_axis[1], per_axis[2],
      r.switches.empty() ? 0.0 : r.switches.back().tick * kTick, r.omega.back().x(),
      r.omega.back().y(), r.omega.back().z(), 1e3 * r.wall_seconds / (kTicks * kTick));
}

TEST(RelaySwitching, FastBodyAndCvodeReferenceSwitchIdentically) {
  const double eps = pl::Parameters{}.aah_deadband;
  const LoopRun rk4 = fast_loop(bd::Integrator::rk4);
  const ReferenceRun cvode = reference_loop();
  print_counts("rk4, 1 ms sub-steps", rk4);
  print_counts("CVODE Adams, rtol 1e-10", cvode.loop);
  std::printf("[ relay ] CVODE: %ld steps, %ld RHS over 60 s (%.1f steps, %.1f RHS per tick)\n",
              cvode.counters.steps, cvode.counters.rhs_evals,
              static_cast<double>(cvode.counters.steps) / kTicks,
              static_cast<double>(cvode.counters.rhs_evals) / kTicks);
  const Agreement g = compare(rk4, cvode.loop, eps);
  std::printf(
      "[ relay ] rk4 vs CVODE: %ld of %zu switches identical from the start; max rate "
      "difference %.2e rad/s; tightest tick %ld (t = %.2f s): margin - difference = %.2e rad/s\n",
      g.common_prefix, rk4.switches.size(), g.max_difference, g.worst_tick, g.worst_tick * kTick,
      g.worst_slack);
  for (const Switch& s : rk4.switches) std::printf("[ relay ]   %s\n", describe(s).c_str());

  // The tumble is really arrested, by switching (otherwise the comparison is empty).
  ASSERT_GE(rk4.switches.size(), 4u);
  EXPECT_LE(rk4.omega.back().cwiseAbs().maxCoeff(), 2.0 * eps);
  // Identical sequences, and identical because the integration error never came near a
  // decision margin (the argument at the top of the file).
  EXPECT_EQ(rk4.switches, cvode.loop.switches);
  EXPECT_GT(g.worst_slack, 0.0);
}

TEST(RelaySwitching, SemiImplicitEulerAgainstTheReference) {
  const double eps = pl::Parameters{}.aah_deadband;
  const LoopRun sie = fast_loop(bd::Integrator::semi_implicit_euler);
  const ReferenceRun cvode = reference_loop();
  print_counts("semi-implicit Euler, 1 ms", sie);
  const Agreement g = compare(cvode.loop, sie, eps);
  std::printf(
      "[ relay ] semi-implicit Euler vs CVODE: %ld of %zu reference switches identical from the "
      "start, %ld at the same tick, %ld within one tick (semi-implicit Euler made %zu); max rate "
      "difference over the common history %.2e rad/s, tightest slack %.2e rad/s at t = %.2f s\n",
      g.common_prefix, cvode.loop.switches.size(), g.exact, g.within_one_tick, sie.switches.size(),
      g.max_difference, g.worst_slack, g.worst_tick * kTick);
  if (g.common_prefix < static_cast<long>(cvode.loop.switches.size())) {
    std::printf("[ relay ]   first difference: reference %s\n",
                describe(cvode.loop.switches[g.common_prefix]).c_str());
    if (g.common_prefix < static_cast<long>(sie.switches.size()))
      std::printf("[ relay ]                     semi-implicit Euler %s\n",
                  describe(sie.switches[g.common_prefix]).c_str());
  }
  // What is defensible for a first-order scheme. During an arrest burn the rate on x or y moves
  // by T h / I_i (>= 2.2e-4 rad/s) per tick, so if the two runs' rates on that axis differ by
  // less than half of that until the burn ends, the first sample inside the dead zone can move
  // by one tick at most: the burns on x and y end within a tick of the reference's. (The
  // difference is measured over the whole burn, including after the z sequences have parted.)
  // torque_z, in contrast, chatters on a rate pushed into the band by the gyroscopic terms at
  // ~1e-4 rad/s per tick and, after the arrest, on rates drifting at ~1e-6 rad/s per tick, where
  // a difference of 1e-6 can move a switch by a tick or more: those are reported, not asserted.
  // And the scheme arrests the tumble all the same.
  const pl::Parameters ctrl;
  const bd::Parameters body = tumbling_body();
  for (int i = 0; i < 2; ++i) {
    const long ref_end = burn_end(cvode.loop, i);
    const long sie_end = burn_end(sie, i);
    ASSERT_GT(ref_end, 0);
    double d = 0.0;
    for (long k = 0; k <= std::max(ref_end, sie_end); ++k)
      d = std::max(d, std::abs(sie.omega[k][i] - cvode.loop.omega[k][i]));
    const double per_tick = ctrl.torque_max[i] * kTick / body.inertia[i];
    std::printf(
        "[ relay ]   arrest burn on axis %c ends at %.2f s (reference) and %.2f s "
        "(semi-implicit Euler); rate difference up to then %.1e rad/s, %.1e of a tick's "
        "change\n",
        "xyz"[i], ref_end * kTick, sie_end * kTick, d, d / per_tick);
    EXPECT_LT(d, 0.5 * per_tick) << "axis " << i;
    EXPECT_LE(std::abs(sie_end - ref_end), 1) << "axis " << i;
  }
  EXPECT_LE(sie.omega.back().cwiseAbs().maxCoeff(), 2.0 * eps);
}

}  // namespace
