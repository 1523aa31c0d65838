/* Robustness harness of the FMU binary (docs/robustness.md): loads the shared library
 * with dlopen, as an importer does, and runs
 *
 *   robust_harness life    <lib.so> <guidForward> <guidInverse> <cycles>
 *       both models: a full life cycle along a trajectory with FMU state
 *       get/set/serialize/deserialize, refused calls (NULL arguments,
 *       unknown value references, wrong GUID, bad steps, illegal calls),
 *       then <cycles> instantiate/free cycles;
 *   robust_harness save    <lib.so> <guid> F|I <blob>
 *       runs 50 steps, writes the serialized FMU state to <blob> and the
 *       outputs now and after one more step to <blob>.expect;
 *   robust_harness restore <lib.so> <guid> F|I <blob>
 *       in a new process: restores <blob> and checks the outputs bit for
 *       bit and the next step against <blob>.expect.
 *
 * Built with gcc against the standard FMI 2.0 headers that fmpy ships;
 * run under valgrind memcheck by scripts/robustness.sh. Exit status 0 iff
 * every check passed.
 *
 * Value references are those of the model descriptions (the FMU contract):
 * PcrInverse inputs p, rpy = 0..5, PcrForward inputs q = 10..15, F, M =
 * 52..57, residual_norm = 58, iterations = 59, converged = 60.
 */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

static int failures = 0;
static int logged_errors = 0;

#define CHECK(cond, ...)                                   \
    do {                                                   \
        if (!(cond)) {                                     \
            fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__); \
            fprintf(stderr, __VA_ARGS__);                  \
            fprintf(stderr, "\n");                         \
            failures++;                                    \
        }                                                  \
    } while (0)

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    char buf[2048];
    va_list ap;
    (void)env;
    (void)name;
    va_start(ap, message);
    vsnprintf(buf, sizeof buf, message, ap);
    va_end(ap);
    if (category == NULL) {
        fprintf(stderr, "FAIL: message with a NULL category: %s\n", buf);
        failures++;
    }
    if (status == fmi2Error) logged_errors++;
    if (getenv("HARNESS_VERBOSE")) fprintf(stderr, "[%s] %s\n", category, buf);
}

/* the functions, looked up with dlsym */
static struct {
    fmi2InstantiateTYPE *instantiate;
    fmi2FreeInstanceTYPE *free_instance;
    fmi2SetupExperimentTYPE *setup;
    fmi2EnterInitializationModeTYPE *enter;
    fmi2ExitInitializationModeTYPE *exit_init;
    fmi2TerminateTYPE *terminate;
    fmi2ResetTYPE *reset;
    fmi2GetRealTYPE *get_real;
    fmi2SetRealTYPE *set_real;
    fmi2GetBooleanTYPE *get_boolean;
    fmi2GetFMUstateTYPE *get_state;
    fmi2SetFMUstateTYPE *set_state;
    fmi2FreeFMUstateTYPE *free_state;
    fmi2SerializedFMUstateSizeTYPE *state_size;
    fmi2SerializeFMUstateTYPE *serialize;
    fmi2DeSerializeFMUstateTYPE *deserialize;
    fmi2DoStepTYPE *do_step;
    fmi2GetBooleanStatusTYPE *get_boolean_status;
    fmi2GetVersionTYPE *get_version;
} F;

static void *lib;

static void *sym(const char *name) {
    void *p = dlsym(lib, name);
    if (!p) {
        fprintf(stderr, "missing symbol %s\n", name);
        exit(2);
    }
    return p;
}

static void load(const char *path) {
    lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "dlopen %s: %s\n", path, dlerror());
        exit(2);
    }
    F.instantiate = sym("fmi2Instantiate");
    F.free_instance = sym("fmi2FreeInstance");
    F.setup = sym("fmi2SetupExperiment");
    F.enter = sym("fmi2EnterInitializationMode");
    F.exit_init = sym("fmi2ExitInitializationMode");
    F.terminate = sym("fmi2Terminate");
    F.reset = sym("fmi2Reset");
    F.get_real = sym("fmi2GetReal");
    F.set_real = sym("fmi2SetReal");
    F.get_boolean = sym("fmi2GetBoolean");
    F.get_state = sym("fmi2GetFMUstate");
    F.set_state = sym("fmi2SetFMUstate");
    F.free_state = sym("fmi2FreeFMUstate");
    F.state_size = sym("fmi2SerializedFMUstateSize");
    F.serialize = sym("fmi2SerializeFMUstate");
    F.deserialize = sym("fmi2DeSerializeFMUstate");
    F.do_step = sym("fmi2DoStep");
    F.get_boolean_status = sym("fmi2GetBooleanStatus");
    F.get_version = sym("fmi2GetVersion");
}

