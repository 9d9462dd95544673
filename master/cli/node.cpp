// lifeline node --name NAME: host components for a master over Cyclone DDS. `run
// --distributed` starts one per component; the master sends the setup and every step.
#include "node.h"
#include "commands.h"

namespace lifeline::cli {

void add_node_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "node",
      "Host components for a master over Cyclone DDS (loopback only): wait for the setup, then "
      "answer one command per macro-step. Exits when the master says so or is gone.\n"
      "`lifeline run --distributed` starts these itself.");
  auto o = std::make_shared<dds::NodeOptions>();
  cmd->add_option("--name", o->name, "the node's name: the master addresses it by this")
      ->required();
  cmd->add_option("--domain", o->domain, "DDS domain id")->check(CLI::Range(0, 200));
  cmd->add_option("--tag", o->tag, "discovery tag (the run's): only a master with it matches");
  cmd->add_option("--setup-timeout", o->setup_timeout_s, "seconds to wait for a master")
      ->check(CLI::PositiveNumber);
  cmd->callback([o, &exit_code] { exit_code = dds::run_node(*o); });
}

}  // namespace lifeline::cli
