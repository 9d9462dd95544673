// Scenario files: a full valid scenario read field by field, and one test per kind of
// error with the exact place (1-based line and column), the field path and the message.
#include "scenario.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "co_simulation.h"
#include "drill.h"
#include "wiring.h"

namespace lifeline::master {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Six lines every error test builds on; the line under test is line 7 unless it says.
const std::string kBase =
    "scenario: t\n"                   // 1
    "time: {stop: 1, step: 0.1}\n"    // 2
    "components:\n"                   // 3
    "  body: {fmu: body_dynamics}\n"  // 4
    "  panel: {fmu: panel_logic}\n"   // 5
    "  operator: {fmu: operator}\n";  // 6

// The header of a scenario whose component section is under test (from line 3 on).
const std::string kHead =
    "scenario: t\n"                 // 1
    "time: {stop: 1, step: 0.1}\n"  // 2
    "components:\n";                // 3

// Every field of the format, with the positions the test checks noted.
const std::string kFull = R"(scenario: tumble_arrest
description: "Arrest a tumble, then return"
time: {start: 0, stop: 180, step: 0.01}
algorithm: jacobi
components:
  body:
    fmu: body_dynamics
    rate: 2
    parameters: {mass: 270, omega0.x: 0.12, integrator: rk4, fast: true}
  panel: {fmu: panel_logic}
  operator:
    fmu: ../fmus/operator.fmu
connections:
  - {from: panel.force, to: body.force}
  - {from: body, to: panel, variables: [r, v, q, omega]}
  - from: operator.aah_button
    to: panel.aah_button
record:
  variables: [body.r, body.omega.x]
  every: 5
drill:
  operator: operator
  script:
    - {at: 1.0, set: pwr_switch, to: 1}
    - {at: 2.5, press: aah_button, for: 0.3}
    - {at: 3, set: mode_switch, to: true}
metrics:
  time_to_arrest: {kind: settle, of: [body.omega.x, body.omega.y, body.omega.z], within: 0.0087266, unit: s}
  time_to_return: {kind: settle, of: [body.r.x, body.r.y, body.r.z], norm: true, center: [0, 0, 0], within: 1.0, unit: s}
  thruster_seconds: {kind: integral, of: [panel.thrusters_on], unit: s}
  final_distance: {kind: final, of: [body.r.x, body.r.y, body.r.z], norm: true, center: [1, -2, 3.5], unit: m}
  peak_rate: {kind: max, of: body.omega.x}
pass:
  - {metric: time_to_arrest, below: 60}
  - {metric: final_distance, below: 1.0, above: -1}
)";

class ScenarioTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() /
           ("lifeline_scenario_test_" + std::to_string(static_cast<long>(::getpid()))) / "drills";
    fs::create_directories(dir_);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(dir_.parent_path(), ec);
  }

  // Writes `text` to a file named after the test and returns its path.
  static fs::path write(const std::string& text) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const fs::path path = dir_ / (std::string(info->name()) + ".yaml");
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  // Loads `text`, which must fail, and returns the error.
  static ScenarioError error_of(const std::string& text) {
    const fs::path path = write(text);
    try {
      load_scenario(path);
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.mark.file, path.string());
      return e;
    }
    ADD_FAILURE() << "loaded without an error:\n" << text;
    return ScenarioError(Mark{}, "", "");
  }

  // Loads `text`, plans it with the project's FMUs, hands the drill to its operator and
  // initialises every component, which must fail with the scenario's error.
  static ScenarioError initialisation_error_of(const std::string& text) {
    const fs::path path = write(text);
    try {
      const Scenario s = load_scenario(path);
      Plan plan = plan_scenario(s, LIFELINE_FMU_DIR);
      attach_drill(plan, s, dir_ / "drill.json");
      DrillErrors drill(s);
      CoSimulation sim(s, plan, drill.watch(nullptr));
      try {
        sim.initialize();
      } catch (...) {
        drill.rethrow();
      }
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.mark.file, path.string());
      return e;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a scenario error: " << e.what();
      return ScenarioError(Mark{}, "", "");
    }
    ADD_FAILURE() << "initialised without an error:\n" << text;
    return ScenarioError(Mark{}, "", "");
  }

  static void expect_error(const std::string& text, int line, int column, const std::string& field,
                           const std::string& phrase) {
    expect_place(error_of(text), line, column, field, phrase);
  }

  static void expect_place(const ScenarioError& e, int line, int column, const std::string& field,
                           const std::string& phrase) {
    EXPECT_EQ(e.mark.line, line) << e.what();
    EXPECT_EQ(e.mark.column, column) << e.what();
    EXPECT_EQ(e.field, field) << e.what();
    EXPECT_THAT(e.message, HasSubstr(phrase)) << e.what();
    const std::string place = e.mark.str() + ": " + (field.empty() ? "" : field + ": ");
    EXPECT_EQ(std::string(e.what()), place + e.message);
  }

  static fs::path dir_;
};

fs::path ScenarioTest::dir_;

// SCOPED_TRACE names the line of the expectation that failed.
#define EXPECT_SCENARIO_ERROR(...) \
  do {                             \
    SCOPED_TRACE("here");          \
    expect_error(__VA_ARGS__);     \
  } while (0)

// ---- Valid scenarios ----------------------------------------------------------------------

