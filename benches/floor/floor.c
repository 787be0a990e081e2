/* Floor: a minimal FMI 2.0 Co-Simulation FMU, the yardstick of benches/master.rs.
 *
 * One rotating inertia J with optional viscous drag c, driven by two torques (inputs tau and
 * tau_load), integrated by explicit Euler with `substeps` fixed steps per communication step
 * (default 1). Outputs: speed w, angle phi, drag power P_drag (Real), the direction of
 * rotation (Integer, -1/0/+1) and whether it turns (Boolean). The variables, their value
 * references and causalities are in modelDescription.xml beside this file.
 *
 * It does the work a simple professional FMU does on every call and nothing more: the
 * instance handle is checked (NULL and a tag), the call is checked against the FMI 2.0
 * Co-Simulation state machine (one test of a bit mask per call), every value reference is
 * checked and every Real set is checked for finiteness (and parameters for their range), the
 * communication point of fmi2DoStep must be the instance's time, errors are logged through the
 * importer's callback. Its FMU state is a plain copy of the model's data; serialized, that
 * copy behind a tag and its size, checked on the way back. The Model Exchange functions and
 * those a Co-Simulation master of this FMU never needs (strings, directional derivatives,
 * input derivatives, asynchronous status) return fmi2Error.
 *
 * Built by the bench: gcc -O2 -shared -fPIC -fvisibility=hidden -I<fmi-sys's headers>.
 */

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#define GUID "{f1005000-be7c-4c1a-9b2e-000000000001}"

/* Value references, as in modelDescription.xml. */
enum {
    VR_TAU = 0,       /* input: drive torque [N.m] */
    VR_TAU_LOAD = 1,  /* input: load torque [N.m] */
    VR_W = 2,         /* output: speed [rad/s] */
    VR_PHI = 3,       /* output: angle [rad] */
    VR_P_DRAG = 4,    /* output: drag power [W] */
    VR_DIRECTION = 5, /* output (Integer): -1, 0, +1 */
    VR_MOVING = 6,    /* output (Boolean): |w| > W_EPS */
    VR_J = 7,         /* parameter: inertia [kg.m2] */
    VR_C = 8,         /* parameter: viscous drag coefficient [N.m.s/rad] */
    VR_W_START = 9,   /* parameter: initial speed [rad/s] */
    VR_PHI_START = 10,/* parameter: initial angle [rad] */
    VR_SUBSTEPS = 11, /* parameter (Integer): Euler steps per communication step */
    VR_DRAG = 12      /* parameter (Boolean): viscous drag on */
};

#define W_EPS 1e-6
#define MAX_SUBSTEPS 1000000

/* The states of the FMI 2.0 Co-Simulation state machine (one bit each). */
enum {
    ST_INSTANTIATED = 1 << 0,
    ST_INITIALIZATION = 1 << 1,
    ST_STEP_COMPLETE = 1 << 2,
    ST_TERMINATED = 1 << 3,
    ST_ERROR = 1 << 4,
    ST_FATAL = 1 << 5
};

#define ST_ANY_LIVE (ST_INSTANTIATED | ST_INITIALIZATION | ST_STEP_COMPLETE | ST_TERMINATED | ST_ERROR)
#define ST_GETTABLE (ST_INITIALIZATION | ST_STEP_COMPLETE | ST_TERMINATED | ST_ERROR)
#define ST_SETTABLE (ST_INSTANTIATED | ST_INITIALIZATION | ST_STEP_COMPLETE)
#define ST_BEFORE_RUN (ST_INSTANTIATED | ST_INITIALIZATION)

#define INSTANCE_TAG 0x464c4f4fu /* "FLOO" */
#define STATE_TAG 0x464c5354u    /* "FLST" */
#define SERIAL_TAG 0x464c5352u   /* "FLSR" */

/* Everything that makes up the FMU's state: copied by fmi2GetFMUstate and serialized. */
typedef struct {
    int state;
    double time;
    int stop_time_defined;
    double stop_time;
    /* parameters */
    double J, c, w_start, phi_start;
    int substeps, drag;
    /* inputs */
    double tau, tau_load;
    /* continuous states and outputs */
    double w, phi, P_drag;
    int direction, moving;
} Data;

typedef struct {
    unsigned tag;
    Data d;
    char *name;
    fmi2CallbackLogger logger;
    fmi2ComponentEnvironment env;
    int logging_on;
} Instance;

