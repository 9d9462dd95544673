// Verification studies against independent answers: two exponential decays with different
// rates (the divergence and its maximum in closed form), two bodies spinning at different
// constant rates (the attitude angle is |delta omega| t wrapped to [0, pi]), the attitude
// measure's edge cases, every resolution error with its place, the per-step path allocating
// nothing, and `lifeline run` on a shortened scenarios/verify_body.yaml.
#include "comparison.h"
#include "allocation_counter.h"
#include "scratch_dir.h"
#include "test_files.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "co_simulation.h"
#include "drill_report.h"
#include "scenario.h"
#include "wiring.h"

namespace fs = std::filesystem;
using namespace lifeline::master;

using lifeline::testing::allocation_count;
using lifeline::testing::read_csv;
using lifeline::testing::slurp;

namespace {

constexpr double kPi = std::numbers::pi;

// The angle |w| t wrapped to [0, pi]: rotations about one axis differ by that much.
double wrapped(double angle) {
  const double a = std::fmod(std::fabs(angle), 2 * kPi);
  return a > kPi ? 2 * kPi - a : a;
}

class Comparisons : public lifeline::testing::ScratchDirTest {
 protected:
  // Runs a scenario with its comparisons in-process, as `lifeline run` does.
  struct Study {
    Scenario scenario;
    std::unique_ptr<Plan> plan;
    std::unique_ptr<CoSimulation> sim;
    std::unique_ptr<DivergenceStudy> study;
    RunSummary summary;
    std::vector<std::string> header;
    std::vector<std::vector<double>> rows;  // of divergence.csv
  };
  std::unique_ptr<Study> run(const std::string& text, long* allocations = nullptr) {
    auto s = std::make_unique<Study>();
    s->scenario = load_scenario(write("s.yaml", text));
    s->plan = std::make_unique<Plan>(plan_scenario(s->scenario, LIFELINE_FMU_DIR));
    auto comparisons = plan_comparisons(s->scenario, *s->plan);
    s->sim = std::make_unique<CoSimulation>(s->scenario, *s->plan, [](const FmuLogMessage&) {});
    s->sim->initialize();
    s->study =
        std::make_unique<DivergenceStudy>(s->scenario, *s->plan, std::move(comparisons), *s->sim);
    {
      ResultWriter results(dir_ / "results.csv", s->sim->column_names());
      ResultWriter divergence(dir_ / "divergence.csv", s->study->column_names());
      s->study->write_rows_to(&divergence);
      const long before = allocation_count();
      s->summary = s->sim->run(results, {}, {s->study.get()});
      if (allocations) *allocations = allocation_count() - before;
    }
    s->rows = read_csv(dir_ / "divergence.csv", &s->header);
    return s;
  }

