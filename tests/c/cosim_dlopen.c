/*
 * cosim_dlopen.c: a plain C co-simulation master for the PCR FMUs.
 *
 * Loads the binaries of unpacked FMUs with dlopen (nothing is unzipped here:
 * tests/c/run.sh unpacks target/fmu/Pcr{Inverse,Forward}.fmu and reads the GUIDs from their
 * modelDescription.xml) and runs the full FMI 2.0 Co-Simulation life cycle:
 *
 *   instantiate (logger callback, unknown GUID refused), setupExperiment,
 *   enter/exitInitializationMode, then a doStep loop along a small helix:
 *   PcrInverse (pose -> q) feeds PcrForward (q -> pose), the pose must come
 *   back within 1e-8 m / rad and the leg forces balance the load; FMU state
 *   get/set and serialize/deserialize (bit-identical outputs and next step);
 *   an unreachable pose (fmi2Discard, converged = false, outputs held,
 *   fmi2Terminated) and the rollback that recovers; terminate, free.
 *
 * Usage: cosim_dlopen INV.so INV_GUID FWD.so FWD_GUID RESOURCE_URI [--dlclose]
 *   (INV.so = <dir>/binaries/linux64/PcrInverse.so, FWD.so likewise; the
 *   same source builds for Windows, INV.so = <dir>/binaries/win64/PcrInverse.dll,
 *   and ARM64 Linux, <dir>/binaries/aarch64-linux/PcrInverse.so: dl.h)
 *   --dlclose: unload the libraries at the end (the FMU keeps no
 *   process-wide state, so nothing leaks; tests/c/run.sh runs it under
 *   valgrind as well).
 * Exit code 0 when every status and value is as expected, 1 otherwise.
 * Headers: the FMI 2.0 headers shipped with fmpy (fmpy/c-code), the value
 * references of include/pcr_fmu_vr.h.
 */
#define _GNU_SOURCE
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dl.h"
#include "fmi2Functions.h"
#include "pcr_fmu_vr.h"

#include "check.h"

#define STATUS(call, want) CHECK((call) == (want), "%s != %s", #call, #want)

/* The importer's logger: counts messages per status; prints them to stderr
   if PCR_FMU_LOG is set (the errors this program provokes are expected). */
typedef struct {
    int count[5];
    int verbose;
} LogEnv;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    LogEnv *log = (LogEnv *)env;
    if (category == NULL || message == NULL) {
        fprintf(stderr, "FAIL: logger called with a NULL category or message\n");
        failures++;
        return;
    }
    if (status >= 0 && status <= 4) log->count[status]++;
    if (log->verbose) {
        va_list ap;
        va_start(ap, message);
        fprintf(stderr, "  [%s %s %d] ", name, category, (int)status);
        vfprintf(stderr, message, ap);
        fputc('\n', stderr);
        va_end(ap);
    }
}

/* The functions this master uses, looked up by name. */
typedef struct {
    void *lib;
    fmi2GetVersionTYPE *GetVersion;
    fmi2GetTypesPlatformTYPE *GetTypesPlatform;
    fmi2InstantiateTYPE *Instantiate;
    fmi2FreeInstanceTYPE *FreeInstance;
    fmi2SetupExperimentTYPE *SetupExperiment;
    fmi2EnterInitializationModeTYPE *EnterInitializationMode;
    fmi2ExitInitializationModeTYPE *ExitInitializationMode;
    fmi2TerminateTYPE *Terminate;
    fmi2GetRealTYPE *GetReal;
    fmi2SetRealTYPE *SetReal;
    fmi2GetBooleanTYPE *GetBoolean;
    fmi2SetBooleanTYPE *SetBoolean;
    fmi2DoStepTYPE *DoStep;
    fmi2GetFMUstateTYPE *GetFMUstate;
    fmi2SetFMUstateTYPE *SetFMUstate;
    fmi2FreeFMUstateTYPE *FreeFMUstate;
    fmi2SerializedFMUstateSizeTYPE *SerializedFMUstateSize;
    fmi2SerializeFMUstateTYPE *SerializeFMUstate;
    fmi2DeSerializeFMUstateTYPE *DeSerializeFMUstate;
    fmi2GetBooleanStatusTYPE *GetBooleanStatus;
    fmi2GetRealStatusTYPE *GetRealStatus;
} Api;

