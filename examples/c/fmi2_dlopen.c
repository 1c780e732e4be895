/* Drives ContinuumRobot.so from an extracted FMU through the raw FMI 2.0 calls, the way a C
 * master does: dlopen, dlsym, instantiate with a (variadic) logger, setup, initialise, 1000 steps
 * of 1 ms with a force, terminate, free. The test runs it under valgrind.
 *
 *   cc -std=c99 -I<fmi2 headers> fmi2_dlopen.c -ldl -o fmi2_dlopen
 *   ./fmi2_dlopen <unzipped FMU>/binaries/linux64/ContinuumRobot.so '<guid>'
 */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

static int errors_logged = 0;

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    char text[1024];
    va_list args;
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args);
    va_end(args);
    (void)env;
    if (status >= fmi2Error) errors_logged++;
    printf("[%s] %s %s: %s\n", instance, category, status == fmi2OK ? "ok" : "error", text);
}

#define LOAD(name)                                                       \
    name##TYPE *name = (name##TYPE *)(size_t)dlsym(lib, #name);          \
    if (!name) { fprintf(stderr, "missing %s\n", #name); return 2; }

#define CALL(expr)                                                       \
    if ((expr) != fmi2OK) { fprintf(stderr, "failed: %s\n", #expr); return 3; }

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: %s ContinuumRobot.so GUID\n", argv[0]);
        return 1;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 2; }
    LOAD(fmi2Instantiate) LOAD(fmi2SetupExperiment) LOAD(fmi2EnterInitializationMode)
    LOAD(fmi2ExitInitializationMode) LOAD(fmi2SetReal) LOAD(fmi2GetReal) LOAD(fmi2DoStep)
    LOAD(fmi2Terminate) LOAD(fmi2FreeInstance) LOAD(fmi2GetVersion)

    fmi2CallbackFunctions callbacks = { logger, calloc, free, NULL, NULL };
    fmi2Component c = fmi2Instantiate("robot", fmi2CoSimulation, argv[2], "file:///tmp",
                                      &callbacks, fmi2False, fmi2False);
    if (!c) { fprintf(stderr, "instantiate failed\n"); return 3; }

    /* A deliberate error first: it must come back through the logger, formatted. */
    const fmi2ValueReference nowhere = 99999;
    const fmi2Real one = 1.0;
    if (fmi2SetReal(c, &nowhere, 1, &one) != fmi2Error || errors_logged != 1) return 4;

    CALL(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, 1.0))
    CALL(fmi2EnterInitializationMode(c))
    CALL(fmi2ExitInitializationMode(c))
    const fmi2ValueReference u_vr[2] = { 0, 1 };   /* u_F1, u_F2 */
    const fmi2ValueReference x_vr[4] = { 2, 3, 4, 5 }; /* theta, phi, theta_dot, phi_dot */
    fmi2Real x[4] = { 0 };
    double t = 0.0;
    for (int k = 0; k < 1000; k++) {
        const fmi2Real u[2] = { 3.0, 0.5 };
        CALL(fmi2SetReal(c, u_vr, 2, u))
        CALL(fmi2DoStep(c, t, 1e-3, fmi2True))
        t += 1e-3;
    }
    CALL(fmi2GetReal(c, x_vr, 4, x))
    CALL(fmi2Terminate(c))
    fmi2FreeInstance(c);
    printf("FMI %s, t = %.3f: theta = %.6f phi = %.6f theta_dot = %.6f phi_dot = %.6f\n",
           fmi2GetVersion(), t, x[0], x[1], x[2], x[3]);
    dlclose(lib);
    return 0;
}
