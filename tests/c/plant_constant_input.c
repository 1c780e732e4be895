/*
 * The native plant (C API, no FMI) under a constant commanded force, the reference for a master
 * that runs ContinuumRobot.fmu alone (tests/python/test_masters_fmi_sim.py). Paper-scenario
 * plant, steps of h = 1 ms on fmi-sim's clock t_k = k h (the FMU follows the master's
 * communication points, and the disturbance and faults depend on t).
 * Usage: plant_constant_input u_F1 u_F2 t_end   -> CSV time,theta,phi,theta_dot,phi_dot on stdout
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "crf.h"

#define CHECK(call)                                                                           \
    do {                                                                                      \
        CrfStatus status_ = (call);                                                           \
        if (status_ != CRF_OK) {                                                              \
            fprintf(stderr, "%s failed: %s: %s\n", #call, crf_status_name(status_),           \
                    crf_last_error());                                                        \
            return EXIT_FAILURE;                                                              \
        }                                                                                     \
    } while (0)

int main(int argc, char **argv) {
    if (argc != 4) {
        fprintf(stderr, "usage: %s u_F1 u_F2 t_end\n", argv[0]);
        return EXIT_FAILURE;
    }
    const double u[2] = {atof(argv[1]), atof(argv[2])};
    const double h = 1e-3;
    const long steps = lround(atof(argv[3]) / h);

    CrfPlantParams params;
    CrfPlant *plant = NULL;
    CHECK(crf_plant_default_params(&params));
    CHECK(crf_plant_create(&params, &plant));
    CrfPlantState x;
    printf("time,theta,phi,theta_dot,phi_dot\n");
    for (long k = 0; k <= steps; ++k) {
        const double t = (double)k * h;
        CHECK(crf_plant_state(plant, &x));
        printf("%.17g,%.17g,%.17g,%.17g,%.17g\n", t, x.q[0], x.q[1], x.q_dot[0], x.q_dot[1]);
        if (k < steps) {
            CHECK(crf_plant_step(plant, t, h, u, NULL));
        }
    }
    crf_plant_free(plant);
    return EXIT_SUCCESS;
}