  // The message of the ScenarioError that resolving the comparisons throws.
  std::string error_of(const std::string& text) {
    try {
      const Scenario s = load_scenario(write("s.yaml", text));
      const Plan p = plan_scenario(s, LIFELINE_FMU_DIR);
      plan_comparisons(s, p);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "no error";
  }
};

// ---- Closed forms -------------------------------------------------------------------------

const char* kDecays = R"(scenario: decays
time: {stop: 3, step: 0.001}
components:
  fast: {fmu: exp_decay, parameters: {k: 2.0, x0: 1.5}}
  slow: {fmu: exp_decay, parameters: {k: 1.0, x0: 1.5}}
record: {variables: [fast.x], every: 10}
compare:
  - {a: fast, b: slow, variables: [x]}
)";

TEST_F(Comparisons, DecaysDivergeAsTheirClosedFormsAndPeakAtLnK1OverK2) {
  const auto s = run(kDecays);
  EXPECT_FALSE(s->summary.failed) << s->summary.failure;
  ASSERT_EQ(s->header, (std::vector<std::string>{"time", "fast_vs_slow.x"}));
  ASSERT_EQ(s->rows.size(), 301u);  // every 10th step of 3000, and t = 0
  const double x0 = 1.5, k1 = 2.0, k2 = 1.0;
  const auto closed = [&](double t) {
    return std::fabs(x0 * std::exp(-k1 * t) - x0 * std::exp(-k2 * t));
  };
  for (const auto& r : s->rows) EXPECT_NEAR(r[1], closed(r[0]), 1e-12) << "t = " << r[0];
  EXPECT_NEAR(s->rows.back()[0], 3.0, 1e-12);

  // d/dt (e^-k2 t - e^-k1 t) = 0 at t* = ln(k1/k2)/(k1 - k2) = ln 2, where it is x0/4; the
  // largest value on the 1 ms grid lies within half a step of it.
  const double t_star = std::log(k1 / k2) / (k1 - k2);
  const auto results = s->study->results();
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].column, "fast_vs_slow.x");
  ASSERT_TRUE(results[0].max.has_value());
  EXPECT_NEAR(*results[0].max, closed(t_star), 1e-6);
  EXPECT_NEAR(*results[0].max, x0 / 4, 1e-6);
  EXPECT_LE(std::fabs(static_cast<double>(results[0].max_t_ns) / 1e9 - t_star), 0.0005 + 1e-12);
  EXPECT_NEAR(results[0].final, closed(3.0), 1e-12);
  EXPECT_EQ(s->study->comparisons()[0].measures[0].kind, MeasureKind::absolute);
  EXPECT_EQ(*s->study->max_of("fast_vs_slow.x"), *results[0].max);
  EXPECT_FALSE(s->study->max_of("fast_vs_slow.y").has_value());
}

const char* kSpins = R"(scenario: spins
time: {stop: 40, step: 0.01}
components:
  a: {fmu: body_dynamics, parameters: {omega0.z: 0.1, integrator: rk4}}
  b: {fmu: body_dynamics, parameters: {omega0.z: 0.3, integrator: rk4}}
record: {variables: [a.q]}
compare:
  - {name: spin, a: a, b: b, variables: [q, omega, r, energy]}
)";

TEST_F(Comparisons, AttitudeAngleOfTwoSpinsIsTheirRateDifferenceTimesTimeWrapped) {
  // Torque-free about a principal axis: q(t) = (cos(w t / 2), 0, 0, sin(w t / 2)), so the two
  // attitudes differ by a rotation of |0.3 - 0.1| t about z, seen as an angle in [0, pi].
  const auto s = run(kSpins);
  ASSERT_EQ(s->header,
            (std::vector<std::string>{"time", "spin.q", "spin.omega", "spin.r", "spin.energy"}));
  ASSERT_EQ(s->rows.size(), 4001u);
  const double dw = 0.2;
  for (const auto& r : s->rows) {
    EXPECT_NEAR(r[1], wrapped(dw * r[0]), 1e-9) << "t = " << r[0];
    EXPECT_NEAR(r[2], dw, 1e-12) << "t = " << r[0];
    EXPECT_EQ(r[3], 0.0) << "t = " << r[0];
    // Kinetic energy: I_z (0.3^2 - 0.1^2) / 2, I_z = 25 kg m2 (the default).
    EXPECT_NEAR(r[4], 0.5 * 25 * (0.09 - 0.01), 1e-9) << "t = " << r[0];
  }
  const auto& m = s->study->comparisons()[0].measures;
  ASSERT_EQ(m.size(), 4u);
  EXPECT_EQ(m[0].kind, MeasureKind::attitude);
  EXPECT_EQ(m[0].unit, "rad");
  EXPECT_EQ(m[0].a[0]->name, "q.w");  // reordered w, x, y, z whatever the declaration order
  EXPECT_EQ(m[0].a[3]->name, "q.z");
  EXPECT_EQ(m[1].kind, MeasureKind::norm);
  EXPECT_EQ(m[1].unit, "rad/s");
  EXPECT_EQ(m[2].unit, "m");
  EXPECT_EQ(m[3].kind, MeasureKind::absolute);
  EXPECT_EQ(m[3].unit, "J");

  // The largest angle: pi, first reached at t = pi / 0.2 = 15.708 s, on the 10 ms grid.
  const auto results = s->study->results();
  EXPECT_NEAR(*results[0].max, kPi, dw * 0.01);
  EXPECT_NEAR(static_cast<double>(results[0].max_t_ns) / 1e9, kPi / dw, 0.01);
  EXPECT_NEAR(results[0].final, wrapped(dw * 40), 1e-9);
  EXPECT_EQ(*results[2].max, 0.0);  // neither moves
}