typedef struct {
    unsigned tag;
    Data d;
} Snapshot;

typedef struct {
    unsigned tag;
    unsigned size;
    Data d;
} Serialized;

static const char *state_name(int state) {
    switch (state) {
    case ST_INSTANTIATED: return "Instantiated";
    case ST_INITIALIZATION: return "InitializationMode";
    case ST_STEP_COMPLETE: return "StepComplete";
    case ST_TERMINATED: return "Terminated";
    case ST_ERROR: return "Error";
    case ST_FATAL: return "Fatal";
    default: return "unknown";
    }
}

/* Logs an error through the importer's logger (errors are logged whatever loggingOn says). */
static void log_error(const Instance *m, const char *fmt, ...) {
    char message[512];
    va_list args;
    va_start(args, fmt);
    vsnprintf(message, sizeof message, fmt, args);
    va_end(args);
    m->logger(m->env, m->name, fmi2Error, "logStatusError", "%s", message);
}

/* The instance behind c if the call f is allowed in its state (one bit test), else NULL. */
static Instance *allowed(fmi2Component c, const char *f, int states) {
    Instance *m = (Instance *)c;
    if (m == NULL || m->tag != INSTANCE_TAG) {
        return NULL;
    }
    if (!(m->d.state & states)) {
        log_error(m, "%s is not allowed in state %s", f, state_name(m->d.state));
        return NULL;
    }
    return m;
}

static int arrays_ok(const Instance *m, const char *f, const void *vr, size_t nvr, const void *value) {
    if (nvr > 0 && (vr == NULL || value == NULL)) {
        log_error(m, "%s: vr or value is NULL with nvr = %zu", f, nvr);
        return 0;
    }
    return 1;
}

static void defaults(Data *d) {
    memset(d, 0, sizeof *d);
    d->state = ST_INSTANTIATED;
    d->J = 0.1;
    d->c = 0.01;
    d->w_start = 10.0;
    d->phi_start = 0.0;
    d->substeps = 1;
    d->drag = 1;
}

static void compute_outputs(Data *d) {
    d->P_drag = d->drag ? d->c * d->w * d->w : 0.0;
    d->direction = (d->w > W_EPS) - (d->w < -W_EPS);
    d->moving = d->direction != 0;
}

/* The initial states from the start values (initialization mode and its exit). */
static void initialize(Data *d) {
    d->w = d->w_start;
    d->phi = d->phi_start;
    compute_outputs(d);
}

/* ---------------------------------------------------------------------------------------- */
/* Common functions */

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    Instance *m = allowed(c, "fmi2SetDebugLogging", ST_ANY_LIVE);
    if (!m) return fmi2Error;
    if (nCategories > 0 && categories == NULL) {
        log_error(m, "fmi2SetDebugLogging: categories is NULL with nCategories = %zu", nCategories);
        return fmi2Error;
    }
    m->logging_on = loggingOn != fmi2False;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn) {
    (void)fmuResourceLocation;
    (void)visible;
    if (functions == NULL || functions->logger == NULL) return NULL;
    const char *name = instanceName ? instanceName : "";
    if (instanceName == NULL || instanceName[0] == '\0' || fmuType != fmi2CoSimulation ||
        fmuGUID == NULL || strcmp(fmuGUID, GUID) != 0) {
        functions->logger(functions->componentEnvironment, name, fmi2Error, "logStatusError",
                          "fmi2Instantiate: needs an instance name, fmi2CoSimulation and the GUID %s",
                          GUID);
        return NULL;
    }
    Instance *m = calloc(1, sizeof *m);
    if (m == NULL) return NULL;
    m->name = malloc(strlen(instanceName) + 1);
    if (m->name == NULL) {
        free(m);
        return NULL;
    }
    strcpy(m->name, instanceName);
    m->tag = INSTANCE_TAG;
    m->logger = functions->logger;
    m->env = functions->componentEnvironment;
    m->logging_on = loggingOn != fmi2False;
    defaults(&m->d);
    return m;
}

