// Importing any FMI 2.0 co-simulation FMU: unpack the archive, read modelDescription.xml,
// load the binary, resolve every function, and drive an instance through the standard's
// calling sequence with the FMU's log messages routed to the run's log.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "fmi2.h"
#include "fmi2_names.h"

namespace lifeline::master {

// The standard's attribute values, shared with the exporter (fmi/fmi2_names.h); to_string
// gives the XML spelling ("" for Initial::none).
using VarType = fmi::Type;
using fmi::Causality;
using fmi::Initial;
using fmi::to_string;
using fmi::Variability;

struct ScalarVariable {
  std::string name;
  fmi2ValueReference vr = 0;
  VarType type = VarType::real;
  Causality causality = Causality::local;
  Variability variability = Variability::continuous;
  Initial initial = Initial::none;  // as declared, else the standard's default for causality
                                    // and variability; none for inputs and independent
  std::string unit;                 // Real only; empty if none
  std::string description;
  std::optional<std::string> start;  // as written in the XML
  int index = 0;  // 1-based position in ModelVariables (ModelStructure refers to it)
};

struct OutputDependencies {
  int index = 0;                // of the output, 1-based
  bool all = true;              // no `dependencies` attribute: depends on everything
  std::vector<int> depends_on;  // 1-based indices, when !all
};

struct ModelDescription {
  std::string fmi_version, model_name, guid, description, generation_tool;
  std::string model_identifier;  // of <CoSimulation>
  bool can_handle_variable_step = false;
  bool can_get_and_set_state = false;
  bool can_serialize_state = false;
  bool can_be_instantiated_only_once = false;
  bool needs_execution_tool = false;
  bool can_interpolate_inputs = false;
  bool can_run_asynchronously = false;  // canRunAsynchronuously, spelt so in the schema
  bool can_not_use_memory_management = false;
  bool provides_directional_derivative = false;
  int max_output_derivative_order = 0;
  std::optional<double> start_time, stop_time, tolerance, step_size;  // DefaultExperiment
  std::vector<ScalarVariable> variables;
  std::vector<OutputDependencies> outputs;

  const ScalarVariable* find(std::string_view name) const;  // nullptr if none
  // True if the output depends directly on any input (per ModelStructure).
  bool has_feedthrough(const ScalarVariable& output) const;
};

// Any import problem (archive, XML, library, missing function) with the file and what failed,
// e.g. "x.fmu: modelDescription.xml:14: ScalarVariable 'u' has no valueReference".
struct ImportError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

ModelDescription parse_model_description(const std::filesystem::path& xml_file);
// The same from text in memory; messages start with display_name ("x.fmu: modelDescription.xml").
ModelDescription parse_model_description_text(std::string_view xml,
                                              const std::string& display_name);
// modelDescription.xml of an FMU archive (or unpacked folder), without unpacking or loading
// anything else: enough to describe an FMU that has no binary for this platform.
ModelDescription read_model_description(const std::filesystem::path& fmu_file);

// All 34 functions, resolved with dlsym.
struct Fmi2Api {
#define LIFELINE_FMI2_POINTER(name) name##TYPE* name = nullptr;
  LIFELINE_FMI2_CS_FUNCTIONS(LIFELINE_FMI2_POINTER)
#undef LIFELINE_FMI2_POINTER
};

// An unpacked, loaded FMU, shared by its instances. Unpacks into a fresh temporary folder
// removed on destruction; loads binaries/linux64/<modelIdentifier>.so with RTLD_LOCAL.
class Fmu {
 public:
  static std::shared_ptr<Fmu> load(const std::filesystem::path& fmu_file);
  ~Fmu();
  Fmu(const Fmu&) = delete;
  Fmu& operator=(const Fmu&) = delete;

  const std::filesystem::path& file() const { return file_; }
  const ModelDescription& description() const { return description_; }
  const Fmi2Api& api() const { return api_; }
  std::string resource_uri() const;  // file:///.../resources
  // The folder the FMU was loaded from: the temporary unpacked copy, or the folder given.
  const std::filesystem::path& directory() const { return unpack_dir_; }

