// Loading and validating scenario files: the YAML read field by field, every value keeping its
// file:line:column so that the wiring and the run can point at it. The format, its rules and
// examples of the messages: docs/scenario-format.md. Every problem is a ScenarioError,
// "file:line:column: field: message"; the first problem found is the one reported.
#include "scenario.h"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "number_text.h"
#include "seconds.h"

namespace lifeline::master {

std::string Mark::str() const {
  if (line <= 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

namespace {

std::string error_text(const Mark& where, const std::string& field, const std::string& message) {
  std::string text = where.str() + ": ";
  if (!field.empty()) text += field + ": ";
  return text + message;
}

}  // namespace

ScenarioError::ScenarioError(const Mark& where, const std::string& field_path,
                             const std::string& text)
    : std::runtime_error(error_text(where, field_path, text)),
      mark(where),
      field(field_path),
      message(text) {}

const ComponentSpec* Scenario::find_component(const std::string& component_name) const {
  for (const ComponentSpec& c : components)
    if (c.name == component_name) return &c;
  return nullptr;
}

const Comparison* Scenario::find_comparison(const std::string& comparison_name) const {
  for (const Comparison& c : compare)
    if (c.name == comparison_name) return &c;
  return nullptr;
}

std::string Scenario::node_of(const std::string& component) const {
  for (const Placement& p : placement)
    if (p.component == component) return p.node;
  return "";
}

namespace {

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

// ---- Texts for messages -------------------------------------------------------------------

// A value as it appears in a message: quoted, control characters escaped, long ones cut.
std::string in_quotes(const std::string& text) {
  constexpr std::size_t max_chars = 60;
  std::string out = "'";
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (i == max_chars) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\x%02x", c);
      out += buffer;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "'";
}

std::string got(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      return in_quotes(node.Scalar());
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

std::string child(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string indexed(const std::string& parent, std::size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

// Letters, digits, _ and -, at least one.
bool is_name(const std::string& text) {
  if (text.empty()) return false;
  for (char c : text) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || is_digit(c) || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

bool ends_with(const std::string& text, std::string_view suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A target of the operator that a drill moves (docs/interfaces.md): a hand's left.qd[K] or
// right.qd[K], K = 1..21 written as the FMU names it (no sign, no leading zero), or a head angle.
// Checked here, not only against the FMU, because the devices script moves these and only these.
bool is_operator_coordinate(const std::string& text) {
  if (text == "head.yaw" || text == "head.pitch" || text == "head.roll") return true;
  std::string_view rest = text;
  if (rest.starts_with("left.qd["))
    rest.remove_prefix(8);
  else if (rest.starts_with("right.qd["))
    rest.remove_prefix(9);
  else
    return false;
  if (rest.size() < 2 || rest.size() > 3 || rest.back() != ']' || rest.front() == '0') return false;
  int k = 0;
  const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size() - 1, k);
  return ec == std::errc() && end == rest.data() + rest.size() - 1 && k >= 1 && k <= 21;
}

// ---- The loader ---------------------------------------------------------------------------

// A value at a field path: the node, where it is, and where its key (or list entry) is.
struct Value {
  YAML::Node node;
  std::string field;
  Mark mark;      // of the value; of the key when the value is empty
  Mark key_mark;  // of the key, or of the list entry
};

bool present(const Value* v) {
  return v != nullptr && !v->node.IsNull();
}

// yaml-cpp's 0-based mark to ours; line 0 where yaml-cpp has none.
Mark to_mark(const std::string& file, const YAML::Mark& m) {
  Mark out{file, 0, 0};
  if (m.line >= 0 && m.column >= 0) {
    out.line = m.line + 1;
    out.column = m.column + 1;
  }
  return out;
}

class Loader {
 public:
  explicit Loader(const std::filesystem::path& file, int depth = 0)
      : path_(file), file_(file.string()), depth_(depth) {}

  Scenario load();

 private:
  class Fields;

  Mark mark_of(const YAML::Node& node) const { return to_mark(file_, node.Mark()); }

  [[noreturn]] void fail(const Mark& where, const std::string& field,
                         const std::string& message) const {
    throw ScenarioError(where, field, message);
  }

  // The key/value pairs of a mapping, in file order; keys are scalars and unique.
  std::vector<std::pair<std::string, Value>> entries(const Value& v,
                                                     const std::string& expected) const;
  // The entries of a list.
  std::vector<Value> items(const Value& v, const std::string& expected) const;

  std::string text(const Value& v, const std::string& expected = "a string") const;
  std::int64_t seconds_ns(const Value& v) const;
  double number(const Value& v, const std::string& expected = "a number") const;
  int positive_integer(const Value& v) const;
  bool boolean(const Value& v) const;
  double number_or_boolean(const Value& v) const;

  std::string declared_components() const;
  void check_component(const std::string& component, const Value& v) const;
  std::string bare_component(const Value& v) const;
  Endpoint endpoint(const Value& v) const;
  std::vector<Value> variable_list(const Value& v, const std::string& expected) const;

  void read_time(const Value& v);
  void read_components(const Value& v);
  void read_connections(const Value& v);
  void read_record(const Value& v);
  void read_drill(const Value& v);
  DrillEvent read_drill_event(const Value& item) const;
  void read_gesture(const Fields& e, const Value& item, const Value& hand, DrillEvent& event) const;
  const Value& drill_action(const Fields& e, const Value& item, DrillEvent& event) const;
  void read_set(const Fields& e, DrillEvent& event) const;
  void read_press(const Fields& e, DrillEvent& event) const;
  void read_move(const Fields& e, const Value& action, bool coordinate, DrillEvent& event) const;
  void read_metrics(const Value& v);
  void read_pass(const Value& v);
  void read_compare(const Value& v);
  void read_placement(const Value& v);

  std::filesystem::path path_;
  std::string file_;
  int depth_ = 0;  // how many scenarios extend this one
  Scenario s_;
};

// A mapping with a fixed set of keys.
class Loader::Fields {
 public:
  Fields(const Loader& loader, const Value& v, std::initializer_list<const char*> allowed)
      : loader_(loader), owner_(v) {
    std::vector<std::string> names(allowed.begin(), allowed.end());
    entries_ = loader.entries(v, "a mapping (" + join(names) + ")");
    for (const auto& [key, value] : entries_) {
      bool known = false;
      for (const std::string& name : names) known = known || name == key;
      if (!known)
        loader.fail(value.key_mark, v.field,
                    "unknown key " + in_quotes(key) + " (expected " + join(names) + ")");
    }
  }

  const Value* get(std::string_view key) const {
    for (const auto& entry : entries_)
      if (entry.first == key) return &entry.second;
    return nullptr;
  }

  const Value& require(std::string_view key, const std::string& why = "") const {
    if (const Value* v = get(key)) return *v;
    loader_.fail(owner_.key_mark, owner_.field,
                 "missing required field '" + std::string(key) + "'" + why);
  }

 private:
  const Loader& loader_;
  const Value& owner_;
  std::vector<std::pair<std::string, Value>> entries_;
};

std::vector<std::pair<std::string, Value>> Loader::entries(const Value& v,
                                                           const std::string& expected) const {
  if (!v.node.IsMap()) fail(v.mark, v.field, "expected " + expected + ", got " + got(v.node));
  std::vector<std::pair<std::string, Value>> out;
  std::map<std::string, Mark> seen;
  for (auto it = v.node.begin(); it != v.node.end(); ++it) {
    const YAML::Node key = it->first;
    const YAML::Node value = it->second;
    const Mark key_mark = mark_of(key);
    if (!key.IsScalar()) fail(key_mark, v.field, "expected a name as key, got " + got(key));
    const std::string name = key.Scalar();
    if (auto [first, inserted] = seen.emplace(name, key_mark); !inserted)
      fail(key_mark, v.field,
           "duplicate key " + in_quotes(name) + " (first at line " +
               std::to_string(first->second.line) + ")");
    Value entry{value, child(v.field, name), value.IsNull() ? key_mark : mark_of(value), key_mark};
    if (entry.mark.line == 0) entry.mark = key_mark;
    out.emplace_back(name, std::move(entry));
  }
  return out;
}

std::vector<Value> Loader::items(const Value& v, const std::string& expected) const {
  if (!v.node.IsSequence()) fail(v.mark, v.field, "expected " + expected + ", got " + got(v.node));
  std::vector<Value> out;
  std::size_t i = 0;
  for (auto it = v.node.begin(); it != v.node.end(); ++it, ++i) {
    const YAML::Node item = *it;
    Mark m = mark_of(item);
    if (m.line == 0) m = v.mark;
    out.push_back(Value{item, indexed(v.field, i), m, m});
  }
  return out;
}

std::string Loader::text(const Value& v, const std::string& expected) const {
  if (!v.node.IsScalar()) fail(v.mark, v.field, "expected " + expected + ", got " + got(v.node));
  return v.node.Scalar();
}

std::int64_t Loader::seconds_ns(const Value& v) const {
  const std::string t = text(v, "a number of seconds");
  std::int64_t ns = 0;
  switch (common::parse_seconds_ns(t, ns)) {
    case common::SecondsResult::ok:
      return ns;
    case common::SecondsResult::not_a_number:
      break;
    case common::SecondsResult::not_whole_ns:
      fail(v.mark, v.field, t + " s is not a whole number of nanoseconds");
    case common::SecondsResult::out_of_range:
      fail(v.mark, v.field, t + " s is out of range (at most about 292 years in nanoseconds)");
  }
  fail(v.mark, v.field, "expected a number of seconds, got " + in_quotes(t));
}

double Loader::number(const Value& v, const std::string& expected) const {
  const std::string t = text(v, expected);
  std::string_view s = t;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double x = 0;
  if (!s.empty() && s.front() != '+') {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
    if (ec == std::errc::result_out_of_range) fail(v.mark, v.field, t + " is out of range");
    if (ec == std::errc() && end == s.data() + s.size() && std::isfinite(x)) return x;
  }
  fail(v.mark, v.field, "expected " + expected + ", got " + in_quotes(t));
}

int Loader::positive_integer(const Value& v) const {
  const std::string t = text(v, "a positive integer");
  std::string_view s = t;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  int k = 0;
  if (!s.empty() && is_digit(s.front())) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), k);
    if (ec == std::errc() && end == s.data() + s.size() && k >= 1) return k;
  }
  fail(v.mark, v.field, "expected a positive integer, got " + in_quotes(t));
}

bool Loader::boolean(const Value& v) const {
  const std::string t = text(v, "true or false");
  if (t == "true" || t == "True" || t == "TRUE") return true;
  if (t == "false" || t == "False" || t == "FALSE") return false;
  fail(v.mark, v.field, "expected true or false, got " + in_quotes(t));
}

double Loader::number_or_boolean(const Value& v) const {
  const std::string t = text(v, "a number or true/false");
  for (const char* word : {"true", "True", "TRUE"})
    if (t == word) return 1;
  for (const char* word : {"false", "False", "FALSE"})
    if (t == word) return 0;
  return number(v, "a number or true/false");
}

std::string Loader::declared_components() const {
  std::vector<std::string> names;
  for (const ComponentSpec& c : s_.components) names.push_back(c.name);
  return "(declared: " + join(names) + ")";
}

void Loader::check_component(const std::string& component, const Value& v) const {
  if (s_.find_component(component) == nullptr)
    fail(v.mark, v.field,
         "unknown component " + in_quotes(component) + " " + declared_components());
}

std::string Loader::bare_component(const Value& v) const {
  const std::string t = text(v, "a component name");
  if (t.find('.') != std::string::npos)
    fail(v.mark, v.field,
         "with 'variables' (the bulk form) this is a bare component name, got " + in_quotes(t));
  check_component(t, v);
  return t;
}

Endpoint Loader::endpoint(const Value& v) const {
  const std::string t = text(v, "component.variable");
  const std::size_t dot = t.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == t.size())
    fail(v.mark, v.field, "expected component.variable, got " + in_quotes(t));
  Endpoint e{t.substr(0, dot), t.substr(dot + 1), v.mark};
  check_component(e.component, v);
  return e;
}

// One or more non-empty strings: a list, or a single scalar for one.
std::vector<Value> Loader::variable_list(const Value& v, const std::string& expected) const {
  std::vector<Value> out;
  if (v.node.IsScalar())
    out.push_back(v);
  else
    out = items(v, expected);
  if (out.empty()) fail(v.mark, v.field, "expected at least one variable");
  for (const Value& item : out)
    if (text(item, "a variable name").empty())
      fail(item.mark, item.field, "a variable name cannot be empty");
  return out;
}

void Loader::read_time(const Value& v) {
  const Fields f(*this, v, {"start", "stop", "step"});
  s_.time.mark = v.key_mark;
  std::string start_text = "0";
  if (const Value* start = f.get("start")) {
    s_.time.start_ns = seconds_ns(*start);
    start_text = start->node.Scalar();
  }
  const Value& stop = f.require("stop");
  const Value& step = f.require("step");
  s_.time.stop_ns = seconds_ns(stop);
  s_.time.step_ns = seconds_ns(step);
  const std::string stop_text = stop.node.Scalar();
  const std::string step_text = step.node.Scalar();
  if (s_.time.step_ns <= 0)
    fail(step.mark, step.field, "the step must be greater than 0 s, got " + step_text + " s");
  if (s_.time.stop_ns <= s_.time.start_ns)
    fail(stop.mark, stop.field,
         "the stop must be after the start (" + start_text + " s), got " + stop_text + " s");
  std::int64_t span = 0;
  if (__builtin_sub_overflow(s_.time.stop_ns, s_.time.start_ns, &span))
    fail(stop.mark, stop.field,
         "the run from " + start_text + " s to " + stop_text +
             " s is out of range (at most about 292 years)");
  if (span % s_.time.step_ns != 0)
    fail(stop.mark, stop.field,
         stop_text + " s is not a whole number of steps of " + step_text + " s from " + start_text);
}

void Loader::read_components(const Value& v) {
  const auto specs = entries(v, "a mapping of component names to their specs");
  if (specs.empty()) fail(v.mark, v.field, "expected at least one component");
  for (const auto& [name, spec] : specs) {
    if (name.empty()) fail(spec.key_mark, v.field, "a component name cannot be empty");
    if (name.find('.') != std::string::npos)
      fail(spec.key_mark, v.field,
           "component name " + in_quotes(name) +
               " cannot contain '.' (it separates component and variable in connections)");
    if (!is_name(name))
      fail(spec.key_mark, v.field,
           "invalid component name " + in_quotes(name) + " (use letters, digits, _ and -)");

    ComponentSpec c;
    c.name = name;
    c.mark = spec.key_mark;
    const Fields f(*this, spec, {"fmu", "rate", "parameters"});

    // A component the extended scenario has: without `fmu`, this spec tunes it (its rate,
    // parameters merged by name); with one, it replaces it.
    const auto inherited = std::find_if(s_.components.begin(), s_.components.end(),
                                        [&](const ComponentSpec& b) { return b.name == c.name; });
    if (inherited != s_.components.end() && !f.get("fmu")) {
      if (const Value* rate = f.get("rate")) inherited->rate = positive_integer(*rate);
      if (const Value* parameters = f.get("parameters"); present(parameters))
        for (const auto& [pname, pvalue] :
             entries(*parameters, "a mapping of parameter names to values")) {
          if (!pvalue.node.IsScalar())
            fail(pvalue.mark, pvalue.field,
                 "expected a scalar value (string, number or bool), got " + got(pvalue.node));
          std::erase_if(inherited->parameters,
                        [&pname = pname](const ParameterValue& p) { return p.name == pname; });
          inherited->parameters.push_back(
              ParameterValue{pname, pvalue.node.Scalar(), pvalue.key_mark, pvalue.mark});
        }
      continue;
    }
    if (inherited != s_.components.end()) s_.components.erase(inherited);

    const Value& fmu = f.require("fmu");
    c.fmu = text(fmu, "a project component or a path to an .fmu");
    c.fmu_mark = fmu.mark;
    const bool is_path = c.fmu.find('/') != std::string::npos || ends_with(c.fmu, ".fmu");
    if (is_path) {
      const std::filesystem::path written(c.fmu);
      if (!written.has_filename())
        fail(fmu.mark, fmu.field, "expected a path to an .fmu file, got " + in_quotes(c.fmu));
      std::error_code ec;
      std::filesystem::path p = std::filesystem::absolute(path_.parent_path() / written, ec);
      if (ec) p = path_.parent_path() / written;
      std::filesystem::path canonical = std::filesystem::weakly_canonical(p, ec);
      c.fmu_path = ec ? p.lexically_normal() : canonical;
    } else if (!is_name(c.fmu)) {
      fail(fmu.mark, fmu.field,
           "expected a project component (letters, digits, _ and -) or a path to an .fmu, got " +
               in_quotes(c.fmu));
    }

    if (const Value* rate = f.get("rate")) c.rate = positive_integer(*rate);

    if (const Value* parameters = f.get("parameters"); present(parameters)) {
      for (const auto& [pname, pvalue] :
           entries(*parameters, "a mapping of parameter names to values")) {
        if (pname.empty())
          fail(pvalue.key_mark, parameters->field, "a parameter name cannot be empty");
        if (!pvalue.node.IsScalar())
          fail(pvalue.mark, pvalue.field,
               "expected a scalar value (string, number or bool), got " + got(pvalue.node));
        c.parameters.push_back(
            ParameterValue{pname, pvalue.node.Scalar(), pvalue.key_mark, pvalue.mark});
      }
    }
    s_.components.push_back(std::move(c));
  }
}

void Loader::read_connections(const Value& v) {
  std::map<std::string, std::string> driven;  // input endpoint -> the field that connects it
  for (const Connection& c : s_.connections) driven.emplace(c.to.str(), c.to.mark.str());
  const auto connect = [&](const Connection& c, const Value& to) {
    if (auto [first, inserted] = driven.emplace(c.to.str(), to.field); !inserted)
      fail(c.to.mark, to.field,
           "input " + c.to.str() + " is already connected (" + first->second + ")");
    s_.connections.push_back(c);
  };
  for (const Value& item : items(v, "a list of connections")) {
    const Fields f(*this, item, {"from", "to", "variables"});
    const Value& from = f.require("from");
    const Value& to = f.require("to");
    if (const Value* variables = f.get("variables")) {
      const std::string source = bare_component(from);
      const std::string target = bare_component(to);
      if (source == target)
        fail(to.mark, to.field, "connects component " + in_quotes(source) + " to itself");
      for (const Value& variable : variable_list(*variables, "a list of variable names")) {
        const std::string name = variable.node.Scalar();
        connect(Connection{Endpoint{source, name, variable.mark},
                           Endpoint{target, name, variable.mark}},
                variable);
      }
    } else {
      Connection c{endpoint(from), endpoint(to)};
      if (c.from.str() == c.to.str())
        fail(to.mark, to.field, "connects " + c.from.str() + " to itself");
      connect(c, to);
    }
  }
}

void Loader::read_record(const Value& v) {
  s_.record.mark = v.key_mark;
  const std::string expected = "\"all\" or a mapping (variables, every)";
  if (v.node.IsScalar()) {
    if (v.node.Scalar() != "all")
      fail(v.mark, v.field, "expected " + expected + ", got " + got(v.node));
    return;
  }
  if (!v.node.IsMap()) fail(v.mark, v.field, "expected " + expected + ", got " + got(v.node));
  const Fields f(*this, v, {"variables", "every"});
  if (const Value* variables = f.get("variables")) {
    s_.record.all_outputs = false;
    for (const Value& variable : variable_list(*variables, "a list of component.variable"))
      s_.record.variables.push_back(endpoint(variable));
  }
  if (const Value* every = f.get("every")) s_.record.every = positive_integer(*every);
}

void Loader::read_drill(const Value& v) {
  const Fields f(*this, v, {"operator", "script"});
  Drill drill;
  drill.mark = v.key_mark;
  const Value& op = f.require("operator");
  drill.operator_component = text(op, "a component name");
  check_component(drill.operator_component, op);

  const Value& script = f.require("script");
  if (present(&script)) {
    for (const Value& item : items(script, "a list of events"))
      drill.script.push_back(read_drill_event(item));
  }
  // What only the operator knows (a gesture's words, how gestures chain, a head turn's range)
  // it checks in initialisation; the master points its error at the event (wiring.h).
  s_.drill = std::move(drill);
}

DrillEvent Loader::read_drill_event(const Value& item) const {
  const Fields e(*this, item, {"at", "set", "to", "press", "for", "move", "over", "left", "right"});
  DrillEvent event;
  event.mark = item.key_mark;
  const Value& at = e.require("at");
  event.at = number(at, "a number of seconds");
  if (event.at < 0) fail(at.mark, at.field, "must be >= 0 s, got " + at.node.Scalar());

  // A gesture: {at: T, right: "flip pwr_switch on"}, checked with the whole script below.
  const Value* hand = e.get("right") ? e.get("right") : e.get("left");
  if (hand != nullptr) {
    read_gesture(e, item, *hand, event);
    return event;
  }
  const Value* action = &drill_action(e, item, event);
  event.reading =
      text(*action, event.action == DrillAction::move ? "a hand coordinate or a head angle"
                                                      : "a panel reading");
  if (event.reading.empty()) fail(action->mark, action->field, "the reading cannot be empty");
  const bool coordinate = is_operator_coordinate(event.reading);
  const Value* over = e.get("over");
  if (over != nullptr && event.action != DrillAction::move)
    fail(over->key_mark, over->field, "'over' goes with 'move'");
  if (coordinate && event.action != DrillAction::move)
    fail(action->mark, action->field,
         "a hand coordinate or a head angle changes by 'move' (with 'to', and 'over' for a "
         "ramp), got " +
             in_quotes(event.reading));
  switch (event.action) {
    case DrillAction::set:
      read_set(e, event);
      break;
    case DrillAction::press:
      read_press(e, event);
      break;
    case DrillAction::move:
      read_move(e, *action, coordinate, event);
      break;
    case DrillAction::gesture:  // read above
      break;
  }
  return event;
}

void Loader::read_gesture(const Fields& e, const Value& item, const Value& hand,
                          DrillEvent& event) const {
  for (const char* other :
       {"set", "press", "move", "to", "for", "over", e.get("right") && e.get("left") ? "left" : ""})
    if (const Value* extra = *other ? e.get(other) : nullptr)
      fail(extra->key_mark, item.field,
           std::string("a gesture ('left' or 'right') takes no '") + other + "'");
  event.action = DrillAction::gesture;
  event.reading = e.get("right") ? "right" : "left";
  event.gesture = text(hand, "a gesture (reach, press, flip, grasp, deflect, release)");
  event.mark = hand.mark;
}

// Exactly one action; with two, the one written second is pointed at.
const Value& Loader::drill_action(const Fields& e, const Value& item, DrillEvent& event) const {
  const Value* action = nullptr;
  std::string first;
  const std::string one_of =
      "expected exactly one of 'set' (with 'to'), 'press' (with 'for'), 'move' (with 'to', "
      "optional 'over') or a gesture ('left' or 'right')";
  for (const auto& [key, kind] :
       {std::pair{"set", DrillAction::set}, std::pair{"press", DrillAction::press},
        std::pair{"move", DrillAction::move}}) {
    const Value* given = e.get(key);
    if (given == nullptr) continue;
    if (action != nullptr) {
      const bool later = std::pair{given->key_mark.line, given->key_mark.column} >
                         std::pair{action->key_mark.line, action->key_mark.column};
      fail(later ? given->key_mark : action->key_mark, item.field,
           one_of + ", got '" + first + "' and '" + key + "'");
    }
    action = given;
    first = key;
    event.action = kind;
  }
  if (action == nullptr) fail(item.key_mark, item.field, one_of);
  return *action;
}

void Loader::read_set(const Fields& e, DrillEvent& event) const {
  const Value* duration = e.get("for");
  if (duration != nullptr)
    fail(duration->key_mark, duration->field,
         "'for' goes with 'press'; a 'set' holds its value until the next event");
  event.value = number_or_boolean(e.require("to", " (the value that 'set' gives the reading)"));
}

void Loader::read_press(const Fields& e, DrillEvent& event) const {
  const Value* to = e.get("to");
  if (to != nullptr)
    fail(to->key_mark, to->field, "'to' goes with 'set'; a 'press' is value 1 for 'for' s");
  const Value& d = e.require("for", " (how long 'press' holds the reading at 1)");
  event.duration = number(d, "a number of seconds");
  if (event.duration <= 0)
    fail(d.mark, d.field, "must be greater than 0 s, got " + d.node.Scalar());
  event.value = 1;
}

void Loader::read_move(const Fields& e, const Value& action, bool coordinate,
                       DrillEvent& event) const {
  const Value* duration = e.get("for");
  const Value* over = e.get("over");
  if (!coordinate)
    fail(action.mark, action.field,
         "expected a hand coordinate left.qd[K] or right.qd[K] (K = 1..21) or a head angle "
         "head.yaw, head.pitch or head.roll, got " +
             in_quotes(event.reading));
  if (duration != nullptr)
    fail(duration->key_mark, duration->field,
         "'for' goes with 'press'; a 'move' takes 'over' (its duration)");
  event.value = number(e.require("to", " (where 'move' takes the coordinate, m or rad)"),
                       "a number (m or rad)");
  if (over != nullptr) {
    event.duration = number(*over, "a number of seconds");
    if (event.duration < 0)
      fail(over->mark, over->field, "must be >= 0 s (0 jumps), got " + over->node.Scalar());
  }
}

void Loader::read_metrics(const Value& v) {
  for (const auto& [name, spec] : entries(v, "a mapping of metric names to metrics")) {
    if (!is_name(name))
      fail(spec.key_mark, v.field,
           "invalid metric name " + in_quotes(name) + " (use letters, digits, _ and -)");
    const Fields f(*this, spec, {"kind", "of", "norm", "center", "within", "unit"});
    Metric m;
    m.name = name;
    m.mark = spec.key_mark;

    const Value& kind = f.require("kind");
    const std::string k = text(kind, "a metric kind");
    if (k == "settle")
      m.kind = MetricKind::settle;
    else if (k == "integral")
      m.kind = MetricKind::integral;
    else if (k == "final")
      m.kind = MetricKind::final;
    else if (k == "max")
      m.kind = MetricKind::max;
    else
      fail(kind.mark, kind.field,
           "unknown kind " + in_quotes(k) + " (expected settle, integral, final, max)");

    const Value& of = f.require("of");
    for (const Value& variable : variable_list(of, "a list of component.variable"))
      m.of.push_back(endpoint(variable));

    if (const Value* norm = f.get("norm")) m.norm = boolean(*norm);
    if (const Value* center = f.get("center")) {
      for (const Value& c : items(*center, "a list of numbers")) m.center.push_back(number(c));
      if (m.center.size() != m.of.size())
        fail(center->mark, center->field,
             "has " + std::to_string(m.center.size()) + " value(s) but 'of' has " +
                 std::to_string(m.of.size()) + " variable(s)");
    }
    if (m.kind == MetricKind::settle) {
      const Value& within = f.require("within", " (kind settle needs it)");
      m.within = number(within);
      if (m.within < 0)
        fail(within.mark, within.field, "must be >= 0, got " + within.node.Scalar());
    } else if (const Value* within = f.get("within")) {
      fail(within->key_mark, within->field, "'within' applies only to kind settle");
    }
    if (const Value* unit = f.get("unit")) m.unit = text(*unit);
    s_.metrics.push_back(std::move(m));
  }
}

void Loader::read_pass(const Value& v) {
  for (const Value& item : items(v, "a list of criteria")) {
    const Fields f(*this, item, {"metric", "below", "above"});
    Criterion c;
    c.mark = item.key_mark;
    const Value& metric = f.require("metric");
    c.metric = text(metric, "a metric name");
    bool declared = false;
    std::vector<std::string> names;
    for (const Metric& m : s_.metrics) {
      declared = declared || m.name == c.metric;
      names.push_back(m.name);
    }
    if (const std::size_t dot = c.metric.find('.'); !declared && dot != std::string::npos) {
      // pair.variable: the largest divergence of a compared variable.
      const std::string pair = c.metric.substr(0, dot);
      const std::string variable = c.metric.substr(dot + 1);
      const Comparison* comparison = s_.find_comparison(pair);
      std::vector<std::string> pairs, compared;
      for (const Comparison& k : s_.compare) pairs.push_back(k.name);
      if (comparison == nullptr)
        fail(metric.mark, metric.field,
             "unknown comparison " + in_quotes(pair) + " in " + in_quotes(c.metric) +
                 (pairs.empty() ? " (no comparisons declared)"
                                : " (declared: " + join(pairs) + ")"));
      for (const ComparedVariable& k : comparison->variables) {
        declared = declared || k.name == variable;
        compared.push_back(k.name);
      }
      if (!declared)
        fail(metric.mark, metric.field,
             "comparison " + in_quotes(pair) + " does not compare " + in_quotes(variable) +
                 " (it compares " + join(compared) + ")");
    }
    if (!declared)
      fail(metric.mark, metric.field,
           "unknown metric " + in_quotes(c.metric) +
               (names.empty() ? " (no metrics declared)" : " (declared: " + join(names) + ")"));
    const Value* below = f.get("below");
    const Value* above = f.get("above");
    if (below != nullptr) c.below = number(*below);
    if (above != nullptr) c.above = number(*above);
    if (below == nullptr && above == nullptr)
      fail(item.key_mark, item.field, "expected 'below' or 'above' (or both)");
    if (c.below && c.above && *c.above >= *c.below)
      fail(above->mark, above->field,
           "can never pass: above " + above->node.Scalar() + " and below " + below->node.Scalar() +
               " leave nothing between");
    s_.pass.push_back(std::move(c));
  }
}

void Loader::read_compare(const Value& v) {
  std::map<std::string, std::string> declared;  // comparison name -> the field declaring it
  for (const Value& item : items(v, "a list of comparisons {name, a, b, variables}")) {
    const Fields f(*this, item, {"name", "a", "b", "variables"});
    Comparison c;
    c.mark = item.key_mark;
    const Value& a = f.require("a", " (the first component compared)");
    const Value& b = f.require("b", " (the component 'a' is compared with)");
    c.a = text(a, "a component name");
    c.a_mark = a.mark;
    check_component(c.a, a);
    c.b = text(b, "a component name");
    c.b_mark = b.mark;
    check_component(c.b, b);
    if (c.a == c.b)
      fail(b.mark, b.field,
           "compares component " + in_quotes(c.a) + " with itself (a and b must differ)");

    const Value* name = f.get("name");
    c.name = name != nullptr ? text(*name, "a comparison name") : c.a + "_vs_" + c.b;
    const Mark& name_mark = name != nullptr ? name->mark : item.key_mark;
    const std::string name_field = name != nullptr ? name->field : item.field;
    if (!is_name(c.name))
      fail(name_mark, name_field,
           "invalid comparison name " + in_quotes(c.name) + " (use letters, digits, _ and -)");
    if (auto [first, inserted] = declared.emplace(c.name, item.field); !inserted)
      fail(name_mark, name_field,
           "comparison " + in_quotes(c.name) + " is declared twice (first: " + first->second + ")");

    const Value& variables = f.require("variables", " (what to compare)");
    std::map<std::string, std::string> listed;  // variable -> its field
    for (const Value& variable : variable_list(variables, "a list of variable names")) {
      const std::string n = variable.node.Scalar();
      if (auto [first, inserted] = listed.emplace(n, variable.field); !inserted)
        fail(variable.mark, variable.field,
             "variable " + in_quotes(n) + " is listed twice (first: " + first->second + ")");
      c.variables.push_back(ComparedVariable{n, variable.mark});
    }
    s_.compare.push_back(std::move(c));
  }
}

void Loader::read_placement(const Value& v) {
  for (const auto& [component, node] : entries(v, "a mapping of component names to node names")) {
    check_component(component, Value{node.node, node.field, node.key_mark, node.key_mark});
    const std::string name = text(node, "a node name");
    if (!is_name(name))
      fail(node.mark, node.field,
           "expected a node name of letters, digits, _ and -, got " + in_quotes(name));
    s_.placement.push_back({component, name, node.mark});
  }
}

Scenario Loader::load() {
  s_.file = path_;
  const Mark file_mark{file_, 0, 0};
  s_.time.mark = file_mark;
  s_.record.mark = file_mark;

  std::string content;
  {
    errno = 0;
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> in(std::fopen(file_.c_str(), "rb"),
                                                       &std::fclose);
    if (!in)
      fail(file_mark, "", std::string("cannot read the scenario file: ") + std::strerror(errno));
    char buffer[4096];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, in.get())) > 0) content.append(buffer, n);
    if (std::ferror(in.get()))
      fail(file_mark, "", std::string("cannot read the scenario file: ") + std::strerror(errno));
  }

  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(content);
  } catch (const YAML::Exception& e) {
    Mark where = to_mark(file_, e.mark);
    if (where.line == 0) where = Mark{file_, 1, 1};
    fail(where, "", "YAML syntax error: " + e.msg);
  }
  // Empty documents (a stray "---" or "...") say nothing; one must remain.
  std::erase_if(documents, [](const YAML::Node& d) { return d.IsNull(); });
  const Mark start{file_, 1, 1};
  if (documents.empty()) fail(start, "", "the scenario file is empty");
  if (documents.size() > 1)
    fail(mark_of(documents[1]), "",
         "expected one YAML document, found " + std::to_string(documents.size()));

