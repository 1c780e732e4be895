/* The paper scenario as a plain C FMI 2.0 master: ContinuumRobot and AftcController loaded from
 * the libraries of the built FMUs (dlopen or LoadLibrary, tests/c/dl.h), wired in the order of
 * the native runner (`crf simulate`): at t_k read the plant state, give it to the controller,
 * read the force, give it to the plant, step both over h. Writes the tracking error and its
 * bounds at every sample as CSV with 17 significant digits, so the caller can compare the
 * samples with the native runner's across platforms. tests/python/test_wine.py builds it with
 * mingw and runs it on the win64 DLLs under wine.
 *
 *   fmi2_closed_loop ROBOT_LIB ROBOT_GUID CONTROLLER_LIB CONTROLLER_GUID OUT.csv T_END name=vr...
 *
 * with robot.<name>=vr and ctrl.<name>=vr for the variables below (from modelDescription.xml).
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dl.h"
#include "closed_loop.h"
#include "fmi2Functions.h"

typedef struct {
    fmi2InstantiateTYPE *Instantiate;
    fmi2SetupExperimentTYPE *SetupExperiment;
    fmi2EnterInitializationModeTYPE *EnterInit;
    fmi2ExitInitializationModeTYPE *ExitInit;
    fmi2SetRealTYPE *SetReal;
    fmi2GetRealTYPE *GetReal;
    fmi2SetIntegerTYPE *SetInteger;
    fmi2GetBooleanTYPE *GetBoolean;
    fmi2DoStepTYPE *DoStep;
    fmi2TerminateTYPE *Terminate;
    fmi2FreeInstanceTYPE *FreeInstance;
    fmi2Component c;
    dl_lib lib;
} Fmu;

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    va_list args;
    va_start(args, message);
    fprintf(stderr, "[%s %d %s] ", instance ? instance : "?", (int)status, category ? category : "");
    vfprintf(stderr, message, args);
    fprintf(stderr, "\n");
    va_end(args);
    (void)env;
}

static const fmi2CallbackFunctions callbacks = { logger, calloc, free, NULL, NULL };

#define LOAD(field, name)                                                              \
    f->field = (name##TYPE *)dl_sym(f->lib, #name);                                    \
    if (!f->field) { fprintf(stderr, "%s: no %s\n", path, #name); exit(3); }

static void open_fmu(Fmu *f, const char *path, const char *guid, const char *instance) {
    f->lib = dl_open(path);
    if (!f->lib) { fprintf(stderr, "%s: %s\n", path, dl_error()); exit(3); }
    LOAD(Instantiate, fmi2Instantiate) LOAD(SetupExperiment, fmi2SetupExperiment)
    LOAD(EnterInit, fmi2EnterInitializationMode) LOAD(ExitInit, fmi2ExitInitializationMode)
    LOAD(SetReal, fmi2SetReal) LOAD(GetReal, fmi2GetReal) LOAD(SetInteger, fmi2SetInteger)
    LOAD(GetBoolean, fmi2GetBoolean) LOAD(DoStep, fmi2DoStep) LOAD(Terminate, fmi2Terminate)
    LOAD(FreeInstance, fmi2FreeInstance)
    f->c = f->Instantiate(instance, fmi2CoSimulation, guid, "", &callbacks, fmi2False, fmi2False);
    if (!f->c) { fprintf(stderr, "%s: instantiate failed\n", path); exit(3); }
}

#define CHECK(call)                                                                    \
    if ((call) != fmi2OK) { fprintf(stderr, "line %d: %s failed\n", __LINE__, #call); exit(4); }

int main(int argc, char **argv) {
    if (argc < 7) {
        fprintf(stderr, "usage: %s ROBOT_LIB GUID CONTROLLER_LIB GUID OUT.csv T_END name=vr...\n",
                argv[0]);
        return 1;
    }
    const Wiring w = wiring(argc, argv, 7);
    const double h = 1e-3, t_end = atof(argv[6]);
    /* The step count the way crf_master.py and the native runner's clock have it. */
    const long n = (long)(t_end / h + 0.5);

    Fmu robot, ctrl;
    open_fmu(&robot, argv[1], argv[2], "robot");
    open_fmu(&ctrl, argv[3], argv[4], "controller");
    const fmi2Integer aftc = 1;
    CHECK(ctrl.SetInteger(ctrl.c, &w.algorithm, 1, &aftc))
    Fmu *both[2] = { &robot, &ctrl };
    for (int i = 0; i < 2; i++) {
        CHECK(both[i]->SetupExperiment(both[i]->c, fmi2False, 0.0, 0.0, fmi2True, t_end))
        CHECK(both[i]->EnterInit(both[i]->c))
        CHECK(both[i]->ExitInit(both[i]->c))
    }
    FILE *csv = csv_open(argv[5]);
    double t = 0.0, x[4], u[2], y[6];
    long outside = 0;
    for (long k = 0; k <= n; k++) {
        fmi2Boolean ok = fmi2False;
        CHECK(robot.GetReal(robot.c, w.robot_x, 4, x))
        CHECK(ctrl.SetReal(ctrl.c, w.ctrl_x, 4, x))
        CHECK(ctrl.GetReal(ctrl.c, w.ctrl_u, 2, u))
        CHECK(ctrl.GetReal(ctrl.c, w.out, 6, y))
        CHECK(ctrl.GetBoolean(ctrl.c, &w.bound_ok, 1, &ok))
        outside += ok ? 0 : 1;
        csv_row(csv, t, y, ok ? 1 : 0);
        if (k == n) break;
        CHECK(robot.SetReal(robot.c, w.robot_u, 2, u))
        CHECK(robot.DoStep(robot.c, t, h, fmi2True))
        CHECK(ctrl.DoStep(ctrl.c, t, h, fmi2True))
        t += h; /* the native runner's clock, so both see the very same times */
    }
    csv_close(csv, argv[5]);
    for (int i = 0; i < 2; i++) {
        CHECK(both[i]->Terminate(both[i]->c))
        both[i]->FreeInstance(both[i]->c);
        dl_close(both[i]->lib);
    }
    printf("closed loop: %ld samples to t = %.6f s, %ld outside the bounds\n", n + 1, t, outside);
    return 0;
}