TEST(AttitudeAngle, IsTheRotationBetweenAttitudesWhateverTheSignAndScale) {
  const double id[4] = {1, 0, 0, 0};
  const double s = std::sqrt(0.5);
  const double x90[4] = {s, s, 0, 0};  // 90 deg about x
  EXPECT_NEAR(attitude_angle(id, x90), kPi / 2, 1e-15);
  EXPECT_NEAR(attitude_angle(x90, id), kPi / 2, 1e-15);
  const double minus_id[4] = {-1, 0, 0, 0};  // q and -q: the same attitude
  EXPECT_EQ(attitude_angle(id, minus_id), 0.0);
  const double scaled[4] = {3 * s, 3 * s, 0, 0};  // not normalised
  EXPECT_NEAR(attitude_angle(x90, scaled), 0.0, 1e-15);
  const double minus_x90[4] = {-s, -s, 0, 0};
  EXPECT_NEAR(attitude_angle(id, minus_x90), kPi / 2, 1e-15);
  const double z180[4] = {0, 0, 0, 1};
  EXPECT_NEAR(attitude_angle(id, z180), kPi, 1e-15);
  // 90 deg about x, then about y, against 90 deg about x: 90 deg apart.
  const double xy[4] = {0.5, 0.5, 0.5, -0.5};  // (s, s, 0, 0) (x) (s, 0, s, 0)
  EXPECT_NEAR(attitude_angle(x90, xy), kPi / 2, 1e-15);
  // Tiny angles keep their precision (2 acos|w| would give 0 or about 2e-8 here).
  const double tiny[4] = {std::cos(0.5e-12), 0, std::sin(0.5e-12), 0};
  EXPECT_NEAR(attitude_angle(id, tiny), 1e-12, 1e-24);
}

// ---- Errors -------------------------------------------------------------------------------

const char* kTwo = R"(scenario: two
time: {stop: 1, step: 0.1}
components:
  a: {fmu: exp_decay}
  b: {fmu: B}
compare:
  - {a: a, b: b, variables: [VARS]}
)";

std::string with(std::string text, const std::string& key, const std::string& value) {
  text.replace(text.find(key), key.size(), value);
  return text;
}

TEST_F(Comparisons, UnknownVariableNamesTheComponentAndPointsAtTheVariable) {
  auto msg = error_of(with(with(kTwo, "B", "exp_decay"), "VARS", "x, y"));
  EXPECT_NE(msg.find("s.yaml:7:33: compare[0].variables[1]: component 'a' (exp_decay) has no "
                     "variable 'y'"),
            std::string::npos)
      << msg;
  // A component with another interface.
  msg = error_of(with(with(kTwo, "B", "feedthrough"), "VARS", "x"));
  EXPECT_NE(msg.find("s.yaml:7:30: compare[0].variables[0]: component 'b' (feedthrough) has no "
                     "variable 'x'"),
            std::string::npos)
      << msg;
}

TEST_F(Comparisons, OnlyOutputsCanBeCompared) {
  const auto msg = error_of(with(with(kTwo, "B", "exp_decay"), "VARS", "k"));
  EXPECT_NE(msg.find("s.yaml:7:30: compare[0].variables[0]: 'k' is parameter in 'a' "
                     "(exp_decay); only outputs can be compared"),
            std::string::npos)
      << msg;
}

