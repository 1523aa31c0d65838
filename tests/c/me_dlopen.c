/*
 * me_dlopen.c: the FMI 2.0 Model Exchange interface of the PCR FMUs, loaded
 * by path (dl.h: dlopen, or LoadLibrary on Windows), as an ODE-solver host
 * drives it.
 *
 * Both models have no continuous states and no event indicators: they are
 * algebraic in their inputs. The life cycle: instantiate (fmi2ModelExchange),
 * setupExperiment, initialization, event mode (fmi2NewDiscreteStates asks for
 * no further iteration), continuous-time mode; then along a small helix,
 * per time point: fmi2SetTime, the inputs, the outputs, fmi2GetDerivatives
 * with nx = 0, fmi2CompletedIntegratorStep (no event asked for). PcrInverse
 * (pose -> q) feeds PcrForward (q -> pose): the pose must come back within
 * 1e-8. Then terminate and free.
 *
 * Usage: me_dlopen INV.so INV_GUID FWD.so FWD_GUID [STEPS]
 *   (INV.so: <dir>/binaries/<platform>/PcrInverse.{so,dll}; STEPS default 20)
 * Exit code 0 when every status and value is as expected, 1 otherwise.
 */
#define _GNU_SOURCE
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dl.h"
#include "fmi2Functions.h"
#include "pcr_fmu_vr.h"

#include "check.h"

#define OK(call) CHECK((call) == fmi2OK, "%s failed", #call)

typedef struct {
    void *lib;
    fmi2InstantiateTYPE *Instantiate;
    fmi2FreeInstanceTYPE *FreeInstance;
    fmi2SetupExperimentTYPE *SetupExperiment;
    fmi2EnterInitializationModeTYPE *EnterInitializationMode;
    fmi2ExitInitializationModeTYPE *ExitInitializationMode;
    fmi2NewDiscreteStatesTYPE *NewDiscreteStates;
    fmi2EnterContinuousTimeModeTYPE *EnterContinuousTimeMode;
    fmi2SetTimeTYPE *SetTime;
    fmi2SetRealTYPE *SetReal;
    fmi2GetRealTYPE *GetReal;
    fmi2GetBooleanTYPE *GetBoolean;
    fmi2GetDerivativesTYPE *GetDerivatives;
    fmi2CompletedIntegratorStepTYPE *CompletedIntegratorStep;
    fmi2TerminateTYPE *Terminate;
} Api;

static int load(Api *a, const char *path) {
    a->lib = dl_open(path);
    if (a->lib == NULL) {
        fprintf(stderr, "FAIL: dl_open(%s): %s\n", path, dl_error());
        return 0;
    }
#define LOAD(f)                                                        \
    do {                                                               \
        void *p = dl_sym(a->lib, "fmi2" #f);                           \
        CHECK(p != NULL, "missing symbol fmi2%s", #f);                 \
        memcpy(&a->f, &p, sizeof p);                                   \
    } while (0)
    LOAD(Instantiate);
    LOAD(FreeInstance);
    LOAD(SetupExperiment);
    LOAD(EnterInitializationMode);
    LOAD(ExitInitializationMode);
    LOAD(NewDiscreteStates);
    LOAD(EnterContinuousTimeMode);
    LOAD(SetTime);
    LOAD(SetReal);
    LOAD(GetReal);
    LOAD(GetBoolean);
    LOAD(GetDerivatives);
    LOAD(CompletedIntegratorStep);
    LOAD(Terminate);
#undef LOAD
    return failures == 0;
}

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    (void)env;
    if (status >= fmi2Error) fprintf(stderr, "  [%s %s %d] %s\n", name, category, (int)status, message);
}

/* Instantiate for Model Exchange and bring the instance to continuous-time mode. */
static fmi2Component start(const Api *a, const char *guid, const char *name, const fmi2CallbackFunctions *cb) {
    fmi2Component c = a->Instantiate(name, fmi2ModelExchange, guid, "", cb, fmi2False, fmi2False);
    CHECK(c != NULL, "fmi2Instantiate(%s, fmi2ModelExchange)", name);
    if (c == NULL) return NULL;
    OK(a->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0));
    OK(a->EnterInitializationMode(c));
    OK(a->ExitInitializationMode(c));
    fmi2EventInfo info;
    memset(&info, 0xff, sizeof info);
    OK(a->NewDiscreteStates(c, &info));
    CHECK(info.newDiscreteStatesNeeded == fmi2False && info.terminateSimulation == fmi2False &&
              info.nextEventTimeDefined == fmi2False,
          "fmi2NewDiscreteStates of %s asks for more", name);
    OK(a->EnterContinuousTimeMode(c));
    return c;
}

