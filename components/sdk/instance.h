// One FMU instance: a component, its declaration table, and the FMI 2.0 co-simulation state
// machine around them (docs/sources.md §1). Every fmi2* function of the exported C API is one
// member here; a call in the wrong state, with an unknown value reference, a non-finite Real
// or a variable its causality forbids setting returns fmi2Error and logs why.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "component.h"
#include "fmi2.h"

namespace lifeline::sdk {

enum class FmiState : std::uint8_t {
  instantiated,
  initialization_mode,
  step_complete,
  step_failed,
  terminated,
  error,
  fatal,
};
const char* to_string(FmiState s);

// An opaque fmi2FMUstate: the serialised values of every variable plus time and FMI state.
struct Snapshot {
  std::vector<fmi2Byte> bytes;
};

class Instance {
 public:
  Instance(std::unique_ptr<Component> component, std::string instance_name,
           const fmi2CallbackFunctions* callbacks, bool logging_on);

  // Instantiate-time checks, then start values written.
  static Instance* instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                               fmi2String fmuResourceLocation,
                               const fmi2CallbackFunctions* functions, fmi2Boolean loggingOn);

  fmi2Status set_debug_logging(fmi2Boolean on, size_t n, const fmi2String categories[]);
  fmi2Status setup_experiment(fmi2Boolean tol_defined, fmi2Real tol, fmi2Real start,
                              fmi2Boolean stop_defined, fmi2Real stop);
  fmi2Status enter_initialization_mode();
  fmi2Status exit_initialization_mode();
  fmi2Status terminate();
  fmi2Status reset();

  fmi2Status get_real(const fmi2ValueReference vr[], size_t n, fmi2Real v[]);
  fmi2Status get_integer(const fmi2ValueReference vr[], size_t n, fmi2Integer v[]);
  fmi2Status get_boolean(const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]);
  fmi2Status get_string(const fmi2ValueReference vr[], size_t n, fmi2String v[]);
  fmi2Status set_real(const fmi2ValueReference vr[], size_t n, const fmi2Real v[]);
  fmi2Status set_integer(const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]);
  fmi2Status set_boolean(const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]);
  fmi2Status set_string(const fmi2ValueReference vr[], size_t n, const fmi2String v[]);

  fmi2Status get_fmu_state(fmi2FMUstate* state);
  fmi2Status set_fmu_state(fmi2FMUstate state);
  fmi2Status free_fmu_state(fmi2FMUstate* state);
  fmi2Status serialized_size(fmi2FMUstate state, size_t* size);
  fmi2Status serialize(fmi2FMUstate state, fmi2Byte out[], size_t size);
  fmi2Status deserialize(const fmi2Byte in[], size_t size, fmi2FMUstate* state);

  fmi2Status do_step(fmi2Real t, fmi2Real h, fmi2Boolean no_set_prior);
  fmi2Status get_status(fmi2StatusKind kind, fmi2Status* value);
  fmi2Status get_real_status(fmi2StatusKind kind, fmi2Real* value);
  fmi2Status get_integer_status(fmi2StatusKind kind, fmi2Integer* value);
  fmi2Status get_boolean_status(fmi2StatusKind kind, fmi2Boolean* value);
  fmi2Status get_string_status(fmi2StatusKind kind, fmi2String* value);

  // A function the component does not support: fmi2Error with the reason logged.
  fmi2Status unsupported(const char* call, const char* reason);

  // Logs through the environment's logger; errors and warnings always, the rest only with
  // debug logging on.
  void log(fmi2Status status, const char* category, const char* format, ...)
      __attribute__((format(printf, 4, 5)));

  FmiState state() const { return state_; }

 private:
  bool allowed(const char* call, unsigned state_mask);
  fmi2Status fail(fmi2Status status);                 // enter error/fatal state
  fmi2Status guarded(const char* call, auto&& body);  // model exceptions -> fmi2Error
  const Variable* lookup(const char* call, fmi2ValueReference vr, Type type);
  const Variable* settable(const char* call, fmi2ValueReference vr, Type type);
  // fmi2Get*/fmi2Set* for a stored type T (double, int, bool, std::string).
  template <class T, class Fmi>
  fmi2Status get_values(const char* call, const fmi2ValueReference vr[], size_t n, Fmi out[]);
  template <class T, class Fmi>
  fmi2Status set_values(const char* call, const fmi2ValueReference vr[], size_t n, const Fmi in[]);
  template <class T, class Fmi>
  bool acceptable(const char* call, const Variable& v, Fmi x);
  void write_start_values();
  void refresh_outputs();  // update_outputs() if a set happened since the last one
  void save(Snapshot& s) const;
  bool load(const fmi2Byte* bytes, size_t size, const char* call);

  std::unique_ptr<Component> component_;
  Ports ports_;
  std::string name_;
  const fmi2CallbackFunctions* callbacks_;
  bool logging_on_ = false;
  FmiState state_ = FmiState::instantiated;
  double start_time_ = 0, time_ = 0;
  bool stop_defined_ = false;
  double stop_time_ = 0;
  bool terminated_by_model_ = false;
  bool needs_initialize_ = true;  // a parameter changed in instantiated/init mode
  bool needs_outputs_ = true;     // an input changed since update_outputs()
  bool has_feedthrough_ = false;
  std::uint64_t guid_hash_ = 0;
};

}  // namespace lifeline::sdk
