// A scenario file: which components (FMUs and their parameters), how they are wired, the
// macro-step and algorithm, what to record, the drill script and the pass criteria.
// load_scenario() checks the file's own syntax and schema; the names of variables are
// checked against the FMUs later (wiring), with the marks kept here for precise messages.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace lifeline::master {

// A place in a scenario file, 1-based.
struct Mark {
  std::string file;
  int line = 0;
  int column = 0;
  std::string str() const;  // "file:line:column"; just "file" when line is 0 (no place)
};

// what() is "file:line:column: FIELD: message", e.g.
//   "drill.yaml:12:5: components.body.rate: expected a positive integer, got 'fast'".
// FIELD is a path of keys and 0-based list positions ("connections[2].to"); it is empty
// (and left out of what()) for problems with the file as a whole: unreadable (line 0),
// YAML syntax, not one mapping, or an unknown top-level key.
struct ScenarioError : std::runtime_error {
  ScenarioError(const Mark& mark, const std::string& field, const std::string& message);
  Mark mark;
  std::string field;
  std::string message;  // the message alone, without place and field
};

// A parameter value as written; its FMI type comes from the FMU's modelDescription.
struct ParameterValue {
  std::string name;
  std::string text;  // the YAML scalar
  Mark mark;         // of the name (the key)
  Mark value_mark;   // of the value
};

struct ComponentSpec {
  std::string name;                // unique in the scenario, no dots
  std::string fmu;                 // as written: a project component ("body_dynamics") or a path
  std::filesystem::path fmu_path;  // resolved against the scenario's folder; empty if built-in
  int rate = 1;  // rate divider k: steps every k-th macro-step with k times the step
  std::vector<ParameterValue> parameters;
  Mark mark;
  Mark fmu_mark;
};

// "component.variable"; variable may be a structured prefix ("force" for force.x/.y/.z),
// which the master expands member by member.
struct Endpoint {
  std::string component;
  std::string variable;
  Mark mark;
  std::string str() const { return component + "." + variable; }
};

struct Connection {
  Endpoint from;  // an output
  Endpoint to;    // an input
};

enum class Algorithm { jacobi, gauss_seidel };

struct TimeSpec {
  std::int64_t start_ns = 0;
  std::int64_t stop_ns = 0;
  std::int64_t step_ns = 0;
  Mark mark;
};

struct RecordSpec {
  bool all_outputs = true;          // default: every output of every component
  std::vector<Endpoint> variables;  // when not all_outputs (prefixes expand as above)
  int every = 1;                    // write a row every k macro-steps
  Mark mark;
};

// set: a panel reading takes a value; press: a reading at 1 for a while; move: a hand
// target (the operator's left.qd[K] or right.qd[K]) goes linearly to a value.
enum class DrillAction { set, press, move, gesture };

struct DrillEvent {
  double at = 0;  // s
  DrillAction action = DrillAction::set;
  std::string
      reading;  // a panel reading of docs/interfaces.md ("aah_button"), or a coordinate to move
  double value = 0;     // set's and move's "to"; 1 for a press
  double duration = 0;  // s; press's "for" (> 0), move's "over" (>= 0, 0 jumps)
  // A gesture of the operator's hands: `reading` is the hand ("right"), this what it does
  // ("flip pwr_switch on"), which the operator reads.
  std::string gesture;
  Mark mark;
};

struct Drill {
  std::string operator_component;  // the component whose `drill` parameter plays the script
  std::vector<DrillEvent> script;
  Mark mark;
};

// The drill as its operator gets it (the String parameter `drill`) and the run folder keeps
// it (drill.json): a JSON array of the events in the scenario's order, one a line, each with
// the fields the scenario gave ("at", and "set"+"to", "press"+"for", "move"+"to"+"over", or
// "left"/"right" and the gesture), numbers in their shortest round-trip form:
//   [
//     {"at": 1, "set": "pwr_switch", "to": 1},
//     {"at": 2, "right": "flip pwr_switch on"}
//   ]
std::string drill_json(const Drill& drill);

enum class MetricKind {
  settle,    // time from which |x - center| <= within holds until the end (per variable,
             // or of the norm); absent if it never settles
  integral,  // integral over the run (sum of the variables, or of the norm)
  final,     // the value at the end
  max,       // the largest value
};

struct Metric {
  std::string name;
  MetricKind kind = MetricKind::final;
  std::vector<Endpoint> of;    // one or more variables
  bool norm = false;           // use the Euclidean norm of (of - center)
  std::vector<double> center;  // empty, or one per variable
  double within = 0;           // settle only
  std::string unit;            // for the report
  Mark mark;
};

struct Criterion {
  std::string metric;
  std::optional<double> below, above;
  Mark mark;
};

// A verification pair: two components with the same interface, run side by side in one
// run and compared every macro-step (master/comparison.h resolves and measures it).
struct ComparedVariable {
  std::string name;  // an exact variable name or a structured prefix ("r", "q", "energy")
  Mark mark;
};

struct Comparison {
  std::string name;  // unique among the comparisons, no dots; default "<a>_vs_<b>"
  std::string a, b;  // two different declared components
  std::vector<ComparedVariable> variables;  // at least one, no repeats
  Mark mark;                                // of the entry
  Mark a_mark, b_mark;                      // of the values of a and b
};

// One component placed on a node (several may share a node).
struct Placement {
  std::string component;
  std::string node;  // letters, digits, _ and -
  Mark mark;         // of the node name
};

struct Scenario {
  std::string name;
  std::string description;
  std::filesystem::path file;
  TimeSpec time;
  Algorithm algorithm = Algorithm::gauss_seidel;
  // Distributed runs: how long the master waits for a node's answer to one round trip (a
  // step, or an exchange of the initialisation) before it gives the node up. In process a
  // hung doStep cannot be interrupted, so this does not apply there.
  std::int64_t step_timeout_ns = 10'000'000'000;
  Mark step_timeout_mark;  // of the value; the file alone when left out
  std::vector<ComponentSpec> components;
  std::vector<Connection> connections;
  RecordSpec record;
  std::optional<Drill> drill;
  std::vector<Metric> metrics;
  std::vector<Criterion> pass;
  // Verification pairs. A criterion's metric may also name "pair.variable": the largest
  // divergence of that measure over the run.
  std::vector<Comparison> compare;
  // Where components run: component -> node name (`lifeline node --name NAME`); a component
  // without an entry runs in the master's process. Empty: everything in process.
  std::vector<Placement> placement;

  const ComponentSpec* find_component(const std::string& name) const;
  const Comparison* find_comparison(const std::string& name) const;
  // The node a component is placed on, or "" (in process).
  std::string node_of(const std::string& component) const;
};

// Throws ScenarioError for the first problem found.
Scenario load_scenario(const std::filesystem::path& file);

}  // namespace lifeline::master