static void *sym(void *lib, const char *name) {
    void *f = dl_sym(lib, name);
    CHECK(f != NULL, "dl_sym(%s): %s", name, dl_error());
    return f;
}

static int load(Api *a, const char *path) {
    a->lib = dl_open(path);
    if (a->lib == NULL) {
        fprintf(stderr, "FAIL: dl_open(%s): %s\n", path, dl_error());
        return 0;
    }
#define LOAD(f) *(void **)(&a->f) = sym(a->lib, "fmi2" #f)
    LOAD(GetVersion);
    LOAD(GetTypesPlatform);
    LOAD(Instantiate);
    LOAD(FreeInstance);
    LOAD(SetupExperiment);
    LOAD(EnterInitializationMode);
    LOAD(ExitInitializationMode);
    LOAD(Terminate);
    LOAD(GetReal);
    LOAD(SetReal);
    LOAD(GetBoolean);
    LOAD(SetBoolean);
    LOAD(DoStep);
    LOAD(GetFMUstate);
    LOAD(SetFMUstate);
    LOAD(FreeFMUstate);
    LOAD(SerializedFMUstateSize);
    LOAD(SerializeFMUstate);
    LOAD(DeSerializeFMUstate);
    LOAD(GetBooleanStatus);
    LOAD(GetRealStatus);
#undef LOAD
    return failures == 0;
}

static void range(fmi2ValueReference *vr, fmi2ValueReference first, size_t n) {
    for (size_t i = 0; i < n; i++) vr[i] = first + (fmi2ValueReference)i;
}

/* Helix of the paper scaled down to a few steps around the home pose:
   radius 0.02 m, z from 0.50 to 0.48 m, a small roll and yaw. */
static void pose_at(int k, int n, double pose[6]) {
    double s = (double)k / n, a = 2.0 * M_PI * s;
    pose[0] = 0.02 * cos(a) - 0.02;
    pose[1] = 0.02 * sin(a);
    pose[2] = 0.50 - 0.02 * s;
    pose[3] = 0.05 * sin(a);
    pose[4] = 0.0;
    pose[5] = 0.03 * s;
}

static fmi2Boolean converged(const Api *a, fmi2Component c) {
    fmi2ValueReference vr = PCR_VR_converged;
    fmi2Boolean b = fmi2False;
    STATUS(a->GetBoolean(c, &vr, 1, &b), fmi2OK);
    return b;
}

static double max_abs_diff(const double *x, const double *y, size_t n) {
    double m = 0.0;
    for (size_t i = 0; i < n; i++) m = worse(m, fabs(x[i] - y[i]));
    return m;
}

