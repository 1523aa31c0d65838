/*
 * coupled_loop.c: the PCR closed loop from C, against the PCR FMUs only.
 *
 *   helix reference -> PcrInverse -> PID -> 6 DC motors (C) -> PcrForward
 *                                              ^------- tau ------'
 *
 * The FMUs are used as any FMI 2.0 importer written in C would: the unzipped
 * FMU folder is read (modelDescription.xml for the GUID and the value
 * references, by name), binaries/linux64/<modelIdentifier>.so is loaded with
 * dlopen and its fmi2* functions looked up with dlsym. Nothing else is linked.
 *
 * The motor, PID and reference are the models of
 * python/pcr_studies/coupling/drive_math.py (same exact zero-order-hold
 * discretisation), and the schedule is the Gauss-Seidel order that
 * python/pcr_studies/coupling/wiring.py derives, so the CSV this writes
 * matches the Python run to the solvers' tolerance. Every number of the
 * models is an argument: the Python driver (pcr_studies.coupling.run.run_c)
 * passes the values of its MotorParams, PidParams and HelixParams, the
 * latter read from reference_paths.json.
 *
 * Usage: coupled_loop FWD_DIR INV_DIR OUT.csv NAME=VALUE...
 *   FWD_DIR, INV_DIR: unzipped PcrForward.fmu / PcrInverse.fmu
 *   NAME=VALUE, every one of PARAMS below, no defaults:
 *     h [s] communication step; Fz [N] payload force on the platform, z;
 *     radius, z_start, z_end, z_home [m], t_approach, t_helix, t_hold [s] (helix);
 *     R [Ohm], L [H], k_t [N.m/A], J_rotor [kg.m^2], b_rotor [N.m.s/rad], N [1],
 *     J_load [kg.m^2] (motor); Kp [V/rad], Ki [V/(rad.s)], Kd [V.s/rad], u_max [V] (PID)
 * Exit status 0 when every solve converged, the path error stayed below
 * 10 mm and the joint error at the end of the hold is below 1e-6 rad;
 * 2 on bad arguments or a failing FMU call.
 * Build: gcc -std=c11 -O2 -Wall -Wextra -I<fmpy>/c-code coupled_loop.c -ldl -lm
 */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

#define NM 6 /* motors / legs */
#define PI 3.14159265358979323846

/* ---------------------------------------------------------------- FMU --- */

typedef struct {
    void *lib;
    char *xml;
    fmi2Component c;
    fmi2InstantiateTYPE *instantiate;
    fmi2SetupExperimentTYPE *setupExperiment;
    fmi2EnterInitializationModeTYPE *enterInit;
    fmi2ExitInitializationModeTYPE *exitInit;
    fmi2SetRealTYPE *setReal;
    fmi2GetRealTYPE *getReal;
    fmi2GetBooleanTYPE *getBoolean;
    fmi2DoStepTYPE *doStep;
    fmi2TerminateTYPE *terminate;
    fmi2FreeInstanceTYPE *freeInstance;
} Fmu;

static void die(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "coupled_loop: ");
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n");
    va_end(ap);
    exit(2);
}

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) die("cannot open %s", path);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    if (!s || fread(s, 1, (size_t)n, f) != (size_t)n) die("cannot read %s", path);
    s[n] = 0;
    fclose(f);
    return s;
}

/* Value of attribute `attr` in the XML start tag that contains `at`. */
static int tag_attr(const char *xml, const char *at, const char *attr, char *out, size_t len) {
    const char *start = at;
    while (start > xml && *start != '<') start--;
    const char *end = strchr(at, '>');
    char key[64];
    snprintf(key, sizeof key, " %s=\"", attr);
    for (const char *p = start; p && p < end; p++) {
        if (strncmp(p, key, strlen(key)) == 0) {
            p += strlen(key);
            const char *q = strchr(p, '"');
            size_t n = (size_t)(q - p) < len - 1 ? (size_t)(q - p) : len - 1;
            memcpy(out, p, n);
            out[n] = 0;
            return 1;
        }
    }
    return 0;
}