static void completed(const Api *a, fmi2Component c) {
    fmi2Boolean event = fmi2True, terminate = fmi2True;
    OK(a->CompletedIntegratorStep(c, fmi2True, &event, &terminate));
    CHECK(event == fmi2False && terminate == fmi2False, "fmi2CompletedIntegratorStep asks for an event");
}

int main(int argc, char **argv) {
    if (argc != 5 && argc != 6) {
        fprintf(stderr, "usage: %s INV.so INV_GUID FWD.so FWD_GUID [STEPS]\n", argv[0]);
        return 2;
    }
    const int n = argc == 6 ? atoi(argv[5]) : 20;
    if (n < 2) {
        fprintf(stderr, "STEPS must be at least 2\n");
        return 2;
    }
    Api inv, fwd;
    if (!load(&inv, argv[1]) || !load(&fwd, argv[3])) return 1;
    const fmi2CallbackFunctions cb = {logger, NULL, NULL, NULL, NULL};
    fmi2Component ci = start(&inv, argv[2], "inverse-me", &cb);
    fmi2Component cf = start(&fwd, argv[4], "forward-me", &cb);
    if (ci == NULL || cf == NULL) return 1;

    fmi2ValueReference vr_pose[6], vr_q[6], vr_conv = PCR_VR_converged;
    for (int i = 0; i < 6; i++) {
        vr_pose[i] = PCR_VR_p + (fmi2ValueReference)i;
        vr_q[i] = PCR_VR_q + (fmi2ValueReference)i;
    }
    double worst = 0.0;
    for (int k = 0; k <= n; k++) {
        const double t = 0.01 * k, s = (double)k / n, a = 2.0 * M_PI * s;
        const double pose[6] = {0.02 * cos(a) - 0.02, 0.02 * sin(a), 0.50 - 0.02 * s, 0.05 * sin(a), 0.0, 0.03 * s};
        double q[6], back[6];
        fmi2Boolean conv_i = fmi2False, conv_f = fmi2False;
        OK(inv.SetTime(ci, t));
        OK(inv.SetReal(ci, vr_pose, 6, pose));
        OK(inv.GetReal(ci, vr_q, 6, q));
        OK(inv.GetBoolean(ci, &vr_conv, 1, &conv_i));
        OK(inv.GetDerivatives(ci, NULL, 0));
        completed(&inv, ci);
        OK(fwd.SetTime(cf, t));
        OK(fwd.SetReal(cf, vr_q, 6, q));
        OK(fwd.GetReal(cf, vr_pose, 6, back));
        OK(fwd.GetBoolean(cf, &vr_conv, 1, &conv_f));
        completed(&fwd, cf);
        CHECK(conv_i && conv_f, "not converged at t = %g", t);
        for (int i = 0; i < 6; i++) worst = worse(worst, fabs(back[i] - pose[i]));
    }
    CHECK(worst < 1e-8, "pose round trip off by %g", worst);
    OK(inv.Terminate(ci));
    OK(fwd.Terminate(cf));
    inv.FreeInstance(ci);
    fwd.FreeInstance(cf);
    printf("me_dlopen: %d time points, pose round trip %.2e, %s\n", n + 1, worst, failures ? "FAILED" : "ok");
    return failures == 0 ? 0 : 1;
}
