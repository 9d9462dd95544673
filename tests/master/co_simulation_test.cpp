// The master against independent answers: closed-form exponential decay through Jacobi and
// Gauss-Seidel (whose one-step delay is a property of the algorithm, not of a bug), rate
// dividers, the ordering derived from the graph, every kind of wiring error with its
// message, and a component failure that keeps the results recorded before it.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "allocation_counter.h"
#include "co_simulation.h"
#include "drill_report.h"
#include "processes.h"
#include "run.h"
#include "scenario.h"
#include "scratch_dir.h"
#include "test_files.h"
#include "wiring.h"

namespace fs = std::filesystem;
using namespace lifeline::master;

using lifeline::testing::allocation_count;
using lifeline::testing::lines;
using lifeline::testing::read_csv;
using lifeline::testing::slurp;

namespace {

class Master : public lifeline::testing::ScratchDirTest {
 protected:
  Plan plan(const fs::path& file, Scenario& s) {
    s = load_scenario(file);
    return plan_scenario(s, LIFELINE_FMU_DIR);
  }
  // The message of the ScenarioError that planning (and initialising) the file throws.
  std::string error_of(const std::string& text) {
    const fs::path file = write("s.yaml", text);
    try {
      Scenario s;
      Plan p = plan(file, s);
      CoSimulation sim(s, p, [](const FmuLogMessage&) {});
      sim.initialize();
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "no error";
  }
  // Runs a scenario in-process to its end and returns the CSV rows.
  std::vector<std::vector<double>> run(const std::string& text, RunSummary* out = nullptr) {
    Scenario s;
    Plan p = plan(write("s.yaml", text), s);
    CoSimulation sim(s, p, [](const FmuLogMessage&) {});
    sim.initialize();
    RunSummary summary;
    {
      ResultWriter results(dir_ / "results.csv", sim.column_names());
      summary = sim.run(results, {}, {});
    }
    if (out) *out = summary;
    return read_csv(dir_ / "results.csv", nullptr);
  }
};

const char* kChain = R"(scenario: chain
time: {stop: 1, step: 0.1}
algorithm: ALGO
components:
  decay: {fmu: exp_decay, parameters: {k: 2.0, x0: 3.0}}
  copy: {fmu: feedthrough}
connections:
  - {from: decay.x, to: copy.u_real}
record: {variables: [decay.x, copy.y_real]}
)";

std::string with(std::string text, const std::string& key, const std::string& value) {
  text.replace(text.find(key), key.size(), value);
  return text;
}

TEST_F(Master, GaussSeidelFeedsTheFreshOutputDownstream) {
  // decay steps first (it feeds copy), so copy sees x(t_{n+1}) within the same macro-step.
  const auto rows = run(with(kChain, "ALGO", "gauss_seidel"));
  ASSERT_EQ(rows.size(), 11u);
  for (const auto& r : rows) {
    EXPECT_NEAR(r[1], 3.0 * std::exp(-2.0 * r[0]), 1e-12) << "t = " << r[0];
    EXPECT_EQ(r[2], r[1]) << "t = " << r[0];
  }
}

TEST_F(Master, JacobiDelaysEveryConnectionByOneMacroStep) {
  // Everyone steps on the outputs of the last communication point (REFERENCE 1.4).
  const auto rows = run(with(kChain, "ALGO", "jacobi"));
  ASSERT_EQ(rows.size(), 11u);
  for (size_t n = 1; n < rows.size(); ++n) {
    EXPECT_NEAR(rows[n][1], 3.0 * std::exp(-2.0 * rows[n][0]), 1e-12);
    EXPECT_EQ(rows[n][2], rows[n - 1][1]) << "t = " << rows[n][0];
  }
}

TEST_F(Master, TimeIsExactIntegerNanoseconds) {
  // 0.1 s steps accumulated in floating point would drift; counted in ns they do not.
  const auto rows = run(with(kChain, "ALGO", "jacobi"));
  std::ifstream in(dir_ / "results.csv");
  std::string line, times;
  std::getline(in, line);
  while (std::getline(in, line)) times += line.substr(0, line.find(',')) + " ";
  EXPECT_EQ(times, "0 0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9 1 ");
}

TEST_F(Master, RateDividerStepsEveryKthMacroStepWithKTimesTheStep) {
  const std::string text = R"(scenario: divided
time: {stop: 1.2, step: 0.1}
components:
  slow: {fmu: exp_decay, rate: 4, parameters: {k: 1.0, x0: 1.0}}
  fast: {fmu: exp_decay, parameters: {k: 1.0, x0: 1.0}}
record: {variables: [slow.x, fast.x]}
)";
  RunSummary summary;
  const auto rows = run(text, &summary);
  ASSERT_EQ(rows.size(), 13u);
  for (size_t n = 0; n < rows.size(); ++n) {
    // slow stepped at n = 0, 4, 8 over 0.4 s, so after macro-step n it stands at
    // t = 0.4 * ceil(n / 4).
    const double t_slow = 0.4 * std::ceil(static_cast<double>(n) / 4.0);
    EXPECT_NEAR(rows[n][1], std::exp(-t_slow), 1e-12) << n;
    EXPECT_NEAR(rows[n][2], std::exp(-rows[n][0]), 1e-12) << n;
  }
  EXPECT_EQ(summary.components[0].steps, 3);
  EXPECT_EQ(summary.components[1].steps, 12);
}

