/* What the closed-loop hosts (fmi2_closed_loop.c, fmi3_closed_loop.c) share, apart from the
 * calls of their standard: the value references, which the caller reads from the model
 * description and passes as `robot.<name>=vr` / `ctrl.<name>=vr` so the hosts hard-code no
 * numbers, and the CSV of e1 and its bounds at every sample, with 17 significant digits so that
 * runs on different platforms can be compared to the last bit. */
#ifndef CRF_TEST_CLOSED_LOOP_H
#define CRF_TEST_CLOSED_LOOP_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int n_vrs;
static char **vr_args;

/* Exits with status 2 when the caller gave no value reference for model.name. */
static unsigned int vr(const char *model, const char *name) {
    char key[128];
    snprintf(key, sizeof key, "%s.%s=", model, name);
    for (int i = 0; i < n_vrs; i++)
        if (strncmp(vr_args[i], key, strlen(key)) == 0)
            return (unsigned int)strtoul(vr_args[i] + strlen(key), NULL, 10);
    fprintf(stderr, "no value reference %s\n", key);
    exit(2);
}

/* The connections of the native runner's loop: plant state to controller, force back, and
 * what is recorded (e1_1, e1_2, k_b1, k_b2, k_c1, k_c2; bound_ok). Both standards' value
 * references are 32-bit unsigned. */
typedef struct {
    unsigned int robot_x[4], ctrl_x[4], robot_u[2], ctrl_u[2], out[6], bound_ok, algorithm;
} Wiring;

static Wiring wiring(int argc, char **argv, int first_vr) {
    static const char *state[4] = { "theta", "phi", "theta_dot", "phi_dot" };
    static const char *signals[6] = { "e1_1", "e1_2", "k_b1", "k_b2", "k_c1", "k_c2" };
    Wiring w;
    n_vrs = argc - first_vr;
    vr_args = argv + first_vr;
    for (int i = 0; i < 4; i++) {
        w.robot_x[i] = vr("robot", state[i]);
        w.ctrl_x[i] = vr("ctrl", state[i]);
    }
    w.robot_u[0] = vr("robot", "u_F1");
    w.robot_u[1] = vr("robot", "u_F2");
    w.ctrl_u[0] = vr("ctrl", "u_F1");
    w.ctrl_u[1] = vr("ctrl", "u_F2");
    for (int i = 0; i < 6; i++) w.out[i] = vr("ctrl", signals[i]);
    w.bound_ok = vr("ctrl", "bound_ok");
    w.algorithm = vr("ctrl", "algorithm");
    return w;
}

static FILE *csv_open(const char *path) {
    FILE *csv = fopen(path, "w");
    if (!csv) { perror(path); exit(5); }
    fprintf(csv, "time,e1_1,e1_2,k_b1,k_b2,k_c1,k_c2,bound_ok\n");
    return csv;
}

static void csv_row(FILE *csv, double t, const double y[6], int ok) {
    fprintf(csv, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d\n", t, y[0], y[1], y[2], y[3],
            y[4], y[5], ok);
}

static void csv_close(FILE *csv, const char *path) {
    if (fclose(csv) != 0) { perror(path); exit(5); }
}

#endif
