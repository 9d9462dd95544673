// A run of a scenario from its file to its report, as `lifeline run` does it: the output
// folder, the run's log, the plan with its drill, the nodes (started here or by hand), the
// step loop with the drill's score and a study's divergence, and report.txt. The CLI, the
// tests and the benchmarks call run_scenario(); `check` shares its set-up (prepare_plan).
#pragma once

#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "co_simulation.h"
#include "fmu.h"
#include "scenario.h"
#include "step_observer.h"
#include "wiring.h"

namespace lifeline::master {

struct RunRequest {
  std::filesystem::path scenario_file;
  std::filesystem::path output_dir;  // empty: results/<scenario>-<date>-<time>
  std::string log_level = "info";    // trace, debug, info, warn, error
  RunOptions options;                // pacing, progress line
  // Where the components run: with `distributed` each on a node process of its own started
  // here; else as the scenario's placement says, its nodes started here with `local_nodes`
  // or by hand (`lifeline node`).
  bool distributed = false, local_nodes = false;
  int dds_domain = -1;  // -1: derived from the run id (nodes started here), else 0
  std::string dds_tag;  // of nodes started by hand
  std::string dds_interface = "127.0.0.1";
  std::vector<std::string> dds_peers;
  double node_timeout_s = 20.0;
  std::filesystem::path node_executable;  // `lifeline`, for the nodes started here
  // Observers of the step loop besides the drill's score and a study (called after them).
  std::vector<StepObserver*> observers;
};

struct RunResult {
  // 0 passed (or no criteria), 1 the drill failed its criteria, 2 the scenario or an FMU is
  // invalid, 3 the run was aborted by a component failure.
  int exit_code = 0;
  std::string error;   // a problem found before the run's log existed (else it is logged)
  std::string report;  // report.txt's text; empty when the run did not start
  std::filesystem::path output_dir;
  RunSummary summary;
};

RunResult run_scenario(const RunRequest& request);

// stderr plus a file, with the level given.
std::shared_ptr<spdlog::logger> make_run_log(const std::filesystem::path& file,
                                             const std::string& level);

// FMU log messages into the run's log, at the level their status implies.
FmuLogSink fmu_log_sink(std::shared_ptr<spdlog::logger> log);

// Load FMUs, check the scenario against them, hand the operator its drill (recorded in
// drill_file), and put relative `output` parameters in the run folder (drill_file's folder).
Plan prepare_plan(const Scenario& scenario, const std::filesystem::path& drill_file);

}  // namespace lifeline::master