/* The value reference of the variable `name` (structured name, e.g. q[1]). */
static fmi2ValueReference vr_of(const Fmu *f, const char *name) {
    char key[96], val[32];
    snprintf(key, sizeof key, "name=\"%s\"", name);
    const char *p = f->xml;
    while ((p = strstr(p, key)) != NULL) {
        if (p[-1] == ' ' || p[-1] == '\n' || p[-1] == '\t') { /* not e.g. modelName= */
            if (tag_attr(f->xml, p, "valueReference", val, sizeof val)) return (fmi2ValueReference)strtoul(val, NULL, 10);
        }
        p += strlen(key);
    }
    die("no variable %s", name);
    return 0;
}

static void vrs_of(const Fmu *f, const char *base, int n, fmi2ValueReference *out) {
    char name[64];
    for (int k = 0; k < n; k++) {
        snprintf(name, sizeof name, "%s[%d]", base, k + 1);
        out[k] = vr_of(f, name);
    }
}

static void logger(fmi2ComponentEnvironment env, fmi2String inst, fmi2Status st, fmi2String cat, fmi2String msg, ...) {
    (void)env;
    if (st == fmi2OK) return;
    va_list ap;
    va_start(ap, msg);
    fprintf(stderr, "[%s %s status %d] ", inst ? inst : "?", cat ? cat : "", (int)st);
    vfprintf(stderr, msg, ap);
    fprintf(stderr, "\n");
    va_end(ap);
}

static const fmi2CallbackFunctions CALLBACKS = {logger, calloc, free, NULL, NULL};

static void *sym(void *lib, const char *name) {
    void *p = dlsym(lib, name);
    if (!p) die("missing %s: %s", name, dlerror());
    return p;
}

static void check(fmi2Status s, const char *what) {
    if (s > fmi2Warning) die("%s returned status %d", what, (int)s);
}

static void fmu_load(Fmu *f, const char *dir, const char *instance) {
    char path[4096], id[128], guid[128];
    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    f->xml = read_file(path);
    const char *cs = strstr(f->xml, "<CoSimulation");
    if (!cs || !tag_attr(f->xml, cs + 1, "modelIdentifier", id, sizeof id)) die("%s: no CoSimulation", path);
    const char *root = strstr(f->xml, "<fmiModelDescription");
    if (!root || !tag_attr(f->xml, root + 1, "guid", guid, sizeof guid)) die("%s: no guid", path);
    snprintf(path, sizeof path, "%s/binaries/linux64/%s.so", dir, id);
    f->lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!f->lib) die("dlopen %s: %s", path, dlerror());
    f->instantiate = (fmi2InstantiateTYPE *)sym(f->lib, "fmi2Instantiate");
    f->setupExperiment = (fmi2SetupExperimentTYPE *)sym(f->lib, "fmi2SetupExperiment");
    f->enterInit = (fmi2EnterInitializationModeTYPE *)sym(f->lib, "fmi2EnterInitializationMode");
    f->exitInit = (fmi2ExitInitializationModeTYPE *)sym(f->lib, "fmi2ExitInitializationMode");
    f->setReal = (fmi2SetRealTYPE *)sym(f->lib, "fmi2SetReal");
    f->getReal = (fmi2GetRealTYPE *)sym(f->lib, "fmi2GetReal");
    f->getBoolean = (fmi2GetBooleanTYPE *)sym(f->lib, "fmi2GetBoolean");
    f->doStep = (fmi2DoStepTYPE *)sym(f->lib, "fmi2DoStep");
    f->terminate = (fmi2TerminateTYPE *)sym(f->lib, "fmi2Terminate");
    f->freeInstance = (fmi2FreeInstanceTYPE *)sym(f->lib, "fmi2FreeInstance");
    char uri[4200];
    snprintf(uri, sizeof uri, "file://%s/resources", dir);
    f->c = f->instantiate(instance, fmi2CoSimulation, guid, uri, &CALLBACKS, fmi2False, fmi2False);
    if (!f->c) die("fmi2Instantiate %s failed", id);
    check(f->setupExperiment(f->c, fmi2False, 0.0, 0.0, fmi2False, 0.0), "fmi2SetupExperiment");
}

