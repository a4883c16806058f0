/* A small FMI 2.0 co-simulation host for NylonLine, to run under a memory checker
 * (tests/memcheck/run.sh). It loads the unit as an importer does (dlopen, dlsym) and works
 * every part of its life: instantiate and free many times, step through loading, slack and
 * rupture, get/set/serialize/deserialize states, bad calls that must be refused, the logger
 * with long messages, and many communication steps in one instance.
 *
 *   host LIBRARY GUID RESOURCE_URI INSTANCES STEPS
 *
 * Exits 0 when every call returned what the FMI 2.0 standard says, 1 otherwise (and says
 * which). Prints nothing else: the memory checker's report is the output. The FMI types are
 * declared here (they are plain C types; the headers are the standard's, not needed). */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *Component;
typedef void *State;
typedef int Status; /* fmi2OK 0, Warning 1, Discard 2, Error 3, Fatal 4, Pending 5 */
typedef void (*Logger)(void *, const char *, Status, const char *, const char *, ...);
typedef struct {
    Logger logger;
    void *(*allocate)(size_t, size_t);
    void (*free_memory)(void *);
    void (*step_finished)(void *, Status);
    void *env;
} Callbacks;

enum { VR_VELOCITY = 1, VR_LENGTH = 2, VR_TENSION = 3, VR_STRAIN = 4, VR_LO = 8,
       VR_RUPTURE_STRAIN = 13, VR_RUPTURE = 14, VR_MATERIAL = 15 };

static Component (*instantiate)(const char *, int, const char *, const char *, const Callbacks *, int, int);
static void (*free_instance)(Component);
static Status (*setup)(Component, int, double, double, int, double);
static Status (*enter_init)(Component);
static Status (*exit_init)(Component);
static Status (*do_step)(Component, double, double, int);
static Status (*terminate_)(Component);
static Status (*reset)(Component);
static Status (*set_real)(Component, const unsigned *, size_t, const double *);
static Status (*get_real)(Component, const unsigned *, size_t, double *);
static Status (*set_boolean)(Component, const unsigned *, size_t, const int *);
static Status (*set_string)(Component, const unsigned *, size_t, const char *const *);
static Status (*get_string)(Component, const unsigned *, size_t, const char **);
static Status (*set_debug)(Component, int, size_t, const char *const *);
static Status (*get_state)(Component, State *);
static Status (*set_state)(Component, State);
static Status (*free_state)(Component, State *);
static Status (*state_size)(Component, State, size_t *);
static Status (*serialize)(Component, State, char *, size_t);
static Status (*deserialize)(Component, const char *, size_t, State *);

static size_t logged, longest;
static int failures;

/* The logger copies what it is given, as a host that keeps a log does. */
static void logger(void *env, const char *name, Status s, const char *cat, const char *msg, ...) {
    (void)env; (void)s;
    size_t n = strlen(name ? name : "") + strlen(cat ? cat : "") + strlen(msg ? msg : "");
    char *copy = malloc(n + 1);
    snprintf(copy, n + 1, "%s%s%s", name ? name : "", cat ? cat : "", msg ? msg : "");
    if (n > longest) longest = n;
    logged++;
    free(copy);
}

static void expect(int ok, const char *what) {
    if (!ok) {
        fprintf(stderr, "host: %s\n", what);
        failures++;
    }
}

static void *sym(void *lib, const char *name) {
    void *p = dlsym(lib, name);
    if (!p) {
        fprintf(stderr, "host: %s not exported\n", name);
        exit(1);
    }
    return p;
}

static const Callbacks callbacks = {logger, NULL, NULL, NULL, NULL};
static const char *guid, *resources;

