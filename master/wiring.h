// The scenario checked against its FMUs: every parameter, connection, recorded variable and
// metric resolved to a variable of a model description, the connection graph checked
// (unknown names, types, units, an input fed twice, output to output), and the
// Gauss-Seidel order derived from it. Nothing here runs an FMU.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "fmu.h"
#include "scenario.h"

namespace lifeline::master {

// One variable of one component.
struct VariableRef {
  int component = -1;
  const ScalarVariable* variable = nullptr;
  std::string str(const std::vector<std::string>& names) const;
};

struct Link {
  VariableRef from, to;  // an output, an input
  Mark mark;
};

struct ParameterSetting {
  const ScalarVariable* variable = nullptr;
  std::string text;
  Mark mark;
};

struct ComponentPlan {
  std::string name;
  std::filesystem::path fmu_file;
  std::shared_ptr<Fmu> fmu;
  int rate = 1;
  std::vector<ParameterSetting> parameters;
};

struct MetricPlan {
  const Metric* spec = nullptr;
  std::vector<VariableRef> of;
};

struct Plan {
  std::vector<ComponentPlan> components;
  std::vector<Link> links;
  std::vector<int> order;             // Gauss-Seidel order (component indices)
  std::vector<VariableRef> recorded;  // results.csv columns after `time`
  std::vector<MetricPlan> metrics;
  std::vector<std::string> names() const;
};

// Where the project's own FMUs are: $LIFELINE_FMU_DIR, else <dir of the executable>/../fmus.
std::filesystem::path builtin_fmu_dir();

// Loads every FMU and checks the scenario against them; throws ScenarioError (with the
// scenario's file:line:column) or ImportError (naming the FMU).
Plan plan_scenario(const Scenario& scenario, const std::filesystem::path& fmu_dir);

// Gauss-Seidel order: components that feed others come first. A cycle is broken where an
// output does not depend directly on its component's inputs (ModelStructure); a cycle made
// only of direct feedthrough is an algebraic loop and an error naming the components.
std::vector<int> gauss_seidel_order(const Plan& plan, const Scenario& scenario);

}  // namespace lifeline::master

namespace lifeline::master {

// Hands the drill to its operator: its `drill` parameter gets drill_json(), which is also
// written to `record_file` (the run folder's drill.json).
void attach_drill(Plan& plan, const Scenario& scenario, const std::filesystem::path& record_file);

// The operator checks its drill in initialisation and reports the first event it cannot play
// through the FMI logger as "drill event K: message" (K as in drill.script[K]). This turns that
// report into the scenario's error at the event's file:line:column:
//   DrillErrors drill(scenario);
//   CoSimulation sim(scenario, plan, drill.watch(sink));
//   try { sim.initialize(); } catch (...) { drill.rethrow(); }
class DrillErrors {
 public:
  explicit DrillErrors(const Scenario& scenario);
  // A sink that notes the operator's report and passes every message on to `next`.
  FmuLogSink watch(FmuLogSink next);
  // In a catch block: the ScenarioError of the reported event if there was one, else the
  // exception being handled, again.
  [[noreturn]] void rethrow() const;

 private:
  struct Report {
    bool reported = false;
    std::size_t index = 0;
    std::string message;
  };
  const Scenario& scenario_;
  std::shared_ptr<Report> state_ = std::make_shared<Report>();
};

// A String parameter named `output`, or ending in `.output`, is a file or folder its component
// writes (the renderer's video or frames, the operator's recorded trace); a relative one is taken
// relative to the run's output folder, so that a run's products stay together wherever the
// component runs.
void place_outputs(Plan& plan, const std::filesystem::path& run_dir);

}  // namespace lifeline::master