  Value top{documents[0], "", mark_of(documents[0]), mark_of(documents[0])};
  if (top.mark.line == 0) top.mark = top.key_mark = start;
  const Fields f(
      *this, top,
      {"scenario", "extends", "description", "time", "algorithm", "step_timeout", "components",
       "connections", "record", "drill", "metrics", "pass", "compare", "placement"});

  // extends: FILE starts from another scenario (resolved against this file's folder): this
  // file adds components and connections, merges parameters into components of the same
  // name, and replaces every other section it gives.
  const Value* extends = f.get("extends");
  if (present(extends)) {
    const std::string base = text(*extends, "a scenario file");
    if (depth_ >= 8)
      fail(extends->mark, extends->field, "scenarios extend each other too deeply (a cycle?)");
    Loader parent(path_.parent_path() / base, depth_ + 1);
    s_ = parent.load();
    s_.file = path_;
  }
  const bool extending = present(extends);

  const Value& name = f.require("scenario");
  s_.name = text(name, "a scenario name");
  if (!is_name(s_.name))
    fail(name.mark, name.field,
         "expected a name of letters, digits, _ and -, got " + in_quotes(s_.name));
  if (const Value* description = f.get("description"); present(description))
    s_.description = text(*description);

  if (const Value* time = f.get("time"); !extending || present(time)) read_time(f.require("time"));

