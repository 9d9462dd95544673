// lifeline: run training drills and verification studies, and FMUs on their own.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Lifeline: FMI 2.0 co-simulation of a cosmonaut's return to the ISS with a jetpack.\n"
      "Run a drill (run), validate a scenario (check), list an FMU's variables (describe),\n"
      "simulate one FMU on its own (simulate), host components for a distributed run (node),\n"
      "or play a recorded trace into a tracker bridge (stream)."};
  app.require_subcommand(1);
  int exit_code = 0;
  lifeline::cli::add_run_command(app, exit_code);
  lifeline::cli::add_check_command(app, exit_code);
  lifeline::cli::add_describe_command(app, exit_code);
  lifeline::cli::add_simulate_command(app, exit_code);
  lifeline::cli::add_node_command(app, exit_code);
  lifeline::cli::add_stream_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return exit_code;
}
