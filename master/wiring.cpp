#include "wiring.h"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <string_view>

namespace lifeline::master {

namespace {

std::string describe_component(const ComponentPlan& c) {
  return "'" + c.name + "' (" + c.fmu->description().model_name + ")";
}

bool is_member_of(const std::string& name, const std::string& prefix) {
  return name.size() > prefix.size() && name.compare(0, prefix.size(), prefix) == 0 &&
         (name[prefix.size()] == '.' || name[prefix.size()] == '[');
}

// An endpoint names one variable or, as a structured prefix, all its members.
std::vector<const ScalarVariable*> resolve(const ComponentPlan& c, const Endpoint& e,
                                           const std::string& field) {
  const ModelDescription& md = c.fmu->description();
  if (const ScalarVariable* v = md.find(e.variable)) return {v};
  std::vector<const ScalarVariable*> members;
  for (const auto& v : md.variables)
    if (is_member_of(v.name, e.variable)) members.push_back(&v);
  if (members.empty())
    throw ScenarioError(
        e.mark, field,
        "component " + describe_component(c) + " has no variable '" + e.variable + "'");
  return members;
}

// What can be recorded or measured: outputs (the exchange holds nothing else). A structured
// prefix keeps its output members ("hands.solver" is solver.iterations and solver.residual,
// not the parameters solver.max_sweeps and solver.tolerance); a variable named exactly must be
// an output.
std::vector<const ScalarVariable*> outputs_of(const ComponentPlan& c, const Endpoint& e,
                                              const std::string& field) {
  std::vector<const ScalarVariable*> found = resolve(c, e, field);
  const bool exact = found.size() == 1 && found[0]->name == e.variable;
  if (exact && found[0]->causality != Causality::output)
    throw ScenarioError(e.mark, field,
                        "'" + e.variable + "' of component " + describe_component(c) + " is " +
                            std::string(to_string(found[0]->causality)) + ", not an output");
  std::erase_if(found, [](const ScalarVariable* v) { return v->causality != Causality::output; });
  if (found.empty())
    throw ScenarioError(e.mark, field,
                        "component " + describe_component(c) + " has no output '" + e.variable +
                            "' (nor outputs under it)");
  return found;
}

int component_index(const Plan& plan, const Endpoint& e, const std::string& field) {
  for (size_t i = 0; i < plan.components.size(); ++i)
    if (plan.components[i].name == e.component) return static_cast<int>(i);
  throw ScenarioError(e.mark, field, "unknown component '" + e.component + "'");
}

std::string unit_text(const ScalarVariable& v) {
  return v.unit.empty() ? std::string("no unit") : "[" + v.unit + "]";
}

}  // namespace

std::string VariableRef::str(const std::vector<std::string>& names) const {
  return names[component] + "." + variable->name;
}

std::vector<std::string> Plan::names() const {
  std::vector<std::string> n;
  for (const auto& c : components) n.push_back(c.name);
  return n;
}

std::filesystem::path builtin_fmu_dir() {
  if (const char* env = std::getenv("LIFELINE_FMU_DIR"); env && *env) return env;
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "fmus";
  buf[n] = 0;
  return std::filesystem::path(buf).parent_path().parent_path() / "fmus";
}

namespace {

// Each component loads its own copy of its FMU (so FMUs that can be instantiated only once per
// process still work side by side); its parameters must be parameters of that FMU.
ComponentPlan plan_component(const ComponentSpec& spec, const std::filesystem::path& fmu_dir) {
  ComponentPlan c;
  c.name = spec.name;
  c.rate = spec.rate;
  c.fmu_file = spec.fmu_path.empty() ? fmu_dir / (spec.fmu + ".fmu") : spec.fmu_path;
  if (!std::filesystem::exists(c.fmu_file))
    throw ScenarioError(spec.fmu_mark, "components." + spec.name + ".fmu",
                        spec.fmu_path.empty()
                            ? "'" + spec.fmu + "' is not a component built by the project (" +
                                  c.fmu_file.string() + " does not exist; built: run the build)"
                            : "no such FMU file " + c.fmu_file.string());
  try {
    c.fmu = Fmu::load(c.fmu_file);
  } catch (const ImportError& e) {
    throw ScenarioError(spec.fmu_mark, "components." + spec.name + ".fmu", e.what());
  }
  for (const auto& p : spec.parameters) {
    const std::string field = "components." + spec.name + ".parameters." + p.name;
    const ScalarVariable* v = c.fmu->description().find(p.name);
    if (!v)
      throw ScenarioError(
          p.mark, field,
          "component " + describe_component(c) + " has no variable '" + p.name + "'");
    if (v->causality != Causality::parameter)
      throw ScenarioError(
          p.mark, field,
          "'" + p.name + "' is " + std::string(to_string(v->causality)) + ", not a parameter");
    c.parameters.push_back({v, p.text, p.mark});
  }
  return c;
}

// One connection, expanded member by member; each pair checked end to end.
void plan_connection(Plan& plan, const Connection& conn) {
  const int a = component_index(plan, conn.from, "connections.from");
  const int b = component_index(plan, conn.to, "connections.to");
  auto from = resolve(plan.components[a], conn.from, "connections.from");
  auto to = resolve(plan.components[b], conn.to, "connections.to");
  std::vector<std::pair<const ScalarVariable*, const ScalarVariable*>> pairs;
  if (from.size() == 1 && to.size() == 1) {
    pairs.emplace_back(from[0], to[0]);
  } else {
    // Structured prefixes: pair members by the part after the prefix.
    for (const ScalarVariable* f : from) {
      const std::string suffix = f->name.substr(conn.from.variable.size());
      const ScalarVariable* t =
          plan.components[b].fmu->description().find(conn.to.variable + suffix);
      if (!t)
        throw ScenarioError(conn.to.mark, "connections.to",
                            conn.from.str() + suffix + " has no counterpart: component " +
                                describe_component(plan.components[b]) + " has no variable '" +
                                conn.to.variable + suffix + "'");
      pairs.emplace_back(f, t);
    }
  }
  for (auto [f, t] : pairs) {
    const std::string ends =
        plan.components[a].name + "." + f->name + " -> " + plan.components[b].name + "." + t->name;
    if (f->causality != Causality::output)
      throw ScenarioError(conn.from.mark, "connections.from",
                          ends + ": " + plan.components[a].name + "." + f->name + " is " +
                              std::string(to_string(f->causality)) +
                              "; a connection starts at an output");
    if (t->causality != Causality::input)
      throw ScenarioError(conn.to.mark, "connections.to",
                          ends + ": " + plan.components[b].name + "." + t->name + " is " +
                              std::string(to_string(t->causality)) +
                              "; a connection ends at an input");
    if (f->type != t->type)
      throw ScenarioError(conn.to.mark, "connections.to",
                          ends + ": type mismatch (" + std::string(to_string(f->type)) + " -> " +
                              std::string(to_string(t->type)) + ")");
    if (f->type == VarType::string)
      throw ScenarioError(conn.to.mark, "connections.to",
                          ends + ": String connections are not supported");
    if (!f->unit.empty() && !t->unit.empty() && f->unit != t->unit)
      throw ScenarioError(
          conn.to.mark, "connections.to",
          ends + ": unit mismatch (" + unit_text(*f) + " -> " + unit_text(*t) + ")");
    plan.links.push_back({{a, f}, {b, t}, conn.to.mark});
  }
}

void check_each_input_fed_once(const Plan& plan) {
  const auto names = [&] { return plan.names(); };
  std::map<std::pair<int, fmi2ValueReference>, const Link*> fed;
  for (const auto& link : plan.links) {
    auto key = std::make_pair(link.to.component, link.to.variable->vr);
    if (auto it = fed.find(key); it != fed.end())
      throw ScenarioError(link.mark, "connections.to",
                          "input " + link.to.str(names()) + " is fed twice: by " +
                              it->second->from.str(names()) + " (at " + it->second->mark.str() +
                              ") and by " + link.from.str(names()));
    fed[key] = &link;
  }
}

// Recorded columns: every output by default.
void plan_recorded(Plan& plan, const Scenario& scenario) {
  if (scenario.record.all_outputs) {
    for (size_t i = 0; i < plan.components.size(); ++i)
      for (const auto& v : plan.components[i].fmu->description().variables)
        if (v.causality == Causality::output && v.type != VarType::string)
          plan.recorded.push_back({static_cast<int>(i), &v});
  } else {
    for (const auto& e : scenario.record.variables) {
      const int c = component_index(plan, e, "record.variables");
      for (const ScalarVariable* v : outputs_of(plan.components[c], e, "record.variables")) {
        if (v->type == VarType::string)
          throw ScenarioError(e.mark, "record.variables",
                              "'" + v->name + "' is a String; results.csv holds numbers");
        plan.recorded.push_back({c, v});
      }
    }
  }
}

void plan_metrics(Plan& plan, const Scenario& scenario) {
  for (const auto& m : scenario.metrics) {
    MetricPlan mp{&m, {}};
    for (const auto& e : m.of) {
      const int c = component_index(plan, e, "metrics." + m.name + ".of");
      for (const ScalarVariable* v :
           outputs_of(plan.components[c], e, "metrics." + m.name + ".of")) {
        if (v->type == VarType::string)
          throw ScenarioError(e.mark, "metrics." + m.name + ".of",
                              "'" + v->name + "' is a String, not a number");
        mp.of.push_back({c, v});
      }
    }
    if (!m.center.empty() && m.center.size() != mp.of.size())
      throw ScenarioError(m.mark, "metrics." + m.name + ".center",
                          "has " + std::to_string(m.center.size()) + " values for " +
                              std::to_string(mp.of.size()) + " variables");
    plan.metrics.push_back(std::move(mp));
  }
}

// The operator plays the drill: it needs a String parameter 'drill' and every reading the
// script touches as a Real output.
void check_drill(const Plan& plan, const Drill& d, const Scenario& scenario) {
  const ComponentSpec* op = scenario.find_component(d.operator_component);
  if (!op) throw ScenarioError(d.mark, "drill.operator", "unknown component");
  int oi = 0;
  while (plan.components[oi].name != op->name) ++oi;
  const ModelDescription& md = plan.components[oi].fmu->description();
  const ScalarVariable* parameter = md.find("drill");
  if (!parameter || parameter->type != VarType::string ||
      parameter->causality != Causality::parameter)
    throw ScenarioError(d.mark, "drill.operator",
                        "component " + describe_component(plan.components[oi]) +
                            " has no String parameter 'drill' to play a script");
  for (const auto& ev : d.script) {
    // A gesture moves a hand's targets: the operator must have them.
    const std::string name = ev.action == DrillAction::gesture ? ev.reading + ".qd[1]" : ev.reading;
    const ScalarVariable* v = md.find(name);
    if (!v || v->causality != Causality::output || v->type != VarType::real)
      throw ScenarioError(ev.mark, "drill.script",
                          "'" + ev.reading + "' is not a Real output of component " +
                              describe_component(plan.components[oi]));
  }
}

}  // namespace

Plan plan_scenario(const Scenario& scenario, const std::filesystem::path& fmu_dir) {
  Plan plan;
  for (const auto& spec : scenario.components)
    plan.components.push_back(plan_component(spec, fmu_dir));
  for (const auto& conn : scenario.connections) plan_connection(plan, conn);
  check_each_input_fed_once(plan);
  plan_recorded(plan, scenario);
  plan_metrics(plan, scenario);
  if (scenario.drill) check_drill(plan, *scenario.drill, scenario);
  plan.order = gauss_seidel_order(plan, scenario);
  return plan;
}

std::vector<int> gauss_seidel_order(const Plan& plan, const Scenario& scenario) {
  const int n = static_cast<int>(plan.components.size());
  // Edges between components; an edge is "direct" if its output has feedthrough.
  std::vector<std::vector<int>> all(n), direct(n);
  for (const auto& l : plan.links) {
    if (l.from.component == l.to.component) continue;
    all[l.from.component].push_back(l.to.component);
    if (plan.components[l.from.component].fmu->description().has_feedthrough(*l.from.variable))
      direct[l.from.component].push_back(l.to.component);
  }

  // Strongly connected components (Tarjan), emitted in reverse topological order.
  std::vector<int> index(n, -1), low(n, 0), scc_of(n, -1);
  std::vector<bool> on_stack(n, false);
  std::vector<int> stack;
  std::vector<std::vector<int>> sccs;
  int counter = 0;
  std::function<void(int)> connect = [&](int v) {
    index[v] = low[v] = counter++;
    stack.push_back(v);
    on_stack[v] = true;
    for (int w : all[v]) {
      if (index[w] < 0) {
        connect(w);
        low[v] = std::min(low[v], low[w]);
      } else if (on_stack[w]) {
        low[v] = std::min(low[v], index[w]);
      }
    }
    if (low[v] == index[v]) {
      std::vector<int> scc;
      int w;
      do {
        w = stack.back();
        stack.pop_back();
        on_stack[w] = false;
        scc_of[w] = static_cast<int>(sccs.size());
        scc.push_back(w);
      } while (w != v);
      std::sort(scc.begin(), scc.end());  // scenario order breaks ties
      sccs.push_back(std::move(scc));
    }
  };
  for (int v = 0; v < n; ++v)
    if (index[v] < 0) connect(v);

  std::vector<int> order;
  const auto names = plan.names();
  for (auto it = sccs.rbegin(); it != sccs.rend(); ++it) {
    // Inside a cycle, order by the direct-feedthrough edges alone (Kahn, scenario order
    // for ties); what remains unordered is an algebraic loop.
    const auto& scc = *it;
    std::map<int, int> indegree;
    for (int v : scc) indegree[v] = 0;
    for (int v : scc)
      for (int w : direct[v])
        if (scc_of[w] == scc_of[v]) ++indegree[w];
    std::vector<int> done;
    while (done.size() < scc.size()) {
      int pick = -1;
      for (int v : scc)
        if (indegree[v] == 0 && std::find(done.begin(), done.end(), v) == done.end()) {
          pick = v;
          break;
        }
      if (pick < 0) {
        std::string loop;
        for (int v : scc)
          if (std::find(done.begin(), done.end(), v) == done.end())
            loop += (loop.empty() ? "" : ", ") + names[v];
        throw ScenarioError(Mark{scenario.file.string(), 0, 0}, "connections",
                            "algebraic loop: components " + loop +
                                " feed each other through direct feedthrough only");
      }
      done.push_back(pick);
      for (int w : direct[pick])
        if (scc_of[w] == scc_of[pick]) --indegree[w];
    }
    order.insert(order.end(), done.begin(), done.end());
  }
  return order;
}

}  // namespace lifeline::master

