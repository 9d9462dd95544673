/* The FMI 2.0 co-simulation interface, declared by Lifeline from the FMI 2.0.4 specification
 * (sections 2.1 and 4): platform types, status codes, the callback struct, and one function
 * type per API function. The names and signatures are the standard's, so an FMU built from
 * this header is callable by any FMI 2.0 importer and any FMI 2.0 FMU is callable through it.
 *
 * Exporters define LIFELINE_FMI2_EXPORT before including it to get the function prototypes.
 * Importers use the fmi2XxxTYPE function types to hold what dlsym returns. */
#ifndef LIFELINE_FMI2_H
#define LIFELINE_FMI2_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* 2.1.2 Platform dependent types, the "default" platform. */
#define fmi2TypesPlatform "default"
#define fmi2Version "2.0"

typedef void* fmi2Component;
typedef void* fmi2ComponentEnvironment;
typedef void* fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char* fmi2String;
typedef char fmi2Byte;

#define fmi2True 1
#define fmi2False 0

/* 2.1.3 Status returned by functions. */
typedef enum {
  fmi2OK = 0,
  fmi2Warning = 1,
  fmi2Discard = 2,
  fmi2Error = 3,
  fmi2Fatal = 4,
  fmi2Pending = 5
} fmi2Status;

typedef enum { fmi2ModelExchange = 0, fmi2CoSimulation = 1 } fmi2Type;

/* 4.2.3 Status kinds for fmi2Get*Status. */
typedef enum {
  fmi2DoStepStatus = 0,
  fmi2PendingStatus = 1,
  fmi2LastSuccessfulTime = 2,
  fmi2Terminated = 3
} fmi2StatusKind;

/* 2.1.5 Callbacks: the environment's logger and memory manager, in the standard's order. */
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment componentEnvironment,
                                   fmi2String instanceName, fmi2Status status, fmi2String category,
                                   fmi2String message, ...);
typedef void* (*fmi2CallbackAllocateMemory)(size_t nobj, size_t size);
typedef void (*fmi2CallbackFreeMemory)(void* obj);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment componentEnvironment, fmi2Status status);

