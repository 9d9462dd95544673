// `lifeline run` and `lifeline check` as a user runs them: the default drill passes, a
// drill that misses its criteria exits 1, a bad scenario exits 2 with file:line:column, an
// aborted run exits 3 with its results kept, and the same scenario gives the same bytes.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "scratch_dir.h"
#include "test_files.h"

namespace fs = std::filesystem;
using lifeline::testing::slurp;

namespace {

using Result = lifeline::testing::CommandResult;
Result lifeline(const std::string& args) {
  return lifeline::testing::run_lifeline(args);
}

class RunCommand : public lifeline::testing::ScratchDirTest {
 protected:
  const std::string drill_ = std::string(LIFELINE_SOURCE_DIR) + "/scenarios/tumble_arrest.yaml";
};

TEST_F(RunCommand, DefaultDrillPassesWithAReport) {
  const auto r = lifeline("run " + drill_ + " --output-dir " + (dir_ / "out").string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("Drill tumble_arrest: PASS"), std::string::npos) << r.output;
  for (const char* metric :
       {"time_to_arrest", "time_to_return", "thruster_seconds", "final_distance"})
    EXPECT_NE(r.output.find(metric), std::string::npos) << metric;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "results.csv"));
  EXPECT_EQ(slurp(dir_ / "out" / "report.txt").substr(0, 26), "Drill tumble_arrest: PASS\n");
  EXPECT_NE(
      slurp(dir_ / "out" / "drill.json").find(R"({"at": 2, "press": "aah_button", "for": 0.3})"),
      std::string::npos);
}

TEST_F(RunCommand, SameScenarioGivesByteIdenticalResults) {
  ASSERT_EQ(lifeline("run " + drill_ + " -o " + (dir_ / "a").string()).code, 0);
  ASSERT_EQ(lifeline("run " + drill_ + " -o " + (dir_ / "b").string()).code, 0);
  const std::string a = slurp(dir_ / "a" / "results.csv"), b = slurp(dir_ / "b" / "results.csv");
  EXPECT_GT(a.size(), 100000u);
  EXPECT_EQ(a, b);
}

TEST_F(RunCommand, DrillThatMissesItsCriteriaExitsOne) {
  // Without RTRN the cosmonaut never comes back.
  std::string text = slurp(drill_);
  const std::string press = "    - {at: 20.0, press: rtrn_button, for: 0.3}\n";
  ASSERT_NE(text.find(press), std::string::npos);
  text.erase(text.find(press), press.size());
  std::ofstream(dir_ / "no_return.yaml") << text;
  const auto r =
      lifeline("run " + (dir_ / "no_return.yaml").string() + " -o " + (dir_ / "out").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("Drill tumble_arrest: FAIL"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("FAIL time_to_return"), std::string::npos) << r.output;
}

TEST_F(RunCommand, InvalidScenarioExitsTwoWithItsPlace) {
  std::ofstream(dir_ / "bad.yaml") << "scenario: bad\ntime: {stop: 1, step: fast}\n"
                                      "components:\n  a: {fmu: devices}\n";
  auto r = lifeline("run " + (dir_ / "bad.yaml").string() + " -o " + (dir_ / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:2:23: time.step"), std::string::npos) << r.output;
  r = lifeline("check " + (dir_ / "bad.yaml").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:2:23: time.step"), std::string::npos) << r.output;
}

// A gesture the operator cannot play is found in its initialisation and pointed at in the
// scenario: `check` and `run` both say where, before the first step.
TEST_F(RunCommand, ADrillEventTheOperatorCannotPlayIsReportedAtItsLine) {
  std::string text = slurp(drill_);
  const std::string press = "    - {at: 20.0, press: rtrn_button, for: 0.3}\n";
  const std::size_t at = text.find(press);
  ASSERT_NE(at, std::string::npos);
  text.insert(at + press.size(), "    - {at: 21, right: wave hello}\n");
  // The line after the press; the column of the gesture's words.
  const int line = static_cast<int>(std::count(text.begin(), text.begin() + at, '\n')) + 2;
  const fs::path file = dir_ / "wave.yaml";
  std::ofstream(file) << text;
  const std::string place = file.string() + ":" + std::to_string(line) + ":23: ";
  for (const std::string& command :
       {"check " + file.string(), "run " + file.string() + " -o " + (dir_ / "out").string()}) {
    SCOPED_TRACE(command);
    const auto r = lifeline(command);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(place + "drill.script: unknown gesture 'wave' (valid: reach, press, "
                                    "flip, grasp, deflect, release, push)"),
              std::string::npos)
        << r.output;
  }
}

TEST_F(RunCommand, CheckValidatesWithoutRunning) {
  const auto r = lifeline("check " + drill_);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("valid: 3 components, 27 connections"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Gauss-Seidel order: operator, panel, body"), std::string::npos);
}

TEST_F(RunCommand, BadParameterValueFailsBeforeTheFirstStep) {
  std::string text = slurp(drill_);
  const std::string mass = "mass: 270";
  text.replace(text.find(mass), mass.size(), "mass: -270");
  std::ofstream(dir_ / "negative.yaml") << text;
  const auto r =
      lifeline("run " + (dir_ / "negative.yaml").string() + " -o " + (dir_ / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("mass must be positive"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[body]"), std::string::npos) << r.output;
}

TEST_F(RunCommand, AbortedRunExitsThreeAndKeepsItsRows) {
  std::ofstream(dir_ / "broken.yaml") << "scenario: broken\ntime: {stop: 2, step: 0.1}\n"
                                         "components:\n"
                                         "  decay: {fmu: exp_decay, parameters: {k: 1, x0: 1}}\n"
                                         "  broken: {fmu: error_at, parameters: {t_error: 0.5}}\n";
  const auto r =
      lifeline("run " + (dir_ / "broken.yaml").string() + " -o " + (dir_ / "out").string());
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("component 'broken' failed at step 5 (t = 0.5 s)"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("Drill broken: ABORTED"), std::string::npos) << r.output;
  const std::string csv = slurp(dir_ / "out" / "results.csv");
  EXPECT_NE(csv.find("\n0.5,"), std::string::npos) << csv;
  EXPECT_EQ(csv.find("\n0.6,"), std::string::npos) << csv;
  EXPECT_NE(slurp(dir_ / "out" / "run.log").find("the model broke"), std::string::npos);
}

TEST_F(RunCommand, DefaultOutputFolderIsNamedAfterTheScenario) {
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_);
  const auto r = lifeline("run " + drill_ + " --no-progress");
  fs::current_path(cwd);
  EXPECT_EQ(r.code, 0) << r.output;
  bool found = false;
  for (const auto& e : fs::directory_iterator(dir_ / "results"))
    found |= e.path().filename().string().rfind("tumble_arrest-", 0) == 0 &&
             fs::exists(e.path() / "results.csv");
  EXPECT_TRUE(found);
}

TEST_F(RunCommand, HelpExplainsEveryCommand) {
  auto r = lifeline("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* c : {"run", "check", "describe", "simulate"})
    EXPECT_NE(r.output.find(c), std::string::npos) << c;
  r = lifeline("run --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("--realtime"), std::string::npos);
  EXPECT_NE(r.output.find("--output-dir"), std::string::npos);
}

}  // namespace
