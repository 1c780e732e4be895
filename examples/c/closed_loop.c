/*
 * The paper's closed loop through the native C API: the simulated continuum robot (plant) and
 * the AFTC controller, sampled at t_k = k T (T = 1 ms) for 60 s, in the order of crf::sim::run:
 * sample at t_k, step the plant from t_k over T with the force held, advance the controller.
 * Prints the tracking RMSE and the bound summary as `key = value` lines.
 *
 * Build (from the repository root, after `cargo build --release`):
 *   cc -std=c99 -O2 -Iinclude examples/c/closed_loop.c -Ltarget/release -lcrf \
 *      -Wl,-rpath,"$PWD/target/release" -lm -o closed_loop
 *   ./closed_loop            # 60 s; ./closed_loop 5 runs 5 s
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "crf.h"

/* Any failure: print the status name and the library's message, then stop. */
#define CHECK(call)                                                                           \
    do {                                                                                      \
        CrfStatus status_ = (call);                                                           \
        if (status_ != CRF_OK) {                                                              \
            fprintf(stderr, "%s failed: %s: %s\n", #call, crf_status_name(status_),           \
                    crf_last_error());                                                        \
            exit(EXIT_FAILURE);                                                               \
        }                                                                                     \
    } while (0)

/* The clock of crf::sim::Scenario::steps (and of an FMU): steps of exactly T, time advancing as
 * t + h, a last partial step if T does not divide t_end (a remainder below 1e-6 T is rounding). */
static double next_step(long k, long full, double T, double t, double t_end) {
    return k < full ? T : t_end - t;
}

int main(int argc, char **argv) {
    const double T = 1e-3;
    const double t_end = argc > 1 ? atof(argv[1]) : 60.0;
    const long full = (long)floor((t_end / T) * (1.0 + 1e-12));

    if (crf_api_version() != CRF_API_VERSION) {
        fprintf(stderr, "crf.h is API %d, the library %u\n", CRF_API_VERSION, crf_api_version());
        return EXIT_FAILURE;
    }

    CrfPlantParams plant_params;
    CrfControllerParams controller_params;
    CHECK(crf_plant_default_params(&plant_params));
    CHECK(crf_controller_default_params(&controller_params));
    controller_params.algorithm = CRF_ALGORITHM_AFTC;

    CrfPlant *plant = NULL;
    CrfController *controller = NULL;
    CHECK(crf_plant_create(&plant_params, &plant));
    CHECK(crf_controller_create(&controller_params, &controller));

    double sum_sq[2] = {0.0, 0.0}, max_mu[2] = {0.0, 0.0}, peak_u[2] = {0.0, 0.0};
    unsigned long samples = 0, outside = 0;
    CrfPlantState x;
    CrfDiagnostics d;
    double u[2];
    double t = 0.0;
    for (long k = 0;; ++k) {
        CHECK(crf_plant_state(plant, &x));
        CHECK(crf_controller_sample(controller, t, x.q, x.q_dot, u, &d));
        ++samples;
        outside += d.bound_ok ? 0 : 1;
        for (int i = 0; i < 2; ++i) {
            sum_sq[i] += d.e1[i] * d.e1[i];
            max_mu[i] = d.mu[i] > max_mu[i] ? d.mu[i] : max_mu[i];
            peak_u[i] = fabs(u[i]) > peak_u[i] ? fabs(u[i]) : peak_u[i];
        }
        const double h = next_step(k, full, T, t, t_end);
        if (k >= full && h <= 1e-6 * T) {
            break;
        }
        CHECK(crf_plant_step(plant, t, h, u, NULL));
        CHECK(crf_controller_advance(controller, h));
        t += h;
    }

    printf("library = %s\n", crf_version());
    printf("algorithm = aftc\n");
    printf("samples = %lu\n", samples);
    printf("rmse_theta = %.17g\n", sqrt(sum_sq[0] / (double)samples));
    printf("rmse_phi = %.17g\n", sqrt(sum_sq[1] / (double)samples));
    printf("samples_outside_bounds = %lu\n", outside);
    printf("max_mu_theta = %.17g\n", max_mu[0]);
    printf("max_mu_phi = %.17g\n", max_mu[1]);
    printf("peak_u_f_theta = %.17g\n", peak_u[0]);
    printf("peak_u_f_phi = %.17g\n", peak_u[1]);

    crf_controller_free(controller);
    crf_plant_free(plant);
    return EXIT_SUCCESS;
}
