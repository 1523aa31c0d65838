/* ik_helix.c: the motor angles and torques along a helix of the platform,
 * through the plain C API of pcr-fmu (include/pcr.h).
 *
 * Build: against a release bundle (scripts/build_release.sh, docs/c-api.md)
 *   cc ik_helix.c $(pkg-config --cflags --libs pcr-fmu) -lm
 * or in the checkout, after cargo build --release --lib,
 *   cc -Iinclude examples/c/ik_helix.c -Ltarget/release -lpcr_fmu \
 *      -Wl,-rpath,"$PWD/target/release" -lm -o ik_helix
 * Run:   ./ik_helix [samples]     prints t, q[1..6] (rad), tau[1..6] (N.m)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "pcr.h"

int main(int argc, char **argv) {
    int n = argc > 1 ? atoi(argv[1]) : 50;
    pcr_solver *solver = NULL;
    if (pcr_solver_new("{\"m_platform\": 0.1}", &solver) != PCR_OK) {
        fprintf(stderr, "pcr_solver_new: %s\n", pcr_last_error());
        return 1;
    }
    const double wrench[6] = {0, 0, -1.0, 0, 0, 0}; /* 1 N down, N and N.m */
    pcr_result r;
    for (int k = 0; k <= n; k++) {
        double t = (double)k / n, a = 6.283185307179586 * t;
        /* x, y, z (m), roll, pitch, yaw (rad): a helix rising 0.1 m */
        double pose[6] = {0.05 * cos(a), 0.05 * sin(a), 0.45 + 0.1 * t, 0, 0, 0};
        int status = pcr_ik(solver, pose, wrench, &r);
        if (status != PCR_OK) {
            fprintf(stderr, "t = %g: %s (failure %d)\n", t, pcr_last_error(), r.failure);
            pcr_solver_free(solver);
            return 1;
        }
        printf("%.3f", t);
        for (int i = 0; i < 6; i++) printf(" %.9f", r.q[i]);
        for (int i = 0; i < 6; i++) printf(" %.6f", r.tau[i]);
        printf(" %s\n", r.stable ? "stable" : "UNSTABLE");
    }
    pcr_solver_free(solver);
    return 0;
}
