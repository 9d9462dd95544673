// `lifeline simulate` and `lifeline describe`, run as the user runs them (a subprocess), on the
// test FMUs of tests/fmus: results against closed forms, the FMU's statuses turned into exit
// codes and messages, and the rows recorded before a failure kept.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fmu.h"
#include "scratch_dir.h"

namespace fs = std::filesystem;
using lifeline::testing::TempDir;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

std::string fmu_file(const std::string& id) {
  return (fs::path(LIFELINE_FMU_DIR) / (id + ".fmu")).string();
}

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Run {
  int exit_code = -1;
  std::string out, err;
};

// `lifeline ARGS...`, with stdout and stderr captured.
Run run_lifeline(const TempDir& dir, const std::vector<std::string>& args) {
  std::string cmd = quote(std::string(LIFELINE_BIN_DIR) + "/lifeline");
  for (const auto& a : args) cmd += " " + quote(a);
  const auto out = dir.path / "stdout.txt", err = dir.path / "stderr.txt";
  cmd += " >" + quote(out.string()) + " 2>" + quote(err.string());
  int status = std::system(cmd.c_str());
  Run r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<std::string> time_text;  // the time column as written
};

Csv read_csv(const fs::path& file) {
  Csv csv;
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line)) return csv;
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');) csv.header.push_back(cell);
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::vector<double> row;
    for (std::string cell; std::getline(ls, cell, ',');) {
      if (row.empty()) csv.time_text.push_back(cell);
      row.push_back(std::strtod(cell.c_str(), nullptr));
    }
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

// A copy of a test FMU as an unpacked folder, with its modelDescription.xml edited.
fs::path edited_copy(const TempDir& dir, const std::string& id, const std::string& from,
                     const std::string& to) {
  const fs::path folder = dir.path / (id + "_edited");
  {
    auto fmu = lifeline::master::Fmu::load(fmu_file(id));
    fs::copy(fmu->directory(), folder, fs::copy_options::recursive);
  }
  std::string xml = slurp(folder / "modelDescription.xml");
  auto at = xml.find(from);
  if (at == std::string::npos) throw std::runtime_error("not in the XML: " + from);
  xml.replace(at, from.size(), to);
  std::ofstream(folder / "modelDescription.xml") << xml;
  return folder;
}

}  // namespace

TEST(Simulate, ExpDecayMatchesTheClosedFormAtEveryRow) {
  TempDir dir;
  const auto csv_file = (dir.path / "out.csv").string();
  auto r = run_lifeline(
      dir, {"simulate", fmu_file("exp_decay"), "--stop-time", "2", "--step-size", "0.01", "--start",
            "k=0.7", "--start", "x0=2.5", "--output-file", csv_file});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("200 steps of 0.01 s, simulated 0 s to 2 s"));
  auto csv = read_csv(csv_file);
  ASSERT_EQ(csv.header, (std::vector<std::string>{"time", "x"}));
  ASSERT_EQ(csv.rows.size(), 201u);
  for (std::size_t n = 0; n < csv.rows.size(); ++n) {
    const double t = static_cast<double>(n) / 100;  // the nearest double to n * 0.01
    ASSERT_EQ(csv.rows[n][0], t) << csv.time_text[n];
    ASSERT_NEAR(csv.rows[n][1], 2.5 * std::exp(-0.7 * t), 1e-13) << "t=" << t;
  }
  EXPECT_EQ(csv.time_text[1], "0.01");
  EXPECT_EQ(csv.time_text[150], "1.5");
  EXPECT_EQ(csv.time_text[200], "2");
}

TEST(Simulate, DefaultsFromTheDefaultExperiment) {
  TempDir dir;
  const auto csv_file = (dir.path / "out.csv").string();
  auto r = run_lifeline(dir, {"simulate", fmu_file("exp_decay"), "-o", csv_file});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto csv = read_csv(csv_file);
  ASSERT_EQ(csv.rows.size(), 11u);  // stopTime 1, stepSize 0.1
  EXPECT_EQ(csv.time_text.back(), "1");
  EXPECT_NEAR(csv.rows.back()[1], std::exp(-1.0), 1e-14);
}

TEST(Simulate, NegativeStartTime) {
  TempDir dir;
  const auto csv_file = (dir.path / "out.csv").string();
  auto r = run_lifeline(dir, {"simulate", fmu_file("exp_decay"), "--start-time", "-0.5",
                              "--stop-time", "0.25", "--step-size", "0.125", "-o", csv_file});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto csv = read_csv(csv_file);
  ASSERT_EQ(csv.time_text,
            (std::vector<std::string>{"-0.5", "-0.375", "-0.25", "-0.125", "0", "0.125", "0.25"}));
  for (const auto& row : csv.rows) EXPECT_NEAR(row[1], std::exp(-(row[0] + 0.5)), 1e-14);
}