static void fmu_init(Fmu *f) {
    check(f->enterInit(f->c), "fmi2EnterInitializationMode");
    check(f->exitInit(f->c), "fmi2ExitInitializationMode");
}

static void fmu_free(Fmu *f) {
    f->terminate(f->c);
    f->freeInstance(f->c);
    dlclose(f->lib);
    free(f->xml);
}

/* ------------------------------------------------------- parameters --- */
/* The names are the fields of drive_math's HelixParams, MotorParams and
 * PidParams (and h, Fz), as the Python driver passes them. */

typedef struct {
    double h, fz;
    double radius, z_start, z_end, z_home, t_approach, t_helix, t_hold;
    double r, l, k_t, j_rotor, b_rotor, n, j_load;
    double kp, ki, kd, u_max;
} Params;

static const struct {
    const char *name;
    size_t offset;
} PARAMS[] = {
    {"h", offsetof(Params, h)},
    {"Fz", offsetof(Params, fz)},
    {"radius", offsetof(Params, radius)},
    {"z_start", offsetof(Params, z_start)},
    {"z_end", offsetof(Params, z_end)},
    {"z_home", offsetof(Params, z_home)},
    {"t_approach", offsetof(Params, t_approach)},
    {"t_helix", offsetof(Params, t_helix)},
    {"t_hold", offsetof(Params, t_hold)},
    {"R", offsetof(Params, r)},
    {"L", offsetof(Params, l)},
    {"k_t", offsetof(Params, k_t)},
    {"J_rotor", offsetof(Params, j_rotor)},
    {"b_rotor", offsetof(Params, b_rotor)},
    {"N", offsetof(Params, n)},
    {"J_load", offsetof(Params, j_load)},
    {"Kp", offsetof(Params, kp)},
    {"Ki", offsetof(Params, ki)},
    {"Kd", offsetof(Params, kd)},
    {"u_max", offsetof(Params, u_max)},
};
#define N_PARAMS (sizeof PARAMS / sizeof PARAMS[0])

/* Every PARAMS entry from NAME=VALUE arguments, each exactly once. */
static void parse_params(int argc, char **argv, Params *p) {
    int seen[N_PARAMS] = {0};
    for (int a = 0; a < argc; a++) {
        const char *eq = strchr(argv[a], '=');
        if (!eq) die("argument \"%s\" is not NAME=VALUE", argv[a]);
        size_t len = (size_t)(eq - argv[a]), k = 0;
        while (k < N_PARAMS && !(strlen(PARAMS[k].name) == len && strncmp(PARAMS[k].name, argv[a], len) == 0)) k++;
        if (k == N_PARAMS) die("unknown parameter \"%.*s\"", (int)len, argv[a]);
        if (seen[k]) die("parameter %s given twice", PARAMS[k].name);
        char *end;
        double v = strtod(eq + 1, &end);
        if (end == eq + 1 || *end || !isfinite(v)) die("%s: \"%s\" is not a finite number", PARAMS[k].name, eq + 1);
        *(double *)((char *)p + PARAMS[k].offset) = v;
        seen[k] = 1;
    }
    for (size_t k = 0; k < N_PARAMS; k++)
        if (!seen[k]) die("missing parameter %s=VALUE", PARAMS[k].name);
    if (!(p->h > 0 && p->t_approach > 0 && p->t_helix > 0 && p->t_hold >= 0))
        die("h, t_approach and t_helix must be > 0 and t_hold >= 0");
    if (!(p->l > 0 && p->n > 0 && p->n * p->n * p->j_rotor + p->j_load > 0 && p->k_t != 0 && p->u_max > 0))
        die("L, N, the inertia N^2 J_rotor + J_load and u_max must be > 0, k_t nonzero");
}