static const fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};

/* ---- the models' value references ---- */
static const fmi2ValueReference INV_IN[6] = {0, 1, 2, 3, 4, 5};
static const fmi2ValueReference FWD_IN[6] = {10, 11, 12, 13, 14, 15};
static fmi2ValueReference OUT[64];
static size_t n_out;

static void outputs_of(char model) {
    n_out = 0;
    for (unsigned vr = 0; vr < 52; vr++) {
        int is_input = model == 'I' ? vr < 6 : (vr >= 10 && vr < 16);
        int is_quat = vr >= 6 && vr < 10;
        if (is_input || (model == 'I' && is_quat)) continue;
        OUT[n_out++] = vr;
    }
    OUT[n_out++] = 58;
}

/* start values of the motion inputs (home pose / home motor angles are
 * read from the FMU at instantiation) */
static double start_in[6];

static const fmi2ValueReference *inputs(char model) { return model == 'I' ? INV_IN : FWD_IN; }

static void trajectory(char model, int k, double out[6]) {
    double s = 2.0 * M_PI * k / 200.0;
    for (int j = 0; j < 6; j++) {
        double a = (model == 'I' && j < 3) ? 0.016 : 0.04;
        out[j] = start_in[j] + a * sin((1.0 + 0.37 * j) * s) * (0.5 + 0.5 * cos(s + j));
    }
}

static fmi2Component make(const char *guid, const char *name) {
    return F.instantiate(name, fmi2CoSimulation, guid, "file:///tmp/pcr-robust/resources",
                         &callbacks, fmi2False, fmi2False);
}

