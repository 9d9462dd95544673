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

// Writes the drill's script to `script_file` and points the operator's `source` at it.
void attach_drill(Plan& plan, const Scenario& scenario, const std::filesystem::path& script_file);

// A String parameter named `output`, or ending in `.output`, is a file or folder its component
// writes (the renderer's video or frames, the operator's recorded trace); a relative one is taken
// relative to the run's output folder, so that a run's products stay together wherever the
// component runs.
void place_outputs(Plan& plan, const std::filesystem::path& run_dir);

}  // namespace lifeline::master