TEST_F(Master, GaussSeidelOrderFollowsTheGraphNotTheFile) {
  Scenario s;
  Plan p = plan(LIFELINE_SOURCE_DIR "/scenarios/tumble_arrest.yaml", s);
  // Reverse the file order: the derived order must not change.
  std::vector<std::string> order;
  for (int c : p.order) order.push_back(p.components[c].name);
  EXPECT_EQ(order, (std::vector<std::string>{"operator", "panel", "body"}));

  const std::string reversed = R"(scenario: reversed
time: {stop: 1, step: 0.01}
components:
  body: {fmu: body_dynamics}
  panel: {fmu: panel_logic}
  operator: {fmu: devices}
connections:
  - {from: body, to: panel, variables: [r, v, q, omega]}
  - {from: panel.force, to: body.force}
  - {from: operator, to: panel, variables: [pwr_switch, aah_button]}
)";
  p = plan(write("r.yaml", reversed), s);
  order.clear();
  for (int c : p.order) order.push_back(p.components[c].name);
  // body's outputs depend on its state only, so the panel <-> body cycle is cut there.
  EXPECT_EQ(order, (std::vector<std::string>{"operator", "panel", "body"}));
}

TEST_F(Master, AlgebraicLoopIsAnErrorNamingTheComponents) {
  const auto msg = error_of(R"(scenario: loop
time: {stop: 1, step: 0.1}
components:
  a: {fmu: feedthrough}
  b: {fmu: feedthrough}
connections:
  - {from: a.y_real, to: b.u_real}
  - {from: b.y_real, to: a.u_real}
)");
  EXPECT_NE(msg.find("algebraic loop: components a, b"), std::string::npos) << msg;
}

TEST_F(Master, OneOutputMayFeedManyInputs) {
  const auto rows = run(R"(scenario: fanout
time: {stop: 0.5, step: 0.1}
components:
  decay: {fmu: exp_decay, parameters: {k: 1.0, x0: 2.0}}
  c1: {fmu: feedthrough}
  c2: {fmu: feedthrough}
connections:
  - {from: decay.x, to: c1.u_real}
  - {from: decay.x, to: c2.u_real}
record: {variables: [decay.x, c1.y_real, c2.y_real]}
)");
  for (const auto& r : rows) {
    EXPECT_EQ(r[2], r[1]);
    EXPECT_EQ(r[3], r[1]);
  }
}

const char* kWiring = R"(scenario: wiring
time: {stop: 1, step: 0.01}
components:
  panel: {fmu: panel_logic}
  body: {fmu: body_dynamics}
connections:
  - CONNECTION
)";

