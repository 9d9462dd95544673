#include "run_setup.h"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

namespace lifeline::cli {

std::shared_ptr<spdlog::logger> make_run_log(const std::filesystem::path& file,
                                             const std::string& level) {
  auto console = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  auto disk = std::make_shared<spdlog::sinks::basic_file_sink_mt>(file.string(), true);
  auto log = std::make_shared<spdlog::logger>("lifeline", spdlog::sinks_init_list{console, disk});
  log->set_level(spdlog::level::from_str(level));
  log->flush_on(spdlog::level::warn);
  return log;
}

master::FmuLogSink fmu_log_sink(std::shared_ptr<spdlog::logger> log) {
  return [log](const master::FmuLogMessage& m) {
    const auto level = m.status >= fmi2Error     ? spdlog::level::err
                       : m.status >= fmi2Warning ? spdlog::level::warn
                                                 : spdlog::level::info;
    log->log(level, "[{}] {}", m.instance, m.text);
  };
}

master::Plan prepare_plan(const master::Scenario& scenario,
                          const std::filesystem::path& script_file) {
  master::Plan plan = master::plan_scenario(scenario, master::builtin_fmu_dir());
  master::attach_drill(plan, scenario, script_file);
  master::place_outputs(plan, script_file.parent_path());
  return plan;
}

}  // namespace lifeline::cli
