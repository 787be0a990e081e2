/* A full scenario through the FMU's shared library, as an importer written in C drives it, for
 * Valgrind memcheck (scripts/memcheck): both models, instantiate, initialize, step, read,
 * FMU state get/set/serialize/deserialize/free, an error path, reset, re-run, terminate, free;
 * then both models in Model Exchange, driven by an explicit Euler loop with their events,
 * through their FMU states. Exits non-zero when a call does not return what the scenario
 * expects.
 *
 * usage: scenario <library.so> <Cone GUID> <Dog GUID> <Cone bad vr> <Dog bad vr> <nx> <nz>
 * (nx, nz: the number of continuous states and of event indicators, the same for both)
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../importer/library.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env;
    (void)category;
    if (status >= 3) { /* errors are expected on the error path; show them briefly */
        va_list args;
        va_start(args, message);
        fprintf(stderr, "[%s] ", name);
        vfprintf(stderr, message, args);
        fputc('\n', stderr);
        va_end(args);
    }
}

static int failures;
static void expect(const char *what, fmi2Status got, fmi2Status want) {
    if (got != want) {
        fprintf(stderr, "%s returned %d, expected %d\n", what, got, want);
        failures++;
    }
}

static fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};

/* An instance of `type`, counted as a failure when there is none. */
static fmi2Component instantiate(const char *name, fmi2Type type, const char *guid, fmi2Boolean logging) {
    fmi2Component c = fmi2Instantiate(name, type, guid, "file:///tmp", &callbacks, fmi2False, logging);
    if (!c) {
        fprintf(stderr, "fmi2Instantiate(%s, type %d) failed\n", name, type);
        failures++;
    }
    return c;
}

/* The serialized form of `state` (malloc'd, its size in `*size`). */
static fmi2Byte *serialized(fmi2Component c, fmi2FMUstate state, size_t *size) {
    expect("fmi2SerializedFMUstateSize", fmi2SerializedFMUstateSize(c, state, size), 0);
    fmi2Byte *bytes = malloc(*size);
    expect("fmi2SerializeFMUstate", fmi2SerializeFMUstate(c, state, bytes, *size), 0);
    return bytes;
}

