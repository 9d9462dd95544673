/* discard_at: x = time; fmi2DoStep returns fmi2Discard once t >= t_discard, and then (if the
 * parameter `terminate` is true) reports fmi2Terminated = true. */
#include "raw_fmu.h"

enum { VR_X = 0, VR_T_DISCARD = 1, VR_TERMINATE = 2 };

typedef struct {
  double t_discard;
  int terminate;
} Data;

static void reset(void* data) {
  Data* d = (Data*)data;
  d->t_discard = 0.5;
  d->terminate = fmi2True;
}

static fmi2Status get(RawFmu* f, char type, fmi2ValueReference vr, void* value) {
  const Data* d = (const Data*)f->data;
  if (type == 'r' && vr == VR_X) {
    *(fmi2Real*)value = f->time;
    return fmi2OK;
  }
  if (type == 'r' && vr == VR_T_DISCARD) {
    *(fmi2Real*)value = d->t_discard;
    return fmi2OK;
  }
  if (type == 'b' && vr == VR_TERMINATE) {
    *(fmi2Boolean*)value = d->terminate;
    return fmi2OK;
  }
  return raw_unknown_vr(f, type, vr);
}

static fmi2Status set(RawFmu* f, char type, fmi2ValueReference vr, const void* value) {
  Data* d = (Data*)f->data;
  int before_end = f->state == RAW_INSTANTIATED || f->state == RAW_INIT_MODE;
  if (type == 'r' && vr == VR_X) return raw_not_settable(f, "x", "it is an output");
  if (type == 'r' && vr == VR_T_DISCARD) {
    if (!before_end) return raw_not_settable(f, "t_discard", "it is a fixed parameter");
    d->t_discard = *(const fmi2Real*)value;
    return fmi2OK;
  }
  if (type == 'b' && vr == VR_TERMINATE) {
    if (!before_end) return raw_not_settable(f, "terminate", "it is a fixed parameter");
    d->terminate = *(const fmi2Boolean*)value ? fmi2True : fmi2False;
    return fmi2OK;
  }
  return raw_unknown_vr(f, type, vr);
}

static fmi2Status do_step(RawFmu* f, double t, double h) {
  const Data* d = (const Data*)f->data;
  (void)h;
  if (t >= d->t_discard) {
    raw_log(f, fmi2Discard, "logStatusDiscard", "t=%g reached t_discard=%g%s", t, d->t_discard,
            d->terminate ? ": the simulation should end here" : "");
    f->terminated_by_model = d->terminate;
    return fmi2Discard;
  }
  return fmi2OK;
}

const RawModel raw_model = {
    "{6f0ac2d4-51b4-4c8e-9a57-0d1c2e3f4a03}", sizeof(Data), 0, reset, 0, get, set, do_step};
