// lifeline check FILE.yaml: everything `run` checks before the first step, and nothing else.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>

#include "co_simulation.h"
#include "commands.h"
#include "comparison.h"
#include "run.h"
#include "scenario.h"
#include "wiring.h"

namespace lifeline::cli {

namespace {

// Exit status 0 if the scenario is valid, 2 if not (the first problem printed).
int check(const std::string& file) {
  std::error_code ec;
  const auto tmp =
      std::filesystem::temp_directory_path() / ("lifeline-check-" + std::to_string(::getpid()));
  int exit_code = 2;
  try {
    const master::Scenario scenario = master::load_scenario(file);
    std::filesystem::create_directories(tmp);
    master::Plan plan = master::prepare_plan(scenario, tmp / "drill.json");
    const auto comparisons = master::plan_comparisons(scenario, plan);
    auto log = spdlog::default_logger();
    master::DrillErrors drill_errors(scenario);
    master::CoSimulation sim(scenario, plan, drill_errors.watch(master::fmu_log_sink(log)));
    try {
      sim.initialize();
    } catch (...) {
      drill_errors.rethrow();  // a drill event the operator cannot play, at its place
    }
    std::string order;
    for (int c : plan.order) order += (order.empty() ? "" : ", ") + plan.components[c].name;
    std::printf(
        "%s: valid: %zu components, %zu connections, %zu recorded columns; "
        "Gauss-Seidel order: %s\n",
        file.c_str(), plan.components.size(), plan.links.size(), plan.recorded.size(),
        order.c_str());
    exit_code = 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
  }
  std::filesystem::remove_all(tmp, ec);
  return exit_code;
}

}  // namespace

void add_check_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "check",
      "Validate a scenario without running it: the file, its FMUs, parameters, connections, "
      "drill and metrics, and the components' initialisation. Exit status 0 if valid, 2 if not.");
  auto file = std::make_shared<std::string>();
  cmd->add_option("FILE", *file, "scenario file (YAML)")->required();
  cmd->callback([file, &exit_code] { exit_code = check(*file); });
}

}  // namespace lifeline::cli
