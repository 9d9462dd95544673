#include "co_simulation.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <thread>

#include "cluster.h"
#include "seconds.h"

namespace lifeline::master {

namespace {

double now_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

using common::seconds;

bool is_boolean(const ScalarVariable& v) {
  return v.type == VarType::boolean;
}
bool is_integer(const ScalarVariable& v) {
  return v.type == VarType::integer || v.type == VarType::enumeration;
}

}  // namespace

// What one component reads and writes each step, resolved to value references and slots
// once, so the per-step path does no lookups and no allocation.
struct CoSimulation::Exchange {
  std::vector<fmi2ValueReference> out_real, out_int, out_bool;
  size_t real_begin = 0, int_begin = 0, bool_begin = 0;
  std::vector<fmi2ValueReference> in_real, in_int, in_bool;
  std::vector<const double*> in_real_src;
  std::vector<const int*> in_int_src, in_bool_src;
  std::vector<double> in_real_buf;
  std::vector<int> in_int_buf, in_bool_buf;
  dds::ValueSlots node;  // on a node: where its values sit in the node's vectors
};

namespace {
// A node's answer that names a failed component (the one it names, or the one asked for).
struct RemoteFailure : std::runtime_error {
  RemoteFailure(const std::string& what, int component_)
      : std::runtime_error(what), component(component_) {}
  int component;
};
}  // namespace

CoSimulation::CoSimulation(const Scenario& scenario, Plan& plan, FmuLogSink sink)
    : scenario_(scenario), plan_(plan), sink_(std::move(sink)) {
  const size_t n = plan_.components.size();
  exchange_.resize(n);
  node_of_.assign(n, -1);
  slot_.assign(n, -1);
  // Slots: every non-String output of every component, contiguous per component and type,
  // so one fmi2Get call per type fills them.
  size_t reals = 0, ints = 0;
  std::map<std::pair<int, fmi2ValueReference>, size_t> real_slot, int_slot;
  for (size_t c = 0; c < n; ++c) {
    Exchange& x = exchange_[c];
    const auto& vars = plan_.components[c].fmu->description().variables;
    x.real_begin = reals;
    for (const auto& v : vars)
      if (v.causality == Causality::output && v.type == VarType::real) {
        real_slot[{static_cast<int>(c), v.vr}] = reals++;
        x.out_real.push_back(v.vr);
      }
    x.int_begin = ints;
    for (const auto& v : vars)
      if (v.causality == Causality::output && is_integer(v)) {
        int_slot[{static_cast<int>(c), v.vr}] = ints++;
        x.out_int.push_back(v.vr);
      }
    x.bool_begin = ints;
    for (const auto& v : vars)
      if (v.causality == Causality::output && is_boolean(v)) {
        int_slot[{static_cast<int>(c), v.vr}] = ints++;
        x.out_bool.push_back(v.vr);
      }
  }
  reals_.assign(reals, 0.0);
  integers_.assign(ints, 0);
  for (const auto& l : plan_.links) {
    Exchange& x = exchange_[l.to.component];
    const auto key = std::make_pair(l.from.component, l.from.variable->vr);
    if (l.from.variable->type == VarType::real) {
      x.in_real.push_back(l.to.variable->vr);
      x.in_real_src.push_back(&reals_[real_slot.at(key)]);
    } else if (is_boolean(*l.from.variable)) {
      x.in_bool.push_back(l.to.variable->vr);
      x.in_bool_src.push_back(&integers_[int_slot.at(key)]);
    } else {
      x.in_int.push_back(l.to.variable->vr);
      x.in_int_src.push_back(&integers_[int_slot.at(key)]);
    }
  }
  for (auto& x : exchange_) {
    x.in_real_buf.resize(x.in_real.size());
    x.in_int_buf.resize(x.in_int.size());
    x.in_bool_buf.resize(x.in_bool.size());
  }
  for (const auto& r : plan_.recorded) recorded_.push_back(source(r));
  row_.resize(recorded_.size());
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

void CoSimulation::set_inputs(int c) {
  Exchange& x = exchange_[c];
  FmuInstance& fmu = *instances_[c];
  for (size_t i = 0; i < x.in_real.size(); ++i) x.in_real_buf[i] = *x.in_real_src[i];
  for (size_t i = 0; i < x.in_int.size(); ++i) x.in_int_buf[i] = *x.in_int_src[i];
  for (size_t i = 0; i < x.in_bool.size(); ++i) x.in_bool_buf[i] = *x.in_bool_src[i];
  if (!x.in_real.empty()) fmu.set_real(x.in_real.data(), x.in_real.size(), x.in_real_buf.data());
  if (!x.in_int.empty()) fmu.set_integer(x.in_int.data(), x.in_int.size(), x.in_int_buf.data());
  if (!x.in_bool.empty()) fmu.set_boolean(x.in_bool.data(), x.in_bool.size(), x.in_bool_buf.data());
}

void CoSimulation::get_outputs(int c) {
  Exchange& x = exchange_[c];
  FmuInstance& fmu = *instances_[c];
  if (!x.out_real.empty())
    fmu.get_real(x.out_real.data(), x.out_real.size(), &reals_[x.real_begin]);
  if (!x.out_int.empty())
    fmu.get_integer(x.out_int.data(), x.out_int.size(), &integers_[x.int_begin]);
  if (!x.out_bool.empty())
    fmu.get_boolean(x.out_bool.data(), x.out_bool.size(), &integers_[x.bool_begin]);
}

void CoSimulation::record(ResultWriter& results, std::int64_t t_ns) {
  for (size_t i = 0; i < recorded_.size(); ++i) row_[i] = recorded_[i].get();
  results.write_row(t_ns, row_.data(), row_.size());
}

void CoSimulation::distribute(dds::Cluster& cluster) {
  std::vector<std::string> own;
  for (const auto& c : plan_.components) own.push_back(c.name);
  distribute(cluster, own);
}

void CoSimulation::distribute(dds::Cluster& cluster, const std::vector<std::string>& node_of) {
  cluster_ = &cluster;
  cluster.set_round_trip_timeout(scenario_.step_timeout_ns);
  cluster.set_log_sink(sink_);
  const int n = static_cast<int>(plan_.components.size());
  std::vector<std::string> names;  // of the nodes, in order of first use
  for (int c = 0; c < n; ++c) {
    if (node_of[c].empty()) continue;
    auto it = std::find(names.begin(), names.end(), node_of[c]);
    node_of_[c] = static_cast<int>(it - names.begin());
    if (it == names.end()) {
      names.push_back(node_of[c]);
      node_members_.emplace_back();
    }
    slot_[c] = static_cast<int>(node_members_[node_of_[c]].size());
    node_members_[node_of_[c]].push_back(c);
  }
  node_sent_.assign(names.size(), 0);
  for (size_t node = 0; node < names.size(); ++node) {
    std::vector<dds::NodeComponent> hosted;
    for (int c : node_members_[node]) {
      const ComponentPlan& p = plan_.components[c];
      Exchange& x = exchange_[c];
      dds::NodeComponent nc;
      nc.instance = p.name;
      nc.fmu_file = std::filesystem::absolute(p.fmu_file);
      for (const auto& par : p.parameters) nc.parameters.emplace_back(par.variable->name, par.text);
      nc.in_real = x.in_real;
      nc.in_int = x.in_int;
      nc.in_bool = x.in_bool;
      nc.out_real = x.out_real;
      nc.out_int = x.out_int;
      nc.out_bool = x.out_bool;
      hosted.push_back(std::move(nc));
    }
    const std::vector<dds::ValueSlots> slots = dds::value_slots(hosted);
    for (int c : node_members_[node]) exchange_[c].node = slots[slot_[c]];
    // Connections inside the node, by position: an input's position is the order of its
    // link among the component's links of that type (as the constructor built in_real etc.),
    // an output's its slot's offset from the component's first.
    std::vector<dds::NodeLink> links;
    std::vector<size_t> reals_seen(n, 0), ints_seen(n, 0), bools_seen(n, 0);
    for (const auto& l : plan_.links) {
      const int from = l.from.component, to = l.to.component;
      const Exchange& xf = exchange_[from];
      const Exchange& xt = exchange_[to];
      const bool real = l.from.variable->type == VarType::real;
      const bool boolean = is_boolean(*l.from.variable);
      const size_t at = real ? reals_seen[to]++ : boolean ? bools_seen[to]++ : ints_seen[to]++;
      if (node_of_[from] != static_cast<int>(node) || node_of_[to] != static_cast<int>(node))
        continue;
      const ValueSource src = source(l.from);
      dds::NodeLink nl;
      nl.integer = !real;
      nl.from_component = slot_[from];
      nl.to_component = slot_[to];
      if (real) {
        nl.from_output = static_cast<std::uint32_t>(
            xf.node.out_real + static_cast<size_t>(src.real - &reals_[0]) - xf.real_begin);
        nl.to_input = static_cast<std::uint32_t>(xt.node.in_real + at);
      } else {
        nl.from_output = static_cast<std::uint32_t>(
            xf.node.out_int + static_cast<size_t>(src.integer - &integers_[0]) - xf.int_begin);
        nl.to_input =
            static_cast<std::uint32_t>(xt.node.in_int + (boolean ? xt.in_int.size() : 0) + at);
      }
      links.push_back(nl);
    }
    cluster.add_node(names[node], std::move(hosted), std::move(links));
  }
}

void CoSimulation::stage(int c, std::int64_t h_ns) {
  const Exchange& x = exchange_[c];
  double* reals = cluster_->real_inputs(node_of_[c]).data() + x.node.in_real;
  int* ints = cluster_->integer_inputs(node_of_[c]).data() + x.node.in_int;
  for (size_t i = 0; i < x.in_real.size(); ++i) reals[i] = *x.in_real_src[i];
  for (size_t i = 0; i < x.in_int.size(); ++i) ints[i] = *x.in_int_src[i];
  for (size_t i = 0; i < x.in_bool.size(); ++i) ints[x.in_int.size() + i] = *x.in_bool_src[i];
  cluster_->activate(node_of_[c], slot_[c], h_ns);
}

fmi2Status CoSimulation::receive(int c) {
  const int node = node_of_[c];
  const dds::NodeReply& r = cluster_->reply(node);
  const auto& members = node_members_[node];
  const bool mine = r.component < 0 || r.component == slot_[c];
  if (r.status == dds::status_failed)
    throw RemoteFailure(r.message, mine || r.component >= static_cast<int>(members.size())
                                       ? c
                                       : members[r.component]);
  const auto st = static_cast<fmi2Status>(r.status);
  if (st == fmi2Discard && mine) return st;
  const Exchange& x = exchange_[c];
  const size_t n_real = x.out_real.size(), n_int = x.out_int.size() + x.out_bool.size();
  std::copy_n(r.reals.begin() + static_cast<std::ptrdiff_t>(x.node.out_real), n_real,
              reals_.begin() + static_cast<std::ptrdiff_t>(x.real_begin));
  std::copy_n(r.integers.begin() + static_cast<std::ptrdiff_t>(x.node.out_int), n_int,
              integers_.begin() + static_cast<std::ptrdiff_t>(x.int_begin));
  return st == fmi2Discard ? fmi2OK : st;
}

template <class Skip>
std::size_t CoSimulation::same_node_run(const std::vector<int>& sequence, std::size_t i,
                                        Skip skip) const {
  const int node = node_of_[sequence[i]];
  std::size_t end = i + 1;
  while (end < sequence.size() && (skip(sequence[end]) || node_of_[sequence[end]] == node)) ++end;
  // Skipped components at the end belong to no run.
  while (end > i + 1 && skip(sequence[end - 1])) --end;
  return end;
}

void CoSimulation::propagate() {
  const std::vector<int>& order = plan_.order;
  const auto never = [](int) { return false; };
  for (std::size_t i = 0; i < order.size();) {
    const int c = order[i];
    if (!remote(c)) {
      set_inputs(c);
      get_outputs(c);
      ++i;
      continue;
    }
    const std::size_t end = same_node_run(order, i, never);
    for (std::size_t j = i; j < end; ++j) stage(order[j], 0);
    cluster_->send(node_of_[c], dds::Op::exchange, -1, scenario_.time.start_ns, true);
    cluster_->wait();
    for (std::size_t j = i; j < end; ++j) receive(order[j]);
    i = end;
  }
}

void CoSimulation::instantiate_local() {
  const double t0 = seconds(scenario_.time.start_ns);
  const double t1 = seconds(scenario_.time.stop_ns);
  instances_.resize(plan_.components.size());
  for (size_t i = 0; i < plan_.components.size(); ++i) {
    const ComponentPlan& c = plan_.components[i];
    if (remote(static_cast<int>(i))) continue;
    auto inst = std::make_unique<FmuInstance>(c.fmu, c.name, sink_);
    for (const auto& p : c.parameters) {
      try {
        inst->set_from_text(*p.variable, p.text);
      } catch (const std::exception& e) {
        throw ScenarioError(p.mark, "components." + c.name + ".parameters." + p.variable->name,
                            e.what());
      }
    }
    inst->setup_experiment(t0, t1, std::nullopt);
    instances_[i] = std::move(inst);
  }
}

void CoSimulation::setup_nodes() {
  try {
    // instantiate ... enter initialisation, outputs back
    cluster_->setup(seconds(scenario_.time.start_ns), seconds(scenario_.time.stop_ns),
                    node_timeout_s_);
  } catch (const dds::SetupFailed& e) {
    // A parameter the node could not set is the scenario's error, with its place.
    if (e.component >= 0 && e.parameter >= 0) {
      const ComponentPlan& c = plan_.components[node_members_[e.node][e.component]];
      if (e.parameter < static_cast<int>(c.parameters.size())) {
        const ParameterSetting& p = c.parameters[e.parameter];
        throw ScenarioError(p.mark, "components." + c.name + ".parameters." + p.variable->name,
                            e.what());
      }
    }
    throw;
  }
}

void CoSimulation::initialize() {
  instantiate_local();
  if (cluster_) setup_nodes();
  const int n = static_cast<int>(plan_.components.size());
  auto named = [&](auto&& f) {
    try {
      f();
    } catch (const RemoteFailure& e) {
      throw std::runtime_error("component '" + plan_.components[e.component].name +
                               "': " + e.what());
    }
  };
  for (auto& inst : instances_)
    if (inst) inst->enter_initialization_mode();
  // Consistent initial values (FMI 2.0 section 4.2.3): outputs from parameters and start
  // values first, then propagated along the graph in Gauss-Seidel order, so that direct
  // feedthrough outputs see their inputs' initial values.
  named([&] {
    for (int c = 0; c < n; ++c)
      if (remote(c))
        receive(c);  // the setup's answer
      else
        get_outputs(c);
    propagate();
  });
  for (auto& inst : instances_)
    if (inst) inst->exit_initialization_mode();
  if (cluster_) {
    for (int c = 0; c < n; ++c)
      if (remote(c)) cluster_->activate(node_of_[c], slot_[c]);
    for (int node = 0; node < cluster_->size(); ++node)
      cluster_->send(node, dds::Op::exit_init, -1, scenario_.time.start_ns);
    cluster_->wait();
    named([&] {
      for (int c = 0; c < n; ++c)
        if (remote(c) && cluster_->reply(node_of_[c]).status == dds::status_failed) receive(c);
    });
  }
  named([&] { propagate(); });
}

RunSummary CoSimulation::run(ResultWriter& results, const RunOptions& options,
                             const StepObserver& observer) {
  RunSummary summary;
  const std::int64_t start = scenario_.time.start_ns, step = scenario_.time.step_ns;
  const std::int64_t steps = (scenario_.time.stop_ns - start) / step;
  summary.steps_planned = steps;
  summary.realtime = options.realtime;
  const int n = static_cast<int>(plan_.components.size());
  for (const auto& c : plan_.components) summary.components.push_back({c.name, 0, 0, 0});

  // Macro-step wall times for the percentiles; thinned on very long runs.
  const std::int64_t keep_every = std::max<std::int64_t>(1, steps / 2'000'000);
  std::vector<float> step_times;
  step_times.reserve(static_cast<size_t>(steps / keep_every + 1));

  const std::vector<int>& order = plan_.order;
  std::vector<int> natural(n);
  for (int c = 0; c < n; ++c) natural[c] = c;
  const bool jacobi = scenario_.algorithm == Algorithm::jacobi;
  const std::vector<int>& sequence = jacobi ? natural : order;

  record(results, start);
  if (observer) observer(start, 0);

  const double wall0 = now_s();
  double last_progress = wall0;
  std::int64_t k = 0;
  int current = -1;
  try {
    for (k = 0; k < steps; ++k) {
      const double step_wall0 = now_s();
      const std::int64_t t_ns = start + k * step;
      auto steps_now = [&](int c) { return k % plan_.components[c].rate == 0; };
      auto span_ns = [&](int c) {
        return std::min<std::int64_t>(plan_.components[c].rate, steps - k) * step;
      };
      auto account = [&](int c, double dt) {
        auto& timing = summary.components[c];
        ++timing.steps;
        timing.total_s += dt;
        timing.max_s = std::max(timing.max_s, dt);
      };
      auto advance = [&](int c) {
        current = c;
        const double w0 = now_s();
        const fmi2Status st = instances_[c]->do_step(seconds(t_ns), seconds(span_ns(c)));
        account(c, now_s() - w0);
        return st;
      };
      fmi2Status worst = fmi2OK;
      int discarded = -1;
      if (jacobi) {
        // Everyone steps on the outputs of the last communication point: set all, step all
        // (independent, so they may run in parallel), then read all. Nodes get their
        // commands first (one per node) and step in parallel with the local components.
        for (int c : sequence) {
          if (!steps_now(c)) continue;
          current = c;
          if (remote(c)) {
            stage(c, span_ns(c));
            node_sent_[node_of_[c]] = 1;
          } else {
            set_inputs(c);
          }
        }
        for (size_t node = 0; node < node_sent_.size(); ++node)
          if (node_sent_[node]) cluster_->send(static_cast<int>(node), dds::Op::step, k, t_ns);
        const double sent = now_s();
        for (int c : sequence)
          if (steps_now(c) && !remote(c)) {
            const fmi2Status st = advance(c);
            if (st == fmi2Discard && discarded < 0) discarded = c;
            worst = std::max(worst, st);
          }
        if (cluster_) {
          current = -1;  // a lost node names itself
          cluster_->wait();
          const double dt = now_s() - sent;
          for (int c : sequence)
            if (steps_now(c) && remote(c)) account(c, dt);
          std::fill(node_sent_.begin(), node_sent_.end(), 0);
        }
        for (int c : sequence) {
          if (!steps_now(c)) continue;
          current = c;
          if (remote(c)) {
            const fmi2Status st = receive(c);
            if (st == fmi2Discard && discarded < 0) discarded = c;
            worst = std::max(worst, st);
          } else {
            get_outputs(c);
          }
        }
      } else {
        const auto idle = [&](int c) { return !steps_now(c); };
        for (size_t i = 0; i < sequence.size();) {
          const int c = sequence[i];
          if (!steps_now(c)) {
            ++i;
            continue;
          }
          current = c;
          if (!remote(c)) {
            set_inputs(c);
            const fmi2Status st = advance(c);
            ++i;
            if (st == fmi2Discard) {
              discarded = c;
              worst = st;
              break;
            }
            get_outputs(c);
            continue;
          }
          // The node's round trip at its place in the order, for the run of components on
          // it that come next (fed each other's fresh outputs on the node).
          const size_t end = same_node_run(sequence, i, idle);
          for (size_t j = i; j < end; ++j)
            if (steps_now(sequence[j])) stage(sequence[j], span_ns(sequence[j]));
          const double w0 = now_s();
          cluster_->send(node_of_[c], dds::Op::step, k, t_ns, true);
          cluster_->wait();
          const double dt = now_s() - w0;
          for (size_t j = i; j < end && discarded < 0; ++j) {
            const int m = sequence[j];
            if (!steps_now(m)) continue;
            current = m;
            account(m, dt);
            if (receive(m) == fmi2Discard) {  // its outputs, unless it discarded the step
              discarded = m;
              worst = fmi2Discard;
            }
          }
          i = end;
          if (discarded >= 0) break;
        }
      }
      if (discarded >= 0) {
        std::optional<bool> terminated;
        std::optional<double> last;
        if (remote(discarded)) {
          const dds::NodeReply& r = cluster_->reply(node_of_[discarded]);
          terminated = r.terminated;
          if (r.has_last_time) last = r.last_successful_time;
        } else {
          FmuInstance& inst = *instances_[discarded];
          terminated = inst.terminated_status();
          last = inst.last_successful_time();
        }
        const std::string& name = plan_.components[discarded].name;
        char buf[256];
        std::snprintf(buf, sizeof buf, " at step %lld (t = %s s)", static_cast<long long>(k),
                      format_time_ns(t_ns).c_str());
        if (terminated.value_or(false)) {
          summary.ended_by_component = true;
          summary.failure = "component '" + name + "' ended the simulation" + buf +
                            (last ? " (last successful time " + std::to_string(*last) + " s)" : "");
        } else {
          summary.failed = true;
          summary.failure = "component '" + name + "' returned fmi2Discard" + buf +
                            ": the fixed-step master does not retry a step";
        }
        break;
      }
      const std::int64_t t_next = t_ns + step;
      if ((k + 1) % scenario_.record.every == 0 || k + 1 == steps) record(results, t_next);
      if (observer) observer(t_next, step);
      ++summary.steps_done;

      const double end = now_s();
      if (k % keep_every == 0) step_times.push_back(static_cast<float>(end - step_wall0));
      if (options.realtime) {
        const double deadline = wall0 + seconds(t_next - start) / options.speed;
        if (end > deadline) {
          ++summary.overruns;
        } else {
          std::this_thread::sleep_for(std::chrono::duration<double>(deadline - end));
        }
      }
      if (options.progress && end - last_progress > 0.2) {
        last_progress = end;
        std::fprintf(stderr, "\r  t = %9.3f / %.3f s   %5.1f%%   RTF %.1f   ", seconds(t_next),
                     seconds(scenario_.time.stop_ns),
                     100.0 * static_cast<double>(k + 1) / static_cast<double>(steps),
                     seconds(t_next - start) / (end - wall0));
      }
    }
  } catch (const std::exception& e) {
    // A node lost while the master waited for several (Jacobi) names itself; a node's
    // failure names the component it was in.
    if (const auto* lost = dynamic_cast<const dds::NodeLost*>(&e);
        lost && current < 0 && node_members_[lost->node].size() == 1)
      current = node_members_[lost->node][0];
    if (const auto* failure = dynamic_cast<const RemoteFailure*>(&e)) current = failure->component;
    summary.failed = true;
    const std::int64_t t_ns = start + k * step;
    summary.failure = (current >= 0 ? "component '" + plan_.components[current].name + "' failed"
                                    : std::string("the run failed")) +
                      " at step " + std::to_string(k) + " (t = " + format_time_ns(t_ns) +
                      " s): " + e.what();
  }
  if (options.progress) std::fprintf(stderr, "\r%78s\r", "");

  summary.wall_s = now_s() - wall0;
  summary.simulated_s = seconds(summary.steps_done * step);
  summary.real_time_factor = summary.wall_s > 0 ? summary.simulated_s / summary.wall_s : 0;
  if (!step_times.empty()) {
    std::sort(step_times.begin(), step_times.end());
    auto pct = [&](double p) {
      return static_cast<double>(step_times[std::min(
          step_times.size() - 1, static_cast<size_t>(p * static_cast<double>(step_times.size())))]);
    };
    summary.step_p50_s = pct(0.5);
    summary.step_p99_s = pct(0.99);
    summary.step_max_s = static_cast<double>(step_times.back());
  }
  return summary;
}

}  // namespace lifeline::master