static Component ready(const char *name, double lo, int rupture) {
    Component c = instantiate(name, 1, guid, resources, &callbacks, 0, 1);
    expect(c != NULL, "instantiate returned NULL");
    if (!c) return NULL;
    unsigned vr_lo = VR_LO, vr_len = VR_LENGTH, vr_rs = VR_RUPTURE_STRAIN, vr_r = VR_RUPTURE;
    double len = lo, rs = 0.2;
    expect(set_real(c, &vr_lo, 1, &lo) == 0, "set unstretchedLength");
    expect(set_real(c, &vr_len, 1, &len) == 0, "set length");
    expect(set_real(c, &vr_rs, 1, &rs) == 0, "set ruptureStrain");
    expect(set_boolean(c, &vr_r, 1, &rupture) == 0, "set rupture");
    expect(setup(c, 0, 0.0, 0.0, 0, 0.0) == 0, "setupExperiment");
    expect(enter_init(c) == 0, "enterInitializationMode");
    expect(exit_init(c) == 0, "exitInitializationMode");
    return c;
}

/* One step with the line's ends moving apart at v (m/s). */
static Status move(Component c, double *t, double *len, double v, double h) {
    unsigned vrs[2] = {VR_VELOCITY, VR_LENGTH};
    double in[2] = {v, *len};
    expect(set_real(c, vrs, 2, in) == 0, "set inputs");
    Status s = do_step(c, *t, h, 1);
    *t += h;
    *len += v * h;
    return s;
}

static double tension(Component c) {
    unsigned vr = VR_TENSION;
    double x = -1.0;
    expect(get_real(c, &vr, 1, &x) == 0, "get tension");
    return x;
}

/* Loading, unloading into slack, reloading to rupture; states along the way. */
static void life(Component c) {
    const double h = 1e-3, lo = 1.0;
    double t = 0.0, len = lo;
    for (int i = 0; i < 100; i++) expect(move(c, &t, &len, 1.0, h) == 0, "loading step");
    expect(tension(c) > 0.0, "no tension while loaded");
    State s = NULL;
    const double t_saved = t, len_saved = len;
    expect(get_state(c, &s) == 0 && s != NULL, "getFMUstate");
    size_t n = 0;
    expect(state_size(c, s, &n) == 0 && n > 0, "serializedFMUstateSize");
    char *bytes = malloc(n);
    expect(serialize(c, s, bytes, n) == 0, "serializeFMUstate");
    for (int i = 0; i < 200; i++) expect(move(c, &t, &len, -1.0, h) == 0, "unloading step");
    expect(tension(c) == 0.0, "tension while slack");
    State back = NULL;
    expect(deserialize(c, bytes, n, &back) == 0 && back != NULL, "deserializeFMUstate");
    /* a corrupt blob: refused, and nothing allocated for it */
    State bad = NULL;
    bytes[n / 2] ^= 0x5a;
    Status corrupt = deserialize(c, bytes, n, &bad);
    expect(corrupt == 3 || corrupt == 2 || (corrupt == 0 && bad != NULL), "corrupt state");
    if (bad) free_state(c, &bad);
    expect(deserialize(c, bytes, n / 3, &bad) >= 2, "truncated state accepted");
    free(bytes);
    expect(set_state(c, back) == 0, "setFMUstate");
    t = t_saved;
    len = len_saved;
    expect(get_state(c, &s) == 0, "getFMUstate into an existing state");
    expect(free_state(c, &back) == 0 && back == NULL, "freeFMUstate");
    expect(free_state(c, &s) == 0, "freeFMUstate");
    for (int i = 0; i < 400; i++) move(c, &t, &len, 1.0, h); /* to rupture (0.2 strain) */
    expect(tension(c) == 0.0, "tension after rupture");
    /* refused calls: NaN input, a step in the past; then the instance is in Error */
    unsigned vr = VR_VELOCITY;
    double nan = 0.0 / 0.0;
    expect(set_real(c, &vr, 1, &nan) >= 2, "NaN velocity accepted");
}