namespace lifeline::master {

void attach_drill(Plan& plan, const Scenario& scenario, const std::filesystem::path& record_file) {
  if (!scenario.drill) return;
  const Drill& d = *scenario.drill;
  const std::string text = drill_json(d);
  {
    std::FILE* f = std::fopen(record_file.c_str(), "w");
    if (!f) throw std::runtime_error("cannot write " + record_file.string());
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
  }
  for (auto& c : plan.components) {
    if (c.name != d.operator_component) continue;
    std::erase_if(c.parameters,
                  [](const ParameterSetting& p) { return p.variable->name == "drill"; });
    c.parameters.push_back({c.fmu->description().find("drill"), text, d.mark});
  }
}

namespace {

// "drill event K: MESSAGE" at the start of an operator's message or after a ": " (the FMU's
// own prefix, such as the name of the call that failed): K and MESSAGE.
bool drill_event_report(std::string_view text, std::size_t& index, std::string& message) {
  constexpr std::string_view kTag = "drill event ";
  for (std::size_t at = text.find(kTag); at != std::string_view::npos;
       at = text.find(kTag, at + 1)) {
    if (at != 0 && (at < 2 || text.substr(at - 2, 2) != ": ")) continue;
    const char* first = text.data() + at + kTag.size();
    const char* last = text.data() + text.size();
    const auto [end, ec] = std::from_chars(first, last, index);
    if (ec != std::errc() || end == first || std::string_view(end, last - end).substr(0, 2) != ": ")
      continue;
    message = std::string(end + 2, last);
    return true;
  }
  return false;
}

}  // namespace

DrillErrors::DrillErrors(const Scenario& scenario) : scenario_(scenario) {}

FmuLogSink DrillErrors::watch(FmuLogSink next) {
  if (!scenario_.drill) return next;
  return [state = state_, op = scenario_.drill->operator_component,
          events = scenario_.drill->script.size(), next](const FmuLogMessage& m) {
    std::size_t index = 0;
    std::string message;
    if (!state->reported && m.instance == op && m.status >= fmi2Error &&
        drill_event_report(m.text, index, message) && index < events) {
      state->reported = true;
      state->index = index;
      state->message = std::move(message);
    }
    if (next) next(m);
  };
}

void DrillErrors::rethrow() const {
  if (state_->reported)
    throw ScenarioError(scenario_.drill->script[state_->index].mark, "drill.script",
                        state_->message);
  throw;
}

void place_outputs(Plan& plan, const std::filesystem::path& run_dir) {
  for (auto& c : plan.components)
    for (ParameterSetting& p : c.parameters)
      if ((p.variable->name == "output" || p.variable->name.ends_with(".output")) &&
          p.variable->type == VarType::string && !p.text.empty() &&
          std::filesystem::path(p.text).is_relative())
        p.text = std::filesystem::absolute(run_dir / p.text).string();
}

}  // namespace lifeline::master