TEST_F(ScenarioTest, FullScenarioLoadsEveryFieldAsWritten) {
  const fs::path path = write(kFull);
  const Scenario s = load_scenario(path);
  const std::string f = path.string();

  EXPECT_EQ(s.name, "tumble_arrest");
  EXPECT_EQ(s.description, "Arrest a tumble, then return");
  EXPECT_EQ(s.file, path);
  EXPECT_EQ(s.time.start_ns, 0);
  EXPECT_EQ(s.time.stop_ns, 180'000'000'000);
  EXPECT_EQ(s.time.step_ns, 10'000'000);
  EXPECT_EQ(s.time.mark.str(), f + ":3:1");
  EXPECT_EQ(s.algorithm, Algorithm::jacobi);

  ASSERT_EQ(s.components.size(), 3u);
  const ComponentSpec& body = s.components[0];
  EXPECT_EQ(body.name, "body");
  EXPECT_EQ(body.fmu, "body_dynamics");
  EXPECT_TRUE(body.fmu_path.empty());
  EXPECT_EQ(body.rate, 2);
  EXPECT_EQ(body.mark.str(), f + ":6:3");
  EXPECT_EQ(body.fmu_mark.str(), f + ":7:10");
  ASSERT_EQ(body.parameters.size(), 4u);
  EXPECT_EQ(body.parameters[0].name, "mass");
  EXPECT_EQ(body.parameters[0].text, "270");
  EXPECT_EQ(body.parameters[0].mark.str(), f + ":9:18");
  EXPECT_EQ(body.parameters[0].value_mark.str(), f + ":9:24");
  EXPECT_EQ(body.parameters[1].name, "omega0.x");
  EXPECT_EQ(body.parameters[1].text, "0.12");
  EXPECT_EQ(body.parameters[1].mark.str(), f + ":9:29");
  EXPECT_EQ(body.parameters[1].value_mark.str(), f + ":9:39");
  EXPECT_EQ(body.parameters[2].name, "integrator");
  EXPECT_EQ(body.parameters[2].text, "rk4");
  EXPECT_EQ(body.parameters[3].name, "fast");
  EXPECT_EQ(body.parameters[3].text, "true");

  const ComponentSpec& panel = s.components[1];
  EXPECT_EQ(panel.name, "panel");
  EXPECT_EQ(panel.fmu, "panel_logic");
  EXPECT_EQ(panel.rate, 1);
  EXPECT_TRUE(panel.parameters.empty());
  EXPECT_EQ(panel.mark.str(), f + ":10:3");
  EXPECT_EQ(panel.fmu_mark.str(), f + ":10:16");

  const ComponentSpec& op = s.components[2];
  EXPECT_EQ(op.fmu, "../fmus/operator.fmu");
  EXPECT_EQ(op.fmu_path, dir_.parent_path() / "fmus" / "operator.fmu");
  EXPECT_TRUE(op.fmu_path.is_absolute());

  // One connection, four from the bulk form (marked at the list entries), one more.
  ASSERT_EQ(s.connections.size(), 6u);
  EXPECT_EQ(s.connections[0].from.str(), "panel.force");
  EXPECT_EQ(s.connections[0].to.str(), "body.force");
  EXPECT_EQ(s.connections[0].from.mark.str(), f + ":14:12");
  EXPECT_EQ(s.connections[0].to.mark.str(), f + ":14:29");
  const std::vector<std::string> bulk = {"r", "v", "q", "omega"};
  const std::vector<int> bulk_columns = {41, 44, 47, 50};
  for (std::size_t i = 0; i < bulk.size(); ++i) {
    const Connection& c = s.connections[1 + i];
    EXPECT_EQ(c.from.component, "body");
    EXPECT_EQ(c.from.variable, bulk[i]);
    EXPECT_EQ(c.to.component, "panel");
    EXPECT_EQ(c.to.variable, bulk[i]);
    EXPECT_EQ(c.from.mark.str(), f + ":15:" + std::to_string(bulk_columns[i]));
    EXPECT_EQ(c.to.mark.str(), f + ":15:" + std::to_string(bulk_columns[i]));
  }
  EXPECT_EQ(s.connections[5].from.component, "operator");
  EXPECT_EQ(s.connections[5].from.variable, "aah_button");
  EXPECT_EQ(s.connections[5].from.mark.str(), f + ":16:11");
  EXPECT_EQ(s.connections[5].to.str(), "panel.aah_button");
  EXPECT_EQ(s.connections[5].to.mark.str(), f + ":17:9");

  EXPECT_FALSE(s.record.all_outputs);
  ASSERT_EQ(s.record.variables.size(), 2u);
  EXPECT_EQ(s.record.variables[0].str(), "body.r");
  EXPECT_EQ(s.record.variables[0].mark.str(), f + ":19:15");
  EXPECT_EQ(s.record.variables[1].component, "body");
  EXPECT_EQ(s.record.variables[1].variable, "omega.x");  // split at the first dot
  EXPECT_EQ(s.record.variables[1].mark.str(), f + ":19:23");
  EXPECT_EQ(s.record.every, 5);
  EXPECT_EQ(s.record.mark.str(), f + ":18:1");

  ASSERT_TRUE(s.drill.has_value());
  EXPECT_EQ(s.drill->operator_component, "operator");
  EXPECT_EQ(s.drill->mark.str(), f + ":21:1");
  ASSERT_EQ(s.drill->script.size(), 3u);
  EXPECT_EQ(s.drill->script[0].at, 1.0);
  EXPECT_EQ(s.drill->script[0].reading, "pwr_switch");
  EXPECT_EQ(s.drill->script[0].value, 1.0);
  EXPECT_EQ(s.drill->script[0].duration, 0.0);
  EXPECT_EQ(s.drill->script[0].mark.str(), f + ":24:7");
  EXPECT_EQ(s.drill->script[1].at, 2.5);
  EXPECT_EQ(s.drill->script[1].reading, "aah_button");
  EXPECT_EQ(s.drill->script[1].value, 1.0);
  EXPECT_EQ(s.drill->script[1].duration, 0.3);
  EXPECT_EQ(s.drill->script[2].reading, "mode_switch");
  EXPECT_EQ(s.drill->script[2].value, 1.0);

  ASSERT_EQ(s.metrics.size(), 5u);
  const Metric& arrest = s.metrics[0];
  EXPECT_EQ(arrest.name, "time_to_arrest");
  EXPECT_EQ(arrest.kind, MetricKind::settle);
  ASSERT_EQ(arrest.of.size(), 3u);
  EXPECT_EQ(arrest.of[0].str(), "body.omega.x");
  EXPECT_EQ(arrest.of[0].mark.str(), f + ":28:39");
  EXPECT_EQ(arrest.of[2].variable, "omega.z");
  EXPECT_FALSE(arrest.norm);
  EXPECT_TRUE(arrest.center.empty());
  EXPECT_EQ(arrest.within, 0.0087266);
  EXPECT_EQ(arrest.unit, "s");
  EXPECT_EQ(arrest.mark.str(), f + ":28:3");
  EXPECT_EQ(s.metrics[1].name, "time_to_return");
  EXPECT_TRUE(s.metrics[1].norm);
  EXPECT_EQ(s.metrics[1].within, 1.0);
  EXPECT_EQ(s.metrics[2].kind, MetricKind::integral);
  EXPECT_EQ(s.metrics[2].of[0].str(), "panel.thrusters_on");
  EXPECT_EQ(s.metrics[3].kind, MetricKind::final);
  EXPECT_EQ(s.metrics[3].center, (std::vector<double>{1, -2, 3.5}));
  EXPECT_EQ(s.metrics[3].unit, "m");
  EXPECT_EQ(s.metrics[4].kind, MetricKind::max);
  ASSERT_EQ(s.metrics[4].of.size(), 1u);  // a single variable needs no list
  EXPECT_EQ(s.metrics[4].of[0].str(), "body.omega.x");
  EXPECT_TRUE(s.metrics[4].unit.empty());

  ASSERT_EQ(s.pass.size(), 2u);
  EXPECT_EQ(s.pass[0].metric, "time_to_arrest");
  EXPECT_EQ(s.pass[0].below, 60.0);
  EXPECT_FALSE(s.pass[0].above.has_value());
  EXPECT_EQ(s.pass[0].mark.str(), f + ":34:5");
  EXPECT_EQ(s.pass[1].metric, "final_distance");
  EXPECT_EQ(s.pass[1].below, 1.0);
  EXPECT_EQ(s.pass[1].above, -1.0);
}

TEST_F(ScenarioTest, DefaultsWhereFieldsAreLeftOut) {
  const Scenario s = load_scenario(write(kBase));
  EXPECT_EQ(s.name, "t");
  EXPECT_TRUE(s.description.empty());
  EXPECT_EQ(s.time.start_ns, 0);
  EXPECT_EQ(s.time.stop_ns, 1'000'000'000);
  EXPECT_EQ(s.time.step_ns, 100'000'000);
  EXPECT_EQ(s.algorithm, Algorithm::gauss_seidel);
  ASSERT_EQ(s.components.size(), 3u);
  EXPECT_EQ(s.components[0].rate, 1);
  EXPECT_TRUE(s.connections.empty());
  EXPECT_TRUE(s.record.all_outputs);
  EXPECT_TRUE(s.record.variables.empty());
  EXPECT_EQ(s.record.every, 1);
  EXPECT_FALSE(s.drill.has_value());
  EXPECT_TRUE(s.metrics.empty());
  EXPECT_TRUE(s.pass.empty());
}

TEST_F(ScenarioTest, EmptySectionsAreTheSameAsNone) {
  const Scenario s = load_scenario(
      write(kBase + "description:\nconnections:\nrecord:\ndrill:\nmetrics:\npass:\n"));
  EXPECT_TRUE(s.connections.empty());
  EXPECT_TRUE(s.record.all_outputs);
  EXPECT_FALSE(s.drill.has_value());
  EXPECT_TRUE(s.metrics.empty());
}

TEST_F(ScenarioTest, RecordAllAndRecordEveryAlone) {
  EXPECT_TRUE(load_scenario(write(kBase + "record: all\n")).record.all_outputs);
  const Scenario s = load_scenario(write(kBase + "record: {every: 10}\n"));
  EXPECT_TRUE(s.record.all_outputs);
  EXPECT_EQ(s.record.every, 10);
}

TEST_F(ScenarioTest, NegativeStartAndExponentTimes) {
  // Fields in any order; quoted numbers are numbers.
  const Scenario s =
      load_scenario(write("components:\n"
                          "  body: {fmu: body_dynamics}\n"
                          "time: {start: -1.5, stop: 2.5e1, step: '5e-4'}\n"
                          "scenario: late_fields_are_fine\n"
                          "algorithm: gauss_seidel\n"));
  EXPECT_EQ(s.time.start_ns, -1'500'000'000);
  EXPECT_EQ(s.time.stop_ns, 25'000'000'000);
  EXPECT_EQ(s.time.step_ns, 500'000);
}

TEST_F(ScenarioTest, FmuPathsResolveAgainstTheScenarioFolder) {
  const Scenario s = load_scenario(write(kHead + "  a: {fmu: local.fmu}\n"
                                                 "  b: {fmu: sub/dir/b.fmu}\n"
                                                 "  c: {fmu: /opt/fmus/c.fmu}\n"
                                                 "  d: {fmu: ./unpacked/d}\n"
                                                 "  e: {fmu: panel_logic}\n"));
  ASSERT_EQ(s.components.size(), 5u);
  EXPECT_EQ(s.components[0].fmu_path, dir_ / "local.fmu");
  EXPECT_EQ(s.components[1].fmu_path, dir_ / "sub" / "dir" / "b.fmu");
  EXPECT_EQ(s.components[2].fmu_path, fs::path("/opt/fmus/c.fmu"));
  EXPECT_EQ(s.components[3].fmu_path, dir_ / "unpacked" / "d");
  EXPECT_TRUE(s.components[4].fmu_path.empty());
  EXPECT_EQ(s.components[4].fmu, "panel_logic");
}

TEST_F(ScenarioTest, FindComponent) {
  const Scenario s = load_scenario(write(kBase));
  ASSERT_NE(s.find_component("panel"), nullptr);
  EXPECT_EQ(s.find_component("panel")->fmu, "panel_logic");
  EXPECT_EQ(s.find_component("operator"), &s.components[2]);
  EXPECT_EQ(s.find_component("bdy"), nullptr);
  EXPECT_EQ(s.find_component(""), nullptr);
}

TEST_F(ScenarioTest, MarkAndErrorTexts) {
  EXPECT_EQ((Mark{"drill.yaml", 12, 5}).str(), "drill.yaml:12:5");
  EXPECT_EQ((Mark{"drill.yaml", 0, 0}).str(), "drill.yaml");
  const ScenarioError e(Mark{"drill.yaml", 12, 5}, "components.body.rate",
                        "expected a positive integer, got 'fast'");
  EXPECT_STREQ(e.what(),
               "drill.yaml:12:5: components.body.rate: expected a positive integer, got 'fast'");
  EXPECT_EQ(e.field, "components.body.rate");
  EXPECT_EQ(e.message, "expected a positive integer, got 'fast'");
  EXPECT_EQ(e.mark.line, 12);
  EXPECT_STREQ(ScenarioError(Mark{"a.yaml", 1, 1}, "", "the scenario file is empty").what(),
               "a.yaml:1:1: the scenario file is empty");
}

// ---- The file as a whole ------------------------------------------------------------------

TEST_F(ScenarioTest, UnreadableFileIsLineZeroWithTheReason) {
  const fs::path missing = dir_ / "no" / "such.yaml";
  try {
    load_scenario(missing);
    ADD_FAILURE() << "loaded a missing file";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.mark.file, missing.string());
    EXPECT_EQ(e.mark.line, 0);
    EXPECT_EQ(e.field, "");
    EXPECT_THAT(e.message, HasSubstr("No such file or directory"));
    EXPECT_EQ(std::string(e.what()), missing.string() + ": " + e.message);
  }
  try {
    load_scenario(dir_);
    ADD_FAILURE() << "loaded a directory";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.mark.line, 0);
    EXPECT_THAT(e.message, HasSubstr("Is a directory"));
  }
}

TEST_F(ScenarioTest, YamlSyntaxErrorHasYamlCppsPlace) {
  EXPECT_SCENARIO_ERROR("scenario: t\ntime: x: y\n", 2, 8, "",
                        "YAML syntax error: illegal map value");
  EXPECT_SCENARIO_ERROR("scenario: t\ntime: {stop: 1, step: 0.1\ncomponents: x\n", 3, 11, "",
                        "end of map flow not found");
}

TEST_F(ScenarioTest, EmptyFile) {
  EXPECT_SCENARIO_ERROR("", 1, 1, "", "the scenario file is empty");
  EXPECT_SCENARIO_ERROR("# only a comment\n\n", 1, 1, "", "the scenario file is empty");
  EXPECT_SCENARIO_ERROR("---\n...\n", 1, 1, "", "the scenario file is empty");
}

TEST_F(ScenarioTest, TopLevelMustBeAMapping) {
  EXPECT_SCENARIO_ERROR("just a scalar\n", 1, 1, "", "got 'just a scalar'");
  EXPECT_SCENARIO_ERROR("- scenario: t\n", 1, 1, "",
                        "expected a mapping (scenario, extends, description");
}

TEST_F(ScenarioTest, OneDocumentOnly) {
  EXPECT_SCENARIO_ERROR(kBase + "---\nscenario: u\n", 8, 1, "",
                        "expected one YAML document, found 2");
}

// ---- Schema -------------------------------------------------------------------------------

TEST_F(ScenarioTest, UnknownKeysAtEveryLevelSayWhatIsAllowed) {
  EXPECT_SCENARIO_ERROR(
      kBase + "algoritm: jacobi\n", 7, 1, "",
      "unknown key 'algoritm' (expected scenario, extends, description, time, algorithm, "
      "step_timeout, components, connections, record, drill, metrics, pass, compare, placement)");
  const ScenarioError e = error_of(kHead +
                                   "  body:\n"
                                   "    fmu: body_dynamics\n"
                                   "    paramters: {mass: 1}\n");
  EXPECT_EQ(e.what(), e.mark.file +
                          ":6:5: components.body: unknown key 'paramters' (expected fmu, rate, "
                          "parameters)");
  EXPECT_SCENARIO_ERROR(
      "scenario: t\ntime: {stop: 1, step: 0.1, strat: 0}\ncomponents: {b: {fmu: b}}\n", 2, 28,
      "time", "unknown key 'strat' (expected start, stop, step)");
  EXPECT_SCENARIO_ERROR(kBase + "connections:\n  - {from: body.r, too: panel.r}\n", 8, 20,
                        "connections[0]", "unknown key 'too' (expected from, to, variables)");
  EXPECT_SCENARIO_ERROR(kBase + "record: {variables: [body.r], evry: 2}\n", 7, 31, "record",
                        "unknown key 'evry' (expected variables, every)");
  EXPECT_SCENARIO_ERROR(kBase + "drill: {operator: operator, script: [], speed: 2}\n", 7, 41,
                        "drill", "unknown key 'speed' (expected operator, script)");
  EXPECT_SCENARIO_ERROR(
      kBase +
          "drill:\n  operator: operator\n  script:\n"
          "    - {at: 1, press: aah_button, for: 1, fro: 2}\n",
      10, 42, "drill.script[0]",
      "unknown key 'fro' (expected at, set, to, press, for, move, over, left, right)");
  EXPECT_SCENARIO_ERROR(kBase + "metrics:\n  m: {kind: max, of: body.r.x, units: m}\n", 8, 32,
                        "metrics.m",
                        "unknown key 'units' (expected kind, of, norm, center, within, unit)");
  EXPECT_SCENARIO_ERROR(kBase +
                            "metrics: {m: {kind: max, of: body.r.x}}\npass:\n"
                            "  - {metric: m, bellow: 3}\n",
                        9, 17, "pass[0]", "unknown key 'bellow' (expected metric, below, above)");
}

TEST_F(ScenarioTest, DuplicateKeys) {
  EXPECT_SCENARIO_ERROR(kHead +
                            "  body: {fmu: body_dynamics}\n"
                            "  body: {fmu: panel_logic}\n",
                        5, 3, "components", "duplicate key 'body' (first at line 4)");
  EXPECT_SCENARIO_ERROR(kBase + "time: {stop: 2, step: 0.1}\n", 7, 1, "",
                        "duplicate key 'time' (first at line 2)");
  EXPECT_SCENARIO_ERROR(kHead + "  body: {fmu: b, parameters: {mass: 1, mass: 2}}\n", 4, 40,
                        "components.body.parameters", "duplicate key 'mass'");
}

TEST_F(ScenarioTest, KeysMustBeNames) {
  EXPECT_SCENARIO_ERROR(kBase + "? [a, b]\n: 1\n", 7, 3, "", "expected a name as key, got a list");
}

TEST_F(ScenarioTest, MissingRequiredFields) {
  EXPECT_SCENARIO_ERROR(kHead + "  body:\n    rate: 2\n", 4, 3, "components.body",
                        "missing required field 'fmu'");
  EXPECT_SCENARIO_ERROR("# a drill\nscenario: t\ncomponents: {b: {fmu: b}}\n", 2, 1, "",
                        "missing required field 'time'");
  EXPECT_SCENARIO_ERROR("time: {stop: 1, step: 0.1}\ncomponents: {b: {fmu: b}}\n", 1, 1, "",
                        "missing required field 'scenario'");
  EXPECT_SCENARIO_ERROR("scenario: t\ntime: {stop: 1, step: 0.1}\n", 1, 1, "",
                        "missing required field 'components'");
  EXPECT_SCENARIO_ERROR("scenario: t\ntime: {stop: 1}\ncomponents: {b: {fmu: b}}\n", 2, 1, "time",
                        "missing required field 'step'");
  EXPECT_SCENARIO_ERROR("scenario: t\ntime:\n  step: 1\ncomponents: {b: {fmu: b}}\n", 2, 1, "time",
                        "missing required field 'stop'");
}

TEST_F(ScenarioTest, WrongTypes) {
  EXPECT_SCENARIO_ERROR("scenario: t\ntime: {stop: 1, step: fast}\ncomponents: {b: {fmu: b}}\n", 2,
                        23, "time.step", "expected a number of seconds, got 'fast'");
  EXPECT_SCENARIO_ERROR("scenario: t\ntime: 10\ncomponents: {b: {fmu: b}}\n", 2, 7, "time",
                        "expected a mapping (start, stop, step), got '10'");
  EXPECT_SCENARIO_ERROR(kHead + "  - body\n", 4, 3, "components",
                        "expected a mapping of component names to their specs, got a list");
  EXPECT_SCENARIO_ERROR(kHead + "  body: body_dynamics\n", 4, 9, "components.body",
                        "expected a mapping (fmu, rate, parameters), got 'body_dynamics'");
  EXPECT_SCENARIO_ERROR(kHead + "  body:\n", 4, 3, "components.body",
                        "expected a mapping (fmu, rate, parameters), got nothing");
  EXPECT_SCENARIO_ERROR(kHead + "  body: {fmu: [a]}\n", 4, 15, "components.body.fmu",
                        "expected a project component or a path to an .fmu, got a list");
  EXPECT_SCENARIO_ERROR(kHead + "  body: {fmu: b, parameters: {mass: [1, 2]}}\n", 4, 37,
                        "components.body.parameters.mass",
                        "expected a scalar value (string, number or bool), got a list");
  EXPECT_SCENARIO_ERROR(kHead + "  body: {fmu: b, parameters: [mass]}\n", 4, 30,
                        "components.body.parameters",
                        "expected a mapping of parameter names to values, got a list");
  EXPECT_SCENARIO_ERROR(kBase + "description: {a: 1}\n", 7, 14, "description",
                        "expected a string, got a mapping");
  EXPECT_SCENARIO_ERROR(kBase + "connections: {from: body.r, to: panel.r}\n", 7, 14, "connections",
                        "expected a list of connections, got a mapping");
  EXPECT_SCENARIO_ERROR(kBase + "connections: [body.r]\n", 7, 15, "connections[0]",
                        "expected a mapping (from, to, variables), got 'body.r'");
  EXPECT_SCENARIO_ERROR(kBase + "metrics:\n  m: {kind: final, of: body.r.x, norm: maybe}\n", 8, 40,
                        "metrics.m.norm", "expected true or false, got 'maybe'");
  EXPECT_SCENARIO_ERROR(kBase + "metrics:\n  m: {kind: final, of: body.r.x, center: 0}\n", 8, 42,
                        "metrics.m.center", "expected a list of numbers, got '0'");
  EXPECT_SCENARIO_ERROR(kBase + "metrics:\n  m: {kind: final, of: body.r.x, center: [zero]}\n", 8,
                        43, "metrics.m.center[0]", "expected a number, got 'zero'");
  EXPECT_SCENARIO_ERROR(kBase + "drill: {operator: operator, script: {at: 1}}\n", 7, 37,
                        "drill.script", "expected a list of events, got a mapping");
  EXPECT_SCENARIO_ERROR(kBase +
                            "drill:\n  operator: operator\n  script:\n"
                            "    - {at: 1, set: pwr_switch, to: on}\n",
                        10, 36, "drill.script[0].to", "expected a number or true/false, got 'on'");
}

TEST_F(ScenarioTest, InvalidScenarioName) {
  EXPECT_SCENARIO_ERROR("scenario: tumble arrest\n", 1, 11, "scenario",
                        "expected a name of letters, digits, _ and -, got 'tumble arrest'");
  EXPECT_SCENARIO_ERROR("scenario: \"\"\n", 1, 11, "scenario", "got ''");
  EXPECT_SCENARIO_ERROR("scenario:\n", 1, 1, "scenario", "expected a scenario name, got nothing");
}

TEST_F(ScenarioTest, ComponentNameWithADot) {
  EXPECT_SCENARIO_ERROR(kHead + "  body.x: {fmu: body_dynamics}\n", 4, 3, "components",
                        "component name 'body.x' cannot contain '.'");
}

TEST_F(ScenarioTest, InvalidOrEmptyComponentName) {
  EXPECT_SCENARIO_ERROR(kHead + "  'my body': {fmu: body_dynamics}\n", 4, 3, "components",
                        "invalid component name 'my body' (use letters, digits, _ and -)");
  EXPECT_SCENARIO_ERROR(kHead + "  \"\": {fmu: body_dynamics}\n", 4, 3, "components",
                        "a component name cannot be empty");
}

TEST_F(ScenarioTest, NoComponents) {
  EXPECT_SCENARIO_ERROR(kHead.substr(0, kHead.size() - 1) + " {}\n", 3, 13, "components",
                        "expected at least one component");
}

TEST_F(ScenarioTest, InvalidFmu) {
  EXPECT_SCENARIO_ERROR(kHead + "  body: {fmu: body dynamics}\n", 4, 15, "components.body.fmu",
                        "expected a project component (letters, digits, _ and -) or a path to an "
                        ".fmu, got 'body dynamics'");
  EXPECT_SCENARIO_ERROR(kHead + "  body: {fmu: fmus/}\n", 4, 15, "components.body.fmu",
                        "expected a path to an .fmu file, got 'fmus/'");
  EXPECT_SCENARIO_ERROR(kHead + "  body: {fmu: ''}\n", 4, 15, "components.body.fmu", "got ''");
}

TEST_F(ScenarioTest, EmptyParameterName) {
  EXPECT_SCENARIO_ERROR(kHead + "  body: {fmu: b, parameters: {'': 1}}\n", 4, 31,
                        "components.body.parameters", "a parameter name cannot be empty");
}

// ---- Time ---------------------------------------------------------------------------------

TEST_F(ScenarioTest, StepMustBePositive) {
  EXPECT_SCENARIO_ERROR("scenario: t\ntime: {stop: 1, step: 0}\ncomponents: {b: {fmu: b}}\n", 2, 23,
                        "time.step", "the step must be greater than 0 s, got 0 s");
  EXPECT_SCENARIO_ERROR("scenario: t\ntime: {stop: 1, step: -0.1}\ncomponents: {b: {fmu: b}}\n", 2,
                        23, "time.step", "got -0.1 s");
}

TEST_F(ScenarioTest, StopMustBeAfterStart) {
  EXPECT_SCENARIO_ERROR(
      "scenario: t\ntime: {start: 5, stop: 5, step: 0.1}\n"
      "components: {b: {fmu: b}}\n",
      2, 24, "time.stop", "the stop must be after the start (5 s), got 5 s");
  EXPECT_SCENARIO_ERROR("scenario: t\ntime: {stop: -1, step: 0.1}\ncomponents: {b: {fmu: b}}\n", 2,
                        14, "time.stop", "after the start (0 s), got -1 s");
}

TEST_F(ScenarioTest, TimesMustBeWholeNanoseconds) {
  EXPECT_SCENARIO_ERROR(
      "scenario: t\ntime: {stop: 1, step: 0.0000000001}\n"
      "components: {b: {fmu: b}}\n",
      2, 23, "time.step", "0.0000000001 s is not a whole number of nanoseconds");
  EXPECT_SCENARIO_ERROR(
      "scenario: t\ntime: {start: 0.5e-10, stop: 1, step: 0.1}\n"
      "components: {b: {fmu: b}}\n",
      2, 15, "time.start", "is not a whole number of nanoseconds");
}

TEST_F(ScenarioTest, StopMustBeAWholeNumberOfSteps) {
  const ScenarioError e =
      error_of("scenario: t\ntime: {stop: 10.005, step: 0.01}\ncomponents: {b: {fmu: b}}\n");
  EXPECT_EQ(e.mark.line, 2);
  EXPECT_EQ(e.mark.column, 14);
  EXPECT_EQ(e.field, "time.stop");
  EXPECT_EQ(e.message, "10.005 s is not a whole number of steps of 0.01 s from 0");
  EXPECT_SCENARIO_ERROR(
      "scenario: t\ntime: {start: 0.003, stop: 1, step: 0.01}\n"
      "components: {b: {fmu: b}}\n",
      2, 28, "time.stop", "1 s is not a whole number of steps of 0.01 s from 0.003");
}

TEST_F(ScenarioTest, TimesOutOfRange) {
  EXPECT_SCENARIO_ERROR("scenario: t\ntime: {stop: 1e30, step: 0.1}\ncomponents: {b: {fmu: b}}\n",
                        2, 14, "time.stop", "1e30 s is out of range");
  EXPECT_SCENARIO_ERROR(
      "scenario: t\ntime: {start: -9e9, stop: 9e9, step: 1}\n"
      "components: {b: {fmu: b}}\n",
      2, 27, "time.stop", "out of range");
}

// ---- Components ---------------------------------------------------------------------------

TEST_F(ScenarioTest, RateMustBeAPositiveInteger) {
  EXPECT_SCENARIO_ERROR(kHead + "  body: {fmu: b, rate: 0}\n", 4, 24, "components.body.rate",
                        "expected a positive integer, got '0'");
  EXPECT_SCENARIO_ERROR(kHead + "  body: {fmu: b, rate: 1.5}\n", 4, 24, "components.body.rate",
                        "expected a positive integer, got '1.5'");
  EXPECT_SCENARIO_ERROR(kHead + "  body: {fmu: b, rate: fast}\n", 4, 24, "components.body.rate",
                        "expected a positive integer, got 'fast'");
  EXPECT_SCENARIO_ERROR(kHead + "  body: {fmu: b, rate: 99999999999}\n", 4, 24,
                        "components.body.rate", "expected a positive integer");
}

TEST_F(ScenarioTest, UnknownAlgorithmListsTheValidOnes) {
  EXPECT_SCENARIO_ERROR(kBase + "algorithm: seidel\n", 7, 12, "algorithm",
                        "unknown algorithm 'seidel' (expected gauss_seidel, jacobi)");
}

// ---- Connections --------------------------------------------------------------------------

TEST_F(ScenarioTest, ConnectionToAnUndeclaredComponent) {
  const ScenarioError e = error_of(kBase +
                                   "connections:\n"
                                   "  - {from: panel.force, to: body.force}\n"
                                   "  - {from: panel.torque, to: body.torque}\n"
                                   "  - {from: body.r, to: bdy.r}\n");
  EXPECT_EQ(e.mark.line, 10);
  EXPECT_EQ(e.mark.column, 24);
  EXPECT_EQ(std::string(e.what()),
            e.mark.file +
                ":10:24: connections[2].to: unknown component 'bdy' (declared: body, panel, "
                "operator)");
  EXPECT_SCENARIO_ERROR(kBase + "connections:\n  - {from: pnl.force, to: body.force}\n", 8, 12,
                        "connections[0].from", "unknown component 'pnl'");
}

TEST_F(ScenarioTest, EndpointMustBeComponentDotVariable) {
  EXPECT_SCENARIO_ERROR(kBase + "connections:\n  - {from: panel, to: body.force}\n", 8, 12,
                        "connections[0].from", "expected component.variable, got 'panel'");
  EXPECT_SCENARIO_ERROR(kBase + "connections:\n  - {from: panel.force, to: body.}\n", 8, 29,
                        "connections[0].to", "expected component.variable, got 'body.'");
  EXPECT_SCENARIO_ERROR(kBase + "connections:\n  - {from: .force, to: body.force}\n", 8, 12,
                        "connections[0].from", "expected component.variable, got '.force'");
  EXPECT_SCENARIO_ERROR(kBase + "connections:\n  - {from: panel.force}\n", 8, 5, "connections[0]",
                        "missing required field 'to'");
}

TEST_F(ScenarioTest, ConnectionToItself) {
  EXPECT_SCENARIO_ERROR(kBase + "connections:\n  - {from: body.r, to: body.r}\n", 8, 24,
                        "connections[0].to", "connects body.r to itself");
}

TEST_F(ScenarioTest, BulkConnectionForm) {
  EXPECT_SCENARIO_ERROR(kBase + "connections:\n  - {from: body.r, to: panel, variables: [r]}\n", 8,
                        12, "connections[0].from",
                        "with 'variables' (the bulk form) this is a bare component name, got "
                        "'body.r'");
  EXPECT_SCENARIO_ERROR(kBase + "connections:\n  - {from: body, to: panl, variables: [r]}\n", 8, 22,
                        "connections[0].to", "unknown component 'panl'");
  EXPECT_SCENARIO_ERROR(kBase + "connections:\n  - {from: body, to: panel, variables: []}\n", 8, 40,
                        "connections[0].variables", "expected at least one variable");
  EXPECT_SCENARIO_ERROR(kBase + "connections:\n  - {from: body, to: panel, variables: [r, '']}\n",
                        8, 44, "connections[0].variables[1]", "a variable name cannot be empty");
  EXPECT_SCENARIO_ERROR(kBase + "connections:\n  - {from: body, to: body, variables: [r]}\n", 8, 22,
                        "connections[0].to", "connects component 'body' to itself");
}

TEST_F(ScenarioTest, InputConnectedTwice) {
  EXPECT_SCENARIO_ERROR(kBase +
                            "connections:\n"
                            "  - {from: body, to: panel, variables: [r, v]}\n"
                            "  - {from: operator.v, to: panel.v}\n",
                        9, 28, "connections[1].to",
                        "input panel.v is already connected (connections[0].variables[1])");
}

// ---- Record -------------------------------------------------------------------------------

TEST_F(ScenarioTest, RecordEveryMustBeAPositiveInteger) {
  EXPECT_SCENARIO_ERROR(kBase + "record:\n  every: 0\n", 8, 10, "record.every",
                        "expected a positive integer, got '0'");
}

TEST_F(ScenarioTest, RecordVariablesNameDeclaredComponents) {
  EXPECT_SCENARIO_ERROR(kBase + "record:\n  variables: [body.r, bdy.v]\n", 8, 23,
                        "record.variables[1]", "unknown component 'bdy'");
  EXPECT_SCENARIO_ERROR(kBase + "record:\n  variables: [body]\n", 8, 15, "record.variables[0]",
                        "expected component.variable, got 'body'");
}

TEST_F(ScenarioTest, RecordIsAllOrAMapping) {
  EXPECT_SCENARIO_ERROR(kBase + "record: some\n", 7, 9, "record",
                        "expected \"all\" or a mapping (variables, every), got 'some'");
  EXPECT_SCENARIO_ERROR(kBase + "record: [body.r]\n", 7, 9, "record", "got a list");
}

// ---- Placement ----------------------------------------------------------------------------

TEST_F(ScenarioTest, PlacementNamesANodeForDeclaredComponents) {
  const fs::path path = write(kBase + "placement:\n  body: gpu-box\n  panel: gpu-box\n");
  const Scenario s = load_scenario(path);
  ASSERT_EQ(s.placement.size(), 2u);
  EXPECT_EQ(s.node_of("body"), "gpu-box");
  EXPECT_EQ(s.node_of("panel"), "gpu-box");
  EXPECT_EQ(s.node_of("operator"), "");  // in process
  EXPECT_EQ(s.placement[1].mark.line, 9);
}

TEST_F(ScenarioTest, PlacementErrors) {
  EXPECT_SCENARIO_ERROR(kBase + "placement:\n  bdy: box\n", 8, 3, "placement.bdy",
                        "unknown component 'bdy' (declared: body, panel, operator)");
  EXPECT_SCENARIO_ERROR(kBase + "placement:\n  body: gpu.box\n", 8, 9, "placement.body",
                        "expected a node name of letters, digits, _ and -, got 'gpu.box'");
  EXPECT_SCENARIO_ERROR(kBase + "placement:\n  body: [a, b]\n", 8, 9, "placement.body",
                        "expected a node name, got a list");
  EXPECT_SCENARIO_ERROR(kBase + "placement: [body]\n", 7, 12, "placement",
                        "expected a mapping of component names to node names, got a list");
}

// ---- Drill --------------------------------------------------------------------------------

const std::string kDrill = kBase + "drill:\n  operator: operator\n  script:\n";  // to line 9

TEST_F(ScenarioTest, DrillOperatorMustBeDeclared) {
  EXPECT_SCENARIO_ERROR(kBase + "drill:\n  operator: pilot\n  script: []\n", 8, 13,
                        "drill.operator",
                        "unknown component 'pilot' (declared: body, panel, operator)");
  EXPECT_SCENARIO_ERROR(kBase + "drill:\n  script: []\n", 7, 1, "drill",
                        "missing required field 'operator'");
}

TEST_F(ScenarioTest, DrillEventNeedsAt) {
  EXPECT_SCENARIO_ERROR(kDrill + "    - {set: pwr_switch, to: 1}\n", 10, 7, "drill.script[0]",
                        "missing required field 'at'");
}

TEST_F(ScenarioTest, DrillEventAtMustBeANonNegativeNumber) {
  EXPECT_SCENARIO_ERROR(kDrill + "    - {at: -1, set: pwr_switch, to: 1}\n", 10, 12,
                        "drill.script[0].at", "must be >= 0 s, got -1");
  EXPECT_SCENARIO_ERROR(kDrill +
                            "    - {at: 1, set: pwr_switch, to: 1}\n"
                            "    - {at: soon, set: pwr_switch, to: 0}\n",
                        11, 12, "drill.script[1].at", "expected a number of seconds, got 'soon'");
}

TEST_F(ScenarioTest, DrillEventIsEitherSetOrPress) {
  EXPECT_SCENARIO_ERROR(
      kDrill + "    - {at: 1, set: pwr_switch, to: 1, press: aah_button, for: 1}\n", 10, 39,
      "drill.script[0]",
      "expected exactly one of 'set' (with 'to'), 'press' (with 'for'), 'move' (with 'to', "
      "optional 'over') or a gesture ('left' or 'right'), got 'set' and 'press'");
  EXPECT_SCENARIO_ERROR(kDrill + "    - {at: 1}\n", 10, 7, "drill.script[0]",
                        "expected exactly one of 'set' (with 'to'), 'press' (with 'for'), "
                        "'move' (with 'to', optional 'over') or a gesture ('left' or 'right')");
}

// kDrill with the project's operator (the same lines and columns).
std::string devices_drill() {
  std::string text = kDrill;
  const std::string op = "  operator: {fmu: operator}\n";
  text.replace(text.find(op), op.size(), "  operator: {fmu: devices}\n");
  return text;
}

#define EXPECT_INITIALISATION_ERROR(text, ...)                \
  do {                                                        \
    SCOPED_TRACE("here");                                     \
    expect_place(initialisation_error_of(text), __VA_ARGS__); \
  } while (0)

TEST_F(ScenarioTest, AGestureTheOperatorCannotPlayPointsAtItsEvent) {
  // The file itself is fine: what only the operator knows, it finds in its initialisation.
  const std::string drill = devices_drill();
  ASSERT_NO_THROW(load_scenario(write(drill + "    - {at: 1, right: wave hello}\n")));
  // The second gesture starts before the first has ended: the operator says so, and the error
  // points at the scenario's event, not at what the operator was handed.
  EXPECT_INITIALISATION_ERROR(drill + "    - {at: 1, right: flip pwr_switch on}\n" +
                                  "    - {at: 1.5, right: press rtrn_button}\n",
                              11, 24, "drill.script", "before");
  EXPECT_INITIALISATION_ERROR(drill + "    - {at: 1, right: wave hello}\n", 10, 22, "drill.script",
                              "gesture");
  // A head turn past half a revolution, likewise: the event's own line.
  EXPECT_INITIALISATION_ERROR(drill + "    - {at: 0.5, set: pwr_switch, to: 1}\n" +
                                  "    - {at: 1, move: head.pitch, to: 4, over: 1}\n",
                              11, 7, "drill.script",
                              "value 4 for head.pitch out of range [-pi, pi] rad");
}

// An invalid gesture in block style: the message is the operator's, the place the YAML's.
TEST_F(ScenarioTest, AnInvalidGestureIsReportedAtItsYamlLineThroughInitialisation) {
  EXPECT_INITIALISATION_ERROR(devices_drill() +
                                  "    - at: 0.5\n"                          // 10
                                  "      set: pwr_switch\n"                  // 11
                                  "      to: 1\n"                            // 12
                                  "    - at: 2\n"                            // 13
                                  "      left: flip pwr_switch sideways\n",  // 14
                              14, 13, "drill.script", "expected 'on' or 'off', got 'sideways'");
}

TEST_F(ScenarioTest, DrillSetNeedsTo) {
  EXPECT_SCENARIO_ERROR(kDrill + "    - at: 1\n      set: pwr_switch\n", 10, 7, "drill.script[0]",
                        "missing required field 'to'");
}

TEST_F(ScenarioTest, DrillPressNeedsFor) {
  EXPECT_SCENARIO_ERROR(kDrill + "    - {at: 1, press: aah_button}\n", 10, 7, "drill.script[0]",
                        "missing required field 'for'");
}

TEST_F(ScenarioTest, DrillMixedUpPairs) {
  EXPECT_SCENARIO_ERROR(kDrill + "    - {at: 1, set: pwr_switch, to: 1, for: 2}\n", 10, 39,
                        "drill.script[0].for", "'for' goes with 'press'");
  EXPECT_SCENARIO_ERROR(kDrill + "    - {at: 1, press: aah_button, to: 1, for: 1}\n", 10, 34,
                        "drill.script[0].to", "'to' goes with 'set'");
}

TEST_F(ScenarioTest, DrillPressForMustBePositive) {
  EXPECT_SCENARIO_ERROR(kDrill + "    - {at: 1, press: aah_button, for: 0}\n", 10, 39,
                        "drill.script[0].for", "must be greater than 0 s, got 0");
}

TEST_F(ScenarioTest, DrillReadingMustBeNamed) {
  EXPECT_SCENARIO_ERROR(kDrill + "    - {at: 1, press: '', for: 1}\n", 10, 22,
                        "drill.script[0].press", "the reading cannot be empty");
}

// Hand moves: a coordinate of the operator's hand targets, to a value, over a duration (0, or
// left out, jumps). In a flow mapping the coordinate is quoted (YAML reads [ ] there as a
// list); in block style it need not be.
TEST_F(ScenarioTest, DrillMoveEvents) {
  const fs::path f = write(kDrill +
                           "    - {at: 1.0, move: 'right.qd[1]', to: 0.3, over: 0.5}\n"  // 10
                           "    - {at: 1.0, move: 'left.qd[21]', to: -0.25}\n"           // 11
                           "    - at: 2\n"                                               // 12
                           "      move: right.qd[6]\n"
                           "      to: -1.5708\n"
                           "      over: 0\n"
                           "    - {at: 3, press: aah_button, for: 0.3}\n"  // 16
                           "    - {at: 4, set: pwr_switch, to: 1}\n");     // 17
  const Scenario s = load_scenario(f);
  ASSERT_TRUE(s.drill.has_value());
  const auto& e = s.drill->script;
  ASSERT_EQ(e.size(), 5u);
  EXPECT_EQ(e[0].action, DrillAction::move);
  EXPECT_EQ(e[0].at, 1.0);
  EXPECT_EQ(e[0].reading, "right.qd[1]");
  EXPECT_EQ(e[0].value, 0.3);
  EXPECT_EQ(e[0].duration, 0.5);
  EXPECT_EQ(e[0].mark.str(), f.string() + ":10:7");
  EXPECT_EQ(e[1].action, DrillAction::move);
  EXPECT_EQ(e[1].reading, "left.qd[21]");
  EXPECT_EQ(e[1].value, -0.25);
  EXPECT_EQ(e[1].duration, 0.0);  // 'over' left out: a jump
  EXPECT_EQ(e[2].action, DrillAction::move);
  EXPECT_EQ(e[2].reading, "right.qd[6]");
  EXPECT_EQ(e[2].duration, 0.0);
  EXPECT_EQ(e[2].mark.str(), f.string() + ":12:7");
  EXPECT_EQ(e[3].action, DrillAction::press);
  EXPECT_EQ(e[3].value, 1.0);
  EXPECT_EQ(e[4].action, DrillAction::set);
}

TEST_F(ScenarioTest, DrillMoveErrors) {
  const std::string coordinates =
      "expected a hand coordinate left.qd[K] or right.qd[K] (K = 1..21) or a head angle "
      "head.yaw, head.pitch or head.roll";
  struct Case {
    std::string event;  // line 10
    int column;
    std::string field, phrase;
  };
  std::vector<Case> cases = {
      {"{at: 1, move: pwr_switch, to: 1}", 21, "move", coordinates + ", got 'pwr_switch'"},
      {"{at: 1, move: '', to: 1}", 21, "move", "the reading cannot be empty"},
      {"{at: 1, set: 'right.qd[1]', to: 0.3}", 20, "set",
       "a hand coordinate or a head angle changes by 'move' (with 'to', and 'over' for a ramp), "
       "got 'right.qd[1]'"},
      {"{at: 1, press: 'left.qd[7]', for: 1}", 22, "press",
       "a hand coordinate or a head angle changes by 'move'"},
      {"{at: 1, set: head.pitch, to: -0.5}", 20, "set",
       "a hand coordinate or a head angle changes by 'move'"},
      {"{at: 1, set: pwr_switch, to: 1, over: 2}", 39, "over", "'over' goes with 'move'"},
      {"{at: 1, press: aah_button, for: 1, over: 2}", 42, "over", "'over' goes with 'move'"},
      {"{at: 1, move: 'right.qd[1]', to: 0.3, for: 2}", 45, "for",
       "'for' goes with 'press'; a 'move' takes 'over' (its duration)"},
      {"{at: 1, move: 'right.qd[1]', to: 0.3, over: -0.5}", 51, "over",
       "must be >= 0 s (0 jumps), got -0.5"},
      {"{at: 1, move: 'right.qd[1]', to: 0.3, over: slow}", 51, "over",
       "expected a number of seconds, got 'slow'"},
      {"{at: 1, move: 'right.qd[1]', to: true}", 40, "to",
       "expected a number (m or rad), got 'true'"},
      {"{at: 1, move: 'right.qd[1]', over: 1}", 7, "",
       "missing required field 'to' (where 'move' takes the coordinate, m or rad)"},
      {"{at: 1, move: 'right.qd[1]', to: 0.3, set: pwr_switch}", 45, "", "got 'set' and 'move'"},
      {"{at: 1, press: aah_button, for: 1, move: 'right.qd[1]'}", 42, "", "got 'press' and 'move'"},
  };
  // Not one of the 42 coordinates: out of range, or not written as the FMU names it.
  for (const char* bad : {"right.qd[22]", "right.qd[0]", "right.qd[01]", "right.q[1]",
                          "right.qd_dot[1]", "middle.qd[1]", "right.qd[1", "right.qd[]"}) {
    cases.push_back({std::string("{at: 1, move: '") + bad + "', to: 1}", 21, "move",
                     coordinates + ", got '" + bad + "'"});
  }
  for (const Case& c : cases) {
    SCOPED_TRACE(c.event);
    expect_error(kDrill + "    - " + c.event + "\n", 10, c.column,
                 "drill.script[0]" + (c.field.empty() ? "" : "." + c.field), c.phrase);
  }
}

// The scenario's events as the operator gets them (its `drill` parameter, JSON) and plays them:
// the same times, readings, values and durations, and the hand targets it then plays.
TEST_F(ScenarioTest, DrillIsHandedToTheOperatorAsJson) {
  const Scenario s =
      load_scenario(write(kDrill + "    - {at: 0.5, set: pwr_switch, to: 1}\n"
                                   "    - {at: 1.0, move: 'right.qd[1]', to: 0.3, over: 0.5}\n"
                                   "    - {at: 1.0, move: 'right.qd[6]', to: -1.5708, over: 0.25}\n"
                                   "    - {at: 1.2, press: aah_button, for: 0.3}\n"
                                   "    - {at: 2, move: 'left.qd[10]', to: 1.1}\n"));
  const std::string text = drill_json(*s.drill);
  EXPECT_THAT(
      text, HasSubstr("\n  {\"at\": 1, \"move\": \"right.qd[1]\", \"to\": 0.3, \"over\": 0.5},\n"));
  EXPECT_THAT(text,
              HasSubstr("\n  {\"at\": 2, \"move\": \"left.qd[10]\", \"to\": 1.1, \"over\": 0}\n"));
  EXPECT_THAT(text, HasSubstr("\n  {\"at\": 1.2, \"press\": \"aah_button\", \"for\": 0.3},\n"));
  namespace dv = lifeline::devices;
  const dv::Script script = dv::parse_drill(text);
  ASSERT_EQ(script.events.size(), 2u);
  EXPECT_EQ(script.events[0].time, 0.5);
  EXPECT_EQ(script.events[0].reading, dv::Reading::pwr_switch);
  EXPECT_EQ(script.events[0].value, 1.0);
  EXPECT_EQ(script.events[1].reading, dv::Reading::aah_button);
  EXPECT_EQ(script.events[1].duration, 0.3);
  ASSERT_EQ(script.moves.size(), 3u);
  EXPECT_EQ(script.moves[0].hand, dv::Hand::right);
  EXPECT_EQ(script.moves[0].coordinate, 0);
  EXPECT_EQ(script.moves[0].time, 1.0);
  EXPECT_EQ(script.moves[0].to, 0.3);
  EXPECT_EQ(script.moves[0].duration, 0.5);
  EXPECT_EQ(script.moves[1].coordinate, 5);
  EXPECT_EQ(script.moves[1].to, -1.5708);
  EXPECT_EQ(script.moves[1].duration, 0.25);
  EXPECT_EQ(script.moves[2].hand, dv::Hand::left);
  EXPECT_EQ(script.moves[2].coordinate, 9);
  EXPECT_EQ(script.moves[2].duration, 0.0);
  const dv::HandTargets mid = dv::evaluate_hands(script, 1.25);
  EXPECT_NEAR(mid.qd[1][0], 0.15 + 0.5 * (0.3 - 0.15), 1e-15);
  EXPECT_NEAR(mid.qd_dot[1][0], (0.3 - 0.15) / 0.5, 1e-12);
  EXPECT_EQ(mid.qd[1][5], -1.5708);
  EXPECT_EQ(dv::evaluate_hands(script, 2.0).qd[0][9], 1.1);
}

// A gesture's words reach the operator as written, whatever characters they hold; an empty
// drill is an empty array (the operator then plays nothing rather than its `source`).
TEST_F(ScenarioTest, DrillJsonKeepsEveryCharacterOfAGesture) {
  const Scenario s = load_scenario(
      write(kDrill + "    - {at: 1, left: \"grasp \\\"joy\\\\stick\\\" \\t\\u00e9\"}\n"));
  const std::vector<lifeline::devices::DrillEvent> events =
      lifeline::devices::read_drill(drill_json(*s.drill));
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].action, lifeline::devices::DrillAction::gesture);
  EXPECT_EQ(events[0].hand, lifeline::devices::Hand::left);
  EXPECT_EQ(events[0].gesture, s.drill->script[0].gesture);
  EXPECT_EQ(events[0].gesture, "grasp \"joy\\stick\" \t\u00e9");
  EXPECT_EQ(drill_json(Drill{}), "[]\n");
}

// ---- Metrics and pass criteria ------------------------------------------------------------

const std::string kMetrics = kBase + "metrics:\n";  // metric on line 8

TEST_F(ScenarioTest, UnknownMetricKind) {
  EXPECT_SCENARIO_ERROR(kMetrics + "  m: {kind: average, of: body.r.x}\n", 8, 13, "metrics.m.kind",
                        "unknown kind 'average' (expected settle, integral, final, max)");
}

TEST_F(ScenarioTest, SettleNeedsANonNegativeWithin) {
  EXPECT_SCENARIO_ERROR(kMetrics + "  m: {kind: settle, of: body.r.x}\n", 8, 3, "metrics.m",
                        "missing required field 'within' (kind settle needs it)");
  EXPECT_SCENARIO_ERROR(kMetrics + "  m: {kind: settle, of: body.r.x, within: -1}\n", 8, 43,
                        "metrics.m.within", "must be >= 0, got -1");
}

TEST_F(ScenarioTest, WithinIsForSettleOnly) {
  EXPECT_SCENARIO_ERROR(kMetrics + "  m: {kind: final, of: body.r.x, within: 1}\n", 8, 34,
                        "metrics.m.within", "'within' applies only to kind settle");
}

TEST_F(ScenarioTest, CenterHasOneValuePerVariable) {
  EXPECT_SCENARIO_ERROR(
      kMetrics + "  m: {kind: final, of: [body.r.x, body.r.y], norm: true, center: [0]}\n", 8, 66,
      "metrics.m.center", "has 1 value(s) but 'of' has 2 variable(s)");
}

TEST_F(ScenarioTest, MetricVariablesNameDeclaredComponents) {
  EXPECT_SCENARIO_ERROR(kMetrics + "  m: {kind: max, of: [bdy.r.x]}\n", 8, 23, "metrics.m.of[0]",
                        "unknown component 'bdy' (declared: body, panel, operator)");
  EXPECT_SCENARIO_ERROR(kMetrics + "  m: {kind: max, of: []}\n", 8, 22, "metrics.m.of",
                        "expected at least one variable");
  EXPECT_SCENARIO_ERROR(kMetrics + "  m: {kind: max}\n", 8, 3, "metrics.m",
                        "missing required field 'of'");
}

TEST_F(ScenarioTest, InvalidMetricName) {
  EXPECT_SCENARIO_ERROR(kMetrics + "  'time to arrest': {kind: max, of: body.r.x}\n", 8, 3,
                        "metrics", "invalid metric name 'time to arrest'");
}

const std::string kPass = kMetrics + "  m: {kind: max, of: body.r.x}\npass:\n";  // criterion on 10

TEST_F(ScenarioTest, PassNeedsADeclaredMetric) {
  EXPECT_SCENARIO_ERROR(kPass + "  - {metric: n, below: 1}\n", 10, 14, "pass[0].metric",
                        "unknown metric 'n' (declared: m)");
  EXPECT_SCENARIO_ERROR(kBase + "pass:\n  - {metric: n, below: 1}\n", 8, 14, "pass[0].metric",
                        "unknown metric 'n' (no metrics declared)");
}

TEST_F(ScenarioTest, PassNeedsBelowOrAbove) {
  EXPECT_SCENARIO_ERROR(kPass + "  - {metric: m, below: 1}\n  - {metric: m}\n", 11, 5, "pass[1]",
                        "expected 'below' or 'above' (or both)");
  EXPECT_SCENARIO_ERROR(kPass + "  - {metric: m, below: low}\n", 10, 24, "pass[0].below",
                        "expected a number, got 'low'");
}

TEST_F(ScenarioTest, PassBandThatCanNeverHold) {
  EXPECT_SCENARIO_ERROR(kPass + "  - {metric: m, below: 1, above: 2}\n", 10, 34, "pass[0].above",
                        "can never pass: above 2 and below 1");
}

// ---- Robustness ---------------------------------------------------------------------------

// Whatever the text, loading either succeeds or throws ScenarioError.
TEST_F(ScenarioTest, NeverCrashesOnMangledInput) {
  const auto survives = [](const std::string& text) {
    const fs::path path = write(text);
    try {
      load_scenario(path);
    } catch (const ScenarioError& e) {
      EXPECT_FALSE(e.mark.file.empty());
      EXPECT_GE(e.mark.line, 1) << e.what();  // only an unreadable file has no place
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a ScenarioError: " << e.what() << "\nfor:\n" << text;
    }
  };
  const std::vector<std::string> odd = {"[",
                                        "{",
                                        "]",
                                        "- - -",
                                        "~",
                                        "scenario: [a]\n",
                                        "!!binary x",
                                        "&a [*a]",
                                        "components: !!map {}\n",
                                        std::string("scenario: t\0\n", 13),
                                        "\xff\xfe\x00garbage",
                                        std::string(5000, '[') + std::string(5000, ']'),
                                        "a: &x {b: *x}\n",
                                        kBase + "connections: [[], {}, ~, 1]\n",
                                        kBase + "drill: [a]\n",
                                        kBase + "metrics: [a]\n",
                                        kBase + "pass: {a: 1}\n",
                                        kBase + "record: {variables: ~}\n",
                                        "? \n: \n"};
  for (const std::string& text : odd) survives(text);
  const std::string marks = "{}[]:-, \n\"'&*!#|>?%@`";
  for (std::size_t i = 0; i < kFull.size(); ++i) {
    survives(kFull.substr(0, i));
    survives(kFull.substr(0, i) + kFull[i] + "\n" + kFull.substr(i + 1));
    survives(kFull.substr(0, i) + marks[i % marks.size()] + kFull.substr(i + 1));
  }
}

}  // namespace
}  // namespace lifeline::master

