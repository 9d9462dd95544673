// The component SDK: a component declares its variables once, in declare(), and the SDK derives
// the fmi2* functions, the state machine, get/set, state save/restore and modelDescription.xml
// from that one table. An example and the rule for state: docs/design.md, "Declaring a component".
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "fmi2_names.h"

namespace lifeline::sdk {

// The standard's names, shared with the importer (fmi/fmi2_names.h). A component declares no
// independent variable and no Enumeration.
using fmi::Causality;
using fmi::Type;
using fmi::Variability;

// Which inputs an output depends on directly, within the same communication point
// (ModelStructure/Outputs dependencies; drives Gauss-Seidel ordering and loop detection).
enum class Feedthrough {
  none,    // a function of the state only (integrators)
  inputs,  // may depend on every input (logic blocks)
};

// The modelDescription.xml spelling: "parameter", "tunable", "Real", ...
using fmi::to_string;

using Value = std::variant<double, int, bool, std::string>;
using Binding = std::variant<double*, int*, bool*, std::string*>;

struct Variable {
  std::string name;
  Type type = Type::real;
  Causality causality = Causality::local;
  Variability variability = Variability::continuous;
  std::string unit;
  std::string description;
  Value start;                                  // written at instantiation and Reset
  std::optional<double> min, max;               // Real and Integer only
  Feedthrough feedthrough = Feedthrough::none;  // outputs only
  Binding value;                                // where the value lives
};

// The declaration table. Value references are the declaration order (0, 1, 2, ...).
class Ports {
 public:
  // Parameters: fixed by default; tunable ones may change between steps.
  void parameter(std::string name, double& v, double start, std::string unit,
                 std::string description, Variability var = Variability::fixed);
  void parameter(std::string name, int& v, int start, std::string description,
                 Variability var = Variability::fixed);
  void parameter(std::string name, bool& v, bool start, std::string description,
                 Variability var = Variability::fixed);
  void parameter(std::string name, std::string& v, std::string start, std::string description,
                 Variability var = Variability::fixed);

  void input(std::string name, double& v, double start, std::string unit, std::string description);

  void output(std::string name, double& v, std::string unit, std::string description,
              Feedthrough f);
  void output(std::string name, int& v, std::string description, Feedthrough f);
  void output(std::string name, bool& v, std::string description, Feedthrough f);

  // Internal state that is not an output (saved with the FMU state, visible to debuggers).
  void local(std::string name, double& v, double start, std::string description);
  void local(std::string name, int& v, int start, std::string description);
  void local(std::string name, bool& v, bool start, std::string description);

  // Bounds of the variable declared last (Real or Integer).
  void range(double min, double max);

  const std::vector<Variable>& variables() const { return variables_; }
  std::vector<Variable>& variables() { return variables_; }

 private:
  void add(std::string name, Causality c, Variability var, std::string unit,
           std::string description, Value start, Binding value, Feedthrough f);
  std::vector<Variable> variables_;
};

struct DefaultExperiment {
  double start_time = 0.0;
  double stop_time = 10.0;
  double step_size = 0.01;
  double tolerance = 1e-6;
};

struct Identity {
  std::string model_identifier;  // library base name and modelName
  std::string description;
  DefaultExperiment default_experiment;
};

// An error in a model, reported through the FMI logger as fmi2Error with this text.
struct ModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Component {
 public:
  virtual ~Component() = default;
  virtual Identity identity() const = 0;
  // Bind every variable, once per instance.
  virtual void declare(Ports& ports) = 0;
  // Derive the initial state from the parameters (called in initialization mode, again on
  // exit from it, and after Reset); throw ModelError naming a bad parameter.
  virtual void initialize() = 0;
  // Advance from t to t + h with the inputs held. The per-step path: no allocation, no I/O.
  virtual void step(double t, double h) = 0;
  // Compute the outputs from the state and the current inputs (after initialize, after each
  // step, and before a get that follows a set of an input, for feedthrough outputs).
  virtual void update_outputs() {}
  // Called after a state was restored (SetFMUstate): rebuild data derived from parameters.
  virtual void restored() {}
  // Called after the state was saved (GetFMUstate): a component whose integrator carries
  // history beyond its declared variables restarts it here, so that the run from the save
  // point and a run from the restored state are the same.
  virtual void state_saved() {}
  // Called by fmi2Terminate: finish what the run produced (close files, flush a video) and
  // throw ModelError if that fails, so the error reaches the master before the instance goes.
  virtual void terminate() {}
  // The directory of the FMU's resources (from fmuResourceLocation), empty if none.
  void set_resource_dir(std::string dir) { resource_dir_ = std::move(dir); }
  const std::string& resource_dir() const { return resource_dir_; }

  // A message to the importer's logger (fmi2OK or fmi2Warning, category "logEvents"). For
  // events of set-up and of the run's end, never in step(): the per-step path logs nothing.
  void log(const std::string& text, bool warning = false) const {
    if (logger_) logger_(text, warning);
  }
  void set_logger(std::function<void(const std::string&, bool)> logger) {
    logger_ = std::move(logger);
  }

 private:
  std::string resource_dir_;
  std::function<void(const std::string&, bool)> logger_;
};

// Defined once by each FMU (LIFELINE_COMPONENT below): a new instance of its component.
std::unique_ptr<Component> make_component();

// modelDescription.xml for a component, from its declaration; the GUID is a hash of the
// identity and the variable table, so a changed interface always gets a new GUID.
std::string model_description_xml(Component& c);
std::string guid_of(const Identity& id, const std::vector<Variable>& vars);

}  // namespace lifeline::sdk

#define LIFELINE_COMPONENT(ComponentClass)                                    \
  std::unique_ptr<lifeline::sdk::Component> lifeline::sdk::make_component() { \
    return std::make_unique<ComponentClass>();                                \
  }
