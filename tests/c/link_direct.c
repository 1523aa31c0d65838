/*
 * link_direct.c: the PCR library linked directly (-lpcr_fmu), no dlopen.
 *
 * One compiled library serves both models; fmi2Instantiate picks the model
 * by its GUID. A short life cycle: PcrInverse at a loaded pose -> motor
 * angles, their sensitivity dq/dz by fmi2GetDirectionalDerivative against a
 * central difference, PcrForward fed with the angles -> the pose back.
 *
 * Usage: link_direct INV_GUID FWD_GUID   (exit code 0 if all checks pass)
 * Build: gcc -I<fmpy/c-code> -Iinclude link_direct.c -Ltarget/release -lpcr_fmu -Wl,-rpath,...
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fmi2Functions.h"
#include "pcr_fmu_vr.h"

#include "check.h"

#define OK(call) CHECK((call) == fmi2OK, "%s failed", #call)

static fmi2Component start(const char *guid, const char *name) {
    /* No logger at all: the FMU must cope with a NULL logger. */
    static const fmi2CallbackFunctions cb = {NULL, NULL, NULL, NULL, NULL};
    fmi2Component c = fmi2Instantiate(name, fmi2CoSimulation, guid, "", &cb, fmi2False, fmi2False);
    CHECK(c != NULL, "fmi2Instantiate(%s)", name);
    if (c == NULL) return NULL;
    const fmi2ValueReference vr_f[3] = {PCR_VR_F, PCR_VR_F + 1, PCR_VR_F + 2};
    const double force[3] = {0.0, 0.5, -3.0};
    OK(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0));
    OK(fmi2EnterInitializationMode(c));
    OK(fmi2SetReal(c, vr_f, 3, force));
    OK(fmi2ExitInitializationMode(c));
    return c;
}

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: %s INV_GUID FWD_GUID\n", argv[0]);
        return 2;
    }
    fmi2Component inv = start(argv[1], "inverse");
    fmi2Component fwd = start(argv[2], "forward");
    if (inv == NULL || fwd == NULL) return 1;

    fmi2ValueReference vr_pose[6], vr_q[6], vr_conv = PCR_VR_converged;
    for (int i = 0; i < 6; i++) {
        vr_pose[i] = PCR_VR_p + i;
        vr_q[i] = PCR_VR_q + i;
    }
    const double pose[6] = {0.03, -0.02, 0.47, 0.05, -0.04, 0.1};
    double q[6], back[6];
    OK(fmi2SetReal(inv, vr_pose, 6, pose));
    OK(fmi2DoStep(inv, 0.0, 0.01, fmi2True));
    OK(fmi2GetReal(inv, vr_q, 6, q));

    /* dq/dz: exact (implicit function theorem) vs a central difference. */
    double dq[6], qp[6], qm[6], seed = 1.0, hz = 1e-6;
    const fmi2ValueReference vr_z = PCR_VR_p + 2;
    OK(fmi2GetDirectionalDerivative(inv, vr_q, 6, &vr_z, 1, &seed, dq));
    double z = pose[2] + hz;
    OK(fmi2SetReal(inv, &vr_z, 1, &z));
    OK(fmi2GetReal(inv, vr_q, 6, qp));
    z = pose[2] - hz;
    OK(fmi2SetReal(inv, &vr_z, 1, &z));
    OK(fmi2GetReal(inv, vr_q, 6, qm));
    double scale = 0.0, err = 0.0;
    for (int i = 0; i < 6; i++) {
        scale = worse(scale, fabs(dq[i]));
        err = worse(err, fabs(dq[i] - (qp[i] - qm[i]) / (2 * hz)));
    }
    CHECK(scale > 0.1 && err < 1e-4 * scale, "dq/dz off: %g of %g", err, scale);

    OK(fmi2SetReal(fwd, vr_q, 6, q));
    OK(fmi2DoStep(fwd, 0.0, 0.01, fmi2True));
    OK(fmi2GetReal(fwd, vr_pose, 6, back));
    fmi2Boolean conv = fmi2False;
    OK(fmi2GetBoolean(fwd, &vr_conv, 1, &conv));
    double worst = 0.0;
    for (int i = 0; i < 6; i++) worst = worse(worst, fabs(back[i] - pose[i]));
    CHECK(conv == fmi2True && worst < 1e-8, "pose back off by %g", worst);

    /* nvr = 0 with NULL arrays is a no-op; a NULL component an error. */
    OK(fmi2GetReal(inv, NULL, 0, NULL));
    CHECK(fmi2DoStep(NULL, 0.0, 0.01, fmi2True) == fmi2Error, "NULL component");

    OK(fmi2Terminate(inv));
    OK(fmi2Terminate(fwd));
    fmi2FreeInstance(inv);
    fmi2FreeInstance(fwd);
    printf("link_direct: %s %s, pose round trip %.2e, dq/dz rel. error %.1e\n",
           fmi2GetVersion(), failures ? "FAILED" : "ok", worst, err / scale);
    return failures == 0 ? 0 : 1;
}