/* ------------------------------------------------- motor, PID, helix --- */
/* The models of python/pcr_studies/coupling/drive_math.py. */

#define NS 5 /* 3 states (i, w, q) + 2 held inputs (u, tau_load) */

static void matmul(const double a[NS][NS], const double b[NS][NS], double c[NS][NS]) {
    double t[NS][NS];
    for (int i = 0; i < NS; i++)
        for (int j = 0; j < NS; j++) {
            double s = 0;
            for (int k = 0; k < NS; k++) s += a[i][k] * b[k][j];
            t[i][j] = s;
        }
    memcpy(c, t, sizeof t);
}

/* exp(M): scaling and squaring with 19 Taylor terms (as drive_math.expm). */
static void expm(double m[NS][NS], double e[NS][NS]) {
    double norm = 0;
    for (int j = 0; j < NS; j++) {
        double s = 0;
        for (int i = 0; i < NS; i++) s += fabs(m[i][j]);
        if (s > norm) norm = s;
    }
    int sc = norm > 0.25 ? (int)ceil(log2(norm / 0.25)) : 0;
    if (sc < 0) sc = 0;
    double x[NS][NS], term[NS][NS];
    for (int i = 0; i < NS; i++)
        for (int j = 0; j < NS; j++) {
            x[i][j] = m[i][j] / pow(2.0, sc);
            e[i][j] = term[i][j] = (i == j);
        }
    for (int k = 1; k < 20; k++) {
        matmul(term, x, term);
        for (int i = 0; i < NS; i++)
            for (int j = 0; j < NS; j++) {
                term[i][j] /= k;
                e[i][j] += term[i][j];
            }
    }
    for (int s = 0; s < sc; s++) matmul(e, e, e);
}

typedef struct {
    double ad[3][3], bd[3][2];
    double x[NM][3]; /* i [A], w [rad/s], q [rad] */
} Motors;

/* The state space of drive_math.motor_matrices, discretised over h (drive_math.zoh). */
static void motors_init(Motors *m, const Params *p, const double *q0) {
    const double N = p->n, R = p->r, L = p->l, KT = p->k_t, h = p->h;
    double jeq = N * N * p->j_rotor + p->j_load, beq = N * N * p->b_rotor;
    double a[3][3] = {{-R / L, -KT * N / L, 0}, {N * KT / jeq, -beq / jeq, 0}, {0, 1, 0}};
    double b[3][2] = {{1 / L, 0}, {0, -1 / jeq}, {0, 0}};
    double mm[NS][NS] = {{0}}, e[NS][NS];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) mm[i][j] = a[i][j] * h;
        for (int j = 0; j < 2; j++) mm[i][3 + j] = b[i][j] * h;
    }
    expm(mm, e);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) m->ad[i][j] = e[i][j];
        for (int j = 0; j < 2; j++) m->bd[i][j] = e[i][3 + j];
    }
    for (int k = 0; k < NM; k++) {
        m->x[k][0] = m->x[k][1] = 0;
        m->x[k][2] = q0[k];
    }
}

static void motors_step(Motors *m, const double *u, const double *tau_load) {
    for (int k = 0; k < NM; k++) {
        double x[3];
        for (int i = 0; i < 3; i++)
            x[i] = m->ad[i][0] * m->x[k][0] + m->ad[i][1] * m->x[k][1] + m->ad[i][2] * m->x[k][2] + m->bd[i][0] * u[k] + m->bd[i][1] * tau_load[k];
        memcpy(m->x[k], x, sizeof x);
    }
}

/* drive_math.DiscretePid with the gains of the arguments. */
typedef struct {
    double kp, ki, kd, umax, integral[NM];
} Pid;

static void pid_init(Pid *c, const Params *p) {
    c->kp = p->kp;
    c->ki = p->ki;
    c->kd = p->kd;
    c->umax = p->u_max;
}

