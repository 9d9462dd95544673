/* The FMI 2.0 co-simulation glue shared by the test FMUs (see raw_fmu.h). */
#ifndef LIFELINE_FMI2_EXPORT
#define LIFELINE_FMI2_EXPORT
#endif
#include "raw_fmu.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#define ANY_STATE                                                                            \
  (RAW_INSTANTIATED | RAW_INIT_MODE | RAW_STEP_COMPLETE | RAW_STEP_FAILED | RAW_TERMINATED | \
   RAW_ERROR)
#define READABLE (RAW_INIT_MODE | RAW_STEP_COMPLETE | RAW_STEP_FAILED | RAW_TERMINATED)
#define WRITABLE (RAW_INSTANTIATED | RAW_INIT_MODE | RAW_STEP_COMPLETE)
#define WITH_STATE \
  (RAW_INSTANTIATED | RAW_INIT_MODE | RAW_STEP_COMPLETE | RAW_STEP_FAILED | RAW_TERMINATED)

void raw_log(RawFmu* f, fmi2Status status, const char* category, const char* format, ...) {
  char text[1024];
  va_list args;
  if (!f || !f->functions || !f->functions->logger) return;
  if (status == fmi2OK && !f->logging_on) return;
  va_start(args, format);
  vsnprintf(text, sizeof text, format, args);
  va_end(args);
  f->functions->logger(f->functions->componentEnvironment, f->name, status, category, "%s", text);
}

static const char* type_name(char type) {
  switch (type) {
    case 'r':
      return "Real";
    case 'i':
      return "Integer";
    case 'b':
      return "Boolean";
    default:
      return "String";
  }
}

fmi2Status raw_unknown_vr(RawFmu* f, char type, fmi2ValueReference vr) {
  raw_log(f, fmi2Error, "logStatusError", "there is no %s variable with value reference %u",
          type_name(type), vr);
  return fmi2Error;
}

fmi2Status raw_not_settable(RawFmu* f, const char* name, const char* why) {
  raw_log(f, fmi2Error, "logStatusError", "variable %s cannot be set: %s", name, why);
  return fmi2Error;
}

static const char* state_name(RawState s) {
  switch (s) {
    case RAW_INSTANTIATED:
      return "instantiated";
    case RAW_INIT_MODE:
      return "initializationMode";
    case RAW_STEP_COMPLETE:
      return "stepComplete";
    case RAW_STEP_FAILED:
      return "stepFailed";
    case RAW_TERMINATED:
      return "terminated";
    case RAW_ERROR:
      return "error";
  }
  return "?";
}

/* The state machine: is `function` allowed now? */
static int allowed(RawFmu* f, const char* function, int states) {
  if (!f) return 0;
  if (f->state & states) return 1;
  raw_log(f, fmi2Error, "logStatusError", "%s must not be called in state %s", function,
          state_name(f->state));
  return 0;
}

/* A model's Error puts the instance into the error state. */
static fmi2Status settle(RawFmu* f, fmi2Status s) {
  if (s == fmi2Error || s == fmi2Fatal) f->state = RAW_ERROR;
  return s;
}

static fmi2Status unsupported(fmi2Component c, const char* function, const char* why) {
  raw_log((RawFmu*)c, fmi2Error, "logStatusError", "%s is not supported: %s", function, why);
  return fmi2Error;
}

/* ---- common functions ---------------------------------------------------------------- */