int main(int argc, char **argv) {
    int unload = argc == 7 && strcmp(argv[6], "--dlclose") == 0;
    if (argc != 6 && !unload) {
        fprintf(stderr, "usage: %s INV.so INV_GUID FWD.so FWD_GUID RESOURCE_URI [--dlclose]\n",
                argv[0]);
        return 2;
    }
    Api inv, fwd;
    if (!load(&inv, argv[1]) || !load(&fwd, argv[3])) return 1;
    CHECK(strcmp(inv.GetVersion(), "2.0") == 0, "fmi2GetVersion = %s", inv.GetVersion());
    CHECK(strcmp(inv.GetTypesPlatform(), "default") == 0, "fmi2GetTypesPlatform");

    const int verbose = getenv("PCR_FMU_LOG") != NULL;
    LogEnv log_inv = {{0}, verbose}, log_fwd = {{0}, verbose};
    const fmi2CallbackFunctions cb_inv = {logger, NULL, NULL, NULL, &log_inv};
    const fmi2CallbackFunctions cb_fwd = {logger, NULL, NULL, NULL, &log_fwd};
    const char *res = argv[5];

    /* An unknown GUID is refused (NULL); Model Exchange is provided too. */
    CHECK(inv.Instantiate("bad", fmi2CoSimulation, "{not-a-guid}", res, &cb_inv, fmi2False,
                          fmi2False) == NULL, "unknown GUID accepted");
    fmi2Component me = inv.Instantiate("me", fmi2ModelExchange, argv[2], res, &cb_inv, fmi2False,
                                       fmi2False);
    CHECK(me != NULL, "ModelExchange refused");
    if (me != NULL) inv.FreeInstance(me);

    fmi2Component ci = inv.Instantiate("inverse", fmi2CoSimulation, argv[2], res, &cb_inv,
                                       fmi2False, fmi2False);
    fmi2Component cf = fwd.Instantiate("forward", fmi2CoSimulation, argv[4], res, &cb_fwd,
                                       fmi2False, fmi2False);
    if (ci == NULL || cf == NULL) {
        fprintf(stderr, "FAIL: fmi2Instantiate returned NULL\n");
        return 1;
    }

    const int n = 40;
    const double h = 0.001, stop = n * h;
    /* Wrong call order: no step before initialization (an error, logged). */
    int errors_before = log_inv.count[fmi2Error];
    STATUS(inv.DoStep(ci, 0.0, h, fmi2True), fmi2Error);
    CHECK(log_inv.count[fmi2Error] == errors_before + 1, "the error was not logged");

    STATUS(inv.SetupExperiment(ci, fmi2False, 0.0, 0.0, fmi2True, stop), fmi2OK);
    STATUS(fwd.SetupExperiment(cf, fmi2False, 0.0, 0.0, fmi2True, stop), fmi2OK);
    STATUS(inv.EnterInitializationMode(ci), fmi2OK);
    STATUS(fwd.EnterInitializationMode(cf), fmi2OK);
    /* A load on the platform, in both FMUs. */
    fmi2ValueReference vr_wrench[6];
    range(vr_wrench, PCR_VR_F, 6);
    const double wrench[6] = {0.4, -0.3, -2.0, 0.01, 0.0, -0.02};
    STATUS(inv.SetReal(ci, vr_wrench, 6, wrench), fmi2OK);
    STATUS(fwd.SetReal(cf, vr_wrench, 6, wrench), fmi2OK);
    STATUS(inv.ExitInitializationMode(ci), fmi2OK);
    STATUS(fwd.ExitInitializationMode(cf), fmi2OK);

    fmi2ValueReference vr_pose[6], vr_q[6], vr_f_leg[18];
    range(vr_pose, PCR_VR_p, 6);
    range(vr_q, PCR_VR_q, 6);
    range(vr_f_leg, PCR_VR_f_leg, 18);

    /* Start values: the home pose p = (0, 0, 0.5), rpy = 0; unloaded, all six
       motor angles are equal by the robot's symmetry. */
    double pose0[6], q[6], back[6], f_leg[18];
    STATUS(inv.GetReal(ci, vr_pose, 6, pose0), fmi2OK);
    CHECK(pose0[0] == 0.0 && pose0[1] == 0.0 && pose0[2] == 0.5, "PcrInverse start pose");

    /* The co-simulation loop: pose -> PcrInverse -> q -> PcrForward -> pose. */
    double t = 0.0, worst = 0.0, worst_balance = 0.0;
    fmi2FMUstate saved_inv = NULL, saved_fwd = NULL;
    double q_saved[6] = {0}, q_next[6] = {0}, pose_saved[6] = {0};
    for (int k = 0; k < n; k++) {
        double pose[6];
        pose_at(k, n, pose);
        if (k == n / 2) {
            STATUS(inv.GetFMUstate(ci, &saved_inv), fmi2OK);
            STATUS(fwd.GetFMUstate(cf, &saved_fwd), fmi2OK);
            memcpy(pose_saved, pose, sizeof pose);
        }
        STATUS(inv.SetReal(ci, vr_pose, 6, pose), fmi2OK);
        STATUS(inv.DoStep(ci, t, h, fmi2True), fmi2OK);
        STATUS(inv.GetReal(ci, vr_q, 6, q), fmi2OK);
        STATUS(inv.GetReal(ci, vr_f_leg, 18, f_leg), fmi2OK);
        STATUS(fwd.SetReal(cf, vr_q, 6, q), fmi2OK);
        STATUS(fwd.DoStep(cf, t, h, fmi2True), fmi2OK);
        STATUS(fwd.GetReal(cf, vr_pose, 6, back), fmi2OK);
        CHECK(converged(&inv, ci) && converged(&fwd, cf), "step %d did not converge", k);
        worst = worse(worst, max_abs_diff(pose, back, 6));
        for (int j = 0; j < 3; j++) { /* sum f_leg + F = 0 (m_platform = 0) */
            double sum = wrench[j];
            for (int i = 0; i < 6; i++) sum += f_leg[3 * i + j];
            worst_balance = worse(worst_balance, fabs(sum));
        }
        if (k == n / 2) memcpy(q_saved, q, sizeof q);
        if (k == n / 2 + 1) memcpy(q_next, q, sizeof q);
        t += h;
    }
    CHECK(worst < 1e-8, "pose round trip off by %g", worst);
    CHECK(worst_balance < 1e-9, "leg forces do not balance the load: %g N", worst_balance);
    CHECK(fabs(t - stop) < 1e-12, "time %g at the end, stop time %g", t, stop);
    /* At the stop time no further step is allowed. */
    STATUS(inv.DoStep(ci, t, h, fmi2True), fmi2Error);

    /* FMU state: roll back to step n/2, redo it and the next one. */
    STATUS(inv.SetFMUstate(ci, saved_inv), fmi2OK);
    STATUS(inv.SetReal(ci, vr_pose, 6, pose_saved), fmi2OK);
    STATUS(inv.DoStep(ci, (n / 2) * h, h, fmi2True), fmi2OK);
    STATUS(inv.GetReal(ci, vr_q, 6, q), fmi2OK);
    CHECK(memcmp(q, q_saved, sizeof q) == 0, "rolled-back step is not bit-identical");

    /* Serialize the saved state, restore it in the forward-coupled copy ... */
    size_t size = 0;
    STATUS(inv.SerializedFMUstateSize(ci, saved_inv, &size), fmi2OK);
    CHECK(size > 0, "serialized size 0");
    fmi2Byte *bytes = malloc(size);
    STATUS(inv.SerializeFMUstate(ci, saved_inv, bytes, size), fmi2OK);
    STATUS(inv.FreeFMUstate(ci, &saved_inv), fmi2OK);
    CHECK(saved_inv == NULL, "fmi2FreeFMUstate leaves the pointer set");

    /* ... in a second instance with another parameter set (the state wins). */
    fmi2Component c2 = inv.Instantiate("inverse2", fmi2CoSimulation, argv[2], res, &cb_inv,
                                       fmi2False, fmi2False);
    CHECK(c2 != NULL, "second instance");
    fmi2ValueReference vr_mass = PCR_VR_m_platform;
    const double mass = 0.7;
    STATUS(inv.SetupExperiment(c2, fmi2False, 0.0, 0.0, fmi2True, stop), fmi2OK);
    STATUS(inv.SetReal(c2, &vr_mass, 1, &mass), fmi2OK);
    STATUS(inv.EnterInitializationMode(c2), fmi2OK);
    STATUS(inv.ExitInitializationMode(c2), fmi2OK);
    fmi2FMUstate restored = NULL;
    STATUS(inv.DeSerializeFMUstate(c2, bytes, size, &restored), fmi2OK);
    STATUS(inv.SetFMUstate(c2, restored), fmi2OK);
    STATUS(inv.FreeFMUstate(c2, &restored), fmi2OK);
    free(bytes);
    STATUS(inv.SetReal(c2, vr_pose, 6, pose_saved), fmi2OK);
    STATUS(inv.DoStep(c2, (n / 2) * h, h, fmi2True), fmi2OK);
    STATUS(inv.GetReal(c2, vr_q, 6, q), fmi2OK);
    CHECK(memcmp(q, q_saved, sizeof q) == 0, "deserialized state: step not bit-identical");
    double pose[6];
    pose_at(n / 2 + 1, n, pose);
    STATUS(inv.SetReal(c2, vr_pose, 6, pose), fmi2OK);
    STATUS(inv.DoStep(c2, (n / 2 + 1) * h, h, fmi2True), fmi2OK);
    STATUS(inv.GetReal(c2, vr_q, 6, q), fmi2OK);
    CHECK(memcmp(q, q_next, sizeof q) == 0, "deserialized state: next step not bit-identical");
    inv.FreeInstance(c2);

    /* An unreachable pose (rods 0.53 m, cranks 0.23 m): fmi2Discard, the
       last good outputs, converged = false, fmi2Terminated; rollback recovers. */
    double q_good[6], q_held[6];
    STATUS(fwd.SetFMUstate(cf, saved_fwd), fmi2OK);
    STATUS(fwd.FreeFMUstate(cf, &saved_fwd), fmi2OK);
    STATUS(inv.GetFMUstate(ci, &saved_inv), fmi2OK);
    STATUS(inv.GetReal(ci, vr_q, 6, q_good), fmi2OK);
    double out_of_reach[6];
    memcpy(out_of_reach, pose_saved, sizeof out_of_reach);
    out_of_reach[2] = 1.6;
    double now = (n / 2 + 1) * h;
    STATUS(inv.SetReal(ci, vr_pose, 6, out_of_reach), fmi2OK);
    STATUS(inv.DoStep(ci, now, h, fmi2True), fmi2Discard);
    STATUS(inv.GetReal(ci, vr_q, 6, q_held), fmi2OK);
    CHECK(memcmp(q_held, q_good, sizeof q_good) == 0, "outputs changed on a failed step");
    CHECK(!converged(&inv, ci), "converged = true after a failed solve");
    fmi2Boolean terminated = fmi2False;
    double last = -1.0;
    STATUS(inv.GetBooleanStatus(ci, fmi2Terminated, &terminated), fmi2OK);
    STATUS(inv.GetRealStatus(ci, fmi2LastSuccessfulTime, &last), fmi2OK);
    CHECK(terminated == fmi2True && fabs(last - now) < 1e-12, "terminated %d at %g", terminated, last);
    STATUS(inv.SetFMUstate(ci, saved_inv), fmi2OK);
    STATUS(inv.FreeFMUstate(ci, &saved_inv), fmi2OK);
    STATUS(inv.SetReal(ci, vr_pose, 6, pose), fmi2OK);
    STATUS(inv.DoStep(ci, now, h, fmi2True), fmi2OK);
    STATUS(inv.GetReal(ci, vr_q, 6, q), fmi2OK);
    CHECK(converged(&inv, ci) && max_abs_diff(q, q_next, 6) < 1e-8, "no recovery after rollback");

    STATUS(inv.Terminate(ci), fmi2OK);
    STATUS(fwd.Terminate(cf), fmi2OK);
    inv.FreeInstance(ci);
    fwd.FreeInstance(cf);
    if (unload) {
        CHECK(dl_close(inv.lib) == 0 && dl_close(fwd.lib) == 0, "dl_close: %s", dl_error());
    }

    printf("cosim_dlopen: %d checks, %d failed; pose round trip %.2e, force balance %.2e N\n",
           checks, failures, worst, worst_balance);
    return failures == 0 ? 0 : 1;
}