static double pid_raw(const Pid *c, int k, double qref, double q, double w) {
    return c->kp * (qref - q) + c->integral[k] - c->kd * w;
}

static double clamp(double v, double lim) { return v > lim ? lim : (v < -lim ? -lim : v); }

static void pid_advance(Pid *c, int k, double qref, double q, double w, double h) {
    double e = qref - q, v = pid_raw(c, k, qref, q, w);
    int sat = fabs(v) >= c->umax && ((e > 0) - (e < 0)) == ((v > 0) - (v < 0));
    if (!sat) c->integral[k] += c->ki * h * e;
}

static double quintic(double s) {
    s = s < 0 ? 0 : (s > 1 ? 1 : s);
    return s * s * s * (10 - 15 * s + 6 * s * s);
}

/* drive_math.helix_pose: the position at time t (the orientation is zero). */
static void helix(const Params *hp, double t, double *p) {
    const double rad = hp->radius, z0 = hp->z_start, z1 = hp->z_end, zh = hp->z_home, ta = hp->t_approach, th = hp->t_helix;
    if (t < ta) {
        double s = quintic(t / ta);
        p[0] = s * rad;
        p[1] = 0;
        p[2] = zh + s * (z0 - zh);
    } else {
        double s = quintic((t - ta) / th), a = 2 * PI * s;
        p[0] = rad * cos(a);
        p[1] = rad * sin(a);
        p[2] = z0 + (z1 - z0) * s;
    }
}

/* ----------------------------------------------------------------- main --- */

