/* missing_functions: a broken FMU. Its library leaves out fmi2SetRealInputDerivatives and
 * fmi2GetRealOutputDerivatives (built with RAW_FMU_OMIT_INTERPOLATION), as an exporter might
 * that skips the functions behind capabilities it lacks. The importer must refuse it and name
 * both. The model itself is x = time. */
#include "raw_fmu.h"

static void reset(void* data) {
  (void)data;
}

static fmi2Status get(RawFmu* f, char type, fmi2ValueReference vr, void* value) {
  if (type != 'r' || vr != 0) return raw_unknown_vr(f, type, vr);
  *(fmi2Real*)value = f->time;
  return fmi2OK;
}

static fmi2Status set(RawFmu* f, char type, fmi2ValueReference vr, const void* value) {
  (void)value;
  return raw_unknown_vr(f, type, vr);
}

static fmi2Status do_step(RawFmu* f, double t, double h) {
  (void)f;
  (void)t;
  (void)h;
  return fmi2OK;
}

const RawModel raw_model = {
    "{6f0ac2d4-51b4-4c8e-9a57-0d1c2e3f4a05}", 1, 0, reset, 0, get, set, do_step};
