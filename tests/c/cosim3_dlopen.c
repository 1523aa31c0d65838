/*
 * cosim3_dlopen.c: the FMI 3.0 Co-Simulation FMUs through dlopen, built
 * against the FMI 3.0 headers that ship with fmpy (c-code/).
 *
 * PcrInverse and PcrForward from their unpacked archives: arrays through
 * one value reference each (p[3], q[6], f_leg[6,3] row-major), the helix
 * through fmi3DoStep, the round trip FK(IK), the adjoint derivative against
 * the directional one (<w, J v> = <J^T w, v>), a serialized FMU state that
 * reproduces the next step bit for bit, and the refusal of eventModeUsed.
 *
 * Usage: cosim3_dlopen INV.so INV_TOKEN FWD.so FWD_TOKEN [--csv FILE]
 * (exit code 0 if all checks pass). INV.so: <dir>/binaries/x86_64-linux/PcrInverse.so,
 * or binaries/x86_64-windows/PcrInverse.dll, binaries/aarch64-linux/PcrInverse.so
 * (the same source builds for each platform: dl.h).
 * --csv FILE: write the helix's inputs and outputs, one row per step with
 * every digit (%.17g), for comparing platforms (tests/cross/compare_csv.py).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dl.h"
#include "fmi3FunctionTypes.h"
#include "pcr_fmu_vr.h"

static const double PI = 3.14159265358979323846;

#include "check.h"

#define OK(call) CHECK((call) == fmi3OK, "%s failed", #call)

typedef struct {
    void *dll;
    fmi3InstantiateCoSimulationTYPE *InstantiateCoSimulation;
    fmi3FreeInstanceTYPE *FreeInstance;
    fmi3EnterInitializationModeTYPE *EnterInitializationMode;
    fmi3ExitInitializationModeTYPE *ExitInitializationMode;
    fmi3TerminateTYPE *Terminate;
    fmi3GetFloat64TYPE *GetFloat64;
    fmi3SetFloat64TYPE *SetFloat64;
    fmi3GetBooleanTYPE *GetBoolean;
    fmi3DoStepTYPE *DoStep;
    fmi3GetDirectionalDerivativeTYPE *GetDirectionalDerivative;
    fmi3GetAdjointDerivativeTYPE *GetAdjointDerivative;
    fmi3GetFMUStateTYPE *GetFMUState;
    fmi3SetFMUStateTYPE *SetFMUState;
    fmi3FreeFMUStateTYPE *FreeFMUState;
    fmi3SerializedFMUStateSizeTYPE *SerializedFMUStateSize;
    fmi3SerializeFMUStateTYPE *SerializeFMUState;
    fmi3DeserializeFMUStateTYPE *DeserializeFMUState;
} Api;

static void *sym(void *dll, const char *name) {
    void *f = dl_sym(dll, name);
    CHECK(f != NULL, "missing symbol %s", name);
    return f;
}

static int load(Api *a, const char *path) {
    a->dll = dl_open(path);
    if (a->dll == NULL) {
        fprintf(stderr, "FAIL: dl_open %s: %s\n", path, dl_error());
        return 0;
    }
#define LOAD(f) a->f = (fmi3##f##TYPE *)sym(a->dll, "fmi3" #f)
    LOAD(InstantiateCoSimulation);
    LOAD(FreeInstance);
    LOAD(EnterInitializationMode);
    LOAD(ExitInitializationMode);
    LOAD(Terminate);
    LOAD(GetFloat64);
    LOAD(SetFloat64);
    LOAD(GetBoolean);
    LOAD(DoStep);
    LOAD(GetDirectionalDerivative);
    LOAD(GetAdjointDerivative);
    LOAD(GetFMUState);
    LOAD(SetFMUState);
    LOAD(FreeFMUState);
    LOAD(SerializedFMUStateSize);
    LOAD(SerializeFMUState);
    LOAD(DeserializeFMUState);
#undef LOAD
    return failures == 0;
}

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    (void)env;
    if (status >= fmi3Error) fprintf(stderr, "[FMU %d %s] %s\n", (int)status, category, message);
}

static fmi3Instance start(const Api *a, const char *token, const char *name) {
    fmi3Instance c = a->InstantiateCoSimulation(name, token, NULL, fmi3False, fmi3False, fmi3False, fmi3True,
                                                NULL, 0, NULL, logger, NULL);
    CHECK(c != NULL, "fmi3InstantiateCoSimulation(%s)", name);
    if (c == NULL) return NULL;
    const fmi3ValueReference vr_f[1] = {PCR_VR_F};
    const double force[3] = {0.0, 0.5, -3.0};
    OK(a->EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0));
    OK(a->SetFloat64(c, vr_f, 1, force, 3));
    OK(a->ExitInitializationMode(c));
    return c;
}

static void step(const Api *a, fmi3Instance c, double t, double h) {
    fmi3Boolean event = fmi3True, terminate = fmi3True, early = fmi3True;
    double last = -1.0;
    OK(a->DoStep(c, t, h, fmi3True, &event, &terminate, &early, &last));
    CHECK(!event && !terminate && !early && fabs(last - (t + h)) < 1e-12, "doStep outputs at t = %g", t);
}

int main(int argc, char **argv) {
    FILE *csv = NULL;
    if (argc == 7 && strcmp(argv[5], "--csv") == 0) {
        csv = fopen(argv[6], "w");
        if (csv == NULL) {
            fprintf(stderr, "cannot write %s\n", argv[6]);
            return 2;
        }
    } else if (argc != 5) {
        fprintf(stderr, "usage: %s INV.so INV_TOKEN FWD.so FWD_TOKEN [--csv FILE]\n", argv[0]);
        return 2;
    }
    Api inv_api, fwd_api;
    if (!load(&inv_api, argv[1]) || !load(&fwd_api, argv[3])) return 1;
    const Api *A = &inv_api, *B = &fwd_api;

    /* eventModeUsed = true is refused: the FMU has no event mode. */
    fmi3Instance bad = A->InstantiateCoSimulation("bad", argv[2], NULL, fmi3False, fmi3False, fmi3True, fmi3False,
                                                  NULL, 0, NULL, NULL, NULL);
    CHECK(bad == NULL, "eventModeUsed = true accepted");

    fmi3Instance inv = start(A, argv[2], "inverse");
    fmi3Instance fwd = start(B, argv[4], "forward");
    if (inv == NULL || fwd == NULL) return 1;

    const fmi3ValueReference vr_pose[2] = {PCR_VR_p, PCR_VR_rpy}, vr_q[1] = {PCR_VR_q};
    const fmi3ValueReference vr_fleg[1] = {PCR_VR_f_leg};
    const fmi3ValueReference vr_conv[1] = {PCR_VR_converged}, vr_tau[1] = {PCR_VR_tau};
    double worst = 0.0;
    const int n = 50;
    if (csv != NULL) {
        fputs("step", csv);
        const char *names[4] = {"pose", "q", "tau", "pose_fk"};
        for (int g = 0; g < 4; g++)
            for (int i = 1; i <= 6; i++) fprintf(csv, ",%s%d", names[g], i);
        fputc('\n', csv);
    }
    for (int k = 0; k < n; k++) {
        double s = (double)k / n, pose[6] = {0.25 * cos(2 * PI * s), 0.25 * sin(2 * PI * s), 0.40 + 0.15 * s,
                                             0.0, 0.0, 0.0};
        double q[6], tau[6], back[6], f_leg[18];
        fmi3Boolean conv = fmi3False;
        OK(A->SetFloat64(inv, vr_pose, 2, pose, 6));
        step(A, inv, k * 0.01, 0.01);
        OK(A->GetFloat64(inv, vr_q, 1, q, 6));
        OK(A->GetBoolean(inv, vr_conv, 1, &conv, 1));
        CHECK(conv, "IK not converged at step %d", k);
        OK(A->GetFloat64(inv, vr_fleg, 1, f_leg, 18));
        double fz = 0.0;
        for (int i = 0; i < 6; i++) fz += f_leg[3 * i + 2]; /* row-major: f_leg[i,3] */
        CHECK(fabs(fz - 3.0) < 1e-6, "leg forces do not balance F_z: %g", fz);
        OK(B->SetFloat64(fwd, vr_q, 1, q, 6));
        step(B, fwd, k * 0.01, 0.01);
        OK(B->GetFloat64(fwd, vr_pose, 2, back, 6));
        for (int i = 0; i < 6; i++) worst = worse(worst, fabs(back[i] - pose[i]));
        if (csv != NULL) {
            OK(A->GetFloat64(inv, vr_tau, 1, tau, 6));
            const double *groups[4] = {pose, q, tau, back};
            fprintf(csv, "%d", k);
            for (int g = 0; g < 4; g++)
                for (int i = 0; i < 6; i++) fprintf(csv, ",%.17g", groups[g][i]);
            fputc('\n', csv);
        }
    }
    if (csv != NULL && fclose(csv) != 0) {
        fprintf(stderr, "FAIL: writing the CSV\n");
        failures++;
    }
    CHECK(worst < 1e-9, "round trip FK(IK) off by %g", worst);
    printf("cosim3_dlopen: helix round trip max error %.3e\n", worst);

    /* Adjoint against directional: <w, J v> = <J^T w, v>, J = d(q, tau)/d(p, rpy, F). */
    const fmi3ValueReference unknowns[2] = {PCR_VR_q, PCR_VR_tau};
    const fmi3ValueReference knowns[3] = {PCR_VR_p, PCR_VR_rpy, PCR_VR_F};
    double v[9], w[12], jv[12], jtw[9], lhs = 0.0, rhs = 0.0;
    for (int i = 0; i < 9; i++) v[i] = sin(1.0 + i);
    for (int i = 0; i < 12; i++) w[i] = cos(2.0 + i);
    OK(A->GetDirectionalDerivative(inv, unknowns, 2, knowns, 3, v, 9, jv, 12));
    OK(A->GetAdjointDerivative(inv, unknowns, 2, knowns, 3, w, 12, jtw, 9));
    for (int i = 0; i < 12; i++) lhs += w[i] * jv[i];
    for (int i = 0; i < 9; i++) rhs += jtw[i] * v[i];
    CHECK(fabs(lhs - rhs) <= 1e-9 * fmax(1.0, fabs(lhs)) && fabs(lhs) > 0.0, "<w,Jv> = %g, <J'w,v> = %g", lhs, rhs);

    /* A serialized state reproduces the next step bit for bit. */
    fmi3FMUState st = NULL, back_st = NULL;
    size_t size = 0;
    OK(A->GetFMUState(inv, &st));
    OK(A->SerializedFMUStateSize(inv, st, &size));
    fmi3Byte *blob = malloc(size);
    OK(A->SerializeFMUState(inv, st, blob, size));
    const double next[6] = {0.01, 0.02, 0.45, 0.05, -0.02, 0.1};
    double q1[6], q2[6];
    OK(A->SetFloat64(inv, vr_pose, 2, next, 6));
    step(A, inv, n * 0.01, 0.01);
    OK(A->GetFloat64(inv, vr_q, 1, q1, 6));
    OK(A->DeserializeFMUState(inv, blob, size, &back_st));
    OK(A->SetFMUState(inv, back_st));
    OK(A->SetFloat64(inv, vr_pose, 2, next, 6));
    step(A, inv, n * 0.01, 0.01);
    OK(A->GetFloat64(inv, vr_q, 1, q2, 6));
    CHECK(memcmp(q1, q2, sizeof q1) == 0, "restored state: next step differs");
    OK(A->FreeFMUState(inv, &st));
    OK(A->FreeFMUState(inv, &back_st));
    CHECK(st == NULL && back_st == NULL, "fmi3FreeFMUState left a pointer");
    free(blob);

    OK(A->Terminate(inv));
    OK(B->Terminate(fwd));
    A->FreeInstance(inv);
    B->FreeInstance(fwd);
    dl_close(inv_api.dll);
    dl_close(fwd_api.dll);
    if (failures) fprintf(stderr, "cosim3_dlopen: %d failure(s)\n", failures);
    return failures != 0;
}
