/* Loading an FMU's shared library and resolving its FMI 2.0 functions with the standard's
 * types, on Linux (dlopen) and on Windows (LoadLibrary), for the C importers of the tests:
 * run.c and ../memcheck/scenario.c. After load_library(path), each function of
 * FMI2_FUNCTIONS is callable by its own name. The include path must hold the official
 * headers (fmi-sys's fmi-standard2/headers).
 */
#ifndef CLUTCH_FMU_TESTS_LIBRARY_H
#define CLUTCH_FMU_TESTS_LIBRARY_H

#include <stdio.h>
#include <stdlib.h>

#include "fmi2FunctionTypes.h"

#ifdef _WIN32
#include <windows.h>
static HMODULE library;
static void *library_function(const char *name) { return (void *)GetProcAddress(library, name); }
#else
#include <dlfcn.h>
static void *library;
static void *library_function(const char *name) { return dlsym(library, name); }
#endif

/* The functions the importers call. */
#define FMI2_FUNCTIONS(X)                                                                      \
    X(fmi2Instantiate) X(fmi2FreeInstance) X(fmi2SetDebugLogging) X(fmi2SetupExperiment)      \
    X(fmi2EnterInitializationMode) X(fmi2ExitInitializationMode) X(fmi2Terminate)             \
    X(fmi2Reset) X(fmi2DoStep) X(fmi2GetReal) X(fmi2SetReal) X(fmi2GetInteger)                \
    X(fmi2SetInteger) X(fmi2GetBoolean) X(fmi2SetBoolean) X(fmi2GetFMUstate)                  \
    X(fmi2SetFMUstate) X(fmi2FreeFMUstate) X(fmi2SerializedFMUstateSize)                      \
    X(fmi2SerializeFMUstate) X(fmi2DeSerializeFMUstate) X(fmi2EnterEventMode)                 \
    X(fmi2NewDiscreteStates) X(fmi2EnterContinuousTimeMode) X(fmi2CompletedIntegratorStep)    \
    X(fmi2SetTime) X(fmi2SetContinuousStates) X(fmi2GetDerivatives) X(fmi2GetEventIndicators) \
    X(fmi2GetContinuousStates) X(fmi2GetNominalsOfContinuousStates)

/* fmi2Xxx: the library's function, with the standard's type fmi2XxxTYPE. */
#define DECLARE(name) static name##TYPE *name;
FMI2_FUNCTIONS(DECLARE)
#undef DECLARE

/* The library's function `name`; exits with 2 when the library does not export it. */
static void *need(const char *name) {
    void *f = library_function(name);
    if (!f) {
        fprintf(stderr, "the library does not export %s\n", name);
        exit(2);
    }
    return f;
}

/* Loads the library at `path` and resolves FMI2_FUNCTIONS; exits with 2 and the reason when
 * it cannot load it or a function is missing. */
static void load_library(const char *path) {
#ifdef _WIN32
    library = LoadLibraryA(path);
    if (!library) {
        fprintf(stderr, "cannot load %s: LoadLibrary error %lu\n", path, GetLastError());
        exit(2);
    }
#else
    library = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!library) {
        fprintf(stderr, "cannot load %s: %s\n", path, dlerror());
        exit(2);
    }
#endif
#define RESOLVE(name) name = (name##TYPE *)need(#name);
    FMI2_FUNCTIONS(RESOLVE)
#undef RESOLVE
}

#endif
