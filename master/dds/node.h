// `lifeline node`: a process that hosts FMUs for a master over DDS (protocol.h). It takes
// its setup, instantiates and initialises its components with master::FmuInstance, then
// answers one command after another. Stale, duplicate and out-of-order commands are counted
// (reported in every result) and never used.
#pragma once

#include <dds/dds.h>

#include <string>

namespace lifeline::dds {

struct NodeOptions {
  std::string name;
  dds_domainid_t domain = 0;
  std::string tag;
  double setup_timeout_s = 30;  // a node that never hears from a master gives up
};

// Serves until the master says stop (0) or the master's writer is gone (0), or a setup
// never comes (1). Messages go to stderr, prefixed with the node's name.
int run_node(const NodeOptions& options);

}  // namespace lifeline::dds
