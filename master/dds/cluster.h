// The master's side of the node protocol (protocol.h): one Setup per node, then commands and
// results in preallocated samples, so a round trip allocates nothing in Lifeline's code.
// Nodes step in parallel: send to several, then wait() for all of them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "component_group.h"
#include "fmi2.h"
#include "fmu.h"
#include "protocol.h"
#include "raii.h"

namespace lifeline::dds {

// A node's setup that failed: on the node's component `component` (-1: the node as a
// whole) and, when setting a parameter failed, its index in MemberSpec::parameters.
struct SetupFailed : std::runtime_error {
  SetupFailed(const std::string& what, int node_, int component_, int parameter_)
      : std::runtime_error(what), node(node_), component(component_), parameter(parameter_) {}
  int node, component, parameter;
};

// A node's last answer. reals/integers are sized at add_node (integers: Integer then Boolean).
struct NodeReply {
  std::uint32_t version = 0;  // the node's protocol_version
  std::int32_t status = 0, component = -1, parameter = -1;
  bool terminated = false, has_last_time = false;
  double last_successful_time = 0;
  std::uint32_t rejected = 0;  // commands the node has rejected so far
  std::string message;
  std::vector<double> reals;
  std::vector<int> integers;
};

// A node that stopped answering: lost liveliness (killed) or missed the deadline.
struct NodeLost : std::runtime_error {
  NodeLost(const std::string& what, int node_) : std::runtime_error(what), node(node_) {}
  int node;
};

// The nodes of one run: it hosts the master's groups that are not in its process
// (master::GroupHost), each on a node (node_group.h).
class Cluster : public master::GroupHost {
 public:
  Cluster(std::uint64_t run_id, dds_domainid_t domain, const std::string& tag,
          const Network& network = {});
  ~Cluster() override;  // tells every node to stop
  Cluster(const Cluster&) = delete;
  Cluster& operator=(const Cluster&) = delete;

  // A node told about its components (a master::GroupSpec: value references in exchange
  // order, the connections between them). Each component's FMU file is read and sent with
  // the setup (an unpacked folder goes as its path).
  int add_node(const std::string& name, std::vector<master::MemberSpec> components,
               std::vector<master::GroupLink> links = {});
  int size() const { return static_cast<int>(nodes_.size()); }
  // A node named `name` for the group, with the round-trip timeout and log sink given.
  std::unique_ptr<master::ComponentGroup> make_group(const std::string& name,
                                                     master::GroupSpec spec,
                                                     std::int64_t call_timeout_ns,
                                                     master::FmuLogSink log) override;
  // FMU log messages from the nodes, as the components' own would be in process.
  void set_log_sink(master::FmuLogSink sink) { log_sink_ = std::move(sink); }

  // Waits until every node has matched, sends each its Setup and waits for the replies
  // (outputs after entering initialisation). Throws NodeLost naming a node that is missing,
  // SetupFailed for one that could not set up its components.
  void setup(double start_time, double stop_time, double timeout_s);
  // The same in two halves, for the groups: the nodes set up once (on the first call, within
  // the setup timeout), then each node's answer checked: SetupFailed for one that could not
  // set up, std::runtime_error naming both versions for a node of another protocol version.
  void set_up_once(double start_time, double stop_time);
  void check_setup(int node) const;
  // How long set_up_once() waits for the nodes (the run's --node-timeout); 20 s unless set.
  void set_setup_timeout(double seconds) { setup_timeout_s_ = seconds; }

  // The node's command inputs (Real, then Integer and Boolean), to fill before send().
  std::vector<double>& real_inputs(int node);
  std::vector<int>& integer_inputs(int node);
  // The node's component `component` acts in the next command (in the order of the calls),
  // stepping by step_ns with Op::step.
  void activate(int node, int component, std::int64_t step_ns = 0);
  // The node's component `component` takes this value of variable vr (type: 0 Real, 1
  // Integer, 2 Boolean) before the components of the next command act.
  void set_value(int node, int component, fmi2ValueReference vr, int type, double real,
                 int integer);
  // Writes the node's command for the components activated since the last one. `fresh`
  // (Gauss-Seidel): a component sees the outputs of those before it in the same command.
  void send(int node, Op op, std::int64_t step, std::int64_t time_ns, bool fresh = false);
  // Until every node sent to has answered; throws NodeLost when one lost liveliness (killed)
  // or did not answer within the round-trip timeout (hung: AUTOMATIC liveliness is asserted
  // by Cyclone's own threads, so a node stuck in doStep stays alive).
  void wait();
  // The same for one node: until it answered (the others' answers are taken as they come).
  void wait(int node);
  // The round-trip timeout of wait() (the scenario's step_timeout); 10 s unless set.
  void set_round_trip_timeout(std::int64_t ns) { round_trip_timeout_ns_ = ns; }
  std::int64_t round_trip_timeout() const { return round_trip_timeout_ns_; }
  // The node a NodeLost was thrown for (the first), or -1: it will not obey a stop, so its
  // process is killed rather than waited for.
  int lost_node() const { return lost_; }
  const NodeReply& reply(int node) const;
  // "node 'body' (components: body)"
  std::string describe(int node) const;
  const std::string& name(int node) const;

  // Takes the FMU log messages that have arrived and passes them to the sink.
  void drain_log();

  void stop_all() noexcept;
  std::uint64_t rejected_results() const { return rejected_; }
  // Where results come from: for tests that play a misbehaving node.
  const Participant& participant() const { return participant_; }

  static constexpr std::int64_t default_round_trip_timeout_ns = 10'000'000'000;

 private:
  struct Node;
  [[noreturn]] void lose(int node, const std::string& why);
  void write_setup(int node, double start_time, double stop_time);
  void throw_setup_failure(int node) const;
  void drain();
  // Until `node` (-1: every node sent to) answered, or the round-trip timeout: then that
  // node (or the first still pending) is lost.
  void wait_for(int node);
  void setup(double start_time, double stop_time, double timeout_s, bool check);
  void check_liveliness();

  std::uint64_t run_id_;
  dds_domainid_t domain_;
  Participant participant_;
  Qos qos_;
  Topic setup_topic_, command_topic_, result_topic_, log_topic_;
  Reader results_, log_;
  master::FmuLogSink log_sink_;
  WaitSet waitset_;
  Condition results_ready_;
  std::vector<std::unique_ptr<Node>> nodes_;
  int pending_ = 0;
  int lost_ = -1;
  std::int64_t round_trip_timeout_ns_ = default_round_trip_timeout_ns;
  std::uint64_t rejected_ = 0, round_trips_ = 0;
  double setup_timeout_s_ = 20.0;
  bool stopped_ = false, set_up_ = false;
};

}  // namespace lifeline::dds
