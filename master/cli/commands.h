// The subcommands of `lifeline`, each in its own file; main.cpp only registers them.
#pragma once

#include <CLI/CLI.hpp>

namespace lifeline::cli {

// Each adds its subcommand to app; the callback sets exit_code.
void add_run_command(CLI::App& app, int& exit_code);
void add_check_command(CLI::App& app, int& exit_code);
void add_describe_command(CLI::App& app, int& exit_code);
void add_simulate_command(CLI::App& app, int& exit_code);
void add_node_command(CLI::App& app, int& exit_code);
void add_stream_command(CLI::App& app, int& exit_code);

}  // namespace lifeline::cli