const char* fmi2GetTypesPlatform(void) {
  return fmi2TypesPlatform;
}
const char* fmi2GetVersion(void) {
  return fmi2Version;
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
  RawFmu* f = (RawFmu*)c;
  (void)nCategories;
  (void)categories;
  if (!allowed(f, "fmi2SetDebugLogging", ANY_STATE)) return fmi2Error;
  f->logging_on = loggingOn != fmi2False;
  return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions* functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn) {
  RawFmu probe;
  RawFmu* f;
  (void)visible;
  if (!functions || !functions->logger || !functions->allocateMemory || !functions->freeMemory)
    return NULL;
  memset(&probe, 0, sizeof probe);
  probe.functions = functions;
  probe.name = (char*)(instanceName ? instanceName : "?");
  if (!instanceName || !instanceName[0]) {
    raw_log(&probe, fmi2Error, "logStatusError", "fmi2Instantiate: no instance name");
    return NULL;
  }
  if (fmuType != fmi2CoSimulation) {
    raw_log(&probe, fmi2Error, "logStatusError",
            "fmi2Instantiate: this FMU supports co-simulation only");
    return NULL;
  }
  if (!fmuGUID || strcmp(fmuGUID, raw_model.guid) != 0) {
    raw_log(&probe, fmi2Error, "logStatusError", "fmi2Instantiate: wrong GUID %s (expected %s)",
            fmuGUID ? fmuGUID : "(null)", raw_model.guid);
    return NULL;
  }
  if (!fmuResourceLocation || strncmp(fmuResourceLocation, "file:", 5) != 0) {
    raw_log(&probe, fmi2Error, "logStatusError",
            "fmi2Instantiate: the resource location \"%s\" is not a file: URI",
            fmuResourceLocation ? fmuResourceLocation : "(null)");
    return NULL;
  }
  f = (RawFmu*)functions->allocateMemory(1, sizeof(RawFmu));
  if (!f) return NULL;
  f->functions = functions;
  f->name = (char*)functions->allocateMemory(strlen(instanceName) + 1, 1);
  f->data = functions->allocateMemory(1, raw_model.data_size);
  if (!f->name || !f->data) {
    functions->freeMemory(f->name);
    functions->freeMemory(f->data);
    functions->freeMemory(f);
    return NULL;
  }
  strcpy(f->name, instanceName);
  f->logging_on = loggingOn != fmi2False;
  f->state = RAW_INSTANTIATED;
  raw_model.reset(f->data);
  raw_log(f, fmi2OK, "logEvents", "instantiated, resources at %s", fmuResourceLocation);
  return f;
}

void fmi2FreeInstance(fmi2Component c) {
  RawFmu* f = (RawFmu*)c;
  if (!f) return;
  f->functions->freeMemory(f->data);
  f->functions->freeMemory(f->name);
  f->functions->freeMemory(f);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
  RawFmu* f = (RawFmu*)c;
  (void)toleranceDefined;
  (void)tolerance;
  if (!allowed(f, "fmi2SetupExperiment", RAW_INSTANTIATED)) return fmi2Error;
  if (stopTimeDefined && stopTime < startTime) {
    raw_log(f, fmi2Error, "logStatusError", "fmi2SetupExperiment: stop time %g < start time %g",
            stopTime, startTime);
    return fmi2Error;
  }
  f->time = startTime;
  return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
  RawFmu* f = (RawFmu*)c;
  if (!allowed(f, "fmi2EnterInitializationMode", RAW_INSTANTIATED)) return fmi2Error;
  f->state = RAW_INIT_MODE;
  return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  RawFmu* f = (RawFmu*)c;
  if (!allowed(f, "fmi2ExitInitializationMode", RAW_INIT_MODE)) return fmi2Error;
  if (raw_model.exit_initialization) raw_model.exit_initialization(f);
  f->state = RAW_STEP_COMPLETE;
  return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) {
  RawFmu* f = (RawFmu*)c;
  if (!allowed(f, "fmi2Terminate", RAW_STEP_COMPLETE | RAW_STEP_FAILED)) return fmi2Error;
  f->state = RAW_TERMINATED;
  return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
  RawFmu* f = (RawFmu*)c;
  if (!allowed(f, "fmi2Reset", ANY_STATE)) return fmi2Error;
  raw_model.reset(f->data);
  f->state = RAW_INSTANTIATED;
  f->time = 0;
  f->terminated_by_model = 0;
  return fmi2OK;
}

/* ---- get and set ----------------------------------------------------------------------- */

static fmi2Status get_values(fmi2Component c, const char* function, char type,
                             const fmi2ValueReference vr[], size_t nvr, void* values, size_t size) {
  RawFmu* f = (RawFmu*)c;
  fmi2Status worst = fmi2OK;
  size_t i;
  if (!allowed(f, function, READABLE)) return fmi2Error;
  if (nvr > 0 && (!vr || !values)) {
    raw_log(f, fmi2Error, "logStatusError", "%s: NULL arguments", function);
    return fmi2Error;
  }
  for (i = 0; i < nvr; ++i) {
    fmi2Status s = raw_model.get(f, type, vr[i], (char*)values + i * size);
    if (s > worst) worst = s;
    if (s >= fmi2Error) break;
  }
  return settle(f, worst);
}