typedef struct {
  const fmi2CallbackLogger logger;
  const fmi2CallbackAllocateMemory allocateMemory;
  const fmi2CallbackFreeMemory freeMemory;
  const fmi2StepFinished stepFinished;
  const fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

/* Function types: common functions (2.1), then co-simulation functions (4.2). */
typedef const char* fmi2GetTypesPlatformTYPE(void);
typedef const char* fmi2GetVersionTYPE(void);
typedef fmi2Status fmi2SetDebugLoggingTYPE(fmi2Component, fmi2Boolean loggingOn, size_t nCategories,
                                           const fmi2String categories[]);
typedef fmi2Component fmi2InstantiateTYPE(fmi2String instanceName, fmi2Type fmuType,
                                          fmi2String fmuGUID, fmi2String fmuResourceLocation,
                                          const fmi2CallbackFunctions* functions,
                                          fmi2Boolean visible, fmi2Boolean loggingOn);
typedef void fmi2FreeInstanceTYPE(fmi2Component);
typedef fmi2Status fmi2SetupExperimentTYPE(fmi2Component, fmi2Boolean toleranceDefined,
                                           fmi2Real tolerance, fmi2Real startTime,
                                           fmi2Boolean stopTimeDefined, fmi2Real stopTime);
typedef fmi2Status fmi2EnterInitializationModeTYPE(fmi2Component);
typedef fmi2Status fmi2ExitInitializationModeTYPE(fmi2Component);
typedef fmi2Status fmi2TerminateTYPE(fmi2Component);
typedef fmi2Status fmi2ResetTYPE(fmi2Component);
typedef fmi2Status fmi2GetRealTYPE(fmi2Component, const fmi2ValueReference vr[], size_t nvr,
                                   fmi2Real value[]);
typedef fmi2Status fmi2GetIntegerTYPE(fmi2Component, const fmi2ValueReference vr[], size_t nvr,
                                      fmi2Integer value[]);
typedef fmi2Status fmi2GetBooleanTYPE(fmi2Component, const fmi2ValueReference vr[], size_t nvr,
                                      fmi2Boolean value[]);
typedef fmi2Status fmi2GetStringTYPE(fmi2Component, const fmi2ValueReference vr[], size_t nvr,
                                     fmi2String value[]);
typedef fmi2Status fmi2SetRealTYPE(fmi2Component, const fmi2ValueReference vr[], size_t nvr,
                                   const fmi2Real value[]);
typedef fmi2Status fmi2SetIntegerTYPE(fmi2Component, const fmi2ValueReference vr[], size_t nvr,
                                      const fmi2Integer value[]);
typedef fmi2Status fmi2SetBooleanTYPE(fmi2Component, const fmi2ValueReference vr[], size_t nvr,
                                      const fmi2Boolean value[]);
typedef fmi2Status fmi2SetStringTYPE(fmi2Component, const fmi2ValueReference vr[], size_t nvr,
                                     const fmi2String value[]);
typedef fmi2Status fmi2GetFMUstateTYPE(fmi2Component, fmi2FMUstate* FMUstate);
typedef fmi2Status fmi2SetFMUstateTYPE(fmi2Component, fmi2FMUstate FMUstate);
typedef fmi2Status fmi2FreeFMUstateTYPE(fmi2Component, fmi2FMUstate* FMUstate);
typedef fmi2Status fmi2SerializedFMUstateSizeTYPE(fmi2Component, fmi2FMUstate FMUstate,
                                                  size_t* size);
typedef fmi2Status fmi2SerializeFMUstateTYPE(fmi2Component, fmi2FMUstate FMUstate,
                                             fmi2Byte serializedState[], size_t size);
typedef fmi2Status fmi2DeSerializeFMUstateTYPE(fmi2Component, const fmi2Byte serializedState[],
                                               size_t size, fmi2FMUstate* FMUstate);
typedef fmi2Status fmi2GetDirectionalDerivativeTYPE(fmi2Component,
                                                    const fmi2ValueReference vUnknown_ref[],
                                                    size_t nUnknown,
                                                    const fmi2ValueReference vKnown_ref[],
                                                    size_t nKnown, const fmi2Real dvKnown[],
                                                    fmi2Real dvUnknown[]);

typedef fmi2Status fmi2SetRealInputDerivativesTYPE(fmi2Component, const fmi2ValueReference vr[],
                                                   size_t nvr, const fmi2Integer order[],
                                                   const fmi2Real value[]);
typedef fmi2Status fmi2GetRealOutputDerivativesTYPE(fmi2Component, const fmi2ValueReference vr[],
                                                    size_t nvr, const fmi2Integer order[],
                                                    fmi2Real value[]);
typedef fmi2Status fmi2DoStepTYPE(fmi2Component, fmi2Real currentCommunicationPoint,
                                  fmi2Real communicationStepSize,
                                  fmi2Boolean noSetFMUStatePriorToCurrentPoint);
typedef fmi2Status fmi2CancelStepTYPE(fmi2Component);
typedef fmi2Status fmi2GetStatusTYPE(fmi2Component, const fmi2StatusKind s, fmi2Status* value);
typedef fmi2Status fmi2GetRealStatusTYPE(fmi2Component, const fmi2StatusKind s, fmi2Real* value);
typedef fmi2Status fmi2GetIntegerStatusTYPE(fmi2Component, const fmi2StatusKind s,
                                            fmi2Integer* value);
typedef fmi2Status fmi2GetBooleanStatusTYPE(fmi2Component, const fmi2StatusKind s,
                                            fmi2Boolean* value);
typedef fmi2Status fmi2GetStringStatusTYPE(fmi2Component, const fmi2StatusKind s,
                                           fmi2String* value);

/* The 34 functions a co-simulation FMU exports, as an X-macro: X(name). Importers resolve
 * exactly this list; exporters define exactly this list. */
#define LIFELINE_FMI2_CS_FUNCTIONS(X) \
  X(fmi2GetTypesPlatform)             \
  X(fmi2GetVersion)                   \
  X(fmi2SetDebugLogging)              \
  X(fmi2Instantiate)                  \
  X(fmi2FreeInstance)                 \
  X(fmi2SetupExperiment)              \
  X(fmi2EnterInitializationMode)      \
  X(fmi2ExitInitializationMode)       \
  X(fmi2Terminate)                    \
  X(fmi2Reset)                        \
  X(fmi2GetReal)                      \
  X(fmi2GetInteger)                   \
  X(fmi2GetBoolean)                   \
  X(fmi2GetString)                    \
  X(fmi2SetReal)                      \
  X(fmi2SetInteger)                   \
  X(fmi2SetBoolean)                   \
  X(fmi2SetString)                    \
  X(fmi2GetFMUstate)                  \
  X(fmi2SetFMUstate)                  \
  X(fmi2FreeFMUstate)                 \
  X(fmi2SerializedFMUstateSize)       \
  X(fmi2SerializeFMUstate)            \
  X(fmi2DeSerializeFMUstate)          \
  X(fmi2GetDirectionalDerivative)     \
  X(fmi2SetRealInputDerivatives)      \
  X(fmi2GetRealOutputDerivatives)     \
  X(fmi2DoStep)                       \
  X(fmi2CancelStep)                   \
  X(fmi2GetStatus)                    \
  X(fmi2GetRealStatus)                \
  X(fmi2GetIntegerStatus)             \
  X(fmi2GetBooleanStatus)             \
  X(fmi2GetStringStatus)

#ifdef LIFELINE_FMI2_EXPORT
#define LIFELINE_FMI2_DECLARE(name) __attribute__((visibility("default"))) name##TYPE name;
LIFELINE_FMI2_CS_FUNCTIONS(LIFELINE_FMI2_DECLARE)
#undef LIFELINE_FMI2_DECLARE
#endif

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* LIFELINE_FMI2_H */
