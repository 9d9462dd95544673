// What one macro-step costs, from the model alone up to the whole drill:
//   BM_BodyModelStep/<integrator>  the body model called directly (10 ms, 1 ms sub-steps)
//   BM_BodyThroughFmi              the same step through the FMU: SetReal, DoStep, GetReal
//   BM_DrillMacroStep              the default drill, three FMUs, Gauss-Seidel, per step
//   BM_DrillRun                    the whole `lifeline run` of it (run_scenario), per run
// Run: build/release/bin/macro_step_bench --benchmark_repetitions=5
//      --benchmark_report_aggregates_only=true
// and compare medians within one run: the ratio BodyThroughFmi / BodyModelStep is the FMI
// overhead, DrillMacroStep / BodyThroughFmi the cost of the rest of the master.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <vector>

#include "body_dynamics.h"
#include "co_simulation.h"
#include "fmu.h"
#include "run.h"
#include "scenario.h"
#include "wiring.h"

namespace bd = lifeline::body_dynamics;
using namespace lifeline::master;

static void BM_BodyModelStep(benchmark::State& state) {
  bd::Parameters p;
  p.integrator = state.range(0) ? bd::Integrator::rk4 : bd::Integrator::semi_implicit_euler;
  p.omega0 = {0.17, 0.17, 0.0};
  bd::State s = bd::initial_state(p);
  bd::Inputs u;
  u.torque = {2.0, 0.0, -2.0};
  for (auto _ : state) {
    bd::step(p, s, u, 0.01);
    benchmark::DoNotOptimize(s);
  }
  state.SetLabel(state.range(0) ? "rk4" : "semi_implicit_euler");
}
BENCHMARK(BM_BodyModelStep)->Arg(0)->Arg(1);

static void BM_BodyThroughFmi(benchmark::State& state) {
  auto fmu = Fmu::load(std::filesystem::path(LIFELINE_FMU_DIR) / "body_dynamics.fmu");
  FmuInstance body(fmu, "body", [](const FmuLogMessage&) {});
  const auto& md = fmu->description();
  std::vector<fmi2ValueReference> in, out;
  for (const char* n : {"force.x", "force.y", "force.z", "torque.x", "torque.y", "torque.z"})
    in.push_back(md.find(n)->vr);
  for (const auto& v : md.variables)
    if (v.causality == Causality::output) out.push_back(v.vr);
  body.setup_experiment(0, std::nullopt, std::nullopt);
  body.enter_initialization_mode();
  body.exit_initialization_mode();
  const double u[6] = {0, 0, 0, 2.0, 0, -2.0};
  std::vector<double> y(out.size());
  long k = 0;
  for (auto _ : state) {
    body.set_real(in.data(), in.size(), u);
    body.do_step(static_cast<double>(k) / 100.0, 0.01);
    body.get_real(out.data(), out.size(), y.data());
    ++k;
    benchmark::DoNotOptimize(y.data());
  }
}
BENCHMARK(BM_BodyThroughFmi);

static void BM_DrillMacroStep(benchmark::State& state) {
  setenv("LIFELINE_FMU_DIR", LIFELINE_FMU_DIR, 1);
  const Scenario scenario =
      load_scenario(std::filesystem::path(LIFELINE_SOURCE_DIR) / "scenarios/tumble_arrest.yaml");
  const auto tmp = std::filesystem::temp_directory_path() / "lifeline-bench";
  std::filesystem::create_directories(tmp);
  std::int64_t steps = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Plan plan = plan_scenario(scenario, LIFELINE_FMU_DIR);
    attach_drill(plan, scenario, tmp / "drill.json");
    CoSimulation sim(scenario, plan, [](const FmuLogMessage&) {});
    sim.initialize();
    ResultWriter results(tmp / "results.csv", sim.column_names());
    state.ResumeTiming();
    const RunSummary s = sim.run(results, {}, {});
    steps += s.steps_done;
  }
  state.counters["macro_steps"] = benchmark::Counter(
      static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  std::filesystem::remove_all(tmp);
}
BENCHMARK(BM_DrillMacroStep)->Unit(benchmark::kMillisecond);

static void BM_DrillRun(benchmark::State& state) {
  setenv("LIFELINE_FMU_DIR", LIFELINE_FMU_DIR, 1);
  const auto tmp = std::filesystem::temp_directory_path() / "lifeline-bench-run";
  RunRequest request;
  request.scenario_file =
      std::filesystem::path(LIFELINE_SOURCE_DIR) / "scenarios/tumble_arrest.yaml";
  request.output_dir = tmp;
  request.log_level = "warn";
  for (auto _ : state) {
    const RunResult r = run_scenario(request);
    if (r.exit_code != 0) state.SkipWithError("the drill did not pass");
  }
  std::filesystem::remove_all(tmp);
}
BENCHMARK(BM_DrillRun)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