TEST(Simulate, LastStepShortenedWhenTheFmuAllowsIt) {
  TempDir dir;
  const auto csv_file = (dir.path / "out.csv").string();
  auto r = run_lifeline(dir, {"simulate", fmu_file("exp_decay"), "--stop-time", "1", "--step-size",
                              "0.3", "-o", csv_file});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_csv(csv_file).time_text,
            (std::vector<std::string>{"0", "0.3", "0.6", "0.9", "1"}));
  // discard_at cannot change its step size: refused up front.
  r = run_lifeline(dir, {"simulate", fmu_file("discard_at"), "--stop-time", "1", "--step-size",
                         "0.3", "-o", csv_file});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("is not a whole number of steps of 0.3 s"));
}

TEST(Simulate, FeedthroughRecordsEveryNonStringOutput) {
  TempDir dir;
  const auto csv_file = (dir.path / "out.csv").string();
  auto r = run_lifeline(
      dir, {"simulate", fmu_file("feedthrough"), "--start", "u_real=1.5", "--start", "u_integer=-7",
            "--start", "u_boolean=true", "--start", "u_string=hi", "-o", csv_file});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("output 'y_string' is a String: not recorded"));
  auto csv = read_csv(csv_file);
  ASSERT_EQ(csv.header, (std::vector<std::string>{"time", "y_real", "y_integer", "y_boolean"}));
  ASSERT_EQ(csv.rows.size(), 3u);  // 0, 0.5, 1
  for (const auto& row : csv.rows) EXPECT_EQ(row, (std::vector<double>{row[0], 1.5, -7, 1}));
}

TEST(Simulate, DiscardWithTerminateEndsTheRunNormally) {
  TempDir dir;
  const auto csv_file = (dir.path / "out.csv").string();
  auto r = run_lifeline(dir, {"simulate", fmu_file("discard_at"), "-o", csv_file});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("FMU 'discard_at' returned fmi2Discard at t=0.5 s: terminated by "
                               "the FMU (last successful time 0.5 s)"));
  EXPECT_THAT(r.err, HasSubstr("[discard_at] logStatusDiscard: t=0.5 reached t_discard=0.5"));
  auto csv = read_csv(csv_file);
  ASSERT_EQ(csv.rows.size(), 6u);  // 0 ... 0.5; the discarded step is not recorded
  EXPECT_EQ(csv.time_text.back(), "0.5");
  EXPECT_THAT(r.out, HasSubstr("5 steps"));
}

TEST(Simulate, DiscardWithoutTerminateIsExitCode2) {
  TempDir dir;
  const auto csv_file = (dir.path / "out.csv").string();
  auto r = run_lifeline(dir, {"simulate", fmu_file("discard_at"), "--start", "terminate=false",
                              "--start", "t_discard=0.25", "--step-size", "0.05", "-o", csv_file});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("FMU 'discard_at' returned fmi2Discard at t=0.25 s: discarded the "
                               "step and cannot roll back"));
  auto csv = read_csv(csv_file);
  ASSERT_EQ(csv.rows.size(), 6u);  // 0 ... 0.25
  EXPECT_EQ(csv.time_text.back(), "0.25");
}

TEST(Simulate, ErrorStopsWithTheFmusMessageAndKeepsTheRows) {
  TempDir dir;
  const auto csv_file = (dir.path / "out.csv").string();
  auto r = run_lifeline(dir, {"simulate", fmu_file("error_at"), "--start", "t_warning=0.3",
                              "--stop-time", "2", "-o", csv_file});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("instance 'error_at': fmi2DoStep(t=0.5, h=0.1) returned "
                               "fmi2Error: the model broke: t=0.5 reached t_error=0.5"));
  EXPECT_THAT(r.err, HasSubstr("the 6 rows up to t=0.5 s are in"));
  // Warnings before the error were logged and the run went on.
  EXPECT_THAT(r.err, HasSubstr("[warning] [error_at] logStatusWarning: t=0.3 is close to "
                               "t_error=0.5"));
  EXPECT_THAT(r.err, HasSubstr("logStatusWarning: t=0.4 is close"));
  auto csv = read_csv(csv_file);
  ASSERT_EQ(csv.rows.size(), 6u);
  for (std::size_t n = 0; n < csv.rows.size(); ++n)
    EXPECT_NEAR(csv.rows[n][1], static_cast<double>(n) / 10, 1e-12);
}

