/* The two FMUs of the chain benchmark (orchestrator/benches/compare.rs), the project's own
 * equivalents of the Modelica Reference FMUs Dahlquist and Feedthrough (Real part only), in C
 * so that the cost per call is the importer's, not a model layer's. Built twice:
 *   -DCHAIN_DAHLQUIST:   Reals 0 x (output, start 1), 1 k (parameter, 1); x' = -k x, one
 *                        explicit Euler step per fmi2DoStep (as the Reference FMU does);
 *   -DCHAIN_FEEDTHROUGH: Reals 0 u (input), 1 y (output) = u.
 * Every FMI 2.0 CS function is exported so that libcosim (FMI Library) loads them too. */
#include <stdlib.h>
#include <string.h>

typedef void *fmi2Component;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef int fmi2Status;
typedef int fmi2Boolean;
typedef const char *fmi2String;
typedef double fmi2Real;

typedef struct { double r[2]; double time; } Inst;

fmi2Component fmi2Instantiate(fmi2String name, int type, fmi2String guid, fmi2String res,
                              const void *cb, fmi2Boolean vis, fmi2Boolean log) {
    Inst *i = calloc(1, sizeof(Inst));
#ifdef CHAIN_DAHLQUIST
    i->r[0] = 1.0; i->r[1] = 1.0;
#endif
    return i;
}
void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String *cat) { return 0; }
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tol, double t, double start, fmi2Boolean s, double stop) {
    ((Inst *)c)->time = start; return 0; }
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return 0; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return 0; }
fmi2Status fmi2Terminate(fmi2Component c) { return 0; }
fmi2Status fmi2Reset(fmi2Component c) { return 0; }
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference *vr, size_t n, double *v) {
    Inst *i = c;
    for (size_t k = 0; k < n; k++) { if (vr[k] > 1) return 3; v[k] = i->r[vr[k]]; }
    return 0;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference *vr, size_t n, const double *v) {
    Inst *i = c;
    for (size_t k = 0; k < n; k++) {
        if (vr[k] > 1) return 3;
        i->r[vr[k]] = v[k];
#ifdef CHAIN_FEEDTHROUGH
        if (vr[k] == 0) i->r[1] = v[k];
#endif
    }
    return 0;
}
fmi2Status fmi2DoStep(fmi2Component c, double t, double h, fmi2Boolean nsp) {
    Inst *i = c;
#ifdef CHAIN_DAHLQUIST
    i->r[0] += h * (-i->r[1] * i->r[0]);
#endif
    i->time = t + h;
    return 0;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference *vr, size_t n, int *v) { return n ? 3 : 0; }
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference *vr, size_t n, const int *v) { return n ? 3 : 0; }
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference *vr, size_t n, int *v) { return n ? 3 : 0; }
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference *vr, size_t n, const int *v) { return n ? 3 : 0; }
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference *vr, size_t n, fmi2String *v) { return n ? 3 : 0; }
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference *vr, size_t n, const fmi2String *v) { return n ? 3 : 0; }
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *st) {
    if (*st == NULL) *st = malloc(sizeof(Inst));
    memcpy(*st, c, sizeof(Inst));
    return 0;
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate st) { memcpy(c, st, sizeof(Inst)); return 0; }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *st) { free(*st); *st = NULL; return 0; }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate st, size_t *n) { *n = sizeof(Inst); return 0; }
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate st, char *b, size_t n) {
    if (n < sizeof(Inst)) return 3; memcpy(b, st, sizeof(Inst)); return 0; }
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const char *b, size_t n, fmi2FMUstate *st) {
    if (n != sizeof(Inst)) return 3; *st = malloc(sizeof(Inst)); memcpy(*st, b, n); return 0; }
const char *fmi2GetTypesPlatform(void) { return "default"; }
const char *fmi2GetVersion(void) { return "2.0"; }
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference *vr, size_t n, const int *order, const double *v) { return n ? 3 : 0; }
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference *vr, size_t n, const int *order, double *v) { return n ? 3 : 0; }
fmi2Status fmi2CancelStep(fmi2Component c) { return 3; }
fmi2Status fmi2GetStatus(fmi2Component c, int s, int *v) { return 3; }
fmi2Status fmi2GetRealStatus(fmi2Component c, int s, double *v) { return 3; }
fmi2Status fmi2GetIntegerStatus(fmi2Component c, int s, int *v) { return 3; }
fmi2Status fmi2GetBooleanStatus(fmi2Component c, int s, fmi2Boolean *v) { return 3; }
fmi2Status fmi2GetStringStatus(fmi2Component c, int s, fmi2String *v) { return 3; }