static fmi2Status set_values(fmi2Component c, const char* function, char type,
                             const fmi2ValueReference vr[], size_t nvr, const void* values,
                             size_t size) {
  RawFmu* f = (RawFmu*)c;
  fmi2Status worst = fmi2OK;
  size_t i;
  if (!allowed(f, function, WRITABLE)) return fmi2Error;
  if (nvr > 0 && (!vr || !values)) {
    raw_log(f, fmi2Error, "logStatusError", "%s: NULL arguments", function);
    return fmi2Error;
  }
  for (i = 0; i < nvr; ++i) {
    fmi2Status s = raw_model.set(f, type, vr[i], (const char*)values + i * size);
    if (s > worst) worst = s;
    if (s >= fmi2Error) break;
  }
  return settle(f, worst);
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[]) {
  return get_values(c, "fmi2GetReal", 'r', vr, nvr, value, sizeof(fmi2Real));
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[]) {
  return get_values(c, "fmi2GetInteger", 'i', vr, nvr, value, sizeof(fmi2Integer));
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[]) {
  return get_values(c, "fmi2GetBoolean", 'b', vr, nvr, value, sizeof(fmi2Boolean));
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[]) {
  return get_values(c, "fmi2GetString", 's', vr, nvr, value, sizeof(fmi2String));
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[]) {
  return set_values(c, "fmi2SetReal", 'r', vr, nvr, value, sizeof(fmi2Real));
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
  return set_values(c, "fmi2SetInteger", 'i', vr, nvr, value, sizeof(fmi2Integer));
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
  return set_values(c, "fmi2SetBoolean", 'b', vr, nvr, value, sizeof(fmi2Boolean));
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[]) {
  return set_values(c, "fmi2SetString", 's', vr, nvr, value, sizeof(fmi2String));
}

/* ---- FMU states (when the model declares canGetAndSetFMUstate) ------------------------- */

typedef struct {
  RawState state;
  double time;
  int terminated_by_model;
  /* the model's data follows */
} SavedState;

static int state_supported(RawFmu* f, const char* function) {
  if (raw_model.can_get_and_set_state) return 1;
  unsupported(f, function, "canGetAndSetFMUstate is false");
  return 0;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) {
  RawFmu* f = (RawFmu*)c;
  SavedState* s;
  if (!allowed(f, "fmi2GetFMUstate", WITH_STATE) || !state_supported(f, "fmi2GetFMUstate"))
    return fmi2Error;
  if (!FMUstate) return unsupported(c, "fmi2GetFMUstate", "NULL argument");
  s = (SavedState*)*FMUstate;
  if (!s)
    s = (SavedState*)f->functions->allocateMemory(1, sizeof(SavedState) + raw_model.data_size);
  if (!s) return fmi2Error;
  s->state = f->state;
  s->time = f->time;
  s->terminated_by_model = f->terminated_by_model;
  memcpy(s + 1, f->data, raw_model.data_size);
  *FMUstate = s;
  return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
  RawFmu* f = (RawFmu*)c;
  const SavedState* s = (const SavedState*)FMUstate;
  if (!allowed(f, "fmi2SetFMUstate", WITH_STATE | RAW_ERROR) ||
      !state_supported(f, "fmi2SetFMUstate"))
    return fmi2Error;
  if (!s) return unsupported(c, "fmi2SetFMUstate", "NULL state");
  f->state = s->state;
  f->time = s->time;
  f->terminated_by_model = s->terminated_by_model;
  memcpy(f->data, s + 1, raw_model.data_size);
  return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) {
  RawFmu* f = (RawFmu*)c;
  if (!allowed(f, "fmi2FreeFMUstate", ANY_STATE) || !state_supported(f, "fmi2FreeFMUstate"))
    return fmi2Error;
  if (FMUstate) {
    f->functions->freeMemory(*FMUstate);
    *FMUstate = NULL;
  }
  return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t* size) {
  (void)FMUstate;
  (void)size;
  return unsupported(c, "fmi2SerializedFMUstateSize", "canSerializeFMUstate is false");
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[],
                                 size_t size) {
  (void)FMUstate;
  (void)serializedState;
  (void)size;
  return unsupported(c, "fmi2SerializeFMUstate", "canSerializeFMUstate is false");
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate* FMUstate) {
  (void)serializedState;
  (void)size;
  (void)FMUstate;
  return unsupported(c, "fmi2DeSerializeFMUstate", "canSerializeFMUstate is false");
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[]) {
  (void)vUnknown_ref;
  (void)nUnknown;
  (void)vKnown_ref;
  (void)nKnown;
  (void)dvKnown;
  (void)dvUnknown;
  return unsupported(c, "fmi2GetDirectionalDerivative", "providesDirectionalDerivative is false");
}

/* ---- co-simulation ---------------------------------------------------------------------- */