  if (const Value* algorithm = f.get("algorithm")) {
    const std::string a = text(*algorithm, "an algorithm");
    if (a == "gauss_seidel")
      s_.algorithm = Algorithm::gauss_seidel;
    else if (a == "jacobi")
      s_.algorithm = Algorithm::jacobi;
    else
      fail(algorithm->mark, algorithm->field,
           "unknown algorithm " + in_quotes(a) + " (expected gauss_seidel, jacobi)");
  }

  s_.step_timeout_mark = file_mark;
  if (const Value* timeout = f.get("step_timeout")) {
    s_.step_timeout_ns = seconds_ns(*timeout);
    s_.step_timeout_mark = timeout->mark;
    if (s_.step_timeout_ns <= 0)
      fail(timeout->mark, timeout->field,
           "the step timeout must be greater than 0 s, got " + timeout->node.Scalar() + " s");
  }

  if (const Value* components = f.get("components"); !extending || present(components))
    read_components(f.require("components"));
  if (const Value* connections = f.get("connections"); present(connections))
    read_connections(*connections);
  if (const Value* record = f.get("record"); present(record)) {
    s_.record = RecordSpec{};
    read_record(*record);
  }
  if (const Value* drill = f.get("drill"); present(drill)) {
    // `drill: none` drops an extended scenario's script (a live run, flown by a person).
    if (drill->node.IsScalar() && drill->node.Scalar() == "none")
      s_.drill.reset();
    else
      read_drill(*drill);
  }
  if (const Value* metrics = f.get("metrics"); present(metrics)) {
    s_.metrics.clear();
    read_metrics(*metrics);
  }
  // Before pass: a criterion may name a compared variable.
  if (const Value* compare = f.get("compare"); present(compare)) {
    s_.compare.clear();
    read_compare(*compare);
  }
  if (const Value* pass = f.get("pass"); present(pass)) {
    s_.pass.clear();
    read_pass(*pass);
  }
  if (const Value* placement = f.get("placement"); present(placement)) {
    s_.placement.clear();
    read_placement(*placement);
  }
  return std::move(s_);
}

}  // namespace

