#include "co_simulation.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>

#include "local_group.h"
#include "run_observers.h"
#include "seconds.h"

namespace lifeline::master {

namespace {

using common::seconds;

bool is_boolean(const ScalarVariable& v) {
  return v.type == VarType::boolean;
}
bool is_integer(const ScalarVariable& v) {
  return v.type == VarType::integer || v.type == VarType::enumeration;
}

// A failed call that names the component it failed in.
struct ComponentFailure : std::runtime_error {
  ComponentFailure(const std::string& what, int component_)
      : std::runtime_error(what), component(component_) {}
  int component;
};

}  // namespace

// What one component reads and writes each step, resolved to value references and slots
// once, so the per-step path does no lookups and no allocation.
struct CoSimulation::Exchange {
  MemberSpec member;  // what its group is told: the FMU, parameters, value references
  size_t real_begin = 0, int_begin = 0, bool_begin = 0;
  std::vector<const double*> in_real_src;
  std::vector<const int*> in_int_src, in_bool_src;
  MemberSlots slots;  // where its values sit in its group's vectors
};

// The state of one run().
struct CoSimulation::Loop {
  explicit Loop(const Plan& p) : plan(p) {}
  const Plan& plan;
  std::int64_t k = 0, steps = 0, t_ns = 0, step_ns = 0;
  int current = -1;  // the component acting, named by a failure; -1: none
  std::vector<StepObserver*> observers;
  bool stopped = false;
  std::string stop_reason;
  bool steps_now(int c) const { return k % plan.components[c].rate == 0; }
  std::int64_t span_ns(int c) const {
    return std::min<std::int64_t>(plan.components[c].rate, steps - k) * step_ns;
  }
};

CoSimulation::CoSimulation(const Scenario& scenario, Plan& plan, FmuLogSink sink)
    : scenario_(scenario), plan_(plan), sink_(std::move(sink)) {
  const size_t n = plan_.components.size();
  exchange_.resize(n);
  // Slots: every non-String output of every component, contiguous per component and type,
  // so one fmi2Get call per type fills them.
  size_t reals = 0, ints = 0;
  std::map<std::pair<int, fmi2ValueReference>, size_t> real_slot, int_slot;
  for (size_t c = 0; c < n; ++c) {
    const ComponentPlan& p = plan_.components[c];
    Exchange& x = exchange_[c];
    MemberSpec& m = x.member;
    m.instance = p.name;
    m.fmu_file = std::filesystem::absolute(p.fmu_file);
    m.fmu = p.fmu;
    for (const auto& par : p.parameters) m.parameters.emplace_back(par.variable->name, par.text);
    const auto& vars = p.fmu->description().variables;
    x.real_begin = reals;
    for (const auto& v : vars)
      if (v.causality == Causality::output && v.type == VarType::real) {
        real_slot[{static_cast<int>(c), v.vr}] = reals++;
        m.out_real.push_back(v.vr);
      }
    x.int_begin = ints;
    for (const auto& v : vars)
      if (v.causality == Causality::output && is_integer(v)) {
        int_slot[{static_cast<int>(c), v.vr}] = ints++;
        m.out_int.push_back(v.vr);
      }
    x.bool_begin = ints;
    for (const auto& v : vars)
      if (v.causality == Causality::output && is_boolean(v)) {
        int_slot[{static_cast<int>(c), v.vr}] = ints++;
        m.out_bool.push_back(v.vr);
      }
  }
  reals_.assign(reals, 0.0);
  integers_.assign(ints, 0);
  for (const auto& l : plan_.links) {
    Exchange& x = exchange_[l.to.component];
    MemberSpec& m = x.member;
    const auto key = std::make_pair(l.from.component, l.from.variable->vr);
    if (l.from.variable->type == VarType::real) {
      m.in_real.push_back(l.to.variable->vr);
      x.in_real_src.push_back(&reals_[real_slot.at(key)]);
    } else if (is_boolean(*l.from.variable)) {
      m.in_bool.push_back(l.to.variable->vr);
      x.in_bool_src.push_back(&integers_[int_slot.at(key)]);
    } else {
      m.in_int.push_back(l.to.variable->vr);
      x.in_int_src.push_back(&integers_[int_slot.at(key)]);
    }
  }
  for (const auto& r : plan_.recorded) recorded_.push_back(source(r));
  row_.resize(recorded_.size());
  place(nullptr, std::vector<std::string>(n));
}

CoSimulation::~CoSimulation() = default;

ValueSource CoSimulation::source(const VariableRef& v) const {
  const Exchange& x = exchange_[v.component];
  const auto& vars = plan_.components[v.component].fmu->description().variables;
  size_t real = x.real_begin, integer = x.int_begin, boolean = x.bool_begin;
  for (const auto& var : vars) {
    if (var.causality != Causality::output) continue;
    const bool same = &var == v.variable || var.vr == v.variable->vr;
    if (var.type == VarType::real) {
      if (same && v.variable->type == VarType::real) return {&reals_[real], nullptr};
      ++real;
    } else if (is_integer(var)) {
      if (same && is_integer(*v.variable)) return {nullptr, &integers_[integer]};
      ++integer;
    } else if (is_boolean(var)) {
      if (same && is_boolean(*v.variable)) return {nullptr, &integers_[boolean]};
      ++boolean;
    }
  }
  throw std::logic_error("not an output in the exchange: " + v.variable->name);
}

std::vector<std::string> CoSimulation::column_names() const {
  std::vector<std::string> names;
  const auto comps = plan_.names();
  for (const auto& r : plan_.recorded) names.push_back(r.str(comps));
  return names;
}

void CoSimulation::record(ResultWriter& results, std::int64_t t_ns) {
  for (size_t i = 0; i < recorded_.size(); ++i) row_[i] = recorded_[i].get();
  results.write_row(t_ns, row_.data(), row_.size());
}

void CoSimulation::distribute(GroupHost& host) {
  place(&host, plan_.names());
}

void CoSimulation::distribute(GroupHost& host, const std::vector<std::string>& group_of) {
  place(&host, group_of);
}

void CoSimulation::place(GroupHost* host, const std::vector<std::string>& group_of) {
  const int n = static_cast<int>(plan_.components.size());
  // The group in this process first, so that it steps while the others' calls are out; the
  // others in the order of their first component.
  std::vector<std::string> names;
  if (std::any_of(group_of.begin(), group_of.end(), [](const auto& g) { return g.empty(); }))
    names.emplace_back();
  for (int c = 0; c < n; ++c)
    if (std::find(names.begin(), names.end(), group_of[c]) == names.end())
      names.push_back(group_of[c]);
  groups_.clear();
  group_members_.assign(names.size(), {});
  group_of_.assign(n, 0);
  member_of_.assign(n, 0);
  for (int c = 0; c < n; ++c) {
    const int g =
        static_cast<int>(std::find(names.begin(), names.end(), group_of[c]) - names.begin());
    group_of_[c] = g;
    member_of_[c] = static_cast<int>(group_members_[g].size());
    group_members_[g].push_back(c);
  }
  for (size_t g = 0; g < names.size(); ++g) {
    GroupSpec spec = group_spec(static_cast<int>(g));
    if (names[g].empty())
      groups_.push_back(std::make_unique<LocalGroup>(std::move(spec), sink_));
    else
      groups_.push_back(
          host->make_group(names[g], std::move(spec), scenario_.step_timeout_ns, sink_));
  }
  answer_.assign(groups_.size(), nullptr);
  called_.assign(groups_.size(), 0);
}

GroupSpec CoSimulation::group_spec(int group) {
  GroupSpec spec;
  for (int c : group_members_[group]) spec.members.push_back(exchange_[c].member);
  const std::vector<MemberSlots> slots = member_slots(spec.members);
  for (size_t i = 0; i < slots.size(); ++i) exchange_[group_members_[group][i]].slots = slots[i];
  spec.links = group_links(group);
  return spec;
}

// Connections inside the group, by position: an input's position is the order of its link
// among the component's links of that type (as the constructor built in_real etc.), an
// output's its slot's offset from the component's first.
std::vector<GroupLink> CoSimulation::group_links(int group) const {
  const size_t n = plan_.components.size();
  std::vector<GroupLink> links;
  std::vector<size_t> reals_seen(n, 0), ints_seen(n, 0), bools_seen(n, 0);
  for (const auto& l : plan_.links) {
    const int from = l.from.component, to = l.to.component;
    const Exchange& xf = exchange_[from];
    const Exchange& xt = exchange_[to];
    const bool real = l.from.variable->type == VarType::real;
    const bool boolean = is_boolean(*l.from.variable);
    const size_t at = real ? reals_seen[to]++ : boolean ? bools_seen[to]++ : ints_seen[to]++;
    if (group_of_[from] != group || group_of_[to] != group) continue;
    const ValueSource src = source(l.from);
    GroupLink gl;
    gl.integer = !real;
    gl.from_member = member_of_[from];
    gl.to_member = member_of_[to];
    if (real) {
      gl.from_output = static_cast<std::uint32_t>(
          xf.slots.out_real + static_cast<size_t>(src.real - &reals_[0]) - xf.real_begin);
      gl.to_input = static_cast<std::uint32_t>(xt.slots.in_real + at);
    } else {
      gl.from_output = static_cast<std::uint32_t>(
          xf.slots.out_int + static_cast<size_t>(src.integer - &integers_[0]) - xf.int_begin);
      gl.to_input = static_cast<std::uint32_t>(xt.slots.in_int +
                                               (boolean ? xt.member.in_int.size() : 0) + at);
    }
    links.push_back(gl);
  }
  return links;
}

void CoSimulation::stage(int c, std::int64_t step_ns) {
  const Exchange& x = exchange_[c];
  ComponentGroup& g = *groups_[group_of_[c]];
  double* reals = g.real_inputs().data() + x.slots.in_real;
  int* ints = g.integer_inputs().data() + x.slots.in_int;
  const size_t n_int = x.in_int_src.size();
  for (size_t i = 0; i < x.in_real_src.size(); ++i) reals[i] = *x.in_real_src[i];
  for (size_t i = 0; i < n_int; ++i) ints[i] = *x.in_int_src[i];
  for (size_t i = 0; i < x.in_bool_src.size(); ++i) ints[n_int + i] = *x.in_bool_src[i];
  g.add(member_of_[c], step_ns);
}

void CoSimulation::copy_outputs(int c) {
  const Exchange& x = exchange_[c];
  const ComponentGroup& g = *groups_[group_of_[c]];
  const size_t n_real = x.member.out_real.size();
  const size_t n_int = x.member.out_int.size() + x.member.out_bool.size();
  std::copy_n(g.real_outputs().begin() + static_cast<std::ptrdiff_t>(x.slots.out_real), n_real,
              reals_.begin() + static_cast<std::ptrdiff_t>(x.real_begin));
  std::copy_n(g.integer_outputs().begin() + static_cast<std::ptrdiff_t>(x.slots.out_int), n_int,
              integers_.begin() + static_cast<std::ptrdiff_t>(x.int_begin));
}

fmi2Status CoSimulation::receive(int c) {
  const int g = group_of_[c];
  const CallResult& r = *answer_[g];
  if (r.failed) {
    const auto& members = group_members_[g];
    const bool named = r.failed_member >= 0 && r.failed_member < static_cast<int>(members.size());
    throw ComponentFailure(r.message, named ? members[r.failed_member] : c);
  }
  if (r.discarded == member_of_[c]) return fmi2Discard;
  copy_outputs(c);
  return fmi2OK;
}

template <class Skip>
std::size_t CoSimulation::same_group_run(const std::vector<int>& sequence, std::size_t i,
                                         Skip skip) const {
  const int group = group_of_[sequence[i]];
  std::size_t end = i + 1;
  while (end < sequence.size() && (skip(sequence[end]) || group_of_[sequence[end]] == group)) ++end;
  // Skipped components at the end belong to no run.
  while (end > i + 1 && skip(sequence[end - 1])) --end;
  return end;
}

void CoSimulation::propagate() {
  const std::vector<int>& order = plan_.order;
  const auto never = [](int) { return false; };
  for (std::size_t i = 0; i < order.size();) {
    const int g = group_of_[order[i]];
    const std::size_t end = same_group_run(order, i, never);
    for (std::size_t j = i; j < end; ++j) stage(order[j], 0);
    groups_[g]->start(Act::exchange, -1, scenario_.time.start_ns, true);
    answer_[g] = &groups_[g]->finish();
    for (std::size_t j = i; j < end; ++j) receive(order[j]);
    i = end;
  }
}

void CoSimulation::set_up_groups() {
  const double t0 = seconds(scenario_.time.start_ns), t1 = seconds(scenario_.time.stop_ns);
  for (size_t g = 0; g < groups_.size(); ++g) {
    try {
      groups_[g]->set_up(t0, t1);
    } catch (const MemberFailure& e) {
      // A parameter the component could not take is the scenario's error, with its place.
      const auto& members = group_members_[g];
      if (e.member >= 0 && e.member < static_cast<int>(members.size()) && e.parameter >= 0) {
        const ComponentPlan& c = plan_.components[members[e.member]];
        if (e.parameter < static_cast<int>(c.parameters.size())) {
          const ParameterSetting& p = c.parameters[e.parameter];
          throw ScenarioError(p.mark, "components." + c.name + ".parameters." + p.variable->name,
                              e.what());
        }
      }
      throw;
    }
  }
}

void CoSimulation::exit_initialization() {
  for (size_t g = 0; g < groups_.size(); ++g) {
    for (size_t m = 0; m < group_members_[g].size(); ++m) groups_[g]->add(static_cast<int>(m));
    groups_[g]->start(Act::exit_init, -1, scenario_.time.start_ns, false);
  }
  for (size_t g = 0; g < groups_.size(); ++g) answer_[g] = &groups_[g]->finish();
  for (size_t g = 0; g < groups_.size(); ++g)
    if (answer_[g]->failed) receive(group_members_[g].front());
}

void CoSimulation::initialize() {
  set_up_groups();
  // Consistent initial values (FMI 2.0 section 4.2.3): outputs from parameters and start
  // values first, then propagated along the graph in Gauss-Seidel order, so that direct
  // feedthrough outputs see their inputs' initial values.
  for (size_t c = 0; c < plan_.components.size(); ++c) copy_outputs(static_cast<int>(c));
  propagate();
  exit_initialization();
  propagate();
}

int CoSimulation::jacobi_step(Loop& loop) {
  // Everyone steps on the outputs of the last communication point: every group's inputs set
  // and its call started (the calls run at once), then every group's answer read.
  const int n = static_cast<int>(plan_.components.size());
  for (int c = 0; c < n; ++c) {
    if (!loop.steps_now(c)) continue;
    loop.current = c;
    stage(c, loop.span_ns(c));
    called_[group_of_[c]] = 1;
  }
  for (size_t g = 0; g < groups_.size(); ++g)
    if (called_[g]) groups_[g]->start(Act::step, loop.k, loop.t_ns, false);
  for (size_t g = 0; g < groups_.size(); ++g) {
    if (!called_[g]) continue;
    called_[g] = 0;
    // A group lost while the master waited for several names its component, if it has one.
    loop.current = group_members_[g].size() == 1 ? group_members_[g][0] : -1;
    answer_[g] = &groups_[g]->finish();
  }
  int discarded = -1;
  for (int c = 0; c < n; ++c) {
    if (!loop.steps_now(c)) continue;
    loop.current = c;
    for (StepObserver* o : loop.observers)
      o->component_stepped(c, answer_[group_of_[c]]->wall_s[member_of_[c]]);
    if (receive(c) == fmi2Discard && discarded < 0) discarded = c;
  }
  return discarded;
}

int CoSimulation::gauss_seidel_step(Loop& loop) {
  const std::vector<int>& order = plan_.order;
  const auto idle = [&](int c) { return !loop.steps_now(c); };
  for (size_t i = 0; i < order.size();) {
    const int c = order[i];
    if (idle(c)) {
      ++i;
      continue;
    }
    // One call at the run's place in the order, for the components of one group that come
    // next (fed each other's fresh outputs in the group).
    const size_t end = same_group_run(order, i, idle);
    for (size_t j = i; j < end; ++j)
      if (!idle(order[j])) stage(order[j], loop.span_ns(order[j]));
    const int g = group_of_[c];
    loop.current = c;
    groups_[g]->start(Act::step, loop.k, loop.t_ns, true);
    answer_[g] = &groups_[g]->finish();
    for (size_t j = i; j < end; ++j) {
      const int m = order[j];
      if (idle(m)) continue;
      loop.current = m;
      for (StepObserver* o : loop.observers)
        o->component_stepped(m, answer_[g]->wall_s[member_of_[m]]);
      if (receive(m) == fmi2Discard) return m;  // its outputs, unless it discarded the step
    }
    i = end;
  }
  return -1;
}

void CoSimulation::report_discard(Loop& loop, int c, RunSummary& summary) const {
  const CallResult& r = *answer_[group_of_[c]];
  const std::string& name = plan_.components[c].name;
  char buf[256];
  std::snprintf(buf, sizeof buf, " at step %lld (t = %s s)", static_cast<long long>(loop.k),
                format_time_ns(loop.t_ns).c_str());
  const std::optional<double>& last = r.last_successful_time;
  if (r.terminated) {
    summary.ended_by_component = true;
    summary.failure = "component '" + name + "' ended the simulation" + buf +
                      (last ? " (last successful time " + std::to_string(*last) + " s)" : "");
  } else {
    summary.failed = true;
    summary.failure = "component '" + name + "' returned fmi2Discard" + buf +
                      ": the fixed-step master does not retry a step";
  }
}

void CoSimulation::notify(Loop& loop, const StepPoint& point) {
  for (StepObserver* o : loop.observers) o->after_step(point, *this);
}

RunSummary CoSimulation::run(ResultWriter& results, const RunOptions& options,
                             const std::vector<StepObserver*>& observers) {
  RunSummary summary;
  const std::int64_t start = scenario_.time.start_ns, step = scenario_.time.step_ns;
  Loop loop(plan_);
  loop.steps = summary.steps_planned = (scenario_.time.stop_ns - start) / step;
  loop.step_ns = step;
  loop.observers = observers;
  StepStatistics statistics(loop.steps, plan_.names());
  std::optional<RealTimePacing> pacing;
  std::optional<ProgressLine> progress;
  loop.observers.push_back(&statistics);
  if (options.realtime) loop.observers.push_back(&pacing.emplace(start, options.speed));
  if (options.progress)
    loop.observers.push_back(&progress.emplace(start, scenario_.time.stop_ns, loop.steps));
  std::fill(called_.begin(), called_.end(), 0);
  loop_ = &loop;
  const bool jacobi = scenario_.algorithm == Algorithm::jacobi;

  record(results, start);
  notify(loop, {0, start, 0});
  try {
    for (loop.k = 0; loop.k < loop.steps && !loop.stopped; ++loop.k) {
      loop.t_ns = start + loop.k * step;
      for (StepObserver* o : loop.observers) o->before_step(loop.k, loop.t_ns);
      const int discarded = jacobi ? jacobi_step(loop) : gauss_seidel_step(loop);
      if (discarded >= 0) {
        report_discard(loop, discarded, summary);
        break;
      }
      const std::int64_t t_next = loop.t_ns + step;
      if ((loop.k + 1) % scenario_.record.every == 0 || loop.k + 1 == loop.steps)
        record(results, t_next);
      notify(loop, {loop.k + 1, t_next, step});
      ++summary.steps_done;
    }
  } catch (const std::exception& e) {
    int current = loop.current;
    if (const auto* failure = dynamic_cast<const ComponentFailure*>(&e))
      current = failure->component;
    summary.failed = true;
    const std::int64_t t_ns = start + loop.k * step;
    summary.failure = (current >= 0 ? "component '" + plan_.components[current].name + "' failed"
                                    : std::string("the run failed")) +
                      " at step " + std::to_string(loop.k) + " (t = " + format_time_ns(t_ns) +
                      " s): " + e.what();
  }
  if (loop.stopped && !summary.failed) {
    summary.stopped = true;
    const std::int64_t t_ns = start + summary.steps_done * step;
    summary.failure = "the run was stopped at t = " + format_time_ns(t_ns) + " s (after " +
                      std::to_string(summary.steps_done) + " steps): " + loop.stop_reason;
  }
  loop_ = nullptr;
  summary.simulated_s = seconds(summary.steps_done * step);
  for (StepObserver* o : loop.observers) o->finished(summary);
  return summary;
}

void CoSimulation::stop(const std::string& reason) {
  if (!loop_) throw std::logic_error("stop() outside a run");
  loop_->stopped = true;
  loop_->stop_reason = reason;
}

void CoSimulation::check_settable(const VariableRef& v, bool real) const {
  if (v.component < 0 || v.component >= static_cast<int>(plan_.components.size()) || !v.variable)
    throw std::invalid_argument("not a variable of this run");
  const ScalarVariable& var = *v.variable;
  const std::string& component = plan_.components[v.component].name;
  if (real != (var.type == VarType::real) || (!real && !is_integer(var) && !is_boolean(var)))
    throw std::invalid_argument(component + "." + var.name + " is " +
                                std::string(to_string(var.type)) + ", not " +
                                (real ? "Real" : "Integer, Enumeration or Boolean"));
  const bool tunable =
      var.causality == Causality::parameter && var.variability == Variability::tunable;
  if (var.causality != Causality::input && !tunable)
    throw std::invalid_argument(component + "." + var.name + " cannot be set (causality " +
                                std::string(to_string(var.causality)) + ", variability " +
                                std::string(to_string(var.variability)) +
                                "): only an input or a tunable parameter can");
  for (const auto& l : plan_.links)
    if (l.to.component == v.component &&
        (l.to.variable == &var || (l.to.variable->vr == var.vr && l.to.variable->type == var.type)))
      throw std::invalid_argument(component + "." + var.name +
                                  " is fed by a connection, which sets it every step");
}

void CoSimulation::set_real(const VariableRef& variable, double value) {
  check_settable(variable, true);
  const int c = variable.component;
  groups_[group_of_[c]]->set_real(member_of_[c], variable.variable->vr, value);
}

void CoSimulation::set_integer(const VariableRef& variable, int value) {
  check_settable(variable, false);
  const int c = variable.component;
  groups_[group_of_[c]]->set_integer(member_of_[c], variable.variable->vr, value,
                                     is_boolean(*variable.variable));
}

}  // namespace lifeline::master
