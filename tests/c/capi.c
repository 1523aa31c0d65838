/* The plain C API (include/pcr.h) from C: the result's layout against the
 * library, IK/FK round trip, failures that keep the last good solution,
 * bad input (NULL, NaN, bad JSON, an unknown preset) refused with a
 * message, a preset robot by name, and the requested accuracy met.
 * Usage: capi            Exit 0 when every check passes. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "pcr.h"

#include "check.h"

#define EXPECT(c) CHECK(c, "check failed: %s", #c)

int main(void) {
    const double zero[6] = {0};
    pcr_result r, fk;
    pcr_solver *s = NULL;

    EXPECT(sizeof(pcr_result) == pcr_result_size());
    EXPECT(strlen(pcr_version()) >= 5);

    /* bad JSON, an unknown field, an invalid value: refused, named */
    EXPECT(pcr_solver_new("{", &s) == PCR_INVALID && s == NULL);
    EXPECT(pcr_solver_new("{\"Lx\": 1}", &s) == PCR_INVALID && strstr(pcr_last_error(), "Lx"));
    EXPECT(pcr_solver_new("{\"L\": -1}", &s) == PCR_INVALID && strstr(pcr_last_error(), "`L`"));
    EXPECT(pcr_solver_new(NULL, NULL) == PCR_INVALID);
    EXPECT(pcr_solver_new(NULL, &s) == PCR_OK && s != NULL);

    /* home pose: the outputs land in their fields */
    const double home[6] = {0, 0, 0.5, 0, 0, 0};
    EXPECT(pcr_ik(s, home, zero, &r) == PCR_OK);
    EXPECT(r.converged == 1 && r.failure == PCR_FAILURE_CONVERGED && r.stable == 1);
    EXPECT(r.p[2] == 0.5 && r.quat[0] == 1.0 && r.iterations > 0);
    EXPECT(fabs(r.q[0] - PCR_HOME_Q) < 1e-9 && fabs(r.q[5] - r.q[0]) < 1e-9);
    EXPECT(r.stability_margin > 0 && r.K[2][2] > 0 && r.error_estimate < 1e-8);
    double fz = 0;
    for (int i = 0; i < 6; i++) fz += r.f_leg[i][2];
    EXPECT(fabs(fz) < 1e-9); /* no load, no platform mass: the legs balance */

    /* the forward solve of those motor angles returns the pose */
    const double tilt[6] = {0.01, -0.02, 0.48, 0.05, -0.03, 0.1};
    EXPECT(pcr_ik(s, tilt, zero, &r) == PCR_OK);
    EXPECT(pcr_fk(s, r.q, zero, &fk) == PCR_OK);
    for (int k = 0; k < 3; k++) EXPECT(fabs(fk.p[k] - tilt[k]) < 1e-8 && fabs(fk.rpy[k] - tilt[3 + k]) < 1e-8);

    /* out of reach: PCR_FAILED, the code, no answer; the next solve works */
    const double far[6] = {0, 0, 2, 0, 0, 0};
    EXPECT(pcr_ik(s, far, zero, &r) == PCR_FAILED);
    EXPECT(r.failure == PCR_FAILURE_OUT_OF_REACH && r.converged == 0 && isnan(r.q[0]) && r.stable == 0);
    EXPECT(strstr(pcr_last_error(), "pcr_ik") && strstr(pcr_last_error(), "reach"));
    EXPECT(pcr_ik(s, tilt, zero, &r) == PCR_OK && r.branch_changed == 0);

    /* NaN and NULL: PCR_INVALID */
    double bad[6] = {0, 0, NAN, 0, 0, 0};
    EXPECT(pcr_ik(s, bad, zero, &r) == PCR_INVALID && r.failure == PCR_FAILURE_INVALID);
    EXPECT(pcr_ik(s, NULL, zero, &r) == PCR_INVALID && strstr(pcr_last_error(), "pose"));
    EXPECT(pcr_ik(NULL, home, zero, &r) == PCR_INVALID);
    EXPECT(pcr_fk(s, r.q, zero, NULL) == PCR_INVALID);

    /* the field accuracy: under a side load the default's estimate misses
       1e-11, the requested one meets it; on a fixed grid it is refused */
    const double side[6] = {3, -1, 0, 0, 0, 0};
    pcr_solver *fine = NULL;
    EXPECT(pcr_ik(s, home, side, &r) == PCR_OK && r.error_estimate > 1e-11);
    EXPECT(pcr_solver_new("{\"accuracy\": 1e-11}", &fine) == PCR_OK);
    EXPECT(pcr_ik(fine, home, side, &r) == PCR_OK && r.error_estimate <= 1e-11);
    EXPECT(pcr_ik(fine, tilt, zero, &r) == PCR_OK && r.error_estimate <= 1e-11);
    pcr_solver_free(fine);
    fine = NULL;
    EXPECT(pcr_solver_new("{\"accuracy\": 1e-11, \"rod_steps\": 8}", &fine) == PCR_INVALID && fine == NULL);
    EXPECT(strstr(pcr_last_error(), "`accuracy`"));

    pcr_solver_free(s);
    pcr_solver_free(NULL);

    /* a preset by name: Till's CSG benchmark robot at its start pose. The
     * inserted lengths (m) are those of the independent reference solver of
     * tests/common/csg_reference.rs. */
    EXPECT(pcr_solver_new("no_such_robot", &s) == PCR_INVALID && strstr(pcr_last_error(), "no_such_robot"));
    s = NULL;
    EXPECT(pcr_solver_new("csg_benchmark", &s) == PCR_OK && s != NULL);
    const double start[6] = {0, 0.02, 0.48, 0, 0, 0};
    const double lengths[3] = {0.482314669008891, 0.487571084139873, 0.484905823498152};
    EXPECT(pcr_ik(s, start, zero, &r) == PCR_OK && r.converged == 1 && r.stable == 1);
    for (int i = 0; i < 6; i++) EXPECT(fabs(r.q[i] - lengths[i % 3]) < 1e-9);
    EXPECT(pcr_fk(s, r.q, zero, &fk) == PCR_OK);
    for (int k = 0; k < 3; k++) EXPECT(fabs(fk.p[k] - start[k]) < 1e-8);
    pcr_solver_free(s);
    printf("capi: %s\n", failures ? "FAILED" : "ok");
    return failures != 0;
}
