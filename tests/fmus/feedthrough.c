/* feedthrough: one input and one output of each type, y = u with direct feedthrough (an
 * output read after setting the input, without a step, already has the new value). */
#include <string.h>

#include "raw_fmu.h"

enum {
  VR_U_REAL = 0,
  VR_U_INTEGER = 1,
  VR_U_BOOLEAN = 2,
  VR_U_STRING = 3,
  VR_Y_REAL = 4,
  VR_Y_INTEGER = 5,
  VR_Y_BOOLEAN = 6,
  VR_Y_STRING = 7
};

typedef struct {
  double u_real;
  int u_integer, u_boolean;
  char u_string[1024];
} Data;

static void reset(void* data) {
  Data* d = (Data*)data;
  d->u_real = 0;
  d->u_integer = 0;
  d->u_boolean = fmi2False;
  d->u_string[0] = '\0';
}

static fmi2Status get(RawFmu* f, char type, fmi2ValueReference vr, void* value) {
  const Data* d = (const Data*)f->data;
  switch (type) {
    case 'r':
      if (vr != VR_U_REAL && vr != VR_Y_REAL) break;
      *(fmi2Real*)value = d->u_real;
      return fmi2OK;
    case 'i':
      if (vr != VR_U_INTEGER && vr != VR_Y_INTEGER) break;
      *(fmi2Integer*)value = d->u_integer;
      return fmi2OK;
    case 'b':
      if (vr != VR_U_BOOLEAN && vr != VR_Y_BOOLEAN) break;
      *(fmi2Boolean*)value = d->u_boolean;
      return fmi2OK;
    case 's':
      if (vr != VR_U_STRING && vr != VR_Y_STRING) break;
      *(fmi2String*)value = d->u_string;
      return fmi2OK;
  }
  return raw_unknown_vr(f, type, vr);
}

static fmi2Status set(RawFmu* f, char type, fmi2ValueReference vr, const void* value) {
  Data* d = (Data*)f->data;
  const char* s;
  if ((type == 'r' && vr == VR_Y_REAL) || (type == 'i' && vr == VR_Y_INTEGER) ||
      (type == 'b' && vr == VR_Y_BOOLEAN) || (type == 's' && vr == VR_Y_STRING)) {
    /* Named the FMI way (#<type><vr>#), for the importer to replace with the name. */
    raw_log(f, fmi2Error, "logStatusError", "variable #%c%u# is an output and cannot be set", type,
            vr);
    return fmi2Error;
  }
  switch (type) {
    case 'r':
      if (vr != VR_U_REAL) break;
      d->u_real = *(const fmi2Real*)value;
      return fmi2OK;
    case 'i':
      if (vr != VR_U_INTEGER) break;
      d->u_integer = *(const fmi2Integer*)value;
      return fmi2OK;
    case 'b':
      if (vr != VR_U_BOOLEAN) break;
      d->u_boolean = *(const fmi2Boolean*)value ? fmi2True : fmi2False;
      return fmi2OK;
    case 's':
      if (vr != VR_U_STRING) break;
      s = *(const fmi2String*)value;
      if (!s) return raw_not_settable(f, "u_string", "NULL is not a string");
      if (strlen(s) >= sizeof d->u_string)
        return raw_not_settable(f, "u_string", "longer than 1023 bytes");
      strcpy(d->u_string, s);
      return fmi2OK;
  }
  return raw_unknown_vr(f, type, vr);
}

static fmi2Status do_step(RawFmu* f, double t, double h) {
  (void)f;
  (void)t;
  (void)h;
  return fmi2OK;
}

const RawModel raw_model = {
    "{6f0ac2d4-51b4-4c8e-9a57-0d1c2e3f4a02}", sizeof(Data), 0, reset, 0, get, set, do_step};
