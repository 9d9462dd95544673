/* Test FMUs standing in for third-party ones: plain C against fmi2.h, each with a hand-written
 * modelDescription.xml. raw_fmu.c holds the FMI glue they share (the 34 exported functions,
 * a basic state machine, logging, status queries, optional FMU states); each model file only
 * defines `raw_model`: its data, start values, get/set per value reference and its step. */
#ifndef LIFELINE_TESTS_RAW_FMU_H
#define LIFELINE_TESTS_RAW_FMU_H

#include "fmi2.h"

typedef enum {
  RAW_INSTANTIATED = 1 << 0,
  RAW_INIT_MODE = 1 << 1,
  RAW_STEP_COMPLETE = 1 << 2,
  RAW_STEP_FAILED = 1 << 3,
  RAW_TERMINATED = 1 << 4,
  RAW_ERROR = 1 << 5
} RawState;

typedef struct {
  const fmi2CallbackFunctions* functions; /* kept, as the standard allows */
  char* name;
  int logging_on;
  RawState state;
  double time; /* the current communication point (the last successful time) */
  int terminated_by_model;
  void* data; /* raw_model.data_size bytes, plain data (copied for FMU states) */
} RawFmu;

/* Type letters as in FMI log messages: 'r' Real, 'i' Integer, 'b' Boolean, 's' String. Values
 * point at fmi2Real, fmi2Integer, fmi2Boolean or fmi2String. */
typedef struct {
  const char* guid;
  unsigned long data_size;
  int can_get_and_set_state;
  void (*reset)(void* data); /* start values */
  void (*exit_initialization)(RawFmu* f);
  fmi2Status (*get)(RawFmu* f, char type, fmi2ValueReference vr, void* value);
  fmi2Status (*set)(RawFmu* f, char type, fmi2ValueReference vr, const void* value);
  fmi2Status (*do_step)(RawFmu* f, double t, double h);
} RawModel;

extern const RawModel raw_model;

/* Logs through the importer's logger (OK-status messages only with logging on). */
void raw_log(RawFmu* f, fmi2Status status, const char* category, const char* format, ...)
    __attribute__((format(printf, 4, 5)));

/* For the models' get/set: the common complaints. */
fmi2Status raw_unknown_vr(RawFmu* f, char type, fmi2ValueReference vr);
fmi2Status raw_not_settable(RawFmu* f, const char* name, const char* why);

/* A model of Reals only: *value = *reals[vr] for vr < count. */
fmi2Status raw_get_real(RawFmu* f, char type, fmi2ValueReference vr, void* value,
                        const double* const* reals, unsigned count);

/* Models that misbehave from a time on (hang_at, crash_at): x = time at value reference 0,
 * the trigger time at 1, a fixed Real parameter called `name` (start 0.5), the model's data
 * (data_size sizeof(double)). */
void raw_reset_trigger(void* data);
double raw_trigger(const RawFmu* f);
fmi2Status raw_get_trigger(RawFmu* f, char type, fmi2ValueReference vr, void* value);
fmi2Status raw_set_trigger(RawFmu* f, char type, fmi2ValueReference vr, const void* value,
                           const char* name);

#endif