int main(int argc, char **argv) {
    if (argc < 4) die("usage: coupled_loop FWD_DIR INV_DIR OUT.csv NAME=VALUE... (see the head of coupled_loop.c)");
    Params par;
    parse_params(argc - 4, argv + 4, &par);
    const double h = par.h, fz = par.fz, N = par.n, R = par.r, KT = par.k_t;
    int n = (int)lround((par.t_approach + par.t_helix + par.t_hold) / h);

    Fmu fwd, inv;
    fmu_load(&fwd, argv[1], "forward");
    fmu_load(&inv, argv[2], "inverse");
    fmi2ValueReference vf_q[NM], vf_tau[NM], vf_p[3], vf_F[3], vf_conv, vi_p[3], vi_rpy[3], vi_q[NM], vi_tau[NM], vi_F[3], vi_conv;
    vrs_of(&fwd, "q", NM, vf_q);
    vrs_of(&fwd, "tau", NM, vf_tau);
    vrs_of(&fwd, "p", 3, vf_p);
    vrs_of(&fwd, "F", 3, vf_F);
    vrs_of(&inv, "p", 3, vi_p);
    vrs_of(&inv, "rpy", 3, vi_rpy);
    vrs_of(&inv, "q", NM, vi_q);
    vrs_of(&inv, "tau", NM, vi_tau);
    vrs_of(&inv, "F", 3, vi_F);
    vf_conv = vr_of(&fwd, "converged");
    vi_conv = vr_of(&inv, "converged");

    double F[3] = {0, 0, fz}, zero3[3] = {0, 0, 0};
    check(fwd.setReal(fwd.c, vf_F, 3, F), "set F");
    check(inv.setReal(inv.c, vi_F, 3, F), "set F");
    fmu_init(&fwd);
    fmu_init(&inv);

    /* Start at rest at the reference pose of t = 0 under the load. */
    double pref[3], qref[NM], tau0[NM];
    helix(&par, 0.0, pref);
    check(inv.setReal(inv.c, vi_p, 3, pref), "set p");
    check(inv.setReal(inv.c, vi_rpy, 3, zero3), "set rpy");
    check(inv.getReal(inv.c, vi_q, NM, qref), "get q");
    check(inv.getReal(inv.c, vi_tau, NM, tau0), "get tau");
    Motors mot;
    motors_init(&mot, &par, qref);
    Pid pid;
    pid_init(&pid, &par);
    for (int k = 0; k < NM; k++) pid.integral[k] = R * tau0[k] / (N * KT);

    FILE *out = fopen(argv[3], "w");
    if (!out) die("cannot write %s", argv[3]);
    fprintf(out, "t,p_ref1,p_ref2,p_ref3,p1,p2,p3");
    const char *cols[] = {"q_ref", "q", "i_a", "tau_m", "tau", "u"};
    for (int c = 0; c < 6; c++)
        for (int k = 1; k <= NM; k++) fprintf(out, ",%s%d", cols[c], k);
    fprintf(out, "\n");

    int ok = 1;
    double max_path = 0, final_err = 0;
    for (int step = 0; step <= n; step++) {
        double t = step * h, q[NM], w[NM], tau[NM], u[NM], p[3];
        fmi2Boolean cf, ci;
        /* stage 1: the outputs without feedthrough (reference pose, motor states) to their inputs */
        helix(&par, t, pref);
        for (int k = 0; k < NM; k++) q[k] = mot.x[k][2], w[k] = mot.x[k][1];
        check(inv.setReal(inv.c, vi_p, 3, pref), "set p");
        check(fwd.setReal(fwd.c, vf_q, NM, q), "set q");
        /* stage 2: the PCR outputs of those inputs (set-points, load torques) */
        check(inv.getReal(inv.c, vi_q, NM, qref), "get q");
        check(fwd.getReal(fwd.c, vf_tau, NM, tau), "get tau");
        check(fwd.getReal(fwd.c, vf_p, 3, p), "get p");
        /* stage 3: the PID output of set-point, angle and speed */
        for (int k = 0; k < NM; k++) u[k] = clamp(pid_raw(&pid, k, qref[k], q[k], w[k]), pid.umax);
        check(fwd.getBoolean(fwd.c, &vf_conv, 1, &cf), "get converged");
        check(inv.getBoolean(inv.c, &vi_conv, 1, &ci), "get converged");
        ok &= cf && ci;
        double d = sqrt(pow(p[0] - pref[0], 2) + pow(p[1] - pref[1], 2) + pow(p[2] - pref[2], 2));
        if (d > max_path) max_path = d;
        final_err = 0;
        for (int k = 0; k < NM; k++) final_err = fmax(final_err, fabs(qref[k] - q[k]));

        fprintf(out, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", t, pref[0], pref[1], pref[2], p[0], p[1], p[2]);
        for (int k = 0; k < NM; k++) fprintf(out, ",%.17g", qref[k]);
        for (int k = 0; k < NM; k++) fprintf(out, ",%.17g", q[k]);
        for (int k = 0; k < NM; k++) fprintf(out, ",%.17g", mot.x[k][0]);
        for (int k = 0; k < NM; k++) fprintf(out, ",%.17g", N * KT * mot.x[k][0]);
        for (int k = 0; k < NM; k++) fprintf(out, ",%.17g", tau[k]);
        for (int k = 0; k < NM; k++) fprintf(out, ",%.17g", u[k]);
        fprintf(out, "\n");

        if (step < n) { /* advance every part from t to t + h, inputs held */
            check(inv.doStep(inv.c, t, h, fmi2True), "PcrInverse doStep");
            check(fwd.doStep(fwd.c, t, h, fmi2True), "PcrForward doStep");
            for (int k = 0; k < NM; k++) pid_advance(&pid, k, qref[k], q[k], w[k], h);
            motors_step(&mot, u, tau);
        }
    }
    fclose(out);
    fmu_free(&fwd);
    fmu_free(&inv);
    printf("coupled_loop: %d steps of %g s, Fz = %g N: max path error %.3f mm, final joint error %.2e rad, all converged: %s\n",
           n, h, fz, 1e3 * max_path, final_err, ok ? "yes" : "no");
    return ok && max_path < 0.010 && final_err < 1e-6 ? 0 : 1;
}