TEST_F(Comparisons, StructuredMembersMustMatchOnBothSides) {
  // body_dynamics has q.w .. q.z as outputs; panel_logic has them as inputs.
  const auto msg = error_of(R"(scenario: two
time: {stop: 1, step: 0.1}
components:
  body: {fmu: body_dynamics}
  panel: {fmu: panel_logic}
compare:
  - {a: body, b: panel, variables: [q]}
)");
  EXPECT_NE(msg.find("s.yaml:7:37: compare[0].variables[0]: 'q.w' is input in 'panel' "
                     "(panel_logic); only outputs can be compared"),
            std::string::npos)
      << msg;
}

// Model descriptions written by hand, for what the project's FMUs cannot show: every
// variable an output that depends on nothing.
ModelDescription description(const std::string& name, const std::vector<std::string>& vars) {
  std::string variables, outputs;
  for (std::size_t i = 0; i < vars.size(); ++i) {
    variables += vars[i];
    outputs += "<Unknown index=\"" + std::to_string(i + 1) + "\" dependencies=\"\"/>";
  }
  return parse_model_description_text(
      R"(<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName=")" +
          name + R"(" guid="{0}">
  <CoSimulation modelIdentifier=")" +
          name + R"("/>
  <ModelVariables>
)" + variables +
          R"(
  </ModelVariables>
  <ModelStructure><Outputs>)" +
          outputs + R"(</Outputs></ModelStructure>
</fmiModelDescription>
)",
      name + ".fmu: modelDescription.xml");
}

std::string real(const std::string& name, int vr, const std::string& unit = "") {
  return "<ScalarVariable name=\"" + name + "\" valueReference=\"" + std::to_string(vr) +
         "\" causality=\"output\"><Real" + (unit.empty() ? "" : " unit=\"" + unit + "\"") +
         "/></ScalarVariable>\n";
}

std::string integer(const std::string& name, int vr) {
  return "<ScalarVariable name=\"" + name + "\" valueReference=\"" + std::to_string(vr) +
         "\" causality=\"output\" variability=\"discrete\"><Integer/></ScalarVariable>\n";
}

