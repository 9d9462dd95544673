#include "node_group.h"

#include <chrono>
#include <string_view>

namespace lifeline::dds {

namespace {
double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

NodeGroup::NodeGroup(Cluster& cluster, int node, int members) : cluster_(cluster), node_(node) {
  active_.reserve(static_cast<std::size_t>(members));
  result_.wall_s.assign(static_cast<std::size_t>(members), 0.0);
  result_.message.reserve(256);
}

void NodeGroup::set_up(double start_time, double stop_time) {
  cluster_.set_up_once(start_time, stop_time);
  try {
    cluster_.check_setup(node_);
  } catch (const SetupFailed& e) {
    throw master::MemberFailure(e.what(), e.component, e.parameter);
  }
}

void NodeGroup::add(int member, std::int64_t step_ns) {
  cluster_.activate(node_, member, step_ns);
  active_.push_back(member);
}

void NodeGroup::set_real(int member, fmi2ValueReference vr, double value) {
  cluster_.set_value(node_, member, vr, 0, value, 0);
}

void NodeGroup::set_integer(int member, fmi2ValueReference vr, int value, bool boolean) {
  cluster_.set_value(node_, member, vr, boolean ? 2 : 1, 0, value);
}

void NodeGroup::start(master::Act act, std::int64_t step, std::int64_t time_ns, bool fresh) {
  sent_s_ = now_s();
  cluster_.send(node_, static_cast<Op>(act), step, time_ns, fresh);
}

const master::CallResult& NodeGroup::finish() {
  master::CallResult& out = result_;
  cluster_.wait(node_);
  const double round_trip = now_s() - sent_s_;
  for (int m : active_) out.wall_s[static_cast<std::size_t>(m)] = round_trip;
  active_.clear();
  const NodeReply& r = cluster_.reply(node_);
  const bool named = r.component >= 0 && r.component < static_cast<int>(out.wall_s.size());
  out.failed = r.status == status_failed;
  out.failed_member = out.failed && named ? r.component : -1;
  out.message.assign(out.failed ? std::string_view(r.message) : std::string_view());
  out.status = out.failed ? fmi2OK : static_cast<fmi2Status>(r.status);
  out.discarded = !out.failed && out.status == fmi2Discard && named ? r.component : -1;
  out.terminated = out.discarded >= 0 && r.terminated;
  out.last_successful_time.reset();
  if (out.discarded >= 0 && r.has_last_time) out.last_successful_time = r.last_successful_time;
  return out;
}

}  // namespace lifeline::dds
