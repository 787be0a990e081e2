/* A co-simulation master in portable C: runs one FMU binary (a Linux .so through dlopen, a
 * Windows .dll through LoadLibrary) over a fixed communication grid and prints every recorded
 * output at every communication point, so that the same run on two platforms can be compared
 * exactly (tests/python/test_platforms.py builds it with gcc and with mingw-w64 for wine).
 *
 * usage: run LIBRARY GUID [option ...]
 *   --stop T          stop time (default 1)
 *   --step H          communication step size (default 1e-3); t_k = k H
 *   -r VR=V           set Real VR to V before initialization (-i Integer, -b Boolean)
 *   --inputs FILE     Real inputs: lines "K VR V", in increasing K, each setting VR to V at the
 *                     communication point t_K = K H, before the step from it
 *   -R VR             record Real VR (-I Integer, -B Boolean); in the given order
 *   --save T FILE     at the communication point T (after its events) serialize the FMU state
 *                     into FILE
 *   --restore FILE T  after initialization, deserialize FILE, set the state and continue from
 *                     the communication point T
 *
 * Numbers are read with strtod: decimal, or C99 hex floats ("0x1.8p+1", exact).
 *
 * Output: one line per communication point from the start (or T of --restore): the time and
 * each recorded value, Reals as the 16 hex digits of their IEEE 754 bits, Integers and Booleans
 * in decimal. Every log message goes to stderr as "[instance] status category: message".
 * A call that does not return fmi2OK prints "status FUNCTION CODE t_hex" on stdout; after a
 * failed fmi2DoStep the status of fmi2GetReal of the first recorded Real is printed the same
 * way, the instance is freed and the exit code is 3. Usage errors exit with 2.
 */
#define __USE_MINGW_ANSI_STDIO 1 /* C99 printf on Windows too */
#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "library.h"


static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env;
    va_list args;
    va_start(args, message);
    fprintf(stderr, "[%s] %d %s: ", name, status, category);
    vfprintf(stderr, message, args);
    fputc('\n', stderr);
    va_end(args);
}

static void usage(const char *why) {
    fprintf(stderr, "run: %s (see tests/importer/run.c for the usage)\n", why);
    exit(2);
}

#define MAX 64
typedef struct { long k; fmi2ValueReference vr; double value; } Setting;
typedef struct { char type; fmi2ValueReference vr; } Record;

static Setting starts[MAX];
static char start_types[MAX];
static int n_starts;
static Setting *inputs;
static size_t n_inputs;
static Record records[MAX];
static int n_records;

static void parse_setting(const char *text, Setting *s) {
    char *end;
    s->vr = (fmi2ValueReference)strtoul(text, &end, 10);
    if (*end != '=') usage("a setting needs VR=V");
    s->value = strtod(end + 1, &end);
    if (*end) usage("a setting's value is not a number");
}

static void read_inputs(const char *path) {
    FILE *f = fopen(path, "r");
    if (!f) usage("cannot open the --inputs file");
    size_t capacity = 0;
    char value[64];
    Setting s;
    while (fscanf(f, "%ld %u %63s", &s.k, &s.vr, value) == 3) {
        char *end;
        s.value = strtod(value, &end);
        if (*end) usage("an --inputs value is not a number");
        if (n_inputs && s.k < inputs[n_inputs - 1].k) usage("--inputs lines not in increasing K");
        if (n_inputs == capacity) {
            capacity = capacity ? 2 * capacity : 1024;
            inputs = realloc(inputs, capacity * sizeof *inputs);
            if (!inputs) usage("out of memory");
        }
        inputs[n_inputs++] = s;
    }
    if (!feof(f)) usage("a line of the --inputs file is not \"K VR V\"");
    fclose(f);
}

static void print_real(double x) {
    uint64_t bits;
    memcpy(&bits, &x, sizeof bits);
    printf(" %016" PRIx64, bits);
}


int main(int argc, char **argv) {
    if (argc < 3) usage("needs LIBRARY GUID");
    double stop = 1.0, h = 1e-3, save_t = -1.0, restore_t = 0.0;
    const char *save_file = NULL, *restore_file = NULL;
    for (int i = 3; i < argc; i++) {
        const char *a = argv[i];
        int more = i + 1 < argc;
        if (!strcmp(a, "--stop") && more) stop = atof(argv[++i]);
        else if (!strcmp(a, "--step") && more) h = atof(argv[++i]);
        else if ((!strcmp(a, "-r") || !strcmp(a, "-i") || !strcmp(a, "-b")) && more) {
            if (n_starts == MAX) usage("too many start values");
            start_types[n_starts] = a[1];
            parse_setting(argv[++i], &starts[n_starts++]);
        } else if (!strcmp(a, "--inputs") && more) {
            read_inputs(argv[++i]);
        } else if ((!strcmp(a, "-R") || !strcmp(a, "-I") || !strcmp(a, "-B")) && more) {
            if (n_records == MAX) usage("too many recorded variables");
            records[n_records].type = a[1];
            records[n_records++].vr = (fmi2ValueReference)strtoul(argv[++i], NULL, 10);
        } else if (!strcmp(a, "--save") && i + 2 < argc) {
            save_t = atof(argv[++i]);
            save_file = argv[++i];
        } else if (!strcmp(a, "--restore") && i + 2 < argc) {
            restore_file = argv[++i];
            restore_t = atof(argv[++i]);
        } else usage("unknown option");
    }

    load_library(argv[1]);
    static fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};
    fmi2Component c = fmi2Instantiate("run", fmi2CoSimulation, argv[2], "file:///", &callbacks,
                                      fmi2False, fmi2False);
    if (!c) {
        printf("status fmi2Instantiate NULL\n");
        return 3;
    }
    double t = 0.0; /* the time of the call that failed, for the status lines */