std::string resolve_error(const ModelDescription& a, const ModelDescription& b,
                          const std::vector<std::string>& variables) {
  Comparison c;
  c.name = "p";
  c.a = "one";
  c.b = "two";
  for (std::size_t i = 0; i < variables.size(); ++i)
    c.variables.push_back({variables[i], Mark{"s.yaml", 9, 30 + 3 * static_cast<int>(i)}});
  try {
    resolve_measures(c, "compare[0]", "'one' (" + a.model_name + ")", a,
                     "'two' (" + b.model_name + ")", b);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ResolveMeasures, TypesUnitsAndMembersMustAgree) {
  const ModelDescription a =
      description("ma", {real("n", 0), real("p.x", 1, "m"), real("p.y", 2, "m"),
                         real("s.a", 3, "m"), real("s.b", 4, "m/s"), real("u", 5, "m")});
  const ModelDescription b = description(
      "mb", {integer("n", 0), real("p.x", 1, "m"), real("p.y", 2, "m"), real("p.z", 3, "m"),
             real("s.a", 4, "m"), real("s.b", 5, "m/s"), real("u", 6, "km")});
  EXPECT_EQ(resolve_error(a, b, {"n"}),
            "s.yaml:9:30: compare[0].variables[0]: 'n' is Real in 'one' (ma) but Integer in "
            "'two' (mb)");
  EXPECT_EQ(resolve_error(a, b, {"u", "p"}),
            "s.yaml:9:30: compare[0].variables[0]: 'u' has [m] in 'one' (ma) but [km] in 'two' "
            "(mb)");
  EXPECT_EQ(resolve_error(a, b, {"s", "p"}),
            "s.yaml:9:30: compare[0].variables[0]: the members of 's' have different units ([m] "
            "for 's.a', [m/s] for 's.b'): list them one by one");
  EXPECT_EQ(resolve_error(a, b, {"s.a", "p"}),
            "s.yaml:9:33: compare[0].variables[1]: component 'one' (ma) has no variable 'p.z' "
            "(which 'two' (mb) has)");
  EXPECT_EQ(resolve_error(b, a, {"p"}),
            "s.yaml:9:30: compare[0].variables[0]: component 'two' (ma) has no variable 'p.z' "
            "(which 'one' (mb) has)");
}

TEST(ResolveMeasures, StructureChoosesTheMeasure) {
  const std::vector<std::string> vars = {
      real("q.x", 0),       real("q.y", 1),    real("q.z", 2), real("q.w", 3), real("a[1]", 4, "m"),
      real("a[2]", 5, "m"), real("e", 6, "J"), real("w.w", 7), real("w.x", 8), real("w.y", 9)};
  const ModelDescription a = description("m", vars), b = description("m", vars);
  Comparison c;
  for (const char* v : {"q", "a", "e", "w", "q.x"}) c.variables.push_back({v, Mark{}});
  const auto m = resolve_measures(c, "compare[0]", "'one' (m)", a, "'two' (m)", b);
  ASSERT_EQ(m.size(), 5u);
  EXPECT_EQ(m[0].kind, MeasureKind::attitude);
  EXPECT_EQ(m[0].a[0]->name, "q.w");
  EXPECT_EQ(m[0].b[1]->name, "q.x");
  EXPECT_EQ(m[0].unit, "rad");
  EXPECT_EQ(m[1].kind, MeasureKind::norm);  // an array
  EXPECT_EQ(m[1].unit, "m");
  EXPECT_EQ(m[2].kind, MeasureKind::absolute);
  EXPECT_EQ(m[3].kind, MeasureKind::norm);  // w, x, y without z is no quaternion
  EXPECT_EQ(m[4].kind, MeasureKind::absolute);
}

// ---- Criteria, allocations, plot ----------------------------------------------------------

TEST_F(Comparisons, CriteriaOnComparedVariablesUseTheLargestDivergence) {
  auto s = run(std::string(kDecays) +
               "pass:\n  - {metric: fast_vs_slow.x, below: 0.4}\n"
               "  - {metric: fast_vs_slow.x, below: 0.374}\n");
  DrillScore score(s->scenario, *s->plan, *s->sim);
  for (const auto& r : s->study->results()) score.set_measured(r.column, r.max);
  const auto c = score.criteria();
  ASSERT_EQ(c.size(), 2u);
  ASSERT_TRUE(c[0].value.has_value());
  EXPECT_NEAR(*c[0].value, 0.375, 1e-6);  // x0 / 4
  EXPECT_TRUE(c[0].passed);
  EXPECT_FALSE(c[1].passed);
  EXPECT_FALSE(score.passed());
}

TEST_F(Comparisons, ObservingAllocatesNothingPerStep) {
  long short_run = 0, long_run = 0;
  run(with(kSpins, "stop: 40", "stop: 2"), &short_run);
  run(with(kSpins, "stop: 40", "stop: 20"), &long_run);
  EXPECT_EQ(long_run, short_run) << "allocations grow with the number of macro-steps";
}

TEST_F(Comparisons, PlotKeepsEachStretchsPeakWithAtMost2000PointsALine) {
  // 30 001 points thinned to 2000 stretches: the highest point of the line is the maximum.
  const auto s = run(with(kDecays, "step: 0.001", "step: 0.0001"));
  const std::string svg = s->study->svg();
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("fast_vs_slow (fast vs slow)"), std::string::npos);  // the legend
  EXPECT_NE(svg.find("time [s]"), std::string::npos);
  const auto start = svg.find("points=\"");
  ASSERT_NE(start, std::string::npos);
  const std::string points =
      svg.substr(start + 8, svg.find('"', start + 8) - start - 8);  // "x,y x,y ..."
  std::stringstream ss(points);
  std::string xy;
  int n = 0;
  double top = 1e9;
  while (ss >> xy) {
    ++n;
    top = std::min(top, std::stod(xy.substr(xy.find(',') + 1)));
  }
  EXPECT_EQ(n, DivergenceStudy::kPlotPoints);
  const auto cy = svg.find("cy=\"");
  ASSERT_NE(cy, std::string::npos);
  EXPECT_EQ(top, std::stod(svg.substr(cy + 4)));  // the circle at the maximum
}

