/*
 * Latency of the real-time calls through the shared library: each call is timed on its own
 * with CLOCK_MONOTONIC, and the median, 99th / 99.9th percentile and maximum are printed in ns
 * (the clock read itself, ~20-30 ns, is included). Inputs as benches/core.rs: a state near the
 * reference, AFTC, T = 1 ms.
 *
 *   cargo build --release
 *   cc -std=c99 -O2 -Iinclude examples/c/sample_timing.c -Ltarget/release -lcrf \
 *      -Wl,-rpath,"$PWD/target/release" -lm -o sample_timing
 *   ./sample_timing            # 1000000 calls each; ./sample_timing 1000 for a quick run
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "crf.h"

#define CHECK(call)                                                                           \
    do {                                                                                      \
        CrfStatus status_ = (call);                                                           \
        if (status_ != CRF_OK) {                                                              \
            fprintf(stderr, "%s failed: %s: %s\n", #call, crf_status_name(status_),           \
                    crf_last_error());                                                        \
            exit(EXIT_FAILURE);                                                               \
        }                                                                                     \
    } while (0)

static double now_ns(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int by_value(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void report(const char *name, double *ns, long n) {
    qsort(ns, (size_t)n, sizeof *ns, by_value);
    printf("%s_p50_ns = %.0f\n", name, ns[n / 2]);
    printf("%s_p99_ns = %.0f\n", name, ns[(long)(0.99 * (double)(n - 1))]);
    printf("%s_p999_ns = %.0f\n", name, ns[(long)(0.999 * (double)(n - 1))]);
    printf("%s_max_ns = %.0f\n", name, ns[n - 1]);
}

int main(int argc, char **argv) {
    const long n = argc > 1 ? atol(argv[1]) : 1000000;
    const double T = 1e-3;
    double *ns = malloc((size_t)n * sizeof *ns);
    if (n < 1 || ns == NULL) {
        fprintf(stderr, "usage: sample_timing [calls >= 1]\n");
        return EXIT_FAILURE;
    }

    CrfControllerParams cp;
    CrfPlantParams pp;
    CrfController *c = NULL;
    CrfPlant *p = NULL;
    CHECK(crf_controller_default_params(&cp));
    CHECK(crf_plant_default_params(&pp));
    CHECK(crf_controller_create(&cp, &c));
    CHECK(crf_plant_create(&pp, &p));

    double u[2];
    CrfDiagnostics d;
    for (long k = 0; k < n; ++k) {
        const double t = fmod((double)k * T, 60.0);
        const double q[2] = {1.0 - cos(t * 0.0897) + 1e-3, 0.5}, q_dot[2] = {0.01, 0.1};
        const double t0 = now_ns();
        CHECK(crf_controller_sample(c, t, q, q_dot, u, &d));
        CHECK(crf_controller_advance(c, T));
        ns[k] = now_ns() - t0;
    }
    report("sample_advance", ns, n);

    for (long k = 0; k < n; ++k) {
        const double t = fmod((double)k * T, 60.0);
        const double q[2] = {1.0 - cos(t * 0.0897) + 1e-3, 0.5}, q_dot[2] = {0.01, 0.1};
        const double t0 = now_ns();
        CHECK(crf_controller_step(c, t, q, q_dot, T, u, &d));
        ns[k] = now_ns() - t0;
    }
    report("step", ns, n);

    const double force[2] = {3.0, 1.0};
    for (long k = 0; k < n; ++k) {
        const double t = fmod((double)k * T, 50.0);
        if (k > 0 && t == 0.0) {
            CHECK(crf_plant_reset(p));
        }
        const double t0 = now_ns();
        CHECK(crf_plant_step(p, t, T, force, NULL));
        ns[k] = now_ns() - t0;
    }
    report("plant_step", ns, n);

    crf_plant_free(p);
    crf_controller_free(c);
    free(ns);
    return EXIT_SUCCESS;
}
