/* error_at: x = time; fmi2DoStep logs "the model broke: ..." and returns fmi2Error once
 * t >= t_error. Before that, steps from t >= t_warning return fmi2Warning with a logged reason
 * (t_warning is 1e300 unless set: no warnings). */
#include "raw_fmu.h"

enum { VR_X = 0, VR_T_ERROR = 1, VR_T_WARNING = 2 };

typedef struct {
  double t_error, t_warning;
} Data;

static void reset(void* data) {
  Data* d = (Data*)data;
  d->t_error = 0.5;
  d->t_warning = 1e300;
}

static fmi2Status get(RawFmu* f, char type, fmi2ValueReference vr, void* value) {
  const Data* d = (const Data*)f->data;
  const double* reals[] = {&f->time, &d->t_error, &d->t_warning}; /* VR_X, VR_T_ERROR, ... */
  return raw_get_real(f, type, vr, value, reals, 3);
}

static fmi2Status set(RawFmu* f, char type, fmi2ValueReference vr, const void* value) {
  Data* d = (Data*)f->data;
  if (type != 'r') return raw_unknown_vr(f, type, vr);
  if (vr == VR_X) return raw_not_settable(f, "x", "it is an output");
  if (vr != VR_T_ERROR && vr != VR_T_WARNING) return raw_unknown_vr(f, type, vr);
  if (f->state != RAW_INSTANTIATED && f->state != RAW_INIT_MODE)
    return raw_not_settable(f, vr == VR_T_ERROR ? "t_error" : "t_warning",
                            "it is a fixed parameter");
  if (vr == VR_T_ERROR)
    d->t_error = *(const fmi2Real*)value;
  else
    d->t_warning = *(const fmi2Real*)value;
  return fmi2OK;
}

static fmi2Status do_step(RawFmu* f, double t, double h) {
  const Data* d = (const Data*)f->data;
  (void)h;
  if (t >= d->t_error) {
    raw_log(f, fmi2Error, "logStatusError", "the model broke: t=%g reached t_error=%g", t,
            d->t_error);
    return fmi2Error;
  }
  if (t >= d->t_warning) {
    raw_log(f, fmi2Warning, "logStatusWarning", "t=%g is close to t_error=%g", t, d->t_error);
    return fmi2Warning;
  }
  return fmi2OK;
}

const RawModel raw_model = {
    "{6f0ac2d4-51b4-4c8e-9a57-0d1c2e3f4a04}", sizeof(Data), 0, reset, 0, get, set, do_step};
