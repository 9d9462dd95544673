// What `run` and `check` share: the run's log and the plan with its drill attached.
#pragma once

#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>
#include <string>

#include "fmu.h"
#include "scenario.h"
#include "wiring.h"

namespace lifeline::cli {

// stderr plus a file, with the level given.
std::shared_ptr<spdlog::logger> make_run_log(const std::filesystem::path& file,
                                             const std::string& level);

// FMU log messages into the run's log, at the level their status implies.
master::FmuLogSink fmu_log_sink(std::shared_ptr<spdlog::logger> log);

// Load FMUs, check the scenario against them, attach the drill script, and put relative
// `output` parameters in the run folder (the folder of script_file).
master::Plan prepare_plan(const master::Scenario& scenario,
                          const std::filesystem::path& script_file);

}  // namespace lifeline::cli