/* instantiated -> step mode at t = 0; remembers the start inputs */
static int init(fmi2Component c, char model) {
    int ok = F.setup(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK;
    ok = ok && F.enter(c) == fmi2OK;
    ok = ok && F.get_real(c, inputs(model), 6, start_in) == fmi2OK;
    ok = ok && F.exit_init(c) == fmi2OK;
    return ok;
}

static int step_to(fmi2Component c, char model, int k, double *t) {
    double u[6];
    trajectory(model, k, u);
    fmi2Status s = F.set_real(c, inputs(model), 6, u);
    if (s != fmi2OK) return 0;
    s = F.do_step(c, *t, 0.01, fmi2True);
    *t += 0.01;
    return s == fmi2OK;
}

static unsigned char *serialize(fmi2Component c, size_t *n) {
    fmi2FMUstate st = NULL;
    unsigned char *buf = NULL;
    *n = 0;
    if (F.get_state(c, &st) != fmi2OK) return NULL;
    if (F.state_size(c, st, n) == fmi2OK && *n > 0) {
        buf = malloc(*n);
        if (F.serialize(c, st, (fmi2Byte *)buf, *n) != fmi2OK) {
            free(buf);
            buf = NULL;
        }
    }
    CHECK(F.free_state(c, &st) == fmi2OK && st == NULL, "fmi2FreeFMUstate");
    return buf;
}

/* ---- life ---- */
static void life(const char *guid, const char *other_guid, char model) {
    fmi2Component c = make(guid, "life");
    CHECK(c != NULL, "instantiate %c", model);
    if (!c) return;
    CHECK(init(c, model), "init %c", model);
    double t = 0.0, y[64], y2[64];
    int k;
    for (k = 0; k < 100; k++) CHECK(step_to(c, model, k, &t), "%c step %d", model, k);

    /* refused calls: each must be fmi2Error and change nothing */
    int before = logged_errors;
    fmi2ValueReference bad_vr[2] = {4000000000u, 127};
    double v[2] = {0.0, 0.0};
    CHECK(F.set_real(c, bad_vr, 2, v) == fmi2Error, "unknown vr");
    CHECK(F.get_real(c, bad_vr, 1, v) == fmi2Error, "unknown vr get");
    CHECK(F.set_real(c, inputs(model), 1, NULL) == fmi2Error, "NULL values");
    CHECK(F.get_real(c, NULL, 3, v) == fmi2Error, "NULL vr");
    CHECK(F.set_real(c, NULL, 0, NULL) == fmi2OK, "nvr = 0 with NULL arrays");
    double nan = NAN;
    CHECK(F.set_real(c, inputs(model), 1, &nan) == fmi2Error, "NaN input");
    CHECK(F.do_step(c, t, 0.0, fmi2True) == fmi2Error, "h = 0");
    CHECK(F.do_step(c, t, -1.0, fmi2True) == fmi2Error, "h < 0");
    CHECK(F.do_step(c, t + 5.0, 0.01, fmi2True) == fmi2Error, "wrong time");
    CHECK(F.enter(c) == fmi2Error, "enter init in step mode");
    CHECK(F.get_state(c, NULL) == fmi2Error, "NULL state pointer");
    CHECK(F.set_state(c, NULL) == fmi2Error, "NULL state");
    CHECK(F.deserialize(c, "garbage", 7, &(fmi2FMUstate){NULL}) == fmi2Error, "garbage blob");
    CHECK(logged_errors >= before + 12, "every refusal logged (%d)", logged_errors - before);
    CHECK(make(other_guid[0] ? "{bad-guid}" : "", "x") == NULL, "wrong GUID refused");
    fmi2Component me = F.instantiate("me", fmi2ModelExchange, guid, NULL, &callbacks, 0, 0);
    CHECK(me != NULL, "ModelExchange accepted");
    if (me != NULL) F.free_instance(me);

    /* FMU state round trip: save, move on, restore, the same step again */
    fmi2FMUstate st = NULL;
    CHECK(F.get_state(c, &st) == fmi2OK, "get state");
    double t_saved = t;
    CHECK(step_to(c, model, k, &t), "step after save");
    CHECK(F.get_real(c, OUT, n_out, y) == fmi2OK, "outputs");
    CHECK(F.set_state(c, st) == fmi2OK, "set state");
    t = t_saved;
    CHECK(step_to(c, model, k, &t), "step after restore");
    CHECK(F.get_real(c, OUT, n_out, y2) == fmi2OK, "outputs");
    CHECK(memcmp(y, y2, n_out * sizeof(double)) == 0, "%c: restored step differs", model);
    CHECK(F.free_state(c, &st) == fmi2OK, "free state");

    /* serialize into a buffer that is exactly right, and one that is short */
    size_t n = 0;
    unsigned char *blob = serialize(c, &n);
    CHECK(blob != NULL && n > 0, "serialize");
    if (blob) {
        fmi2FMUstate s2 = NULL, own = NULL;
        CHECK(F.get_state(c, &own) == fmi2OK, "get");
        size_t m = 0;
        CHECK(F.state_size(c, own, &m) == fmi2OK && m == n, "size");
        unsigned char *small = malloc(n - 1);
        CHECK(F.serialize(c, own, (fmi2Byte *)small, n - 1) == fmi2Error, "short buffer");
        free(small);
        CHECK(F.free_state(c, &own) == fmi2OK, "free");
        CHECK(F.deserialize(c, (fmi2Byte *)blob, n, &s2) == fmi2OK, "deserialize own");
        CHECK(F.deserialize(c, (fmi2Byte *)blob, n - 1, &s2) == fmi2Error, "truncated");
        CHECK(F.set_state(c, s2) == fmi2OK, "set deserialized");
        CHECK(F.free_state(c, &s2) == fmi2OK, "free deserialized");
        free(blob);
    }
    /* a failed step and a reset */
    double far[6] = {0, 0, 3.0, 0, 0, 0};
    if (model == 'F') for (int j = 0; j < 6; j++) far[j] = (j % 2) ? -0.3 : 1.5;
    F.set_real(c, inputs(model), 6, far);
    fmi2Status s = F.do_step(c, t, 0.01, fmi2True);
    CHECK(s == fmi2Discard || s == fmi2OK || s == fmi2Warning, "far step: %d", s);
    CHECK(F.reset(c) == fmi2OK, "reset");
    CHECK(init(c, model), "init after reset");
    CHECK(F.terminate(c) == fmi2OK, "terminate");
    F.free_instance(c);
    F.free_instance(NULL); /* ignored */
}

static void cycles(const char *guid, char model, int n) {
    for (int i = 0; i < n; i++) {
        fmi2Component c = make(guid, "cycle");
        if (!c) {
            CHECK(0, "cycle %d: instantiate", i);
            return;
        }
        if (i % 500 == 0) {
            CHECK(init(c, model), "cycle init");
            fmi2FMUstate st = NULL;
            CHECK(F.get_state(c, &st) == fmi2OK, "cycle state");
            CHECK(F.free_state(c, &st) == fmi2OK, "cycle free state");
        }
        F.free_instance(c);
    }
}

/* ---- save / restore across processes ---- */
static char *expect_path(const char *blob) {
    static char p[4096];
    snprintf(p, sizeof p, "%s.expect", blob);
    return p;
}

static int save(const char *guid, char model, const char *path) {
    fmi2Component c = make(guid, "save");
    CHECK(c && init(c, model), "init");
    double t = 0.0, y[64], y_next[64];
    int k;
    for (k = 0; k < 50; k++) CHECK(step_to(c, model, k, &t), "step %d", k);
    size_t n = 0;
    unsigned char *blob = serialize(c, &n);
    CHECK(blob != NULL, "serialize");
    CHECK(F.get_real(c, OUT, n_out, y) == fmi2OK, "outputs");
    CHECK(step_to(c, model, k, &t), "next step");
    CHECK(F.get_real(c, OUT, n_out, y_next) == fmi2OK, "outputs");
    FILE *f = fopen(path, "wb");
    CHECK(f && blob && fwrite(blob, 1, n, f) == n, "write blob");
    if (f) fclose(f);
    f = fopen(expect_path(path), "wb");
    CHECK(f != NULL, "open expect");
    if (f) {
        fwrite(&t, sizeof t, 1, f);
        fwrite(y, sizeof(double), n_out, f);
        fwrite(y_next, sizeof(double), n_out, f);
        fclose(f);
    }
    free(blob);
    F.free_instance(c);
    return failures;
}

static int restore(const char *guid, char model, const char *path) {
    FILE *f = fopen(path, "rb");
    CHECK(f != NULL, "open blob");
    if (!f) return failures;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *blob = malloc(n);
    CHECK(fread(blob, 1, n, f) == (size_t)n, "read blob");
    fclose(f);
    double t_end, y[64], y_next[64], z[64];
    f = fopen(expect_path(path), "rb");
    CHECK(f != NULL, "open expect");
    if (!f) return failures;
    CHECK(fread(&t_end, sizeof t_end, 1, f) == 1, "read");
    CHECK(fread(y, sizeof(double), n_out, f) == n_out, "read");
    CHECK(fread(y_next, sizeof(double), n_out, f) == n_out, "read");
    fclose(f);

    fmi2Component c = make(guid, "restore");
    CHECK(c && init(c, model), "init");
    fmi2FMUstate st = NULL;
    CHECK(F.deserialize(c, (fmi2Byte *)blob, (size_t)n, &st) == fmi2OK, "deserialize");
    CHECK(F.set_state(c, st) == fmi2OK, "set state");
    CHECK(F.free_state(c, &st) == fmi2OK, "free state");
    CHECK(F.get_real(c, OUT, n_out, z) == fmi2OK, "outputs");
    CHECK(memcmp(y, z, n_out * sizeof(double)) == 0, "restored outputs differ");
    double t = t_end - 0.01;
    CHECK(step_to(c, model, 50, &t), "next step");
    CHECK(F.get_real(c, OUT, n_out, z) == fmi2OK, "outputs");
    double worst = 0.0;
    for (size_t i = 0; i < n_out; i++) {
        double d = fabs(z[i] - y_next[i]) / (1.0 + fabs(y_next[i]));
        if (d > worst) worst = d;
    }
    int same = memcmp(z, y_next, n_out * sizeof(double)) == 0;
    printf("restore %c in another process: outputs bit for bit, next step %s (max rel %.3g)\n",
           model, same ? "bit for bit" : "differs", worst);
    CHECK(worst < 1e-9, "next step after restore differs by %g", worst);
    free(blob);
    F.free_instance(c);
    return failures;
}

int main(int argc, char **argv) {
    if (argc < 3) {
        fprintf(stderr, "usage: see the header of robust_harness.c\n");
        return 2;
    }
    load(argv[2]);
    CHECK(strcmp(F.get_version(), "2.0") == 0, "version");
    if (strcmp(argv[1], "life") == 0 && argc == 6) {
        int n = atoi(argv[5]);
        outputs_of('F');
        life(argv[3], argv[4], 'F');
        cycles(argv[3], 'F', n / 2);
        outputs_of('I');
        life(argv[4], argv[3], 'I');
        cycles(argv[4], 'I', n / 2);
        printf("life: both models, %d instantiate/free cycles, %d failures\n", n, failures);
    } else if ((strcmp(argv[1], "save") == 0 || strcmp(argv[1], "restore") == 0) && argc == 6) {
        char model = argv[4][0];
        outputs_of(model);
        if (argv[1][0] == 's')
            save(argv[3], model, argv[5]);
        else
            restore(argv[3], model, argv[5]);
    } else {
        fprintf(stderr, "bad arguments\n");
        return 2;
    }
    if (!getenv("HARNESS_KEEP_LOADED")) dlclose(lib);
    return failures == 0 ? 0 : 1;
}
