// The exported FMI 2.0 C API: each function forwards to the Instance, which checks the state
// machine and the arguments. Compiled into every FMU library, exported by the version script.
#include "fmi2.h"
#include "instance.h"

using lifeline::sdk::Instance;

namespace {

Instance* self(fmi2Component c) {
  return static_cast<Instance*>(c);
}

}  // namespace

// A NULL component cannot log (the logger belongs to it), so it can only return Error.
#define LIFELINE_CALL(expr)   \
  do {                        \
    if (!c) return fmi2Error; \
    try {                     \
      return expr;            \
    } catch (...) {           \
      return fmi2Error;       \
    }                         \
  } while (0)

extern "C" {

const char* fmi2GetTypesPlatform(void) {
  return fmi2TypesPlatform;
}
const char* fmi2GetVersion(void) {
  return fmi2Version;
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n,
                               const fmi2String categories[]) {
  LIFELINE_CALL(self(c)->set_debug_logging(on, n, categories));
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions* functions, fmi2Boolean,
                              fmi2Boolean loggingOn) {
  try {
    return Instance::instantiate(instanceName, fmuType, fmuGUID, fmuResourceLocation, functions,
                                 loggingOn);
  } catch (...) {
    return nullptr;
  }
}

void fmi2FreeInstance(fmi2Component c) {
  delete self(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
  LIFELINE_CALL(
      self(c)->setup_experiment(toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime));
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
  LIFELINE_CALL(self(c)->enter_initialization_mode());
}
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  LIFELINE_CALL(self(c)->exit_initialization_mode());
}
fmi2Status fmi2Terminate(fmi2Component c) {
  LIFELINE_CALL(self(c)->terminate());
}
fmi2Status fmi2Reset(fmi2Component c) {
  LIFELINE_CALL(self(c)->reset());
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
  LIFELINE_CALL(self(c)->get_real(vr, n, v));
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                          fmi2Integer v[]) {
  LIFELINE_CALL(self(c)->get_integer(vr, n, v));
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                          fmi2Boolean v[]) {
  LIFELINE_CALL(self(c)->get_boolean(vr, n, v));
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
  LIFELINE_CALL(self(c)->get_string(vr, n, v));
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                       const fmi2Real v[]) {
  LIFELINE_CALL(self(c)->set_real(vr, n, v));
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                          const fmi2Integer v[]) {
  LIFELINE_CALL(self(c)->set_integer(vr, n, v));
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                          const fmi2Boolean v[]) {
  LIFELINE_CALL(self(c)->set_boolean(vr, n, v));
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                         const fmi2String v[]) {
  LIFELINE_CALL(self(c)->set_string(vr, n, v));
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* s) {
  LIFELINE_CALL(self(c)->get_fmu_state(s));
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) {
  LIFELINE_CALL(self(c)->set_fmu_state(s));
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* s) {
  LIFELINE_CALL(self(c)->free_fmu_state(s));
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t* size) {
  LIFELINE_CALL(self(c)->serialized_size(s, size));
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte out[], size_t size) {
  LIFELINE_CALL(self(c)->serialize(s, out, size));
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte in[], size_t size,
                                   fmi2FMUstate* s) {
  LIFELINE_CALL(self(c)->deserialize(in, size, s));
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference[], size_t,
                                        const fmi2ValueReference[], size_t, const fmi2Real[],
                                        fmi2Real[]) {
  LIFELINE_CALL(self(c)->unsupported("fmi2GetDirectionalDerivative",
                                     "not provided (providesDirectionalDerivative=false)"));
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t,
                                       const fmi2Integer[], const fmi2Real[]) {
  LIFELINE_CALL(
      self(c)->unsupported("fmi2SetRealInputDerivatives",
                           "inputs are held constant over a step (canInterpolateInputs=false)"));
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t,
                                        const fmi2Integer[], fmi2Real[]) {
  LIFELINE_CALL(self(c)->unsupported("fmi2GetRealOutputDerivatives",
                                     "not provided (maxOutputDerivativeOrder=0)"));
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetPrior) {
  LIFELINE_CALL(self(c)->do_step(t, h, noSetPrior));
}
fmi2Status fmi2CancelStep(fmi2Component c) {
  LIFELINE_CALL(self(c)->unsupported(
      "fmi2CancelStep", "doStep is synchronous and never pending (canRunAsynchronuously=false)"));
}
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status* v) {
  LIFELINE_CALL(self(c)->get_status(s, v));
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* v) {
  LIFELINE_CALL(self(c)->get_real_status(s, v));
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer* v) {
  LIFELINE_CALL(self(c)->get_integer_status(s, v));
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* v) {
  LIFELINE_CALL(self(c)->get_boolean_status(s, v));
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String* v) {
  LIFELINE_CALL(self(c)->get_string_status(s, v));
}

}  // extern "C"