#define CHECK(call, name)                                                                  \
    do {                                                                                   \
        fmi2Status s_ = (call);                                                            \
        if (s_ != fmi2OK) {                                                                \
            printf("status %s %d", name, s_);                                              \
            print_real(t);                                                                 \
            printf("\n");                                                                  \
            if (s_ > fmi2Warning) {                                                        \
                fmi2FreeInstance(c);                                                       \
                return 3;                                                                  \
            }                                                                              \
        }                                                                                  \
    } while (0)

    for (int i = 0; i < n_starts; i++) {
        fmi2Integer n = (fmi2Integer)starts[i].value;
        if (start_types[i] == 'r') CHECK(fmi2SetReal(c, &starts[i].vr, 1, &starts[i].value), "fmi2SetReal");
        else if (start_types[i] == 'i') CHECK(fmi2SetInteger(c, &starts[i].vr, 1, &n), "fmi2SetInteger");
        else CHECK(fmi2SetBoolean(c, &starts[i].vr, 1, &n), "fmi2SetBoolean");
    }
    CHECK(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, stop), "fmi2SetupExperiment");
    CHECK(fmi2EnterInitializationMode(c), "fmi2EnterInitializationMode");
    CHECK(fmi2ExitInitializationMode(c), "fmi2ExitInitializationMode");

    long k0 = 0;
    if (restore_file) {
        FILE *f = fopen(restore_file, "rb");
        if (!f) usage("cannot open the --restore file");
        static fmi2Byte bytes[1 << 20];
        size_t n = fread(bytes, 1, sizeof bytes, f);
        if (!feof(f)) usage("the --restore file is larger than 1 MiB");
        fclose(f);
        fmi2FMUstate state = NULL;
        CHECK(fmi2DeSerializeFMUstate(c, bytes, n, &state), "fmi2DeSerializeFMUstate");
        CHECK(fmi2SetFMUstate(c, state), "fmi2SetFMUstate");
        CHECK(fmi2FreeFMUstate(c, &state), "fmi2FreeFMUstate");
        k0 = (long)(restore_t / h + 0.5);
    }
    long steps = (long)(stop / h + 0.5);
    size_t next_input = 0;
    int saved = 0;
    while (next_input < n_inputs && inputs[next_input].k < k0) next_input++;
    for (long k = k0;; k++) {
        t = (double)k * h;
        print_real(t);
        for (int i = 0; i < n_records; i++) {
            fmi2Real x;
            fmi2Integer n;
            if (records[i].type == 'R') {
                CHECK(fmi2GetReal(c, &records[i].vr, 1, &x), "fmi2GetReal");
                print_real(x);
            } else {
                if (records[i].type == 'I') CHECK(fmi2GetInteger(c, &records[i].vr, 1, &n), "fmi2GetInteger");
                else CHECK(fmi2GetBoolean(c, &records[i].vr, 1, &n), "fmi2GetBoolean");
                printf(" %d", n);
            }
        }
        printf("\n");
        if (k == steps) break;
        for (; next_input < n_inputs && inputs[next_input].k == k; next_input++)
            CHECK(fmi2SetReal(c, &inputs[next_input].vr, 1, &inputs[next_input].value), "fmi2SetReal");
        if (save_file && (long)(save_t / h + 0.5) == k) {
            fmi2FMUstate state = NULL;
            size_t size = 0;
            CHECK(fmi2GetFMUstate(c, &state), "fmi2GetFMUstate");
            CHECK(fmi2SerializedFMUstateSize(c, state, &size), "fmi2SerializedFMUstateSize");
            fmi2Byte *bytes = malloc(size);
            if (!bytes) usage("out of memory");
            CHECK(fmi2SerializeFMUstate(c, state, bytes, size), "fmi2SerializeFMUstate");
            FILE *f = fopen(save_file, "wb");
            if (!f || fwrite(bytes, 1, size, f) != size) usage("cannot write the --save file");
            fclose(f);
            free(bytes);
            CHECK(fmi2FreeFMUstate(c, &state), "fmi2FreeFMUstate");
            saved = 1;
        }
        fmi2Status s = fmi2DoStep(c, t, h, fmi2True);
        if (s != fmi2OK) {
            printf("status fmi2DoStep %d", s);
            print_real(t);
            printf("\n");
            if (s > fmi2Warning) {
                fmi2Real x;
                fmi2ValueReference vr = 0;
                for (int i = n_records - 1; i >= 0; i--)
                    if (records[i].type == 'R') vr = records[i].vr;
                printf("status fmi2GetReal %d", fmi2GetReal(c, &vr, 1, &x));
                print_real(t);
                printf("\n");
                fmi2FreeInstance(c);
                return 3;
            }
        }
    }
    if (save_file && !saved) usage("--save T: T is not a communication point of the run");
    CHECK(fmi2Terminate(c), "fmi2Terminate");
    fmi2FreeInstance(c);
    free(inputs);
    return 0;
}
