/* The paper scenario as a plain C FMI 3.0 master: ContinuumRobot and AftcController loaded from
 * the libraries of the built FMI 3.0 FMUs (dlopen or LoadLibrary, tests/c/dl.h), in the order of
 * the native runner (`crf simulate`) and of tests/c/fmi2_closed_loop.c: at t_k read the plant
 * state, give it to the controller, read the force, give it to the plant, step both over h.
 * Writes the tracking error and its bounds at every sample as CSV with 17 significant digits, so
 * the caller can compare runs across platforms: tests/python/test_qemu.py cross-builds it for
 * aarch64-linux and runs it under qemu-aarch64, tests/python/test_wine.py builds it with mingw
 * and runs it under wine, both also natively.
 *
 *   fmi3_closed_loop ROBOT_LIB ROBOT_TOKEN CONTROLLER_LIB CONTROLLER_TOKEN OUT.csv T_END ALGORITHM
 *                    name=vr...
 *
 * ALGORITHM is the controller's enumeration value (AFTC = 1, PID = 2, AFFTC = 3), set through
 * fmi3SetInt64 as FMI 3.0 sets enumerations; robot.<name>=vr and ctrl.<name>=vr give the value
 * references of the variables below (from modelDescription.xml). Every fmi3DoStep report is
 * checked: this FMU never asks for events, never stops early and always reaches t + h.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dl.h"
#include "closed_loop.h"
#include "fmi3Functions.h"

typedef struct {
    fmi3InstantiateCoSimulationTYPE *Instantiate;
    fmi3EnterInitializationModeTYPE *EnterInit;
    fmi3ExitInitializationModeTYPE *ExitInit;
    fmi3SetFloat64TYPE *SetFloat64;
    fmi3GetFloat64TYPE *GetFloat64;
    fmi3SetInt64TYPE *SetInt64;
    fmi3GetBooleanTYPE *GetBoolean;
    fmi3DoStepTYPE *DoStep;
    fmi3TerminateTYPE *Terminate;
    fmi3FreeInstanceTYPE *FreeInstance;
    fmi3Instance c;
    dl_lib lib;
} Fmu;

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                   fmi3String message) {
    fprintf(stderr, "[%s %d %s] %s\n", (const char *)env, (int)status, category ? category : "",
            message ? message : "");
}

#define LOAD(field, name)                                                              \
    f->field = (name##TYPE *)dl_sym(f->lib, #name);                                    \
    if (!f->field) { fprintf(stderr, "%s: no %s\n", path, #name); exit(3); }

static void open_fmu(Fmu *f, const char *path, const char *token, const char *instance) {
    f->lib = dl_open(path);
    if (!f->lib) { fprintf(stderr, "%s: %s\n", path, dl_error()); exit(3); }
    LOAD(Instantiate, fmi3InstantiateCoSimulation)
    LOAD(EnterInit, fmi3EnterInitializationMode) LOAD(ExitInit, fmi3ExitInitializationMode)
    LOAD(SetFloat64, fmi3SetFloat64) LOAD(GetFloat64, fmi3GetFloat64)
    LOAD(SetInt64, fmi3SetInt64) LOAD(GetBoolean, fmi3GetBoolean) LOAD(DoStep, fmi3DoStep)
    LOAD(Terminate, fmi3Terminate) LOAD(FreeInstance, fmi3FreeInstance)
    /* No event mode, no early return, no intermediate variables: what this FMU supports. */
    f->c = f->Instantiate(instance, token, NULL, fmi3False, fmi3False, fmi3False, fmi3False, NULL,
                          0, (fmi3InstanceEnvironment)instance, logger, NULL);
    if (!f->c) { fprintf(stderr, "%s: instantiate failed\n", path); exit(3); }
}

#define CHECK(call)                                                                    \
    if ((call) != fmi3OK) { fprintf(stderr, "line %d: %s failed\n", __LINE__, #call); exit(4); }

static void step(Fmu *f, double t, double h) {
    fmi3Boolean event = fmi3True, terminate = fmi3True, early = fmi3True;
    fmi3Float64 last = -1.0;
    CHECK(f->DoStep(f->c, t, h, fmi3True, &event, &terminate, &early, &last))
    if (event || terminate || early || last != t + h) {
        fprintf(stderr, "fmi3DoStep at t = %.17g: event %d, terminate %d, early %d, last %.17g\n",
                t, (int)event, (int)terminate, (int)early, last);
        exit(4);
    }
}

int main(int argc, char **argv) {
    if (argc < 8) {
        fprintf(stderr, "usage: %s ROBOT_LIB TOKEN CONTROLLER_LIB TOKEN OUT.csv T_END ALGORITHM "
                "name=vr...\n", argv[0]);
        return 1;
    }
    const Wiring w = wiring(argc, argv, 8);
    const double h = 1e-3, t_end = atof(argv[6]);
    const fmi3Int64 algorithm = atol(argv[7]);
    /* The step count the way crf_master.py and the native runner's clock have it. */
    const long n = (long)(t_end / h + 0.5);

    Fmu robot, ctrl;
    open_fmu(&robot, argv[1], argv[2], "robot");
    open_fmu(&ctrl, argv[3], argv[4], "controller");
    CHECK(ctrl.SetInt64(ctrl.c, &w.algorithm, 1, &algorithm, 1))
    Fmu *both[2] = { &robot, &ctrl };
    for (int i = 0; i < 2; i++) {
        CHECK(both[i]->EnterInit(both[i]->c, fmi3False, 0.0, 0.0, fmi3True, t_end))
        CHECK(both[i]->ExitInit(both[i]->c))
    }
    FILE *csv = csv_open(argv[5]);
    double t = 0.0, x[4], u[2], y[6];
    long outside = 0;
    for (long k = 0; k <= n; k++) {
        fmi3Boolean ok = fmi3False;
        CHECK(robot.GetFloat64(robot.c, w.robot_x, 4, x, 4))
        CHECK(ctrl.SetFloat64(ctrl.c, w.ctrl_x, 4, x, 4))
        CHECK(ctrl.GetFloat64(ctrl.c, w.ctrl_u, 2, u, 2))
        CHECK(ctrl.GetFloat64(ctrl.c, w.out, 6, y, 6))
        CHECK(ctrl.GetBoolean(ctrl.c, &w.bound_ok, 1, &ok, 1))
        outside += ok ? 0 : 1;
        csv_row(csv, t, y, ok ? 1 : 0);
        if (k == n) break;
        CHECK(robot.SetFloat64(robot.c, w.robot_u, 2, u, 2))
        step(&robot, t, h);
        step(&ctrl, t, h);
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