 private:
  friend class FmuInstance;
  Fmu() = default;
  std::filesystem::path file_, unpack_dir_;
  ModelDescription description_;
  Fmi2Api api_;
  void* library_ = nullptr;
  bool owns_unpack_dir_ = false;  // false when loaded from an unpacked folder
  int live_instances_ = 0;        // for canBeInstantiatedOnlyOncePerProcess
};

// A message an FMU logged: where it came from and what it said.
struct FmuLogMessage {
  std::string instance;
  fmi2Status status;
  std::string category;
  std::string text;
};
using FmuLogSink = std::function<void(const FmuLogMessage&)>;

// A failed FMI call: "instance 'body': fmi2DoStep(t=1.25, h=0.01) returned fmi2Error: <last
// message the FMU logged>".
struct FmiError : std::runtime_error {
  FmiError(const std::string& what, fmi2Status status) : std::runtime_error(what), status(status) {}
  fmi2Status status;
};

// One instance, through the standard's calling sequence. Calls that fail throw FmiError,
// except do_step, which returns the status so the caller can handle Discard. Get/set of
// arrays of value references allocate nothing.
class FmuInstance {
 public:
  FmuInstance(std::shared_ptr<Fmu> fmu, std::string instance_name, FmuLogSink sink,
              bool logging_on = false);
  ~FmuInstance();  // Terminate (if initialised) and FreeInstance
  FmuInstance(const FmuInstance&) = delete;
  FmuInstance& operator=(const FmuInstance&) = delete;

  const std::string& name() const { return name_; }
  const Fmu& fmu() const { return *fmu_; }
  const ModelDescription& description() const { return fmu_->description(); }

  void setup_experiment(double start, std::optional<double> stop, std::optional<double> tol);
  void enter_initialization_mode();
  void exit_initialization_mode();
  fmi2Status do_step(double t, double h);  // OK, Warning, Discard returned; Error/Fatal throw
  void terminate();

  void set_real(const fmi2ValueReference* vr, std::size_t n, const double* v);
  void set_integer(const fmi2ValueReference* vr, std::size_t n, const int* v);
  void set_boolean(const fmi2ValueReference* vr, std::size_t n, const int* v);
  void set_string(const fmi2ValueReference* vr, std::size_t n, const char* const* v);
  void get_real(const fmi2ValueReference* vr, std::size_t n, double* v);
  void get_integer(const fmi2ValueReference* vr, std::size_t n, int* v);
  void get_boolean(const fmi2ValueReference* vr, std::size_t n, int* v);
  void get_string(const fmi2ValueReference* vr, std::size_t n, const char** v);

  // Sets a variable from text ("1.5", "3", "true", "abc") according to its declared type;
  // throws FmiError/ImportError naming the variable if the text does not fit the type.
  void set_from_text(const ScalarVariable& var, const std::string& text);

  // After a Discard: fmi2GetBooleanStatus(fmi2Terminated), fmi2GetRealStatus(LastSuccessfulTime).
  std::optional<bool> terminated_status();
  std::optional<double> last_successful_time();

  const std::string& last_error() const { return last_error_; }  // last Error/Fatal text logged

 private:
  static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                     fmi2String category, fmi2String message, ...);
  [[noreturn]] void fail(const std::string& call, fmi2Status status);
  // fail() for get/set calls: names the variables (and, for set, the values) in the message.
  [[noreturn]] void fail_values(const char* call, char type, const fmi2ValueReference* vr,
                                std::size_t n, const void* values, fmi2Status status);
  std::shared_ptr<Fmu> fmu_;
  std::string name_;
  FmuLogSink sink_;
  std::unique_ptr<fmi2CallbackFunctions> callbacks_;
  fmi2Component component_ = nullptr;
  bool initialized_ = false, terminated_ = false;
  bool failed_ = false;  // an Error/Fatal came back: only FreeInstance is left (none after Fatal)
  fmi2Status worst_ = fmi2OK;
  std::string last_error_;
  std::string last_message_;  // last message of any status
  // Sequence numbers of logged messages, to tell what a failing call logged itself.
  std::uint64_t messages_logged_ = 0, last_error_seq_ = 0, call_mark_ = 0;
};

}  // namespace lifeline::master