// ---- The command line ---------------------------------------------------------------------

struct CommandResult {
  int code = -1;
  std::string output;
};

CommandResult lifeline(const std::string& args) {
  const std::string cmd = std::string(LIFELINE_BIN_DIR) + "/lifeline " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  CommandResult r;
  char buf[4096];
  while (size_t n = std::fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST_F(Comparisons, VerifyBodyStudyRunsFromTheCommandLine) {
  // scenarios/verify_body.yaml shortened from 10 minutes to 20 s.
  ASSERT_TRUE(fs::exists(fs::path(LIFELINE_FMU_DIR) / "body_reference.fmu"))
      << "the study needs the body_reference FMU (target body_reference_fmu)";
  std::string text = slurp(LIFELINE_SOURCE_DIR "/scenarios/verify_body.yaml");
  ASSERT_NE(text.find("stop: 600"), std::string::npos);
  text = with(text, "stop: 600", "stop: 20");
  const fs::path file = write("verify_body_20s.yaml", text);
  const fs::path out = dir_ / "out";
  const auto r = lifeline("run " + file.string() + " -o " + out.string() + " --no-progress");
  EXPECT_EQ(r.code, 0) << r.output;

  std::vector<std::string> header;
  const auto rows = read_csv(out / "divergence.csv", &header);
  ASSERT_GE(header.size(), 7u);
  EXPECT_EQ(
      std::vector<std::string>(header.begin(), header.begin() + 7),
      (std::vector<std::string>{"time", "sie_vs_cvode.r", "sie_vs_cvode.q", "sie_vs_cvode.omega",
                                "rk4_vs_cvode.r", "rk4_vs_cvode.q", "rk4_vs_cvode.omega"}));
  EXPECT_EQ(rows.size(), 201u);  // every 100th millisecond step, and t = 0
  EXPECT_NEAR(rows.back()[0], 20.0, 1e-12);
  EXPECT_GT(rows.back()[1], 0.0);

  const std::string svg = slurp(out / "divergence.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(svg.find("sie_vs_cvode (body_sie vs reference)"), std::string::npos);

  const std::string report = slurp(out / "report.txt");
  for (const char* phrase :
       {"Comparison sie_vs_cvode: body_sie (body_dynamics) against reference (body_reference)",
        "Comparison rk4_vs_cvode: body_rk4 (body_dynamics) against reference (body_reference)",
        "max error", "final error", "rad/s", "cost per simulated second: body_sie",
        "ok   rk4_vs_cvode.q", "divergence.svg"})
    EXPECT_NE(report.find(phrase), std::string::npos) << phrase << "\n" << report;
  EXPECT_NE(r.output.find("Comparison sie_vs_cvode"), std::string::npos) << r.output;
}

TEST_F(Comparisons, DivergenceBeyondItsBoundFailsTheRun) {
  const fs::path file = write(
      "bound.yaml", std::string(kDecays) + "pass:\n  - {metric: fast_vs_slow.x, below: 0.3}\n");
  const auto r = lifeline("run " + file.string() + " -o " + (dir_ / "out").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("FAIL fast_vs_slow.x"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("3.750e-01"), std::string::npos) << r.output;
}

TEST_F(Comparisons, CompareErrorsExitTwoWithTheirPlace) {
  const fs::path file = write("bad.yaml", with(with(kTwo, "B", "exp_decay"), "VARS", "x, y"));
  const auto r = lifeline("run " + file.string() + " -o " + (dir_ / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:7:33: compare[0].variables[1]"), std::string::npos) << r.output;
}

}  // namespace
