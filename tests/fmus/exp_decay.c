/* exp_decay: x' = -k x, x(t0) = x0. Each step multiplies by exp(-k h), the exact solution, so
 * the result is the closed form x0 exp(-k (t - t0)) up to rounding. Supports FMU states. */
#include <math.h>

#include "raw_fmu.h"

enum { VR_X = 0, VR_K = 1, VR_X0 = 2 };

typedef struct {
  double k, x0, x;
} Data;

static void reset(void* data) {
  Data* d = (Data*)data;
  d->k = 1.0;
  d->x0 = 1.0;
  d->x = 1.0;
}

static void exit_initialization(RawFmu* f) {
  Data* d = (Data*)f->data;
  d->x = d->x0;
}

static fmi2Status get(RawFmu* f, char type, fmi2ValueReference vr, void* value) {
  const Data* d = (const Data*)f->data;
  /* VR_X, VR_K, VR_X0; x is x0 until initialisation ends */
  const double* reals[] = {f->state == RAW_INIT_MODE ? &d->x0 : &d->x, &d->k, &d->x0};
  return raw_get_real(f, type, vr, value, reals, 3);
}

static fmi2Status set(RawFmu* f, char type, fmi2ValueReference vr, const void* value) {
  Data* d = (Data*)f->data;
  double v;
  if (type != 'r') return raw_unknown_vr(f, type, vr);
  v = *(const fmi2Real*)value;
  switch (vr) {
    case VR_X:
      return raw_not_settable(f, "x", "it is an output");
    case VR_K:
    case VR_X0:
      if (f->state != RAW_INSTANTIATED && f->state != RAW_INIT_MODE)
        return raw_not_settable(f, vr == VR_K ? "k" : "x0",
                                "a fixed parameter is set before initialisation ends");
      if (vr == VR_K)
        d->k = v;
      else
        d->x0 = v;
      return fmi2OK;
  }
  return raw_unknown_vr(f, type, vr);
}

static fmi2Status do_step(RawFmu* f, double t, double h) {
  Data* d = (Data*)f->data;
  (void)t;
  d->x *= exp(-d->k * h);
  return fmi2OK;
}

const RawModel raw_model = {"{6f0ac2d4-51b4-4c8e-9a57-0d1c2e3f4a01}",
                            sizeof(Data),
                            1,
                            reset,
                            exit_initialization,
                            get,
                            set,
                            do_step};
