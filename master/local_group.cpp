#include "local_group.h"

#include <algorithm>
#include <chrono>
#include <utility>

namespace lifeline::master {

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The same conversion wherever a group runs, so that every host agrees bit for bit.
double seconds(std::int64_t ns) {
  return static_cast<double>(ns) / 1e9;
}

}  // namespace

std::vector<MemberSlots> member_slots(const std::vector<MemberSpec>& members, MemberSlots* totals) {
  std::vector<MemberSlots> slots;
  MemberSlots at;
  for (const auto& m : members) {
    slots.push_back(at);
    at.in_real += m.in_real.size();
    at.in_int += m.in_int.size() + m.in_bool.size();
    at.out_real += m.out_real.size();
    at.out_int += m.out_int.size() + m.out_bool.size();
  }
  if (totals) *totals = at;
  return slots;
}

struct LocalGroup::Member {
  MemberSpec spec;
  MemberSlots at;
  std::unique_ptr<FmuInstance> instance;
  std::vector<GroupLink> links_in;  // the group's links that end at this member
};

LocalGroup::LocalGroup(GroupSpec spec, FmuLogSink log) : log_(std::move(log)) {
  MemberSlots totals;
  const std::vector<MemberSlots> slots = member_slots(spec.members, &totals);
  const int n = static_cast<int>(spec.members.size());
  for (int i = 0; i < n; ++i) members_.push_back({std::move(spec.members[i]), slots[i], {}, {}});
  for (const GroupLink& l : spec.links) {
    const std::size_t outputs = l.integer ? totals.out_int : totals.out_real;
    const std::size_t inputs = l.integer ? totals.in_int : totals.in_real;
    if (l.from_output >= outputs || l.to_input >= inputs || l.from_member < 0 ||
        l.from_member >= n || l.to_member < 0 || l.to_member >= n)
      throw std::invalid_argument("malformed setup: a local link out of range");
    members_[l.to_member].links_in.push_back(l);
  }
  in_reals_.assign(totals.in_real, 0.0);
  in_integers_.assign(totals.in_int, 0);
  out_reals_.assign(totals.out_real, 0.0);
  out_integers_.assign(totals.out_int, 0);
  active_.assign(members_.size(), 0);
  step_ns_.assign(members_.size(), 0);
  acted_.assign(members_.size(), 0);
  settings_.reserve(16);
  result_.wall_s.assign(members_.size(), 0.0);
  result_.message.reserve(256);
}

LocalGroup::~LocalGroup() = default;

int LocalGroup::size() const {
  return static_cast<int>(members_.size());
}

void LocalGroup::set_up(double start_time, double stop_time) {
  for (int i = 0; i < size(); ++i) {
    Member& m = members_[i];
    try {
      m.instance = std::make_unique<FmuInstance>(m.spec.fmu, m.spec.instance, log_);
    } catch (const std::exception& e) {
      throw MemberFailure(e.what(), i);
    }
    const auto& parameters = m.spec.parameters;
    for (std::size_t p = 0; p < parameters.size(); ++p) {
      const auto& [name, text] = parameters[p];
      try {
        const ScalarVariable* v = m.spec.fmu->description().find(name);
        if (!v) throw std::runtime_error("no variable '" + name + "'");
        m.instance->set_from_text(*v, text);
      } catch (const std::exception& e) {
        throw MemberFailure(e.what(), i, static_cast<int>(p));
      }
    }
    try {
      m.instance->setup_experiment(start_time, stop_time, std::nullopt);
    } catch (const std::exception& e) {
      throw MemberFailure(e.what(), i);
    }
  }
  for (int i = 0; i < size(); ++i) {
    try {
      members_[i].instance->enter_initialization_mode();
      get_outputs(members_[i]);
    } catch (const std::exception& e) {
      throw MemberFailure(e.what(), i);
    }
  }
}

void LocalGroup::add(int member, std::int64_t step_ns) {
  if (member < 0 || member >= size() || active_count_ >= active_.size())
    throw std::logic_error("a group's member added twice, or one it does not have");
  active_[active_count_] = member;
  step_ns_[active_count_] = step_ns;
  ++active_count_;
}

void LocalGroup::set_real(int member, fmi2ValueReference vr, double value) {
  settings_.push_back({member, vr, VarType::real, value, 0});
}