TEST_F(Master, UnknownVariableNamesComponentAndVariable) {
  const auto msg = error_of(with(kWiring, "CONNECTION", "{from: panel.forse, to: body.force}"));
  EXPECT_NE(msg.find("s.yaml:7:12: connections.from:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("component 'panel' (panel_logic) has no variable 'forse'"), std::string::npos)
      << msg;
}

TEST_F(Master, TypeMismatchNamesBothEnds) {
  const auto msg = error_of(with(kWiring, "CONNECTION", "{from: panel.mode, to: body.force.x}"));
  EXPECT_NE(msg.find("panel.mode -> body.force.x: type mismatch (Integer -> Real)"),
            std::string::npos)
      << msg;
}

TEST_F(Master, UnitMismatchNamesBothEnds) {
  const auto msg =
      error_of(with(kWiring, "CONNECTION", "{from: panel.force.x, to: body.torque.x}"));
  EXPECT_NE(msg.find("panel.force.x -> body.torque.x: unit mismatch ([N] -> [N.m])"),
            std::string::npos)
      << msg;
}

TEST_F(Master, OutputToOutputAndInputToInputAreErrors) {
  auto msg = error_of(with(kWiring, "CONNECTION", "{from: panel.force.x, to: body.r.x}"));
  EXPECT_NE(msg.find("body.r.x is output; a connection ends at an input"), std::string::npos)
      << msg;
  msg = error_of(with(kWiring, "CONNECTION", "{from: panel.r.x, to: body.force.x}"));
  EXPECT_NE(msg.find("panel.r.x is input; a connection starts at an output"), std::string::npos)
      << msg;
}

TEST_F(Master, InputFedTwiceNamesBothSources) {
  // The same name twice is caught in the file already ...
  auto msg = error_of(with(kWiring, "CONNECTION",
                           "{from: panel.force.x, to: body.force.x}\n"
                           "  - {from: panel.force.y, to: body.force.x}"));
  EXPECT_NE(msg.find("s.yaml:8:31: connections[1].to: input body.force.x is already connected"),
            std::string::npos)
      << msg;
  // ... and one hidden behind a structured prefix when the FMUs are known.
  msg = error_of(with(kWiring, "CONNECTION",
                      "{from: panel.force, to: body.force}\n"
                      "  - {from: panel.force.z, to: body.force.y}"));
  EXPECT_NE(msg.find("s.yaml:8:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("input body.force.y is fed twice: by panel.force.y (at "), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("and by panel.force.z"), std::string::npos) << msg;
}

TEST_F(Master, PrefixWithoutCounterpartIsAnError) {
  const auto msg = error_of(R"(scenario: wiring
time: {stop: 1, step: 0.01}
components:
  panel: {fmu: panel_logic}
  body: {fmu: body_dynamics}
connections:
  - {from: body.q, to: panel.omega}
)");
  EXPECT_NE(msg.find("body.q.w has no counterpart: component 'panel' (panel_logic) has no "
                     "variable 'omega.w'"),
            std::string::npos)
      << msg;
}

TEST_F(Master, ParameterErrorsPointAtTheParameter) {
  const std::string base = R"(scenario: params
time: {stop: 1, step: 0.01}
components:
  body:
    fmu: body_dynamics
    parameters: {PARAM}
)";
  auto msg = error_of(with(base, "PARAM", "mas: 270"));
  EXPECT_NE(msg.find("s.yaml:6:18: components.body.parameters.mas: component 'body' "
                     "(body_dynamics) has no variable 'mas'"),
            std::string::npos)
      << msg;
  msg = error_of(with(base, "PARAM", "r.x: 1"));
  EXPECT_NE(msg.find("'r.x' is output, not a parameter"), std::string::npos) << msg;
  msg = error_of(with(base, "PARAM", "mass: heavy"));
  EXPECT_NE(msg.find("components.body.parameters.mass"), std::string::npos) << msg;
  EXPECT_NE(msg.find("heavy"), std::string::npos) << msg;
}

// results.csv and metrics hold outputs: a prefix keeps its output members, a parameter named
// exactly is an error with its place.
TEST_F(Master, OnlyOutputsAreRecordedOrMeasured) {
  const std::string base = R"(scenario: rec
time: {stop: 1, step: 0.01}
components:
  body: {fmu: body_dynamics}
record:
  variables: [WHAT]
)";
  auto msg = error_of(with(base, "WHAT", "body.mass"));
  EXPECT_NE(msg.find("s.yaml:6:15: record.variables: 'mass' of component 'body' (body_dynamics) "
                     "is parameter, not an output"),
            std::string::npos)
      << msg;
  msg = error_of(with(base, "WHAT", "body.r0"));
  EXPECT_NE(msg.find("record.variables: component 'body' (body_dynamics) has no output 'r0'"),
            std::string::npos)
      << msg;
  Scenario s;
  const Plan p = plan(write("ok.yaml", with(base, "WHAT", "body.omega")), s);
  EXPECT_EQ(p.recorded.size(), 3u);  // omega.x, .y, .z
}

TEST_F(Master, UnknownBuiltInComponent) {
  const auto msg = error_of(R"(scenario: x
time: {stop: 1, step: 0.01}
components:
  body: {fmu: body_dynamix}
)");
  EXPECT_NE(msg.find("s.yaml:4:15: components.body.fmu: 'body_dynamix' is not a component built "
                     "by the project"),
            std::string::npos)
      << msg;
}

TEST_F(Master, DrillReadingMustBeAnOutputOfTheOperator) {
  const auto msg = error_of(R"(scenario: x
time: {stop: 1, step: 0.01}
components:
  operator: {fmu: devices}
drill:
  operator: operator
  script:
    - {at: 1.0, press: aah_buton, for: 0.3}
)");
  EXPECT_NE(msg.find("s.yaml:8:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'aah_buton' is not a Real output of component 'operator' (devices)"),
            std::string::npos)
      << msg;
}

TEST_F(Master, ComponentFailureNamesComponentStepAndTimeAndKeepsTheResults) {
  RunSummary summary;
  const auto rows = run(R"(scenario: broken
time: {stop: 2, step: 0.1}
components:
  decay: {fmu: exp_decay, parameters: {k: 1.0, x0: 1.0}}
  broken: {fmu: error_at, parameters: {t_error: 0.5}}
)",
                        &summary);
  EXPECT_TRUE(summary.failed);
  EXPECT_NE(summary.failure.find("component 'broken' failed at step 5 (t = 0.5 s)"),
            std::string::npos)
      << summary.failure;
  EXPECT_NE(summary.failure.find("the model broke"), std::string::npos) << summary.failure;
  // Every completed step is in the file: t = 0 ... 0.5.
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_NEAR(rows.back()[0], 0.5, 1e-12);
  EXPECT_NEAR(rows.back()[1], std::exp(-0.5), 1e-12);
}

TEST_F(Master, MacroStepsAllocateNothing) {
  // The whole drill, 10 s and 100 s: the allocations of run() must not grow with the steps.
  auto allocations_for = [&](const std::string& stop) {
    std::ifstream in(LIFELINE_SOURCE_DIR "/scenarios/tumble_arrest.yaml");
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    text.replace(text.find("stop: 150"), 9, "stop: " + stop);
    Scenario s;
    Plan p = plan(write("a.yaml", text), s);
    attach_drill(p, s, dir_ / "drill.json");
    CoSimulation sim(s, p, [](const FmuLogMessage&) {});
    sim.initialize();
    DrillScore score(s, p, sim);
    ResultWriter results(dir_ / "results.csv", sim.column_names());
    const long before = allocation_count();
    const RunSummary summary = sim.run(results, {}, {&score});
    EXPECT_FALSE(summary.failed) << summary.failure;
    return allocation_count() - before;
  };
  const long short_run = allocations_for("10"), long_run = allocations_for("100");
  EXPECT_EQ(long_run, short_run) << "allocations grow with the number of macro-steps";
}

TEST_F(Master, DrillScoreMeasuresSettleIntegralFinalAndMax) {
  // exp decay from 1 with k = 1: |x| <= 0.1 from t = ln 10; the integral is 1 - e^-T;
  // final e^-T; max 1. Checked against the closed forms at the step resolution.
  const std::string text = R"(scenario: score
time: {stop: 4, step: 0.001}
components:
  d: {fmu: exp_decay, parameters: {k: 1.0, x0: 1.0}}
metrics:
  settle: {kind: settle, of: [d.x], within: 0.1}
  area: {kind: integral, of: [d.x]}
  last: {kind: final, of: [d.x]}
  peak: {kind: max, of: [d.x]}
pass:
  - {metric: settle, below: 2.5}
  - {metric: last, above: 0.5}
)";
  Scenario s;
  Plan p = plan(write("s.yaml", text), s);
  CoSimulation sim(s, p, [](const FmuLogMessage&) {});
  sim.initialize();
  DrillScore score(s, p, sim);
  ResultWriter results(dir_ / "results.csv", sim.column_names());
  sim.run(results, {}, {&score});
  const auto m = score.metrics();
  ASSERT_EQ(m.size(), 4u);
  EXPECT_NEAR(*m[0].value, std::log(10.0), 1e-3);
  EXPECT_NEAR(*m[1].value, 1 - std::exp(-4.0), 1e-3);  // right-rectangle rule: O(h)
  EXPECT_NEAR(*m[2].value, std::exp(-4.0), 1e-12);
  EXPECT_NEAR(*m[3].value, 1.0, 1e-12);
  const auto c = score.criteria();
  EXPECT_TRUE(c[0].passed);
  EXPECT_FALSE(c[1].passed);
  EXPECT_FALSE(score.passed());
}

}  // namespace

