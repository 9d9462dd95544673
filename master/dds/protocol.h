// The master-node protocol over DDS. The master writes one Setup per node, then one
// StepCommand per node per round trip, each answered by one StepResult:
//   setup       -> instantiate, parameters, setup experiment, enter initialisation; reply
//                  with the outputs (seq 0)
//   exchange    -> set inputs, get outputs (the initialisation's propagation)
//   exit_init   -> exit initialisation mode
//   step        -> set inputs, do_step, get outputs
//   stop        -> no reply: terminate, free and exit
// A node hosts its components as a master::LocalGroup, and a command is one call of that
// group (component_group.h): Op's numbers are master::Act's. Variables an observer set
// between steps travel in the next command (`sets`).
// Setup and commands go to the node's own partition, so a node never sees another's traffic;
// results come back on one topic that the master demultiplexes by node index. FMU log
// messages travel on a topic of their own, so they never delay a result.
#pragma once

#include <cstdint>
#include <string>

#include "component_group.h"

namespace lifeline::dds {

// The protocol's version, in Setup and StepResult: a node refuses a master of another
// version, and a master a node of another one, naming both. Version 1: the first with a
// version (and with `sets` in StepCommand). A change to the samples' meaning, or new members
// (at the end of a struct: the types are appendable), makes the next version.
constexpr std::uint32_t protocol_version = 1;

enum class Op : std::int32_t {
  exchange = static_cast<std::int32_t>(master::Act::exchange),
  exit_init = static_cast<std::int32_t>(master::Act::exit_init),
  step = static_cast<std::int32_t>(master::Act::step),
  stop = 4,
};

// StepResult.status: an fmi2Status (0 OK .. 2 Discard), or this when a call threw.
constexpr std::int32_t status_failed = 100;

constexpr const char* setup_topic = "lifeline_setup";
constexpr const char* command_topic = "lifeline_step_command";
constexpr const char* result_topic = "lifeline_step_result";
constexpr const char* log_topic = "lifeline_log";

// Larger than the number of samples that can be in flight on any reader (one command per
// node, one result per node), so KEEP_LAST never drops one.
constexpr std::int32_t history_depth = 256;

inline std::string node_partition(const std::string& node) {
  return "lifeline.node." + node;
}

// Why a sample is not the one expected (counted, never used).
enum class Verdict { use, foreign_run, stale_or_duplicate, out_of_order };
inline Verdict classify(std::uint64_t run_id, std::uint64_t expected_run, std::uint64_t seq,
                        std::uint64_t expected_seq) {
  if (run_id != expected_run) return Verdict::foreign_run;
  if (seq < expected_seq) return Verdict::stale_or_duplicate;
  if (seq > expected_seq) return Verdict::out_of_order;
  return Verdict::use;
}

}  // namespace lifeline::dds