/* Runs one model: `bad_vr` gets `bad` to provoke an initialization error. */
static void scenario(const char *guid, const char *name, fmi2ValueReference bad_vr, fmi2Real bad) {
    fmi2Component c = instantiate(name, fmi2CoSimulation, guid, fmi2True);
    if (!c) return;
    const char *categories[] = {"logEvents", "logAll"};
    expect("fmi2SetDebugLogging", fmi2SetDebugLogging(c, 1, 2, categories), 0);
    expect("fmi2SetupExperiment", fmi2SetupExperiment(c, 1, 1e-6, 0.0, 0, 0.0), 0);
    expect("fmi2EnterInitializationMode", fmi2EnterInitializationMode(c), 0);
    expect("fmi2ExitInitializationMode", fmi2ExitInitializationMode(c), 0);
    double t = 0.0, h = 1e-3;
    for (int k = 0; k < 200; k++, t += h) expect("fmi2DoStep", fmi2DoStep(c, t, h, 1), 0);
    fmi2ValueReference vrs[4] = {0, 1, 2, 3};
    fmi2Real values[4];
    expect("fmi2GetReal", fmi2GetReal(c, vrs, 4, values), 0);

    /* FMU state: take, run on, restore, serialize, deserialize, overwrite, free. */
    fmi2FMUstate state = NULL, copy = NULL;
    expect("fmi2GetFMUstate", fmi2GetFMUstate(c, &state), 0);
    for (int k = 0; k < 50; k++, t += h) expect("fmi2DoStep", fmi2DoStep(c, t, h, 1), 0);
    expect("fmi2GetFMUstate (reuse)", fmi2GetFMUstate(c, &state), 0);
    size_t size = 0;
    fmi2Byte *bytes = serialized(c, state, &size);
    expect("fmi2DeSerializeFMUstate", fmi2DeSerializeFMUstate(c, bytes, size, &copy), 0);
    expect("fmi2DeSerializeFMUstate (reuse)", fmi2DeSerializeFMUstate(c, bytes, size, &copy), 0);
    bytes[size / 2] ^= 1;
    fmi2FMUstate rejected = NULL;
    expect("fmi2DeSerializeFMUstate (corrupt)", fmi2DeSerializeFMUstate(c, bytes, size, &rejected), 3);
    free(bytes);
    for (int k = 0; k < 50; k++, t += h) expect("fmi2DoStep", fmi2DoStep(c, t, h, 1), 0);
    expect("fmi2SetFMUstate", fmi2SetFMUstate(c, copy), 0);
    t -= 50 * h;
    for (int k = 0; k < 50; k++, t += h) expect("fmi2DoStep", fmi2DoStep(c, t, h, 1), 0);
    expect("fmi2FreeFMUstate", fmi2FreeFMUstate(c, &state), 0);
    expect("fmi2FreeFMUstate", fmi2FreeFMUstate(c, &copy), 0);
    /* A state left for fmi2FreeInstance to leave behind would be the importer's leak: none. */

    /* The error path: an invalid parameter fails initialization; reset recovers. */
    expect("fmi2Reset", fmi2Reset(c), 0);
    expect("fmi2SetReal (bad value)", fmi2SetReal(c, &bad_vr, 1, &bad), 0);
    expect("fmi2SetupExperiment", fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
    expect("fmi2EnterInitializationMode", fmi2EnterInitializationMode(c), 0);
    expect("fmi2ExitInitializationMode (invalid)", fmi2ExitInitializationMode(c), 3);
    expect("fmi2Reset", fmi2Reset(c), 0);
    expect("fmi2SetupExperiment", fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
    expect("fmi2EnterInitializationMode", fmi2EnterInitializationMode(c), 0);
    expect("fmi2ExitInitializationMode", fmi2ExitInitializationMode(c), 0);
    t = 0.0;
    for (int k = 0; k < 100; k++, t += h) expect("fmi2DoStep", fmi2DoStep(c, t, h, 1), 0);
    expect("fmi2Terminate", fmi2Terminate(c), 0);
    fmi2FreeInstance(c);
}

/* A model in Model Exchange with `nx` states and `nz` event indicators: its default run (with
 * the `n_switches` Integer parameters `switch_vr` set to `switch_value`) by explicit Euler steps
 * of 1 ms, an event update wherever an indicator changed its domain (at least `min_events` of
 * them: the Cone's lock), an FMU state taken, serialized, deserialized and restored on the way,
 * then terminate and free. */
static void exchange_scenario(const char *guid, const char *name, size_t nx, size_t nz, int min_events,
                              const fmi2ValueReference *switch_vr, const fmi2Integer *switch_value,
                              size_t n_switches) {
    fmi2Component c = instantiate(name, fmi2ModelExchange, guid, fmi2False);
    if (!c) return;
    double *x = calloc(nx, sizeof *x), *dx = calloc(nx, sizeof *dx), *nominal = calloc(nx, sizeof *nominal);
    double *z = calloc(nz, sizeof *z), *z_old = calloc(nz, sizeof *z_old);
    fmi2EventInfo info;
    expect("fmi2SetupExperiment", fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
    expect("fmi2EnterInitializationMode", fmi2EnterInitializationMode(c), 0);
    if (n_switches) expect("fmi2SetInteger", fmi2SetInteger(c, switch_vr, n_switches, switch_value), 0);
    expect("fmi2ExitInitializationMode", fmi2ExitInitializationMode(c), 0);
    expect("fmi2NewDiscreteStates", fmi2NewDiscreteStates(c, &info), 0);
    expect("fmi2EnterContinuousTimeMode", fmi2EnterContinuousTimeMode(c), 0);
    expect("fmi2GetNominalsOfContinuousStates", fmi2GetNominalsOfContinuousStates(c, nominal, nx), 0);
    expect("fmi2GetEventIndicators", fmi2GetEventIndicators(c, z_old, nz), 0);
    fmi2FMUstate state = NULL;
    int events = 0;
    double t = 0.0, h = 1e-3;
    for (int k = 0; k < 400; k++) {
        expect("fmi2GetContinuousStates", fmi2GetContinuousStates(c, x, nx), 0);
        expect("fmi2GetDerivatives", fmi2GetDerivatives(c, dx, nx), 0);
        for (size_t i = 0; i < nx; i++) x[i] += h * dx[i];
        t += h;
        expect("fmi2SetTime", fmi2SetTime(c, t), 0);
        expect("fmi2SetContinuousStates", fmi2SetContinuousStates(c, x, nx), 0);
        expect("fmi2GetEventIndicators", fmi2GetEventIndicators(c, z, nz), 0);
        fmi2Boolean enter = fmi2True, terminate = fmi2True;
        expect("fmi2CompletedIntegratorStep", fmi2CompletedIntegratorStep(c, fmi2True, &enter, &terminate), 0);
        int event = enter;
        for (size_t i = 0; i < nz; i++) event |= (z[i] > 0) != (z_old[i] > 0);
        if (event) {
            events++;
            expect("fmi2EnterEventMode", fmi2EnterEventMode(c), 0);
            expect("fmi2NewDiscreteStates", fmi2NewDiscreteStates(c, &info), 0);
            expect("fmi2EnterContinuousTimeMode", fmi2EnterContinuousTimeMode(c), 0);
            expect("fmi2GetEventIndicators", fmi2GetEventIndicators(c, z, nz), 0);
        }
        memcpy(z_old, z, nz * sizeof *z);
        if (k == 100) {
            expect("fmi2GetFMUstate", fmi2GetFMUstate(c, &state), 0);
            size_t size = 0;
            fmi2Byte *bytes = serialized(c, state, &size);
            expect("fmi2DeSerializeFMUstate (reuse)", fmi2DeSerializeFMUstate(c, bytes, size, &state), 0);
            free(bytes);
            expect("fmi2SetFMUstate", fmi2SetFMUstate(c, state), 0);
            expect("fmi2FreeFMUstate", fmi2FreeFMUstate(c, &state), 0);
        }
    }
    if (events < min_events) {
        fprintf(stderr, "%s: %d events, expected at least %d\n", name, events, min_events);
        failures++;
    }
    expect("fmi2Terminate", fmi2Terminate(c), 0);
    expect("fmi2GetContinuousStates (terminated)", fmi2GetContinuousStates(c, x, nx), 0);
    fmi2FreeInstance(c);
    free(x);
    free(dx);
    free(nominal);
    free(z);
    free(z_old);
}

int main(int argc, char **argv) {
    if (argc != 10) {
        fprintf(stderr, "usage: %s library.so cone-guid dog-guid cone-bad-vr dog-bad-vr cone-nx cone-nz "
                        "dog-torque-transmission-model-vr dog-shift-linkage-model-vr\n", argv[0]);
        return 2;
    }
    load_library(argv[1]);
    /* Cone: mu_static below mu_kinetic; Dog: J_R = 0. */
    scenario(argv[2], "memcheck-cone", (fmi2ValueReference)atoi(argv[4]), 0.1);
    scenario(argv[3], "memcheck-dog", (fmi2ValueReference)atoi(argv[5]), 0.0);
    /* Twice more: anything an instance left behind would now show up three times. */
    scenario(argv[2], "memcheck-cone-2", (fmi2ValueReference)atoi(argv[4]), 0.1);
    scenario(argv[3], "memcheck-dog-2", (fmi2ValueReference)atoi(argv[5]), 0.0);
    size_t nx = (size_t)atoi(argv[6]), nz = (size_t)atoi(argv[7]);
    exchange_scenario(argv[2], "memcheck-cone-me", nx, nz, 1, NULL, NULL, 0);
    exchange_scenario(argv[3], "memcheck-dog-me", nx, nz, 0, NULL, NULL, 0);
    /* The Dog's backlash model (its own Model Exchange form) with the conserving port, at rest
     * before the teeth (explicit Euler at 1 ms could not follow its stiff contact). */
    const fmi2ValueReference backlash_vr[2] = {(fmi2ValueReference)atoi(argv[8]), (fmi2ValueReference)atoi(argv[9])};
    const fmi2Integer backlash[2] = {3, 2};
    exchange_scenario(argv[3], "memcheck-dog-backlash-me", nx, nz, 0, backlash_vr, backlash, 2);
    exchange_scenario(argv[2], "memcheck-cone-me-2", nx, nz, 1, NULL, NULL, 0);
    exchange_scenario(argv[3], "memcheck-dog-me-2", nx, nz, 0, NULL, NULL, 0);
    /* The library is not unloaded: its model descriptions, computed once per process on first
     * use, are Rust statics, which are never dropped, so after dlclose memcheck would report
     * them as lost although nothing leaks per instance. Loaded, they are still reachable. */
    if (failures) {
        fprintf(stderr, "%d unexpected results\n", failures);
        return 1;
    }
    printf("memcheck scenario: both models ran as expected\n");
    return 0;
}
