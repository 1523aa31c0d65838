/* The checks of the C test programs: CHECK(cond, printf-format, ...) counts
 * every check and reports a failed one with its file and line; `failures`
 * is the number that failed. One program per translation unit. */
#ifndef PCR_TEST_CHECK_H
#define PCR_TEST_CHECK_H

#include <math.h>
#include <stdio.h>

static int failures = 0;
static int checks = 0;

#define CHECK(cond, ...)                                         \
    do {                                                         \
        checks++;                                                \
        if (!(cond)) {                                           \
            failures++;                                          \
            fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__); \
            fprintf(stderr, __VA_ARGS__);                        \
            fputc('\n', stderr);                                 \
        }                                                        \
    } while (0)

/* The larger of a and b, NaN if either is NaN: a running maximum of errors
 * that a NaN cannot drop out of (fmax returns the other argument). */
static inline double worse(double a, double b) {
    return (isnan(a) || isnan(b)) ? NAN : fmax(a, b);
}

#endif