namespace {

// The shortest round trip, so the operator reads the scenario's very double.
std::string json_number(double v) {
  return common::number_text(v);
}

std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace

std::string drill_json(const Drill& drill) {
  std::string text = "[";
  for (std::size_t i = 0; i < drill.script.size(); ++i) {
    const DrillEvent& e = drill.script[i];
    text += i == 0 ? "\n  {" : ",\n  {";
    text += "\"at\": " + json_number(e.at) + ", ";
    switch (e.action) {
      case DrillAction::set:
        text += "\"set\": " + json_string(e.reading) + ", \"to\": " + json_number(e.value);
        break;
      case DrillAction::press:
        text += "\"press\": " + json_string(e.reading) + ", \"for\": " + json_number(e.duration);
        break;
      case DrillAction::move:  // "over" always written, so that a jump reads as one
        text += "\"move\": " + json_string(e.reading) + ", \"to\": " + json_number(e.value) +
                ", \"over\": " + json_number(e.duration);
        break;
      case DrillAction::gesture:
        text += json_string(e.reading) + ": " + json_string(e.gesture);
        break;
    }
    text += "}";
  }
  return text + (drill.script.empty() ? "]\n" : "\n]\n");
}

Scenario load_scenario(const std::filesystem::path& file) {
  Loader loader(file);
  try {
    return loader.load();
  } catch (const YAML::Exception& e) {
    // Not expected past parsing (the nodes are only read), but never let one escape.
    throw ScenarioError(to_mark(file.string(), e.mark), "", e.what());
  }
}

}  // namespace lifeline::master
