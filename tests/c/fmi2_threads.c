/* Plant and controller instances on several threads at once, loaded with dlopen the way a C
 * master does, for valgrind's thread checkers (helgrind, DRD): each thread instantiates its own
 * plant + controller, runs a closed loop with a state save/restore in the middle, logs one
 * deliberate error through its own logger environment, and frees. Threads 0 and 2 (and 1 and
 * 3) do the same work and must end with the same bits. The same source builds with mingw
 * (LoadLibrary through tests/c/dl.h, winpthreads) for tests/python/test_wine.py.
 *
 *   cc -std=c99 -pthread -I<fmi2 headers> fmi2_threads.c -ldl -o fmi2_threads
 *   ./fmi2_threads libcrf.so '<robot guid>' '<controller guid>' [steps [warm]]
 *
 * "warm" first runs one plant step on the main thread (a state read alone no longer evaluates
 * the dynamics: the plant computes its diagnostics lazily), so that std's CPU-feature
 * cache (is_x86_feature_detected, written once with relaxed atomics, which valgrind's tools do
 * not model) is filled before the threads start; see tests/python/test_threads_valgrind.py.
 */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dl.h"
#include "fmi2Functions.h"

#define THREADS 4

static fmi2InstantiateTYPE *Instantiate;
static fmi2SetupExperimentTYPE *SetupExperiment;
static fmi2EnterInitializationModeTYPE *EnterInit;
static fmi2ExitInitializationModeTYPE *ExitInit;
static fmi2SetRealTYPE *SetReal;
static fmi2GetRealTYPE *GetReal;
static fmi2DoStepTYPE *DoStep;
static fmi2GetFMUstateTYPE *GetFMUstate;
static fmi2SetFMUstateTYPE *SetFMUstate;
static fmi2FreeFMUstateTYPE *FreeFMUstate;
static fmi2FreeInstanceTYPE *FreeInstance;
static fmi2GetVersionTYPE *FmiVersion; /* not GetVersion: windows.h has one */

static const char *robot_guid, *controller_guid;
static int steps = 200;

struct job {
    int index;
    int errors_logged; /* written only by this thread's logger calls */
    int failed;
    double x[4];
    double u[2];
};

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    char text[512];
    va_list args;
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args);
    va_end(args);
    (void)instance;
    (void)category;
    if (status >= fmi2Error) ((struct job *)env)->errors_logged++;
}

#define CHECK(expr)                                                      \
    if ((expr) != fmi2OK) { job->failed = __LINE__; return NULL; }

static void *run(void *arg) {
    struct job *job = arg;
    fmi2CallbackFunctions cb = { logger, calloc, free, NULL, job };
    char pname[32], cname[32];
    snprintf(pname, sizeof pname, "plant %d", job->index);
    snprintf(cname, sizeof cname, "controller %d", job->index);
    fmi2Component p = Instantiate(pname, fmi2CoSimulation, robot_guid, "", &cb, fmi2False, fmi2False);
    fmi2Component c = Instantiate(cname, fmi2CoSimulation, controller_guid, "", &cb, fmi2False, fmi2False);
    if (!p || !c || strcmp(FmiVersion(), "2.0") != 0) { job->failed = __LINE__; return NULL; }

    const fmi2ValueReference nowhere = 99999;
    const double dummy = 0.0;
    if (SetReal(p, &nowhere, 1, &dummy) != fmi2Error || job->errors_logged != 1) {
        job->failed = __LINE__;
        return NULL;
    }
    fmi2Component both[2] = { p, c };
    for (int i = 0; i < 2; i++) {
        CHECK(SetupExperiment(both[i], fmi2False, 0.0, 0.0, fmi2False, 0.0))
        CHECK(EnterInit(both[i]))
        CHECK(ExitInit(both[i]))
    }
    const fmi2ValueReference plant_x[4] = { 2, 3, 4, 5 }, plant_u[2] = { 0, 1 };
    const fmi2ValueReference ctrl_x[4] = { 0, 1, 2, 3 }, ctrl_u[2] = { 4, 5 };
    const double bias = 0.1 * (job->index % 2);
    fmi2FMUstate saved = NULL;
    double t = 0.0;
    for (int k = 0; k < steps; k++) {
        CHECK(GetReal(p, plant_x, 4, job->x))
        CHECK(SetReal(c, ctrl_x, 4, job->x))
        CHECK(GetReal(c, ctrl_u, 2, job->u))
        job->u[1] += bias;
        CHECK(SetReal(p, plant_u, 2, job->u))
        if (k == steps / 2) CHECK(GetFMUstate(p, &saved))
        CHECK(DoStep(p, t, 1e-3, fmi2False))
        CHECK(DoStep(c, t, 1e-3, fmi2False))
        t += 1e-3;
    }
    /* Restore the plant to the middle and back: the state functions on every thread too. */
    double end[4];
    CHECK(GetReal(p, plant_x, 4, end))
    CHECK(SetFMUstate(p, saved))
    CHECK(FreeFMUstate(p, &saved))
    CHECK(GetReal(p, plant_x, 4, job->x))
    if (memcmp(end, job->x, sizeof end) == 0) { job->failed = __LINE__; return NULL; }
    memcpy(job->x, end, sizeof end);
    FreeInstance(p);
    FreeInstance(c);
    return NULL;
}