TEST(Simulate, StartValueErrors) {
  TempDir dir;
  const auto csv_file = (dir.path / "out.csv").string();
  auto r =
      run_lifeline(dir, {"simulate", fmu_file("exp_decay"), "--start", "kk=1", "-o", csv_file});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("--start: FMU 'exp_decay' has no variable 'kk'"));

  r = run_lifeline(dir, {"simulate", fmu_file("exp_decay"), "--start", "k", "-o", csv_file});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("--start: expected NAME=VALUE, got \"k\""));

  r = run_lifeline(dir, {"simulate", fmu_file("exp_decay"), "--start", "k=fast", "-o", csv_file});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("variable 'k' (Real): \"fast\" is not a number"));

  // Setting an output: the FMU itself refuses, and its reason is shown.
  r = run_lifeline(dir,
                   {"simulate", fmu_file("feedthrough"), "--start", "y_real=2", "-o", csv_file});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("--start y_real=2: instance 'feedthrough': fmi2SetReal(y_real=2) "
                               "returned fmi2Error: variable y_real is an output and cannot be "
                               "set"));
  EXPECT_THAT(r.out, Not(HasSubstr("steps")));
}

TEST(Simulate, TimeErrors) {
  TempDir dir;
  const auto csv_file = (dir.path / "out.csv").string();
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  for (const auto& c : std::vector<Case>{
           {{"--step-size", "0.0000000001"},
            "--step-size: \"0.0000000001\" is not a whole number of nanoseconds"},
           {{"--step-size", "1e-10"}, "is not a whole number of nanoseconds"},
           {{"--step-size", "0"}, "the step size must be positive"},
           {{"--step-size", "fast"}, "--step-size: \"fast\" is not a number of seconds"},
           {{"--stop-time", "1s"}, "--stop-time: \"1s\" is not a number of seconds"},
           {{"--stop-time", "99999999999"}, "is too large"},
           {{"--stop-time", "0"}, "the stop time (0 s) must be after the start time (0 s)"}}) {
    std::vector<std::string> args = {"simulate", fmu_file("exp_decay"), "-o", csv_file};
    args.insert(args.end(), c.args.begin(), c.args.end());
    auto r = run_lifeline(dir, args);
    EXPECT_EQ(r.exit_code, 1) << c.message;
    EXPECT_THAT(r.err, HasSubstr(c.message));
  }
  // Exact parsing: 1e-3 and 0.001 are the same step; a step of 1 ns is fine.
  auto r = run_lifeline(dir, {"simulate", fmu_file("exp_decay"), "--stop-time", "0.000000003",
                              "--step-size", "1e-9", "-o", csv_file});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_csv(csv_file).time_text,
            (std::vector<std::string>{"0", "0.000000001", "0.000000002", "0.000000003"}));
}

TEST(Simulate, NoStopTimeAnywhere) {
  TempDir dir;
  auto folder = edited_copy(
      dir, "exp_decay", R"(<DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>)", "");
  const auto csv_file = (dir.path / "out.csv").string();
  auto r = run_lifeline(dir, {"simulate", folder.string(), "-o", csv_file});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("no --stop-time given and FMU 'exp_decay' has no DefaultExperiment "
                               "stopTime"));
  r = run_lifeline(dir, {"simulate", folder.string(), "--stop-time", "1", "-o", csv_file});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("no --step-size given"));
  r = run_lifeline(
      dir, {"simulate", folder.string(), "--stop-time", "1", "--step-size", "0.5", "-o", csv_file});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(Simulate, ImportErrors) {
  TempDir dir;
  const auto csv_file = (dir.path / "out.csv").string();
  auto r = run_lifeline(dir, {"simulate", (dir.path / "none.fmu").string(), "-o", csv_file});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("none.fmu: no such file or folder"));
  r = run_lifeline(dir, {"simulate", fmu_file("missing_functions"), "-o", csv_file});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("does not export 2 required functions"));
  r = run_lifeline(
      dir, {"simulate", fmu_file("exp_decay"), "-o", (dir.path / "no/such/dir.csv").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("cannot open for writing"));
}

// ---- describe -------------------------------------------------------------------------------

