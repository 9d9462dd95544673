// lifeline run FILE.yaml: a drill or study from its scenario, results and report on disk.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "run.h"

namespace lifeline::cli {

void add_run_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "run",
      "Run a scenario: results.csv, report.txt, run.log and the drill script in the output "
      "folder.\nExit status: 0 passed (or no criteria), 1 the drill failed its criteria, 2 the "
      "scenario or an FMU is invalid, 3 the run was aborted by a component failure.");
  struct Options {
    master::RunRequest run;  // the options below, but these three
    std::string file, output_dir;
    bool no_progress = false;
  };
  auto o = std::make_shared<Options>();
  master::RunRequest& r = o->run;
  cmd->add_option("FILE", o->file, "scenario file (YAML)")->required();
  cmd->add_option("--output-dir,-o", o->output_dir,
                  "folder for the results (default: results/<scenario>-<date>-<time>)");
  cmd->add_flag("--realtime", r.options.realtime, "pace the run against the wall clock");
  cmd->add_option("--speed", r.options.speed, "with --realtime: simulated seconds per wall second")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--distributed", r.distributed,
                "run every component in a node process of its own (`lifeline node`), over "
                "Cyclone DDS on the loopback interface; the results are the same bit for bit");
  cmd->add_flag("--local-nodes", r.local_nodes,
                "start the nodes the scenario's placement names as local processes, instead "
                "of using nodes started with `lifeline node`");
  cmd->add_option("--dds-domain", r.dds_domain,
                  "the DDS domain id: with --distributed or --local-nodes one derived from the "
                  "run id unless given (runs that share a domain are kept apart by their "
                  "discovery tags); with a placement of external nodes 0 unless given")
      ->check(CLI::Range(0, 200));
  cmd->add_option("--node-timeout", r.node_timeout_s,
                  "seconds to wait for the nodes to appear and set up (default 20)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--dds-tag", r.dds_tag,
                  "the discovery tag of external nodes (as their --tag); default none");
  cmd->add_option("--dds-interface", r.dds_interface,
                  "the IPv4 address of the interface to use (default 127.0.0.1: this machine "
                  "only); across machines, this machine's address")
      ->check(CLI::ValidIPV4);
  cmd->add_option("--dds-peer", r.dds_peers,
                  "across machines: the address of a machine with nodes (repeat for each)")
      ->check(CLI::ValidIPV4);
  cmd->add_flag("--no-progress", o->no_progress, "no progress line even on a terminal");
  cmd->add_option("--log-level", r.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  cmd->callback([o, &exit_code] {
    master::RunRequest& request = o->run;
    request.scenario_file = o->file;
    request.output_dir = o->output_dir;
    request.options.progress = !o->no_progress && ::isatty(STDERR_FILENO);
    request.node_executable = std::filesystem::read_symlink("/proc/self/exe");
    const master::RunResult result = master::run_scenario(request);
    if (!result.error.empty()) std::fprintf(stderr, "error: %s\n", result.error.c_str());
    if (!result.report.empty()) std::cout << result.report << std::flush;
    exit_code = result.exit_code;
  });
}

}  // namespace lifeline::cli