#define LOAD(var, name)                                                       \
    var = (name##TYPE *)dl_sym(lib, #name);                                   \
    if (!var) { fprintf(stderr, "missing %s\n", #name); return 2; }

int main(int argc, char **argv) {
    if (argc < 4) {
        fprintf(stderr, "usage: %s libcrf.so ROBOT_GUID CONTROLLER_GUID [steps]\n", argv[0]);
        return 1;
    }
    robot_guid = argv[2];
    controller_guid = argv[3];
    if (argc > 4) steps = atoi(argv[4]);
    dl_lib lib = dl_open(argv[1]);
    if (!lib) { fprintf(stderr, "%s\n", dl_error()); return 2; }
    LOAD(Instantiate, fmi2Instantiate) LOAD(SetupExperiment, fmi2SetupExperiment)
    LOAD(EnterInit, fmi2EnterInitializationMode) LOAD(ExitInit, fmi2ExitInitializationMode)
    LOAD(SetReal, fmi2SetReal) LOAD(GetReal, fmi2GetReal) LOAD(DoStep, fmi2DoStep)
    LOAD(GetFMUstate, fmi2GetFMUstate) LOAD(SetFMUstate, fmi2SetFMUstate)
    LOAD(FreeFMUstate, fmi2FreeFMUstate) LOAD(FreeInstance, fmi2FreeInstance)
    LOAD(FmiVersion, fmi2GetVersion)

    if (argc > 5 && strcmp(argv[5], "warm") == 0) {
        struct job warm = { 0 };
        fmi2CallbackFunctions cb = { logger, calloc, free, NULL, &warm };
        fmi2Component p = Instantiate("warm", fmi2CoSimulation, robot_guid, "", &cb, fmi2False, fmi2False);
        const fmi2ValueReference theta = 2;
        double x = 0.0;
        if (!p || SetupExperiment(p, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK ||
            EnterInit(p) != fmi2OK || ExitInit(p) != fmi2OK || GetReal(p, &theta, 1, &x) != fmi2OK ||
            DoStep(p, 0.0, 1e-3, fmi2True) != fmi2OK)
            return 3;
        FreeInstance(p);
    }
    struct job jobs[THREADS];
    pthread_t threads[THREADS];
    memset(jobs, 0, sizeof jobs);
    for (int i = 0; i < THREADS; i++) {
        jobs[i].index = i;
        if (pthread_create(&threads[i], NULL, run, &jobs[i]) != 0) return 3;
    }
    for (int i = 0; i < THREADS; i++) pthread_join(threads[i], NULL);
    for (int i = 0; i < THREADS; i++) {
        if (jobs[i].failed) {
            fprintf(stderr, "thread %d failed at line %d\n", i, jobs[i].failed);
            return 4;
        }
    }
    if (memcmp(jobs[0].x, jobs[2].x, sizeof jobs[0].x) != 0 ||
        memcmp(jobs[1].x, jobs[3].x, sizeof jobs[1].x) != 0 ||
        memcmp(jobs[0].x, jobs[1].x, sizeof jobs[0].x) == 0) {
        fprintf(stderr, "threads with the same work disagree, or different work agrees\n");
        return 5;
    }
    printf("%d threads x %d steps: phi = %.9f / %.9f\n", THREADS, steps, jobs[0].x[1], jobs[1].x[1]);
    dl_close(lib);
    return 0;
}
