/* hang_at: x = time; fmi2DoStep never returns once t >= t_hang (a model stuck in a loop): it
 * sleeps 10 ms at a time. A distributed master gives the node up after its step timeout and
 * kills the process; in process this FMU hangs the master (nothing can interrupt a call).
 * So that a forgotten process cannot linger forever, the step gives up after 300 s and
 * returns fmi2Error. */
#define _POSIX_C_SOURCE 200809L

#include <time.h>

#include "raw_fmu.h"

static fmi2Status set(RawFmu* f, char type, fmi2ValueReference vr, const void* value) {
  return raw_set_trigger(f, type, vr, value, "t_hang");
}

static fmi2Status do_step(RawFmu* f, double t, double h) {
  (void)h;
  if (t < raw_trigger(f)) return fmi2OK;
  const struct timespec tick = {0, 10 * 1000 * 1000};
  for (int i = 0; i < 300 * 100; ++i) nanosleep(&tick, 0);
  raw_log(f, fmi2Error, "logStatusError", "hung for 300 s at t=%g (t_hang=%g); giving up", t,
          raw_trigger(f));
  return fmi2Error;
}

const RawModel raw_model = {"{6f0ac2d4-51b4-4c8e-9a57-0d1c2e3f4a06}",
                            sizeof(double),
                            0,
                            raw_reset_trigger,
                            0,
                            raw_get_trigger,
                            set,
                            do_step};