void fmi2FreeInstance(fmi2Component c) {
    Instance *m = (Instance *)c;
    if (m == NULL || m->tag != INSTANCE_TAG) return;
    m->tag = 0;
    free(m->name);
    free(m);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined,
                               fmi2Real stopTime) {
    (void)toleranceDefined;
    (void)tolerance; /* fixed-step Euler: no tolerance */
    Instance *m = allowed(c, "fmi2SetupExperiment", ST_INSTANTIATED);
    if (!m) return fmi2Error;
    if (!isfinite(startTime) || (stopTimeDefined && !(stopTime >= startTime))) {
        log_error(m, "fmi2SetupExperiment: startTime = %g, stopTime = %g", startTime, stopTime);
        return fmi2Error;
    }
    m->d.time = startTime;
    m->d.stop_time_defined = stopTimeDefined != fmi2False;
    m->d.stop_time = stopTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    Instance *m = allowed(c, "fmi2EnterInitializationMode", ST_INSTANTIATED);
    if (!m) return fmi2Error;
    m->d.state = ST_INITIALIZATION;
    initialize(&m->d);
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Instance *m = allowed(c, "fmi2ExitInitializationMode", ST_INITIALIZATION);
    if (!m) return fmi2Error;
    initialize(&m->d);
    m->d.state = ST_STEP_COMPLETE;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) {
    Instance *m = allowed(c, "fmi2Terminate", ST_STEP_COMPLETE);
    if (!m) return fmi2Error;
    m->d.state = ST_TERMINATED;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c) {
    Instance *m = allowed(c, "fmi2Reset", ST_ANY_LIVE);
    if (!m) return fmi2Error;
    defaults(&m->d);
    return fmi2OK;
}

