// A component group on a node of a Cluster: each call is one command to the node and its
// result (protocol.h); the node process steps the members in a master::LocalGroup of its own.
#pragma once

#include <vector>

#include "cluster.h"
#include "component_group.h"

namespace lifeline::dds {

class NodeGroup : public master::ComponentGroup {
 public:
  NodeGroup(Cluster& cluster, int node, int members);

  // The cluster's nodes are set up together, at the first of their groups' set_up().
  void set_up(double start_time, double stop_time) override;
  std::span<double> real_inputs() override { return cluster_.real_inputs(node_); }
  std::span<int> integer_inputs() override { return cluster_.integer_inputs(node_); }
  void add(int member, std::int64_t step_ns = 0) override;
  void set_real(int member, fmi2ValueReference vr, double value) override;
  void set_integer(int member, fmi2ValueReference vr, int value, bool boolean) override;
  void start(master::Act act, std::int64_t step, std::int64_t time_ns, bool fresh) override;
  // Throws NodeLost for a node that died or did not answer within the round-trip timeout.
  const master::CallResult& finish() override;
  std::span<const double> real_outputs() const override { return cluster_.reply(node_).reals; }
  std::span<const int> integer_outputs() const override { return cluster_.reply(node_).integers; }

 private:
  Cluster& cluster_;
  int node_;
  std::vector<int> active_;  // the call's members (capacity: every member)
  double sent_s_ = 0;
  master::CallResult result_;
};

}  // namespace lifeline::dds