#ifndef RAW_FMU_OMIT_INTERPOLATION /* for missing_functions: forgets these two */
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
  (void)vr;
  (void)nvr;
  (void)order;
  (void)value;
  return unsupported(c, "fmi2SetRealInputDerivatives", "canInterpolateInputs is false");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
  (void)vr;
  (void)nvr;
  (void)order;
  (void)value;
  return unsupported(c, "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder is 0");
}
#endif

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
  RawFmu* f = (RawFmu*)c;
  fmi2Status s;
  double t = currentCommunicationPoint, h = communicationStepSize;
  (void)noSetFMUStatePriorToCurrentPoint;
  if (!allowed(f, "fmi2DoStep", RAW_STEP_COMPLETE)) return fmi2Error;
  if (!(h > 0)) {
    raw_log(f, fmi2Error, "logStatusError", "fmi2DoStep: the step size %g is not positive", h);
    return settle(f, fmi2Error);
  }
  if (fabs(t - f->time) > 1e-9 * (1.0 + fabs(t))) {
    raw_log(f, fmi2Error, "logStatusError",
            "fmi2DoStep: the communication point %.17g is not the FMU's time %.17g", t, f->time);
    return settle(f, fmi2Error);
  }
  s = raw_model.do_step(f, t, h);
  if (s == fmi2OK || s == fmi2Warning) {
    f->time = t + h;
  } else if (s == fmi2Discard) {
    f->state = RAW_STEP_FAILED;
  }
  return settle(f, s);
}

fmi2Status fmi2CancelStep(fmi2Component c) {
  return unsupported(c, "fmi2CancelStep", "fmi2DoStep never returns fmi2Pending");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status* value) {
  RawFmu* f = (RawFmu*)c;
  (void)s;
  (void)value;
  if (!allowed(f, "fmi2GetStatus", RAW_STEP_COMPLETE | RAW_STEP_FAILED | RAW_TERMINATED))
    return fmi2Error;
  return fmi2Discard; /* no asynchronous step: nothing to report */
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value) {
  RawFmu* f = (RawFmu*)c;
  if (!allowed(f, "fmi2GetRealStatus", RAW_STEP_COMPLETE | RAW_STEP_FAILED | RAW_TERMINATED))
    return fmi2Error;
  if (s != fmi2LastSuccessfulTime || !value) return fmi2Discard;
  *value = f->time;
  return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer* value) {
  RawFmu* f = (RawFmu*)c;
  (void)s;
  (void)value;
  if (!allowed(f, "fmi2GetIntegerStatus", RAW_STEP_COMPLETE | RAW_STEP_FAILED | RAW_TERMINATED))
    return fmi2Error;
  return fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value) {
  RawFmu* f = (RawFmu*)c;
  if (!allowed(f, "fmi2GetBooleanStatus", RAW_STEP_COMPLETE | RAW_STEP_FAILED | RAW_TERMINATED))
    return fmi2Error;
  if (s != fmi2Terminated || !value) return fmi2Discard;
  *value = f->terminated_by_model ? fmi2True : fmi2False;
  return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String* value) {
  RawFmu* f = (RawFmu*)c;
  (void)s;
  (void)value;
  if (!allowed(f, "fmi2GetStringStatus", RAW_STEP_COMPLETE | RAW_STEP_FAILED | RAW_TERMINATED))
    return fmi2Error;
  return fmi2Discard;
}

fmi2Status raw_get_real(RawFmu* f, char type, fmi2ValueReference vr, void* value,
                        const double* const* reals, unsigned count) {
  if (type != 'r' || vr >= count) return raw_unknown_vr(f, type, vr);
  *(fmi2Real*)value = *reals[vr];
  return fmi2OK;
}

void raw_reset_trigger(void* data) {
  *(double*)data = 0.5;
}

double raw_trigger(const RawFmu* f) {
  return *(const double*)f->data;
}

fmi2Status raw_get_trigger(RawFmu* f, char type, fmi2ValueReference vr, void* value) {
  if (type != 'r' || vr > 1) return raw_unknown_vr(f, type, vr);
  *(fmi2Real*)value = vr == 0 ? f->time : *(const double*)f->data;
  return fmi2OK;
}

fmi2Status raw_set_trigger(RawFmu* f, char type, fmi2ValueReference vr, const void* value,
                           const char* name) {
  if (type != 'r' || vr > 1) return raw_unknown_vr(f, type, vr);
  if (vr == 0) return raw_not_settable(f, "x", "it is an output");
  if (f->state != RAW_INSTANTIATED && f->state != RAW_INIT_MODE)
    return raw_not_settable(f, name, "it is a fixed parameter");
  *(double*)f->data = *(const fmi2Real*)value;
  return fmi2OK;
}