namespace {

// Observers that act on the run: one stops it at a time, one sets variables at a time.
class StopAt : public StepObserver {
 public:
  explicit StopAt(std::int64_t t_ns) : t_ns_(t_ns) {}
  void after_step(const StepPoint& p, StepControl& control) override {
    ++calls;
    if (p.t_ns == t_ns_) control.stop("seen enough");
  }
  int calls = 0;

 private:
  std::int64_t t_ns_;
};

class SetAt : public StepObserver {
 public:
  SetAt(std::int64_t t_ns, std::function<void(StepControl&)> act)
      : t_ns_(t_ns), act_(std::move(act)) {}
  void after_step(const StepPoint& p, StepControl& control) override {
    if (p.t_ns == t_ns_) act_(control);
  }

 private:
  std::int64_t t_ns_;
  std::function<void(StepControl&)> act_;
};

TEST_F(Master, AnObserversStopEndsTheRunAtThatStepWithTheRowsBefore) {
  for (const std::string algorithm : {"jacobi", "gauss_seidel"}) {
    SCOPED_TRACE(algorithm);
    const auto full = run(with(kChain, "ALGO", algorithm));
    ASSERT_EQ(full.size(), 11u);
    Scenario s;
    Plan p = plan(write("s.yaml", with(kChain, "ALGO", algorithm)), s);
    CoSimulation sim(s, p, [](const FmuLogMessage&) {});
    sim.initialize();
    StopAt stop(500'000'000);
    RunSummary summary;
    {
      ResultWriter results(dir_ / "results.csv", sim.column_names());
      summary = sim.run(results, {}, {&stop});
    }
    EXPECT_TRUE(summary.stopped);
    EXPECT_FALSE(summary.failed);
    EXPECT_EQ(summary.steps_done, 5);
    EXPECT_EQ(summary.steps_planned, 10);
    EXPECT_EQ(summary.failure, "the run was stopped at t = 0.5 s (after 5 steps): seen enough");
    EXPECT_EQ(stop.calls, 6);  // the initial point and five steps, none after the stop
    const auto rows = read_csv(dir_ / "results.csv");
    ASSERT_EQ(rows.size(), 6u);  // t = 0 ... 0.5, as the full run has them
    for (size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(rows[i], full[i]) << i;
  }
}

TEST_F(Master, AnObserverSetsAnUnconnectedInputFromTheNextStepOn) {
  const std::string text = R"(scenario: set
time: {stop: 0.6, step: 0.1}
components:
  copy: {fmu: feedthrough}
record: {variables: [copy.y_real, copy.y_integer, copy.y_boolean]}
)";
  Scenario s;
  Plan p = plan(write("s.yaml", text), s);
  CoSimulation sim(s, p, [](const FmuLogMessage&) {});
  sim.initialize();
  const auto& md = p.components[0].fmu->description();
  const VariableRef u_real{0, md.find("u_real")}, u_integer{0, md.find("u_integer")},
      u_boolean{0, md.find("u_boolean")}, y_real{0, md.find("y_real")};
  SetAt set(300'000'000, [&](StepControl& c) {
    c.set_real(u_real, 2.5);
    c.set_integer(u_integer, -7);
    c.set_integer(u_boolean, 1);
    EXPECT_THROW(c.set_real(y_real, 1.0), std::invalid_argument);     // an output
    EXPECT_THROW(c.set_integer(u_real, 1), std::invalid_argument);    // a Real
    EXPECT_THROW(c.set_real(u_integer, 1.0), std::invalid_argument);  // an Integer
  });
  {
    ResultWriter results(dir_ / "results.csv", sim.column_names());
    const RunSummary summary = sim.run(results, {}, {&set});
    EXPECT_FALSE(summary.failed) << summary.failure;
  }
  const auto rows = read_csv(dir_ / "results.csv");
  ASSERT_EQ(rows.size(), 7u);
  for (size_t n = 0; n < rows.size(); ++n) {
    const bool set_yet = n >= 4;  // set after t = 0.3: the step to 0.4 is the first with it
    EXPECT_EQ(rows[n][1], set_yet ? 2.5 : 0.0) << n;
    EXPECT_EQ(rows[n][2], set_yet ? -7 : 0) << n;
    EXPECT_EQ(rows[n][3], set_yet ? 1 : 0) << n;
  }
}

TEST_F(Master, AConnectedInputOrAFixedParameterCannotBeSet) {
  Scenario s;
  Plan p = plan(write("s.yaml", with(kChain, "ALGO", "jacobi")), s);
  CoSimulation sim(s, p, [](const FmuLogMessage&) {});
  sim.initialize();
  const VariableRef u_real{1, p.components[1].fmu->description().find("u_real")};
  const VariableRef k{0, p.components[0].fmu->description().find("k")};
  std::string connected, fixed;
  SetAt set(0, [&](StepControl& c) {
    try {
      c.set_real(u_real, 1.0);
    } catch (const std::invalid_argument& e) {
      connected = e.what();
    }
    try {
      c.set_real(k, 1.0);
    } catch (const std::invalid_argument& e) {
      fixed = e.what();
    }
  });
  ResultWriter results(dir_ / "results.csv", sim.column_names());
  sim.run(results, {}, {&set});
  EXPECT_EQ(connected, "copy.u_real is fed by a connection, which sets it every step");
  EXPECT_EQ(fixed,
            "decay.k cannot be set (causality parameter, variability fixed): only an input or a "
            "tunable parameter can");
}

// The run as `lifeline run` makes it, from the library: an observer's stop keeps the rows
// before it, and the report and exit code are those of a run that did not fail.
TEST_F(Master, RunScenarioTakesObserversAndWritesTheRunFolder) {
  setenv("LIFELINE_FMU_DIR", LIFELINE_FMU_DIR, 1);
  StopAt stop(2'000'000'000);
  RunRequest request;
  request.scenario_file = LIFELINE_SOURCE_DIR "/scenarios/tumble_arrest.yaml";
  request.output_dir = dir_ / "run";
  request.log_level = "warn";
  request.observers = {&stop};
  const RunResult r = run_scenario(request);
  EXPECT_EQ(r.exit_code, 1);  // stopped at 2 s, the drill cannot pass its criteria
  EXPECT_TRUE(r.summary.stopped);
  EXPECT_EQ(r.summary.steps_done, 200);
  EXPECT_EQ(lines(dir_ / "run" / "results.csv"), 202u);  // header, t = 0 and 200 steps
  EXPECT_EQ(slurp(dir_ / "run" / "report.txt"), r.report);
  EXPECT_EQ(r.report.rfind("Drill tumble_arrest: FAIL\n", 0), 0u) << r.report;
  EXPECT_TRUE(fs::exists(dir_ / "run" / "run.log"));

  request.scenario_file = dir_ / "missing.yaml";
  const RunResult missing = run_scenario(request);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.error.find("missing.yaml"), std::string::npos) << missing.error;
}

}  // namespace