/* ---------------------------------------------------------------------------------------- */
/* Getting and setting variable values */

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[]) {
    Instance *m = allowed(c, "fmi2GetReal", ST_GETTABLE);
    if (!m || !arrays_ok(m, "fmi2GetReal", vr, nvr, value)) return fmi2Error;
    const Data *d = &m->d;
    for (size_t i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR_TAU: value[i] = d->tau; break;
        case VR_TAU_LOAD: value[i] = d->tau_load; break;
        case VR_W: value[i] = d->w; break;
        case VR_PHI: value[i] = d->phi; break;
        case VR_P_DRAG: value[i] = d->P_drag; break;
        case VR_J: value[i] = d->J; break;
        case VR_C: value[i] = d->c; break;
        case VR_W_START: value[i] = d->w_start; break;
        case VR_PHI_START: value[i] = d->phi_start; break;
        default:
            log_error(m, "fmi2GetReal: %u is not the value reference of a Real", vr[i]);
            return fmi2Error;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[]) {
    Instance *m = allowed(c, "fmi2GetInteger", ST_GETTABLE);
    if (!m || !arrays_ok(m, "fmi2GetInteger", vr, nvr, value)) return fmi2Error;
    for (size_t i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR_DIRECTION: value[i] = m->d.direction; break;
        case VR_SUBSTEPS: value[i] = m->d.substeps; break;
        default:
            log_error(m, "fmi2GetInteger: %u is not the value reference of an Integer", vr[i]);
            return fmi2Error;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[]) {
    Instance *m = allowed(c, "fmi2GetBoolean", ST_GETTABLE);
    if (!m || !arrays_ok(m, "fmi2GetBoolean", vr, nvr, value)) return fmi2Error;
    for (size_t i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR_MOVING: value[i] = m->d.moving ? fmi2True : fmi2False; break;
        case VR_DRAG: value[i] = m->d.drag ? fmi2True : fmi2False; break;
        default:
            log_error(m, "fmi2GetBoolean: %u is not the value reference of a Boolean", vr[i]);
            return fmi2Error;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[]) {
    Instance *m = allowed(c, "fmi2GetString", ST_GETTABLE);
    if (!m || !arrays_ok(m, "fmi2GetString", vr, nvr, value)) return fmi2Error;
    if (nvr > 0) {
        log_error(m, "fmi2GetString: %u is not the value reference of a String", vr[0]);
        return fmi2Error;
    }
    return fmi2OK;
}

/* A parameter may be set before the run only. */
static int parameter_settable(const Instance *m, const char *f, fmi2ValueReference vr) {
    if (!(m->d.state & ST_BEFORE_RUN)) {
        log_error(m, "%s: parameter %u is fixed after initialization", f, vr);
        return 0;
    }
    return 1;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[]) {
    Instance *m = allowed(c, "fmi2SetReal", ST_SETTABLE);
    if (!m || !arrays_ok(m, "fmi2SetReal", vr, nvr, value)) return fmi2Error;
    Data *d = &m->d;
    for (size_t i = 0; i < nvr; i++) {
        double v = value[i];
        if (!isfinite(v)) {
            log_error(m, "fmi2SetReal: value %g of %u is not finite", v, vr[i]);
            return fmi2Error;
        }
        switch (vr[i]) {
        case VR_TAU: d->tau = v; break;
        case VR_TAU_LOAD: d->tau_load = v; break;
        case VR_J:
        case VR_C:
        case VR_W_START:
        case VR_PHI_START:
            if (!parameter_settable(m, "fmi2SetReal", vr[i])) return fmi2Error;
            if ((vr[i] == VR_J && !(v > 0)) || (vr[i] == VR_C && !(v >= 0))) {
                log_error(m, "fmi2SetReal: %g is out of the range of parameter %u", v, vr[i]);
                return fmi2Error;
            }
            if (vr[i] == VR_J) d->J = v;
            else if (vr[i] == VR_C) d->c = v;
            else if (vr[i] == VR_W_START) d->w_start = v;
            else d->phi_start = v;
            break;
        default:
            log_error(m, "fmi2SetReal: %u is not the value reference of a Real input or parameter",
                      vr[i]);
            return fmi2Error;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[]) {
    Instance *m = allowed(c, "fmi2SetInteger", ST_SETTABLE);
    if (!m || !arrays_ok(m, "fmi2SetInteger", vr, nvr, value)) return fmi2Error;
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] != VR_SUBSTEPS) {
            log_error(m, "fmi2SetInteger: %u is not the value reference of an Integer parameter",
                      vr[i]);
            return fmi2Error;
        }
        if (!parameter_settable(m, "fmi2SetInteger", vr[i])) return fmi2Error;
        if (value[i] < 1 || value[i] > MAX_SUBSTEPS) {
            log_error(m, "fmi2SetInteger: substeps = %d is not in 1..%d", value[i], MAX_SUBSTEPS);
            return fmi2Error;
        }
        m->d.substeps = value[i];
    }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[]) {
    Instance *m = allowed(c, "fmi2SetBoolean", ST_SETTABLE);
    if (!m || !arrays_ok(m, "fmi2SetBoolean", vr, nvr, value)) return fmi2Error;
    for (size_t i = 0; i < nvr; i++) {
        if (vr[i] != VR_DRAG) {
            log_error(m, "fmi2SetBoolean: %u is not the value reference of a Boolean parameter",
                      vr[i]);
            return fmi2Error;
        }
        if (!parameter_settable(m, "fmi2SetBoolean", vr[i])) return fmi2Error;
        m->d.drag = value[i] != fmi2False;
    }
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[]) {
    Instance *m = allowed(c, "fmi2SetString", ST_SETTABLE);
    if (!m || !arrays_ok(m, "fmi2SetString", vr, nvr, value)) return fmi2Error;
    if (nvr > 0) {
        log_error(m, "fmi2SetString: %u is not the value reference of a String", vr[0]);
        return fmi2Error;
    }
    return fmi2OK;
}

/* ---------------------------------------------------------------------------------------- */
/* FMU state */

static Snapshot *snapshot(const Instance *m, const char *f, fmi2FMUstate s) {
    Snapshot *snap = (Snapshot *)s;
    if (snap == NULL || snap->tag != STATE_TAG) {
        log_error(m, "%s: not an FMU state of this FMU (or freed already)", f);
        return NULL;
    }
    return snap;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    Instance *m = allowed(c, "fmi2GetFMUstate", ST_ANY_LIVE);
    if (!m) return fmi2Error;
    if (FMUstate == NULL) {
        log_error(m, "fmi2GetFMUstate: FMUstate is NULL");
        return fmi2Error;
    }
    Snapshot *snap;
    if (*FMUstate == NULL) {
        snap = malloc(sizeof *snap);
        if (snap == NULL) {
            log_error(m, "fmi2GetFMUstate: out of memory");
            return fmi2Error;
        }
        snap->tag = STATE_TAG;
        *FMUstate = snap;
    } else if (!(snap = snapshot(m, "fmi2GetFMUstate", *FMUstate))) {
        return fmi2Error;
    }
    snap->d = m->d;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    Instance *m = allowed(c, "fmi2SetFMUstate", ST_ANY_LIVE);
    if (!m) return fmi2Error;
    const Snapshot *snap = snapshot(m, "fmi2SetFMUstate", FMUstate);
    if (!snap) return fmi2Error;
    m->d = snap->d;
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    Instance *m = allowed(c, "fmi2FreeFMUstate", ST_ANY_LIVE);
    if (!m) return fmi2Error;
    if (FMUstate == NULL) {
        log_error(m, "fmi2FreeFMUstate: FMUstate is NULL");
        return fmi2Error;
    }
    if (*FMUstate == NULL) return fmi2OK;
    Snapshot *snap = snapshot(m, "fmi2FreeFMUstate", *FMUstate);
    if (!snap) return fmi2Error;
    snap->tag = 0;
    free(snap);
    *FMUstate = NULL;
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t *size) {
    Instance *m = allowed(c, "fmi2SerializedFMUstateSize", ST_ANY_LIVE);
    if (!m || !snapshot(m, "fmi2SerializedFMUstateSize", FMUstate)) return fmi2Error;
    if (size == NULL) {
        log_error(m, "fmi2SerializedFMUstateSize: size is NULL");
        return fmi2Error;
    }
    *size = sizeof(Serialized);
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[],
                                 size_t size) {
    Instance *m = allowed(c, "fmi2SerializeFMUstate", ST_ANY_LIVE);
    if (!m) return fmi2Error;
    const Snapshot *snap = snapshot(m, "fmi2SerializeFMUstate", FMUstate);
    if (!snap) return fmi2Error;
    if (serializedState == NULL || size < sizeof(Serialized)) {
        log_error(m, "fmi2SerializeFMUstate: needs %zu bytes, has %zu", sizeof(Serialized), size);
        return fmi2Error;
    }
    Serialized out;
    memset(&out, 0, sizeof out);
    out.tag = SERIAL_TAG;
    out.size = (unsigned)sizeof(Serialized);
    out.d = snap->d;
    memcpy(serializedState, &out, sizeof out);
    return fmi2OK;
}

/* Whether deserialized data can be run: a reachable state, parameters in range, finite. */
static int data_valid(const Data *d) {
    int one_state = d->state == ST_INSTANTIATED || d->state == ST_INITIALIZATION ||
                    d->state == ST_STEP_COMPLETE || d->state == ST_TERMINATED ||
                    d->state == ST_ERROR;
    return one_state && d->J > 0 && d->c >= 0 && d->substeps >= 1 && d->substeps <= MAX_SUBSTEPS &&
           isfinite(d->time) && isfinite(d->J) && isfinite(d->c) && isfinite(d->w_start) &&
           isfinite(d->phi_start) && isfinite(d->tau) && isfinite(d->tau_load) &&
           isfinite(d->w) && isfinite(d->phi) && isfinite(d->P_drag);
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate *FMUstate) {
    Instance *m = allowed(c, "fmi2DeSerializeFMUstate", ST_ANY_LIVE);
    if (!m) return fmi2Error;
    if (FMUstate == NULL || serializedState == NULL || size != sizeof(Serialized)) {
        log_error(m, "fmi2DeSerializeFMUstate: needs %zu bytes and FMUstate", sizeof(Serialized));
        return fmi2Error;
    }
    Serialized in;
    memcpy(&in, serializedState, sizeof in);
    if (in.tag != SERIAL_TAG || in.size != sizeof(Serialized) || !data_valid(&in.d)) {
        log_error(m, "fmi2DeSerializeFMUstate: not a valid serialized state of this FMU");
        return fmi2Error;
    }
    Snapshot *snap;
    if (*FMUstate == NULL) {
        snap = malloc(sizeof *snap);
        if (snap == NULL) {
            log_error(m, "fmi2DeSerializeFMUstate: out of memory");
            return fmi2Error;
        }
        snap->tag = STATE_TAG;
        *FMUstate = snap;
    } else if (!(snap = snapshot(m, "fmi2DeSerializeFMUstate", *FMUstate))) {
        return fmi2Error;
    }
    snap->d = in.d;
    return fmi2OK;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[]) {
    (void)vUnknown_ref, (void)nUnknown, (void)vKnown_ref, (void)nKnown, (void)dvKnown,
        (void)dvUnknown;
    Instance *m = allowed(c, "fmi2GetDirectionalDerivative", ST_ANY_LIVE);
    if (m) log_error(m, "fmi2GetDirectionalDerivative: not provided");
    return fmi2Error;
}

/* ---------------------------------------------------------------------------------------- */
/* Co-Simulation */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    (void)vr, (void)nvr, (void)order, (void)value;
    Instance *m = allowed(c, "fmi2SetRealInputDerivatives", ST_ANY_LIVE);
    if (m) log_error(m, "fmi2SetRealInputDerivatives: canInterpolateInputs is false");
    return fmi2Error;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[], fmi2Real value[]) {
    (void)vr, (void)nvr, (void)order, (void)value;
    Instance *m = allowed(c, "fmi2GetRealOutputDerivatives", ST_ANY_LIVE);
    if (m) log_error(m, "fmi2GetRealOutputDerivatives: maxOutputDerivativeOrder is 0");
    return fmi2Error;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    Instance *m = allowed(c, "fmi2DoStep", ST_STEP_COMPLETE);
    if (!m) return fmi2Error;
    Data *d = &m->d;
    double t = currentCommunicationPoint, h = communicationStepSize;
    double eps = 1e-12 * (fabs(t) > 1.0 ? fabs(t) : 1.0);
    if (!(h > 0) || !isfinite(h) || fabs(t - d->time) > eps ||
        (d->stop_time_defined && t + h > d->stop_time + eps)) {
        log_error(m, "fmi2DoStep: step from %g by %g (time %g, stop %g)", t, h, d->time,
                  d->stop_time);
        return fmi2Error;
    }
    double dt = h / d->substeps;
    double drive = d->tau - d->tau_load;
    double c_drag = d->drag ? d->c : 0.0;
    for (int i = 0; i < d->substeps; i++) {
        double accel = (drive - c_drag * d->w) / d->J;
        d->phi += d->w * dt;
        d->w += accel * dt;
    }
    d->time = t + h;
    compute_outputs(d);
    if (!isfinite(d->w) || !isfinite(d->phi)) {
        d->state = ST_ERROR;
        log_error(m, "fmi2DoStep: the state is no longer finite at t = %g", d->time);
        return fmi2Error;
    }
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    Instance *m = allowed(c, "fmi2CancelStep", ST_ANY_LIVE);
    if (m) log_error(m, "fmi2CancelStep: fmi2DoStep never returns fmi2Pending");
    return fmi2Error;
}

static fmi2Status no_status(fmi2Component c, const char *f) {
    Instance *m = allowed(c, f, ST_ANY_LIVE);
    if (m) log_error(m, "%s: canRunAsynchronuously is false, there is no status to inquire", f);
    return fmi2Error;
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    (void)s, (void)value;
    return no_status(c, "fmi2GetStatus");
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    (void)s, (void)value;
    return no_status(c, "fmi2GetRealStatus");
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value) {
    (void)s, (void)value;
    return no_status(c, "fmi2GetIntegerStatus");
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    (void)s, (void)value;
    return no_status(c, "fmi2GetBooleanStatus");
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value) {
    (void)s, (void)value;
    return no_status(c, "fmi2GetStringStatus");
}

/* ---------------------------------------------------------------------------------------- */
/* Model Exchange: not provided (the model description declares Co-Simulation only). */

static fmi2Status model_exchange(fmi2Component c, const char *f) {
    Instance *m = allowed(c, f, ST_ANY_LIVE);
    if (m) log_error(m, "%s: this FMU is Co-Simulation only", f);
    return fmi2Error;
}

fmi2Status fmi2EnterEventMode(fmi2Component c) { return model_exchange(c, "fmi2EnterEventMode"); }

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *fmi2eventInfo) {
    (void)fmi2eventInfo;
    return model_exchange(c, "fmi2NewDiscreteStates");
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
    return model_exchange(c, "fmi2EnterContinuousTimeMode");
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c,
                                       fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode,
                                       fmi2Boolean *terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint, (void)enterEventMode, (void)terminateSimulation;
    return model_exchange(c, "fmi2CompletedIntegratorStep");
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
    (void)time;
    return model_exchange(c, "fmi2SetTime");
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    (void)x, (void)nx;
    return model_exchange(c, "fmi2SetContinuousStates");
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx) {
    (void)derivatives, (void)nx;
    return model_exchange(c, "fmi2GetDerivatives");
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni) {
    (void)eventIndicators, (void)ni;
    return model_exchange(c, "fmi2GetEventIndicators");
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    (void)x, (void)nx;
    return model_exchange(c, "fmi2GetContinuousStates");
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx) {
    (void)x_nominal, (void)nx;
    return model_exchange(c, "fmi2GetNominalsOfContinuousStates");
}
