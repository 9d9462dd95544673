#include "cluster.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>

#include "lifeline.h"
#include "node_group.h"

namespace lifeline::dds {

namespace {

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

}  // namespace

struct Cluster::Node {
  std::string name;
  std::vector<master::MemberSpec> components;
  std::vector<master::GroupLink> links;
  std::vector<std::vector<std::uint8_t>> archives;  // per component; empty for a folder
  std::vector<std::string> fmu_names;               // per component, the archive's file name
  Writer setup_writer, command_writer;
  std::vector<std::int32_t> active;  // capacity: one per component
  std::vector<std::int64_t> step_ns;
  std::uint32_t active_count = 0;
  std::vector<lifeline_dds_VariableValue> sets;  // for the next command
  std::vector<double> reals;
  std::vector<int> integers;
  lifeline_dds_StepCommand command{};
  std::uint64_t seq = 0;  // of the last command sent; the setup reply is 0
  bool pending = false;
  dds_instance_handle_t publication = 0;  // the node's result writer, once it answered
  NodeReply reply;
};

Cluster::Cluster(std::uint64_t run_id, dds_domainid_t domain, const std::string& tag,
                 const Network& network)
    : run_id_(run_id),
      domain_(domain),
      participant_(domain, tag, network),
      qos_(history_depth),
      setup_topic_(make_topic(participant_, &lifeline_dds_Setup_desc, setup_topic, qos_)),
      command_topic_(make_topic(participant_, &lifeline_dds_StepCommand_desc, command_topic, qos_)),
      result_topic_(make_topic(participant_, &lifeline_dds_StepResult_desc, result_topic, qos_)),
      log_topic_(make_topic(participant_, &lifeline_dds_LogMessage_desc, log_topic, qos_)),
      results_(make_reader(participant_, result_topic_, qos_, "")),
      log_(make_reader(participant_, log_topic_, qos_, "")),
      waitset_(participant_),
      results_ready_(make_read_condition(results_)) {
  check(dds_set_status_mask(results_.get(), DDS_LIVELINESS_CHANGED_STATUS), "dds_set_status_mask");
  waitset_.attach(results_ready_.get(), 1);
  waitset_.attach(results_.get(), 2);
}

Cluster::~Cluster() {
  stop_all();
}

int Cluster::add_node(const std::string& name, std::vector<master::MemberSpec> components,
                      std::vector<master::GroupLink> links) {
  auto n = std::make_unique<Node>();
  n->name = name;
  n->links = std::move(links);
  for (const auto& c : components) {
    std::vector<std::uint8_t> bytes;
    if (!std::filesystem::is_directory(c.fmu_file)) {
      std::ifstream in(c.fmu_file, std::ios::binary);
      bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
      if (!in.good() && !in.eof())
        throw std::runtime_error("cannot read " + c.fmu_file.string() + " to send it to node '" +
                                 name + "'");
    }
    n->archives.push_back(std::move(bytes));
    n->fmu_names.push_back(c.fmu_file.filename().string());
  }
  n->setup_writer = make_writer(participant_, setup_topic_, qos_, node_partition(name));
  n->command_writer = make_writer(participant_, command_topic_, qos_, node_partition(name));
  master::MemberSlots size;
  master::member_slots(components, &size);
  n->components = std::move(components);
  n->step_ns.assign(n->components.size(), 0);
  n->active.assign(n->components.size(), 0);
  n->reals.assign(size.in_real, 0.0);
  n->integers.assign(size.in_int, 0);
  n->reply.reals.assign(size.out_real, 0.0);
  n->reply.integers.assign(size.out_int, 0);
  n->reply.message.reserve(256);
  n->sets.reserve(16);
  n->command.node_index = static_cast<std::int32_t>(nodes_.size());
  n->command.run_id = run_id_;
  point(n->command.step_ns, n->step_ns);
  point(n->command.active, n->active);
  point(n->command.reals, n->reals);
  point(n->command.integers, n->integers);
  nodes_.push_back(std::move(n));
  return static_cast<int>(nodes_.size()) - 1;
}

std::unique_ptr<master::ComponentGroup> Cluster::make_group(const std::string& name,
                                                            master::GroupSpec spec,
                                                            std::int64_t call_timeout_ns,
                                                            master::FmuLogSink log) {
  set_round_trip_timeout(call_timeout_ns);
  set_log_sink(std::move(log));
  const int members = static_cast<int>(spec.members.size());
  const int node = add_node(name, std::move(spec.members), std::move(spec.links));
  return std::make_unique<NodeGroup>(*this, node, members);
}

const std::string& Cluster::name(int node) const {
  return nodes_[node]->name;
}

std::string Cluster::describe(int node) const {
  const Node& n = *nodes_[node];
  std::string s = "node '" + n.name + "' (component" + (n.components.size() == 1 ? "" : "s") + ": ";
  for (std::size_t i = 0; i < n.components.size(); ++i)
    s += (i ? ", " : "") + n.components[i].instance;
  return s + ")";
}

void Cluster::write_setup(int i, double start_time, double stop_time) {
  Node& n = *nodes_[i];
  // Views into the MemberSpecs, which outlive the write.
  std::vector<lifeline_dds_ComponentSetup> comps(n.components.size());
  std::vector<std::vector<lifeline_dds_Parameter>> params(n.components.size());
  for (std::size_t j = 0; j < n.components.size(); ++j) {
    master::MemberSpec& c = n.components[j];
    lifeline_dds_ComponentSetup& cs = comps[j];
    cs.instance = c.instance.data();
    cs.fmu_name = n.fmu_names[j].data();
    cs.fmu_path = const_cast<char*>(c.fmu_file.c_str());
    point(cs.fmu_archive, n.archives[j]);
    for (auto& [name, value] : c.parameters) params[j].push_back({name.data(), value.data()});
    point(cs.parameters, params[j]);
    point(cs.in_real, c.in_real);
    point(cs.in_int, c.in_int);
    point(cs.in_bool, c.in_bool);
    point(cs.out_real, c.out_real);
    point(cs.out_int, c.out_int);
    point(cs.out_bool, c.out_bool);
  }
  lifeline_dds_Setup s{};
  s.version = protocol_version;
  s.run_id = run_id_;
  s.node = n.name.data();
  s.node_index = i;
  s.start_time = start_time;
  s.stop_time = stop_time;
  point(s.components, comps);
  std::vector<lifeline_dds_LocalLink> links;
  for (const master::GroupLink& l : n.links)
    links.push_back({l.integer, l.from_output, l.to_input, l.from_member, l.to_member});
  point(s.links, links);
  check(dds_write(n.setup_writer.get(), &s), "dds_write");
}

void Cluster::setup(double start_time, double stop_time, double timeout_s) {
  setup(start_time, stop_time, timeout_s, true);
}

void Cluster::setup(double start_time, double stop_time, double timeout_s, bool check) {
  const dds_time_t deadline = dds_time() + static_cast<dds_duration_t>(timeout_s * 1e9);
  // Volatile topics: a sample written before its reader matched is lost, so match first,
  // both ways (our writers to the nodes' readers, the nodes' result writers to our reader).
  for (int i = 0; i < size(); ++i) {
    Node& n = *nodes_[i];
    while (matched_readers(n.setup_writer) == 0 || matched_readers(n.command_writer) == 0 ||
           matched_writers(results_) < static_cast<std::uint32_t>(i + 1)) {
      if (dds_time() > deadline)
        lose(i, describe(i) + " did not appear within " + seconds_text(timeout_s) +
                    " s (is `lifeline node --name " + n.name + "` running, on DDS domain " +
                    std::to_string(domain_) + " with the same tag and network?)");
      dds_sleepfor(DDS_MSECS(1));
    }
  }
  for (int i = 0; i < size(); ++i) {
    write_setup(i, start_time, stop_time);
    nodes_[i]->pending = true;
    ++pending_;
  }
  // Matching is seen from each side separately: if a node's reader had not yet matched our
  // setup writer, the setup is gone, so it is sent again (a node takes only the first).
  for (;;) {
    drain();
    if (pending_ == 0) break;
    check_liveliness();
    if (dds_time() > deadline)
      for (int i = 0; i < size(); ++i)
        if (nodes_[i]->pending)
          lose(i,
               describe(i) + " did not answer its setup within " + seconds_text(timeout_s) + " s");
    if (!waitset_.wait_until(std::min(deadline, dds_time() + DDS_MSECS(500))))
      for (int i = 0; i < size(); ++i)
        if (nodes_[i]->pending) write_setup(i, start_time, stop_time);
  }
  drain_log();
  set_up_ = true;
  if (check)
    for (int i = 0; i < size(); ++i) check_setup(i);
}

void Cluster::set_up_once(double start_time, double stop_time) {
  if (!set_up_) setup(start_time, stop_time, setup_timeout_s_, false);
}

void Cluster::check_setup(int i) const {
  const NodeReply& r = nodes_[i]->reply;
  if (r.version != protocol_version)
    throw std::runtime_error(describe(i) + " speaks version " + std::to_string(r.version) +
                             " of Lifeline's DDS protocol, this master version " +
                             std::to_string(protocol_version) +
                             ": run the same Lifeline on the master and its nodes");
  if (r.status == status_failed) throw_setup_failure(i);
}

void Cluster::throw_setup_failure(int i) const {
  const NodeReply& r = nodes_[i]->reply;
  const Node& n = *nodes_[i];
  std::string what = describe(i) + ": setup failed: ";
  if (r.component >= 0 && r.component < static_cast<int>(n.components.size())) {
    const master::MemberSpec& c = n.components[r.component];
    what += "component '" + c.instance + "'";
    if (r.parameter >= 0 && r.parameter < static_cast<int>(c.parameters.size()))
      what += ", parameter " + c.parameters[r.parameter].first + " = " +
              c.parameters[r.parameter].second;
    what += ": ";
  }
  throw SetupFailed(what + r.message, i, r.component, r.parameter);
}

std::vector<double>& Cluster::real_inputs(int node) {
  return nodes_[node]->reals;
}

std::vector<int>& Cluster::integer_inputs(int node) {
  return nodes_[node]->integers;
}

void Cluster::activate(int node, int component, std::int64_t step_ns) {
  Node& n = *nodes_[node];
  if (n.active_count >= n.active.size())
    throw std::logic_error("node '" + n.name + "': a component activated twice in one command");
  n.active[n.active_count] = component;
  n.step_ns[n.active_count] = step_ns;
  ++n.active_count;
}

void Cluster::set_value(int node, int component, fmi2ValueReference vr, int type, double real,
                        int integer) {
  nodes_[node]->sets.push_back({component, vr, type, real, integer});
}

void Cluster::send(int node, Op op, std::int64_t step, std::int64_t time_ns, bool fresh) {
  Node& n = *nodes_[node];
  point(n.command.sets, n.sets);
  n.command.active._length = n.command.step_ns._length = n.active_count;
  n.active_count = 0;
  n.command.fresh = fresh;
  n.command.seq = ++n.seq;
  n.command.step = step;
  n.command.op = static_cast<std::int32_t>(op);
  n.command.time_ns = time_ns;
  check(dds_write(n.command_writer.get(), &n.command), "dds_write");
  n.sets.clear();
  if (op != Op::stop && !n.pending) {
    n.pending = true;
    ++pending_;
  }
}

void Cluster::wait() {
  wait_for(-1);
}

void Cluster::wait(int node) {
  wait_for(node);
}

void Cluster::wait_for(int node) {
  const auto done = [&] { return node < 0 ? pending_ == 0 : !nodes_[node]->pending; };
  const dds_time_t deadline = dds_time() + round_trip_timeout_ns_;
  // FMU log messages are rare: looked for every 64th round trip, not in every one.
  if ((++round_trips_ & 63) == 0) drain_log();
  for (;;) {
    drain();
    if (done()) return;
    check_liveliness();
    if (!waitset_.wait_until(deadline)) {
      drain();  // an answer that came in with the deadline still counts
      if (done()) return;
      drain_log();  // the hung component's last words
      char limit[64];
      std::snprintf(limit, sizeof limit, " did not answer within %g s (step timeout)",
                    static_cast<double>(round_trip_timeout_ns_) / 1e9);
      if (node >= 0) lose(node, describe(node) + limit);
      for (int i = 0; i < size(); ++i)
        if (nodes_[i]->pending) lose(i, describe(i) + limit);
    }
  }
}

void Cluster::lose(int node, const std::string& why) {
  drain_log();
  if (lost_ < 0) lost_ = node;
  throw NodeLost(why, node);
}

void Cluster::drain() {
  constexpr int max = 16;
  void* samples[max] = {nullptr};
  dds_sample_info_t info[max];
  for (;;) {
    const int n = check(dds_take(results_.get(), samples, info, max, max), "dds_take");
    if (n <= 0) return;
    for (int k = 0; k < n; ++k) {
      if (!info[k].valid_data) continue;
      const auto& r = *static_cast<const lifeline_dds_StepResult*>(samples[k]);
      Node* node =
          r.node_index >= 0 && r.node_index < size() ? nodes_[r.node_index].get() : nullptr;
      if (!node || !node->pending ||
          classify(r.run_id, run_id_, r.seq, node->seq) != Verdict::use) {
        ++rejected_;
        continue;
      }
      node->pending = false;
      --pending_;
      node->publication = info[k].publication_handle;
      NodeReply& out = node->reply;
      out.version = r.version;
      out.status = r.status;
      out.component = r.component;
      out.parameter = r.parameter;
      out.terminated = r.terminated;
      out.has_last_time = r.has_last_time;
      out.last_successful_time = r.last_successful_time;
      out.rejected = r.rejected;
      out.message.assign(r.message ? r.message : "");
      if (r.reals._length == out.reals.size() && r.integers._length == out.integers.size()) {
        std::copy_n(r.reals._buffer, r.reals._length, out.reals.data());
        std::copy_n(r.integers._buffer, r.integers._length, out.integers.data());
      } else if (out.status != status_failed) {
        out.status = status_failed;
        out.message.assign("malformed result: the value counts do not match the setup");
      }
    }
    dds_return_loan(results_.get(), samples, n);
  }
}

void Cluster::check_liveliness() {
  dds_liveliness_changed_status_t st{};
  check(dds_get_liveliness_changed_status(results_.get(), &st),
        "dds_get_liveliness_changed_status");
  if (st.not_alive_count == 0) return;
  for (int i = 0; i < size(); ++i)
    if (nodes_[i]->publication == st.last_publication_handle)
      lose(i, describe(i) + " lost liveliness (the process died or hung)");
  for (int i = 0; i < size(); ++i)
    if (nodes_[i]->pending) lose(i, describe(i) + " lost liveliness");
}

void Cluster::drain_log() {
  constexpr int max = 16;
  void* samples[max] = {nullptr};
  dds_sample_info_t info[max];
  for (;;) {
    const int n = check(dds_take(log_.get(), samples, info, max, max), "dds_take");
    if (n <= 0) return;
    for (int k = 0; k < n; ++k) {
      if (!info[k].valid_data) continue;
      const auto& m = *static_cast<const lifeline_dds_LogMessage*>(samples[k]);
      if (m.run_id != run_id_ || !log_sink_) continue;
      log_sink_({m.instance ? m.instance : "", static_cast<fmi2Status>(m.status),
                 m.category ? m.category : "",
                 std::string(m.text ? m.text : "") + " (on node " + (m.node ? m.node : "?") + ")"});
    }
    dds_return_loan(log_.get(), samples, n);
  }
}

const NodeReply& Cluster::reply(int node) const {
  return nodes_[node]->reply;
}

void Cluster::stop_all() noexcept {
  if (stopped_) return;
  stopped_ = true;
  for (int i = 0; i < size(); ++i) {
    try {
      nodes_[i]->active_count = 0;
      send(i, Op::stop, -1, 0);
    } catch (const std::exception&) {
      // The node also leaves when this participant goes away.
    }
  }
}

}  // namespace lifeline::dds