void LocalGroup::set_integer(int member, fmi2ValueReference vr, int value, bool boolean) {
  settings_.push_back({member, vr, boolean ? VarType::boolean : VarType::integer, 0, value});
}

void LocalGroup::start(Act act, std::int64_t /*step*/, std::int64_t time_ns, bool fresh) {
  act_ = act;
  time_ns_ = time_ns;
  fresh_ = fresh;
}

const CallResult& LocalGroup::finish() {
  CallResult& r = result_;
  r.status = fmi2OK;
  r.discarded = r.failed_member = -1;
  r.terminated = r.failed = false;
  r.last_successful_time.reset();
  r.message.clear();
  std::fill(acted_.begin(), acted_.end(), 0);
  const std::size_t count = std::exchange(active_count_, 0);
  int current = -1;
  try {
    apply_settings(current);
    for (std::size_t a = 0; a < count; ++a) {
      current = active_[a];
      act(current, a);
      if (r.discarded >= 0 && fresh_) break;  // Gauss-Seidel stops at a discarded step
    }
  } catch (const std::exception& e) {
    r.failed = true;
    r.failed_member = current;
    r.message.assign(e.what());
  }
  settings_.clear();
  return r;
}

void LocalGroup::act(int member, std::size_t position) {
  Member& m = members_[member];
  if (act_ == Act::exit_init) {
    m.instance->exit_initialization_mode();
    return;
  }
  if (fresh_) apply_links(member);
  set_inputs(m);
  if (act_ == Act::step) {
    const double t0 = now_s();
    const fmi2Status st = m.instance->do_step(seconds(time_ns_), seconds(step_ns_[position]));
    result_.wall_s[member] = now_s() - t0;
    result_.status = std::max(result_.status, st);
    if (st == fmi2Discard) {
      if (result_.discarded < 0) {
        result_.discarded = member;
        result_.terminated = m.instance->terminated_status().value_or(false);
        result_.last_successful_time = m.instance->last_successful_time();
      }
      return;  // its outputs are not read
    }
  }
  get_outputs(m);
  acted_[member] = 1;
}

// Inputs fed by a member that already acted in this call take its new outputs, as they
// would have reached it through the master.
void LocalGroup::apply_links(int member) {
  for (const GroupLink& l : members_[member].links_in) {
    if (!acted_[l.from_member]) continue;
    if (l.integer)
      in_integers_[l.to_input] = out_integers_[l.from_output];
    else
      in_reals_[l.to_input] = out_reals_[l.from_output];
  }
}

void LocalGroup::apply_settings(int& current) {
  for (const Setting& s : settings_) {
    current = s.member;
    FmuInstance& f = *members_[s.member].instance;
    if (s.type == VarType::real)
      f.set_real(&s.vr, 1, &s.real);
    else if (s.type == VarType::boolean)
      f.set_boolean(&s.vr, 1, &s.integer);
    else
      f.set_integer(&s.vr, 1, &s.integer);
  }
}

void LocalGroup::set_inputs(Member& m) {
  FmuInstance& f = *m.instance;
  const MemberSpec& s = m.spec;
  const int* ints = in_integers_.data() + m.at.in_int;
  if (!s.in_real.empty()) f.set_real(s.in_real.data(), s.in_real.size(), &in_reals_[m.at.in_real]);
  if (!s.in_int.empty()) f.set_integer(s.in_int.data(), s.in_int.size(), ints);
  if (!s.in_bool.empty()) f.set_boolean(s.in_bool.data(), s.in_bool.size(), ints + s.in_int.size());
}

void LocalGroup::get_outputs(Member& m) {
  FmuInstance& f = *m.instance;
  const MemberSpec& s = m.spec;
  int* ints = out_integers_.data() + m.at.out_int;
  if (!s.out_real.empty())
    f.get_real(s.out_real.data(), s.out_real.size(), out_reals_.data() + m.at.out_real);
  if (!s.out_int.empty()) f.get_integer(s.out_int.data(), s.out_int.size(), ints);
  if (!s.out_bool.empty())
    f.get_boolean(s.out_bool.data(), s.out_bool.size(), ints + s.out_int.size());
}

}  // namespace lifeline::master