TEST(Describe, ExpDecay) {
  TempDir dir;
  auto r = run_lifeline(dir, {"describe", fmu_file("exp_decay")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Model          exp_decay (modelIdentifier exp_decay)"));
  EXPECT_THAT(r.out, HasSubstr("GUID           {6f0ac2d4-51b4-4c8e-9a57-0d1c2e3f4a01}"));
  EXPECT_THAT(r.out, HasSubstr("Generated by   hand-written (Lifeline test FMU)"));
  EXPECT_THAT(r.out, HasSubstr("canHandleVariableCommunicationStepSize, canGetAndSetFMUstate"));
  EXPECT_THAT(r.out, HasSubstr("Default run    start 0 s, stop 1 s, step 0.1 s"));
  EXPECT_THAT(r.out, HasSubstr("exports all 34"));
  EXPECT_THAT(r.out, HasSubstr("Variables (3)"));
  EXPECT_THAT(r.out,
              ::testing::ContainsRegex("k +1 +Real +parameter +fixed +exact +1/s +1 +decay rate"));
  EXPECT_THAT(r.out, HasSubstr("x: no direct feedthrough"));
}

TEST(Describe, Feedthrough) {
  TempDir dir;
  auto r = run_lifeline(dir, {"describe", fmu_file("feedthrough")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* t : {"real", "integer", "boolean", "string"})
    EXPECT_THAT(r.out, HasSubstr(std::string("y_") + t + ": depends directly on u_" + t));
}

TEST(Describe, OneFmuUnlessMarkdown) {
  TempDir dir;
  auto r = run_lifeline(dir, {"describe", fmu_file("exp_decay"), fmu_file("feedthrough")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("give one FMU (or --markdown for several)"));
  r = run_lifeline(dir, {"describe"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("give one FMU"));
}

TEST(DescribeMarkdown, OneSectionPerFmuWithItsVariablesInATable) {
  TempDir dir;
  auto r =
      run_lifeline(dir, {"describe", "--markdown", fmu_file("exp_decay"), fmu_file("feedthrough")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("## exp_decay\n\nExponential decay x' = -k x, stepped with its exact "
                        "solution\n\n`exp_decay.fmu` (modelIdentifier `exp_decay`), 3 variables; "
                        "default experiment: start 0 s, stop 1 s, step 0.1 s.\n\n",
                        0),
            0u)
      << r.out;
  EXPECT_THAT(r.out,
              HasSubstr("| name | causality | variability | type | unit | start | "
                        "description |\n|---|---|---|---|---|---|---|\n"
                        "| `x` | output | continuous | Real |  |  | the decaying quantity |\n"
                        "| `k` | parameter | fixed | Real | 1/s | 1 | decay rate |\n"
                        "| `x0` | parameter | fixed | Real |  | 1 | initial value |\n\n"
                        "## feedthrough\n"));
  EXPECT_THAT(r.out, HasSubstr("| `u_string` | input | discrete | String |  | \"\" |"));
  EXPECT_EQ(r.out.back(), '\n');
  EXPECT_NE(r.out.substr(r.out.size() - 2), "\n\n");
}

TEST(DescribeMarkdown, EscapesWhatWouldBreakTheTable) {
  TempDir dir;
  const auto folder = edited_copy(dir, "exp_decay", R"(description="decay rate")",
                                  R"(description="decay | rate, *k* &lt; 1 `s` \")");
  const auto r = run_lifeline(dir, {"describe", "--markdown", folder.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("| 1/s | 1 | decay \\| rate, \\*k\\* &lt; 1 \\`s\\` \\\\ |\n"));
}

TEST(DescribeMarkdown, WithoutFmusTheProjectsSevenInTheirOrder) {
  TempDir dir;
  const auto r = run_lifeline(dir, {"describe", "--markdown"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> headings;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("## ", 0) == 0) headings.push_back(line.substr(3));
  EXPECT_THAT(headings,
              ::testing::ElementsAre("body_dynamics", "body_reference", "panel_logic",
                                     "hand_dynamics", "devices", "camera_rig", "stereo_render"));
  EXPECT_THAT(r.out, HasSubstr("| `r.x` | output | continuous | Real | m |"));
}

TEST(DescribeMarkdown, AMissingFmuIsAnError) {
  TempDir dir;
  const auto r = run_lifeline(dir, {"describe", "--markdown", (dir.path / "none.fmu").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("none.fmu: no such file or folder"));
  EXPECT_EQ(r.out, "");
}

TEST(Describe, BrokenFmus) {
  TempDir dir;
  auto r = run_lifeline(dir, {"describe", fmu_file("missing_functions")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.out, HasSubstr("Model          missing_functions"));  // the XML is fine
  EXPECT_THAT(r.err, HasSubstr("fmi2SetRealInputDerivatives, fmi2GetRealOutputDerivatives"));

  r = run_lifeline(dir, {"describe", (dir.path / "none.fmu").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("none.fmu: no such file or folder"));

  auto folder = edited_copy(dir, "feedthrough", R"(name="u_integer" valueReference="1")",
                            R"(name="u_integer")");
  const std::string xml = slurp(folder / "modelDescription.xml");
  const auto line =
      1 + std::count(xml.begin(), xml.begin() + static_cast<long>(xml.find(R"(name="u_integer")")),
                     '\n');
  r = run_lifeline(dir, {"describe", folder.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("modelDescription.xml:" + std::to_string(line) +
                               ": ScalarVariable 'u_integer' has no valueReference"));
}
