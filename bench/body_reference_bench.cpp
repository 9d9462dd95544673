// What the CVODE reference costs against the fast body, per simulated second:
//   BM_TumbleArrest/<body>   60 s of attitude hold (13) arresting a 10 deg/s two-axis tumble,
//                            panel_logic every 10 ms (ZOH), the body stepped 10 ms at a time:
//                            0 = semi-implicit Euler 1 ms, 1 = RK4 1 ms, 2 = CVODE rtol 1e-10,
//                            3 = CVODE rtol 1e-12
//   BM_ReferenceMacroStep/<-log10 rtol>  one 10 ms macro-step of the reference from a fixed
//                            tumbling state with torque on (CVodeReInit + CVode)
// Run: build/release/bin/body_reference_bench --benchmark_repetitions=5
//      --benchmark_report_aggregates_only=true
// and compare medians within one run; "per_sim_s" is wall time per simulated second, "steps"
// and "rhs" CVODE's work per 10 ms macro-step.
#include <benchmark/benchmark.h>

#include <cmath>

#include "attitude_hold_loop.h"
#include "body_dynamics.h"
#include "body_reference.h"
#include "panel_logic.h"

namespace bd = lifeline::body_dynamics;
namespace pl = lifeline::panel_logic;

namespace {

constexpr double kTick = 0.01;
constexpr long kTicks = 6000;

using lifeline::testing::tumbling_body;

template <class StepBody>
void tumble_arrest(const bd::Parameters& body, StepBody&& step_body) {
  benchmark::DoNotOptimize(lifeline::testing::run_attitude_hold(
      body, kTicks, kTick, step_body, [](long, const pl::Commands&, const bd::State&) {}));
}

}  // namespace

static void BM_TumbleArrest(benchmark::State& state) {
  const long which = state.range(0);
  bd::Parameters p = tumbling_body();
  long cvode_steps = 0, cvode_rhs = 0, runs = 0;
  for (auto _ : state) {
    if (which < 2) {
      p.integrator = which == 1 ? bd::Integrator::rk4 : bd::Integrator::semi_implicit_euler;
      tumble_arrest(p,
                    [&](bd::State& x, const bd::Inputs& u, double) { bd::step(p, x, u, kTick); });
    } else {
      state.PauseTiming();
      bd::ReferenceParameters rp;
      rp.body = p;
      rp.rtol = which == 2 ? 1e-10 : 1e-12;
      rp.atol = 1e-2 * rp.rtol;
      bd::Reference ref(rp);
      state.ResumeTiming();
      tumble_arrest(p,
                    [&](bd::State& x, const bd::Inputs& u, double t) { ref.step(x, u, t, kTick); });
      cvode_steps += ref.totals().steps;
      cvode_rhs += ref.totals().rhs_evals;
    }
    ++runs;
  }
  static constexpr const char* kLabels[] = {"semi_implicit_euler 1 ms", "rk4 1 ms",
                                            "cvode adams rtol 1e-10", "cvode adams rtol 1e-12"};
  state.SetLabel(kLabels[which]);
  const double simulated = static_cast<double>(runs) * kTicks * kTick;
  state.counters["per_sim_s"] =
      benchmark::Counter(simulated, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  if (which >= 2) {
    state.counters["steps"] =
        static_cast<double>(cvode_steps) / (static_cast<double>(runs) * kTicks);
    state.counters["rhs"] = static_cast<double>(cvode_rhs) / (static_cast<double>(runs) * kTicks);
  }
}
BENCHMARK(BM_TumbleArrest)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

static void BM_ReferenceMacroStep(benchmark::State& state) {
  bd::ReferenceParameters rp;
  rp.body = tumbling_body();
  rp.rtol = std::pow(10.0, -static_cast<double>(state.range(0)));
  rp.atol = 1e-2 * rp.rtol;
  bd::Reference ref(rp);
  const bd::State start = bd::initial_state(rp.body);
  const bd::Inputs u{Eigen::Vector3d::Zero(), Eigen::Vector3d(-2.0, -2.0, 2.0)};
  for (auto _ : state) {
    bd::State x = start;
    ref.step(x, u, 0.0, kTick);
    benchmark::DoNotOptimize(x);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["steps"] = static_cast<double>(ref.totals().steps) / n;
  state.counters["rhs"] = static_cast<double>(ref.totals().rhs_evals) / n;
}
BENCHMARK(BM_ReferenceMacroStep)->Arg(8)->Arg(10)->Arg(12);

BENCHMARK_MAIN();