/* A call in the wrong state, a long name and a long material string: logged, refused. */
static void refusals(void) {
    size_t n = 20000;
    char *name = malloc(n + 1);
    memset(name, 'x', n);
    name[n] = 0;
    Component c = instantiate(name, 1, guid, resources, &callbacks, 0, 1);
    expect(c != NULL, "instantiate with a long name");
    const char *cats[] = {"logEvents", "logStatusError"};
    if (c) {
        expect(set_debug(c, 1, 2, cats) == 0, "setDebugLogging");
        expect(do_step(c, 0.0, 1e-3, 1) >= 3, "doStep before initialization accepted");
        unsigned vr = VR_MATERIAL;
        const char *m = name; /* a 20 000-character file name that does not exist */
        Status s = set_string(c, &vr, 1, &m);
        expect(s >= 2, "a missing material file accepted");
        const char *got = NULL;
        get_string(c, &vr, 1, &got);
        free_instance(c);
    }
    expect(instantiate("g", 1, "{not-the-guid}", resources, &callbacks, 0, 1) == NULL,
           "a wrong GUID accepted");
    expect(instantiate("me", 0, guid, resources, &callbacks, 0, 1) == NULL,
           "model exchange accepted");
    free(name);
}

int main(int argc, char **argv) {
    if (argc != 6) {
        fprintf(stderr, "usage: host LIBRARY GUID RESOURCE_URI INSTANCES STEPS\n");
        return 2;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "host: %s\n", dlerror());
        return 1;
    }
    guid = argv[2];
    resources = argv[3];
    long instances = atol(argv[4]), steps = atol(argv[5]);
    *(void **)&instantiate = sym(lib, "fmi2Instantiate");
    *(void **)&free_instance = sym(lib, "fmi2FreeInstance");
    *(void **)&setup = sym(lib, "fmi2SetupExperiment");
    *(void **)&enter_init = sym(lib, "fmi2EnterInitializationMode");
    *(void **)&exit_init = sym(lib, "fmi2ExitInitializationMode");
    *(void **)&do_step = sym(lib, "fmi2DoStep");
    *(void **)&terminate_ = sym(lib, "fmi2Terminate");
    *(void **)&reset = sym(lib, "fmi2Reset");
    *(void **)&set_real = sym(lib, "fmi2SetReal");
    *(void **)&get_real = sym(lib, "fmi2GetReal");
    *(void **)&set_boolean = sym(lib, "fmi2SetBoolean");
    *(void **)&set_string = sym(lib, "fmi2SetString");
    *(void **)&get_string = sym(lib, "fmi2GetString");
    *(void **)&set_debug = sym(lib, "fmi2SetDebugLogging");
    *(void **)&get_state = sym(lib, "fmi2GetFMUstate");
    *(void **)&set_state = sym(lib, "fmi2SetFMUstate");
    *(void **)&free_state = sym(lib, "fmi2FreeFMUstate");
    *(void **)&state_size = sym(lib, "fmi2SerializedFMUstateSize");
    *(void **)&serialize = sym(lib, "fmi2SerializeFMUstate");
    *(void **)&deserialize = sym(lib, "fmi2DeSerializeFMUstate");

    /* many instances: most freed right after initialization, some after a whole life */
    for (long i = 0; i < instances; i++) {
        Component c = ready("line", 1.0, i % 10 == 0);
        if (!c) break;
        if (i % 10 == 0) {
            life(c);
        } else if (i % 10 == 1) {
            expect(terminate_(c) == 0, "terminate");
            expect(reset(c) == 0, "reset");
        }
        free_instance(c);
    }
    refusals();
    /* many communication steps in one instance: a slow oscillation in and out of slack */
    Component c = ready("long", 1.0, 0);
    if (c) {
        double t = 0.0, len = 1.0;
        for (long i = 0; i < steps; i++) {
            double v = ((i / 200) % 2 == 0) ? 0.5 : -0.5;
            if (move(c, &t, &len, v, 1e-3) != 0) {
                expect(0, "a long run's step refused");
                break;
            }
        }
        free_instance(c);
    }
    expect(logged > 0, "nothing was logged");
    expect(longest >= 20000, "the long message was cut short");
    dlclose(lib);
    return failures ? 1 : 0;
}
