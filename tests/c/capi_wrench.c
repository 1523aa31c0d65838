/* Wrench sensing through the plain C API (include/pcr.h): the result's
 * layout against the library; the wrench of an inverse solve comes back
 * from its motor angles and torques (1e-6 N, 1e-7 N.m) with a symmetric
 * covariance whose diagonal is the square of the standard deviations;
 * efforts no wrench explains fail with their code and keep the estimate;
 * NaN, a negative standard deviation and NULL are refused.
 * Usage: capi_wrench     Exit 0 when every check passes. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "pcr.h"

#include "check.h"

#define EXPECT(c) CHECK(c, "check failed: %s", #c)

int main(void) {
    pcr_result ik;
    pcr_wrench_result w;
    pcr_solver *s = NULL;

    EXPECT(sizeof(pcr_wrench_result) == pcr_wrench_result_size());
    EXPECT(pcr_solver_new(NULL, &s) == PCR_OK && s != NULL);

    const double pose[6] = {0.02, -0.01, 0.48, 0.05, -0.03, 0.08};
    const double load[6] = {1.0, -0.5, -3.0, 0.05, 0.02, -0.03};
    const double std[6] = {0.01, 0.02, 0.01, 0.015, 0.01, 0.02};
    EXPECT(pcr_ik(s, pose, load, &ik) == PCR_OK);
    EXPECT(pcr_wrench(s, ik.q, ik.tau, std, &w) == PCR_OK);
    EXPECT(w.converged == 1 && w.failure == PCR_SENSING_CONVERGED && w.ill_conditioned == 0);
    for (int k = 0; k < 3; k++) {
        EXPECT(fabs(w.F[k] - load[k]) < 1e-6 && fabs(w.M[k] - load[3 + k]) < 1e-7);
        EXPECT(fabs(w.solution.p[k] - pose[k]) < 1e-8);
        EXPECT(fabs(w.F_std[k] * w.F_std[k] - w.W_cov[k][k]) <= 1e-12 * w.W_cov[k][k]);
        EXPECT(fabs(w.M_std[k] * w.M_std[k] - w.W_cov[3 + k][3 + k]) <= 1e-12 * w.W_cov[3 + k][3 + k]);
    }
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) EXPECT(w.W_cov[i][j] == w.W_cov[j][i]);
    EXPECT(w.condition >= 1 && w.solution.converged == 1 && w.sensing_iterations >= 1);

    /* without standard deviations: no covariance */
    EXPECT(pcr_wrench(s, ik.q, ik.tau, NULL, &w) == PCR_OK && isnan(w.W_cov[0][0]));

    /* a kilonewton-metre on every motor: PCR_FAILED with its code; the next
     * sensing of the good efforts works */
    const double huge[6] = {1e3, 1e3, 1e3, 1e3, 1e3, 1e3};
    EXPECT(pcr_wrench(s, ik.q, huge, NULL, &w) == PCR_FAILED);
    EXPECT(w.converged == 0 && (w.failure == PCR_SENSING_NOT_CONVERGED || w.failure == PCR_SENSING_SOLVE_FAILED));
    EXPECT(isnan(w.F[0]) && strstr(pcr_last_error(), "pcr_wrench"));
    EXPECT(pcr_wrench(s, ik.q, ik.tau, NULL, &w) == PCR_OK && fabs(w.F[2] - load[2]) < 1e-6);

    /* NaN, a negative standard deviation, NULL: PCR_INVALID */
    double bad[6];
    memcpy(bad, ik.tau, sizeof bad);
    bad[3] = NAN;
    EXPECT(pcr_wrench(s, ik.q, bad, NULL, &w) == PCR_INVALID && w.failure == PCR_SENSING_INVALID);
    EXPECT(strstr(pcr_last_error(), "tau[4]"));
    const double negative[6] = {0.01, -0.01, 0, 0, 0, 0};
    EXPECT(pcr_wrench(s, ik.q, ik.tau, negative, &w) == PCR_INVALID);
    EXPECT(pcr_wrench(s, NULL, ik.tau, NULL, &w) == PCR_INVALID && strstr(pcr_last_error(), "q"));
    EXPECT(pcr_wrench(s, ik.q, ik.tau, NULL, NULL) == PCR_INVALID);

    pcr_solver_free(s);
    printf("capi_wrench: %s\n", failures ? "FAILED" : "ok");
    return failures != 0;
}