// ---- Verification pairs (compare) ---------------------------------------------------------

namespace lifeline::master {
namespace {

const std::string kCompare = kBase + "compare:\n";  // pairs from line 8 on

TEST_F(ScenarioTest, CompareLoadsEveryPairAsWritten) {
  const fs::path path = write(kCompare +
                              "  - {name: fast, a: body, b: panel, variables: [r, q.w, omega]}\n"
                              "  - a: panel\n"
                              "    b: body\n"
                              "    variables: energy\n"
                              "pass:\n"
                              "  - {metric: fast.q.w, below: 1e-3}\n"
                              "  - {metric: panel_vs_body.energy, above: 0}\n");
  const Scenario s = load_scenario(path);
  ASSERT_EQ(s.compare.size(), 2u);
  const Comparison& c = s.compare[0];
  EXPECT_EQ(c.name, "fast");
  EXPECT_EQ(c.a, "body");
  EXPECT_EQ(c.b, "panel");
  ASSERT_EQ(c.variables.size(), 3u);
  EXPECT_EQ(c.variables[1].name, "q.w");
  EXPECT_EQ(c.variables[1].mark.str(), path.string() + ":8:52");
  EXPECT_EQ(c.mark.str(), path.string() + ":8:5");
  EXPECT_EQ(c.a_mark.str(), path.string() + ":8:21");
  EXPECT_EQ(c.b_mark.str(), path.string() + ":8:30");
  EXPECT_EQ(s.compare[1].name, "panel_vs_body");  // the default: a_vs_b
  ASSERT_EQ(s.compare[1].variables.size(), 1u);
  EXPECT_EQ(s.compare[1].variables[0].name, "energy");
  EXPECT_EQ(s.find_comparison("fast"), &s.compare[0]);
  EXPECT_EQ(s.find_comparison("slow"), nullptr);
  ASSERT_EQ(s.pass.size(), 2u);
  EXPECT_EQ(s.pass[0].metric, "fast.q.w");

  // Left empty it is absent.
  EXPECT_TRUE(load_scenario(write(kCompare)).compare.empty());
}

TEST_F(ScenarioTest, ComparePairsNameDeclaredComponents) {
  EXPECT_SCENARIO_ERROR(kCompare + "  - {a: body, b: bdy, variables: [r]}\n", 8, 18, "compare[0].b",
                        "unknown component 'bdy' (declared: body, panel, operator)");
  EXPECT_SCENARIO_ERROR(kCompare + "  - {a: [body], b: panel, variables: [r]}\n", 8, 9,
                        "compare[0].a", "expected a component name, got a list");
}

TEST_F(ScenarioTest, CompareNeedsTwoDifferentComponents) {
  EXPECT_SCENARIO_ERROR(kCompare + "  - {a: body, b: body, variables: [r]}\n", 8, 18,
                        "compare[0].b",
                        "compares component 'body' with itself (a and b must differ)");
  EXPECT_SCENARIO_ERROR(kCompare + "  - {a: body, variables: [r]}\n", 8, 5, "compare[0]",
                        "missing required field 'b'");
}

TEST_F(ScenarioTest, CompareNeedsVariables) {
  EXPECT_SCENARIO_ERROR(kCompare + "  - {a: body, b: panel}\n", 8, 5, "compare[0]",
                        "missing required field 'variables' (what to compare)");
  EXPECT_SCENARIO_ERROR(kCompare + "  - {a: body, b: panel, variables: []}\n", 8, 36,
                        "compare[0].variables", "expected at least one variable");
  EXPECT_SCENARIO_ERROR(kCompare + "  - {a: body, b: panel, variables: [r, '']}\n", 8, 40,
                        "compare[0].variables[1]", "a variable name cannot be empty");
}

TEST_F(ScenarioTest, CompareVariableListedTwice) {
  EXPECT_SCENARIO_ERROR(kCompare + "  - {a: body, b: panel, variables: [r, q, r]}\n", 8, 43,
                        "compare[0].variables[2]",
                        "variable 'r' is listed twice (first: compare[0].variables[0])");
}

TEST_F(ScenarioTest, CompareNamesAreUnique) {
  EXPECT_SCENARIO_ERROR(kCompare +
                            "  - {name: p, a: body, b: panel, variables: [r]}\n"
                            "  - {name: p, a: panel, b: body, variables: [q]}\n",
                        9, 12, "compare[1].name",
                        "comparison 'p' is declared twice (first: compare[0])");
  // A default name counts too; the entry is the place.
  EXPECT_SCENARIO_ERROR(kCompare +
                            "  - {name: body_vs_panel, a: body, b: operator, variables: [r]}\n"
                            "  - {a: body, b: panel, variables: [q]}\n",
                        9, 5, "compare[1]",
                        "comparison 'body_vs_panel' is declared twice (first: compare[0])");
}

TEST_F(ScenarioTest, CompareNameIsLettersDigitsUnderscoreAndDash) {
  EXPECT_SCENARIO_ERROR(kCompare + "  - {name: a.b, a: body, b: panel, variables: [r]}\n", 8, 12,
                        "compare[0].name",
                        "invalid comparison name 'a.b' (use letters, digits, _ and -)");
}

TEST_F(ScenarioTest, CompareUnknownKeysAndShape) {
  EXPECT_SCENARIO_ERROR(kCompare + "  - {a: body, b: panel, variables: [r], tolerance: 1}\n", 8, 41,
                        "compare[0]", "unknown key 'tolerance' (expected name, a, b, variables)");
  EXPECT_SCENARIO_ERROR(kBase + "compare: {a: body, b: panel}\n", 7, 10, "compare",
                        "expected a list of comparisons {name, a, b, variables}, got a mapping");
}

TEST_F(ScenarioTest, PassOnAComparedVariable) {
  const std::string pair =
      kCompare + "  - {name: p, a: body, b: panel, variables: [r, q]}\npass:\n";
  EXPECT_SCENARIO_ERROR(pair + "  - {metric: s.r, below: 1}\n", 10, 14, "pass[0].metric",
                        "unknown comparison 's' in 's.r' (declared: p)");
  EXPECT_SCENARIO_ERROR(pair + "  - {metric: p.omega, below: 1}\n", 10, 14, "pass[0].metric",
                        "comparison 'p' does not compare 'omega' (it compares r, q)");
  EXPECT_SCENARIO_ERROR(kBase + "pass:\n  - {metric: p.r, below: 1}\n", 8, 14, "pass[0].metric",
                        "unknown comparison 'p' in 'p.r' (no comparisons declared)");
}

// Whatever the text of a compare section, loading either succeeds or throws ScenarioError.
TEST_F(ScenarioTest, CompareNeverCrashesOnMangledInput) {
  const std::string text = kCompare +
                           "  - {name: p, a: body, b: panel, variables: [r, q]}\n"
                           "  - {a: panel, b: operator, variables: energy}\n"
                           "pass:\n  - {metric: p.q, below: 1e-3}\n";
  const std::string marks = "{}[]:-, \n\"'&*!#|>?%@`.";
  for (std::size_t i = kBase.size(); i < text.size(); ++i) {
    for (const std::string& mangled :
         {text.substr(0, i), text.substr(0, i) + marks[i % marks.size()] + text.substr(i + 1)}) {
      const fs::path path = write(mangled);
      try {
        load_scenario(path);
      } catch (const ScenarioError& e) {
        EXPECT_GE(e.mark.line, 1) << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << "not a ScenarioError: " << e.what() << "\nfor:\n" << mangled;
      }
    }
  }
}

// ---- step_timeout (distributed runs) --------------------------------------------------------

TEST_F(ScenarioTest, StepTimeoutDefaultsToTenSecondsAndIsReadExactly) {
  EXPECT_EQ(load_scenario(write(kBase)).step_timeout_ns, 10'000'000'000);
  const Scenario s = load_scenario(write(kBase + "step_timeout: 0.25\n"));
  EXPECT_EQ(s.step_timeout_ns, 250'000'000);
  EXPECT_EQ(s.step_timeout_mark.line, 7);
  EXPECT_EQ(s.step_timeout_mark.column, 15);
  EXPECT_EQ(load_scenario(write(kBase + "step_timeout: \"2\"\n")).step_timeout_ns, 2'000'000'000);
}

TEST_F(ScenarioTest, StepTimeoutMustBeAPositiveNumberOfSeconds) {
  EXPECT_SCENARIO_ERROR(kBase + "step_timeout: 0\n", 7, 15, "step_timeout",
                        "the step timeout must be greater than 0 s, got 0 s");
  EXPECT_SCENARIO_ERROR(kBase + "step_timeout: -1.5\n", 7, 15, "step_timeout",
                        "the step timeout must be greater than 0 s, got -1.5 s");
  EXPECT_SCENARIO_ERROR(kBase + "step_timeout: soon\n", 7, 15, "step_timeout",
                        "expected a number of seconds, got 'soon'");
  EXPECT_SCENARIO_ERROR(kBase + "step_timeout: 1e-10\n", 7, 15, "step_timeout",
                        "1e-10 s is not a whole number of nanoseconds");
  EXPECT_SCENARIO_ERROR(kBase + "step_timeout: [1]\n", 7, 15, "step_timeout",
                        "expected a number of seconds, got a list");
  EXPECT_SCENARIO_ERROR(kBase + "step_timeout:\n", 7, 1, "step_timeout",
                        "expected a number of seconds");
}

}  // namespace
}  // namespace lifeline::master

namespace lifeline::master {
namespace {

// ---- extends ------------------------------------------------------------------------------

class ExtendsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lifeline_extends_test_" + std::to_string(static_cast<long>(::getpid())));
    fs::create_directories(dir_ / "sub");
    std::ofstream(dir_ / "base.yaml") << kFull;
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path put(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

TEST_F(ExtendsTest, AddsComponentsMergesParametersAndReplacesSections) {
  const Scenario base = load_scenario(dir_ / "base.yaml");
  const Scenario s = load_scenario(put("sub/view.yaml", R"(scenario: view
extends: ../base.yaml
components:
  body:
    parameters: {mass: 300, r0.x: 2}
  view:
    fmu: stereo_render
    parameters: {width: 64}
connections:
  - {from: body, to: view, variables: [r, q]}
pass:
  - {metric: peak_rate, below: 1}
)"));
  EXPECT_EQ(s.name, "view");
  EXPECT_EQ(s.file, dir_ / "sub/view.yaml");
  EXPECT_EQ(s.time.stop_ns, base.time.stop_ns);  // inherited
  EXPECT_EQ(s.algorithm, Algorithm::jacobi);
  ASSERT_EQ(s.components.size(), base.components.size() + 1);
  const ComponentSpec& body = s.components[0];
  EXPECT_EQ(body.fmu, "body_dynamics");
  EXPECT_EQ(body.rate, 2);
  std::map<std::string, std::string> p;
  for (const ParameterValue& v : body.parameters) p[v.name] = v.text;
  EXPECT_EQ(p["mass"], "300");        // overridden
  EXPECT_EQ(p["r0.x"], "2");          // added
  EXPECT_EQ(p["integrator"], "rk4");  // kept
  EXPECT_EQ(s.components.back().name, "view");
  EXPECT_EQ(s.connections.size(), base.connections.size() + 2);
  ASSERT_EQ(s.pass.size(), 1u);  // replaced, not appended
  EXPECT_EQ(s.pass[0].metric, "peak_rate");
  EXPECT_EQ(s.metrics.size(), base.metrics.size());
  ASSERT_TRUE(s.drill);
  EXPECT_EQ(s.drill->script.size(), base.drill->script.size());
}

TEST_F(ExtendsTest, DrillNoneDropsTheBasesScript) {
  const Scenario s =
      load_scenario(put("live.yaml", "scenario: live\nextends: base.yaml\ndrill: none\n"));
  EXPECT_FALSE(s.drill);
  EXPECT_TRUE(load_scenario(dir_ / "base.yaml").drill);
}

TEST_F(ExtendsTest, AnErrorInTheBaseNamesTheBaseFile) {
  put("broken.yaml",
      "scenario: b\ntime: {stop: 1, step: 0.1}\ncomponents:\n  body: {fmu: body_dynamics, rate: "
      "fast}\n");
  try {
    load_scenario(put("top.yaml", "scenario: t\nextends: broken.yaml\n"));
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.mark.file, (dir_ / "broken.yaml").string());
    EXPECT_EQ(e.mark.line, 4);
  }
}

TEST_F(ExtendsTest, ACycleIsAnErrorNotAHang) {
  put("a.yaml", "scenario: a\nextends: b.yaml\n");
  put("b.yaml", "scenario: b\nextends: a.yaml\n");
  try {
    load_scenario(dir_ / "a.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.message, HasSubstr("too deeply"));
  }
}

TEST_F(ExtendsTest, AnInputDrivenTwiceAcrossFilesIsAnError) {
  try {
    load_scenario(put("twice.yaml",
                      "scenario: t\nextends: base.yaml\nconnections:\n"
                      "  - {from: operator.aah_button, to: panel.aah_button}\n"));
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.mark.line, 4);
    EXPECT_THAT(e.message, HasSubstr("already connected"));
  }
}

}  // namespace
}  // namespace lifeline::master
