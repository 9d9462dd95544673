/* crash_at: x = time; the step that starts at t >= t_crash crashes the process with SIGSEGV
 * (a model with a wild pointer). Its first step logs a warning, the last words a master must
 * still see. In process it takes the master down; on a node, only that node. */
#include <signal.h>

#include "raw_fmu.h"

static fmi2Status set(RawFmu* f, char type, fmi2ValueReference vr, const void* value) {
  return raw_set_trigger(f, type, vr, value, "t_crash");
}

static fmi2Status do_step(RawFmu* f, double t, double h) {
  (void)h;
  if (t == 0) raw_log(f, fmi2Warning, "logStatusWarning", "armed: crashes at t=%g", raw_trigger(f));
  if (t < raw_trigger(f)) return fmi2OK;
  raise(SIGSEGV); /* as a wild pointer would, without undefined behaviour */
  return fmi2Error;
}

const RawModel raw_model = {"{7a1bd3e5-62c5-4d9f-8b68-1e2d3f4a5b07}",
                            sizeof(double),
                            0,
                            raw_reset_trigger,
                            0,
                            raw_get_trigger,
                            set,
                            do_step};
