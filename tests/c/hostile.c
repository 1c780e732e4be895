/* A hostile FMI 2.0 host: loads ContinuumRobot.so and AftcController.so from the built FMUs with
 * dlopen (LoadLibrary on Windows, tests/c/dl.h) and feeds every export what careless or
 * malicious masters pass. Each check prints "FAIL ..." when the FMU misbehaves; the exit code
 * is the number of failures. The policy each check holds the FMU to is in docs/reliability.md
 * §1. tests/python/test_hostile.py compiles this with -Wall -Wextra -Werror and runs it under
 * valgrind ("all") and natively ("long"); tests/python/test_wine.py builds it with mingw and
 * runs "all" on the win64 DLLs under wine.
 *
 * The Model Exchange functions get the same: NULL, foreign and freed instances ("freed", run
 * natively), NULL arrays, wrong lengths, NaN states, and calls of the other interface type.
 *
 *   hostile all|long|freed ROBOT.so ROBOT_GUID CONTROLLER.so CONTROLLER_GUID name=vr...
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dl.h"
#include "fmi2Functions.h"
#include "hostile_common.h"

#define FN(name) name##TYPE *name;
typedef struct {
    FN(fmi2GetTypesPlatform) FN(fmi2GetVersion) FN(fmi2SetDebugLogging) FN(fmi2Instantiate)
    FN(fmi2FreeInstance) FN(fmi2SetupExperiment) FN(fmi2EnterInitializationMode)
    FN(fmi2ExitInitializationMode) FN(fmi2Terminate) FN(fmi2Reset) FN(fmi2GetReal)
    FN(fmi2GetInteger) FN(fmi2GetBoolean) FN(fmi2GetString) FN(fmi2SetReal) FN(fmi2SetInteger)
    FN(fmi2SetBoolean) FN(fmi2SetString) FN(fmi2GetFMUstate) FN(fmi2SetFMUstate)
    FN(fmi2FreeFMUstate) FN(fmi2SerializedFMUstateSize) FN(fmi2SerializeFMUstate)
    FN(fmi2DeSerializeFMUstate) FN(fmi2GetDirectionalDerivative)
    FN(fmi2SetRealInputDerivatives) FN(fmi2GetRealOutputDerivatives) FN(fmi2DoStep)
    FN(fmi2CancelStep) FN(fmi2GetStatus) FN(fmi2GetRealStatus) FN(fmi2GetIntegerStatus)
    FN(fmi2GetBooleanStatus) FN(fmi2GetStringStatus)
    FN(fmi2EnterEventMode) FN(fmi2NewDiscreteStates) FN(fmi2EnterContinuousTimeMode)
    FN(fmi2CompletedIntegratorStep) FN(fmi2SetTime) FN(fmi2SetContinuousStates)
    FN(fmi2GetDerivatives) FN(fmi2GetEventIndicators) FN(fmi2GetContinuousStates)
    FN(fmi2GetNominalsOfContinuousStates)
    dl_lib lib;
    const char *guid;
    const char *model; /* "robot" or "ctrl": the prefix of its name=vr arguments */
} Fmu;

/* ---- the logger: formats like most C masters, with vsnprintf on the format it is given ---- */

static char last_text[8192];
static char last_instance[1024];
static fmi2Status last_status;
static int n_logged = 0;
static int format_not_percent_s = 0;

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    va_list args;
    va_start(args, message);
    /* A message used as the format would be formatted here: "%n" would write through a garbage
     * pointer. The FMU must pass "%s" and the text as its argument. */
    vsnprintf(last_text, sizeof last_text, message, args);
    va_end(args);
    if (strcmp(message, "%s") != 0) format_not_percent_s++;
    snprintf(last_instance, sizeof last_instance, "%s", instance ? instance : "(NULL)");
    last_status = status;
    n_logged++;
    (void)env;
    (void)category;
}

static fmi2CallbackFunctions callbacks = { logger, calloc, free, NULL, NULL };

/* ---- value references, passed by the test as name=vr (from modelDescription.xml) ---- */

static fmi2ValueReference vr(const Fmu *f, const char *name) { return vr_of(f->model, name); }

static size_t outputs(const Fmu *f, fmi2ValueReference *out, size_t cap) {
    return outputs_of(f->model, out, cap);
}

#define LOAD(name)                                                                \
    f->name = (name##TYPE *)dl_sym(f->lib, #name);                                \
    if (!f->name) { fprintf(stderr, "missing %s in %s\n", #name, path); exit(101); }

static void load(Fmu *f, const char *path, const char *guid, const char *model) {
    f->lib = dl_open(path);
    if (!f->lib) { fprintf(stderr, "%s\n", dl_error()); exit(101); }
    f->guid = guid;
    f->model = model;
    LOAD(fmi2GetTypesPlatform) LOAD(fmi2GetVersion) LOAD(fmi2SetDebugLogging)
    LOAD(fmi2Instantiate) LOAD(fmi2FreeInstance) LOAD(fmi2SetupExperiment)
    LOAD(fmi2EnterInitializationMode) LOAD(fmi2ExitInitializationMode) LOAD(fmi2Terminate)
    LOAD(fmi2Reset) LOAD(fmi2GetReal) LOAD(fmi2GetInteger) LOAD(fmi2GetBoolean)
    LOAD(fmi2GetString) LOAD(fmi2SetReal) LOAD(fmi2SetInteger) LOAD(fmi2SetBoolean)
    LOAD(fmi2SetString) LOAD(fmi2GetFMUstate) LOAD(fmi2SetFMUstate) LOAD(fmi2FreeFMUstate)
    LOAD(fmi2SerializedFMUstateSize) LOAD(fmi2SerializeFMUstate) LOAD(fmi2DeSerializeFMUstate)
    LOAD(fmi2GetDirectionalDerivative) LOAD(fmi2SetRealInputDerivatives)
    LOAD(fmi2GetRealOutputDerivatives) LOAD(fmi2DoStep) LOAD(fmi2CancelStep)
    LOAD(fmi2GetStatus) LOAD(fmi2GetRealStatus) LOAD(fmi2GetIntegerStatus)
    LOAD(fmi2GetBooleanStatus) LOAD(fmi2GetStringStatus)
    LOAD(fmi2EnterEventMode) LOAD(fmi2NewDiscreteStates) LOAD(fmi2EnterContinuousTimeMode)
    LOAD(fmi2CompletedIntegratorStep) LOAD(fmi2SetTime) LOAD(fmi2SetContinuousStates)
    LOAD(fmi2GetDerivatives) LOAD(fmi2GetEventIndicators) LOAD(fmi2GetContinuousStates)
    LOAD(fmi2GetNominalsOfContinuousStates)
}

static fmi2Component make(const Fmu *f, const char *name) {
    fmi2Component c = f->fmi2Instantiate(name, fmi2CoSimulation, f->guid, "file:///tmp",
                                         &callbacks, fmi2False, fmi2False);
    if (!c) { printf("FAIL instantiate %s: %s\n", f->model, last_text); exit(102); }
    return c;
}

static int init(const Fmu *f, fmi2Component c) {
    return f->fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK
        && f->fmi2EnterInitializationMode(c) == fmi2OK
        && f->fmi2ExitInitializationMode(c) == fmi2OK;
}

static double get1(const Fmu *f, fmi2Component c, const char *name) {
    fmi2ValueReference r = vr(f, name);
    fmi2Real x = NAN;
    CHECK(f->fmi2GetReal(c, &r, 1, &x) == fmi2OK, "%s: %s", name, last_text);
    return x;
}

static fmi2Status set1(const Fmu *f, fmi2Component c, const char *name, double x) {
    fmi2ValueReference r = vr(f, name);
    return f->fmi2SetReal(c, &r, 1, &x);
}

/* Every Real output is finite whenever the getter says fmi2OK. */
static void outputs_finite_or_error(const Fmu *f, fmi2Component c, const char *when) {
    fmi2ValueReference out[256];
    fmi2Real x[256];
    size_t n = outputs(f, out, 256);
    fmi2Status s = f->fmi2GetReal(c, out, n, x);
    CHECK(s == fmi2OK || s == fmi2Error, "%s: status %d", when, s);
    if (s == fmi2OK)
        for (size_t i = 0; i < n; i++)
            CHECK(isfinite(x[i]), "%s: vr %u = %g with fmi2OK", when, out[i], x[i]);
}

/* ---- Model Exchange ---- */

static fmi2Component make_me(const Fmu *f, const char *name) {
    fmi2Component c = f->fmi2Instantiate(name, fmi2ModelExchange, f->guid, "file:///tmp",
                                         &callbacks, fmi2False, fmi2False);
    if (!c) { printf("FAIL instantiate %s for Model Exchange: %s\n", f->model, last_text); exit(102); }
    return c;
}

/* The continuous states of the model (the controller has none). */
static size_t n_states(const Fmu *f) { return f->model[0] == 'r' ? 4 : 0; }

/* One fmi2NewDiscreteStates into a fresh event info. */
static fmi2Status new_discrete_states(const Fmu *f, fmi2Component c) {
    fmi2EventInfo info;
    memset(&info, 0xA5, sizeof info);
    return f->fmi2NewDiscreteStates(c, &info);
}

/* Every Model Exchange function, with valid-looking arguments, returns fmi2Error on `c`. */
static void me_functions_refuse(const Fmu *f, fmi2Component c, const char *what) {
    double xs[4] = { 0 };
    fmi2Boolean b1 = 0, b2 = 0;
    size_t n = n_states(f);
    CHECK(f->fmi2EnterEventMode(c) == fmi2Error, "%s", what);
    CHECK(new_discrete_states(f, c) == fmi2Error, "%s", what);
    CHECK(f->fmi2EnterContinuousTimeMode(c) == fmi2Error, "%s", what);
    CHECK(f->fmi2CompletedIntegratorStep(c, fmi2True, &b1, &b2) == fmi2Error, "%s", what);
    CHECK(f->fmi2SetTime(c, 0.0) == fmi2Error, "%s", what);
    CHECK(f->fmi2SetContinuousStates(c, xs, n) == fmi2Error, "%s", what);
    CHECK(f->fmi2GetDerivatives(c, xs, n) == fmi2Error, "%s", what);
    CHECK(f->fmi2GetEventIndicators(c, xs, 0) == fmi2Error, "%s", what);
    CHECK(f->fmi2GetContinuousStates(c, xs, n) == fmi2Error, "%s", what);
    CHECK(f->fmi2GetNominalsOfContinuousStates(c, xs, n) == fmi2Error, "%s", what);
}

/* Initialised, the initial event settled, in Continuous-Time Mode. */
static int init_me(const Fmu *f, fmi2Component c) {
    return init(f, c) && new_discrete_states(f, c) == fmi2OK
        && f->fmi2EnterContinuousTimeMode(c) == fmi2OK;
}

/* An error naming `want`, one message for it, and the instance still in Continuous-Time Mode
 * (FMI 2.0 lets a refused argument keep the state). */
#define REFUSED(call, want)                                                                   \
    do {                                                                                      \
        int before_ = n_logged;                                                               \
        CHECK((call) == fmi2Error && n_logged == before_ + 1 && last_status == fmi2Error      \
              && strstr(last_text, want), "%s: %s", #call, last_text);                        \
        CHECK(f->fmi2SetTime(c, 1e-3) == fmi2OK, "still usable after %s: %s", #call, last_text); \
    } while (0)

static void model_exchange(const Fmu *f) {
    int robot = f->model[0] == 'r';
    size_t n = n_states(f);
    double x[8] = { 0 }, dx[8] = { 0 };
    fmi2Boolean b1 = 0, b2 = 0;
    fmi2Component c = make_me(f, "model-exchange");
    /* Before initialisation the state functions are out of sequence. */
    CHECK(f->fmi2GetDerivatives(c, dx, n) == fmi2Error && strstr(last_text, "illegal call sequence"), "%s", last_text);
    CHECK(f->fmi2Reset(c) == fmi2OK, "%s", last_text);
    CHECK(init(f, c), "%s", last_text);
    /* A NULL event info changes nothing: the update is then made with a valid one. */
    CHECK(f->fmi2NewDiscreteStates(c, NULL) == fmi2Error && strstr(last_text, "fmi2eventInfo is NULL"), "%s", last_text);
    CHECK(new_discrete_states(f, c) == fmi2OK, "%s", last_text);
    CHECK(f->fmi2EnterContinuousTimeMode(c) == fmi2OK, "%s", last_text);
    CHECK(f->fmi2GetContinuousStates(c, x, n) == fmi2OK, "%s", last_text);
    /* NULL arrays with n > 0, NULL out-arguments. */
    if (robot) {
        REFUSED(f->fmi2SetContinuousStates(c, NULL, n), "x is NULL");
        REFUSED(f->fmi2GetDerivatives(c, NULL, n), "derivatives is NULL");
        REFUSED(f->fmi2GetContinuousStates(c, NULL, n), "x is NULL");
        REFUSED(f->fmi2GetNominalsOfContinuousStates(c, NULL, n), "x_nominal is NULL");
    }
    REFUSED(f->fmi2GetEventIndicators(c, NULL, 1), "ni = 1");
    REFUSED(f->fmi2CompletedIntegratorStep(c, fmi2True, NULL, &b2), "enterEventMode is NULL");
    REFUSED(f->fmi2CompletedIntegratorStep(c, fmi2True, &b1, NULL), "terminateSimulation is NULL");
    /* Wrong lengths, the impossible one included: refused before any element is touched. */
    const size_t wrong[3] = { n + 1, n == 0 ? 5 : n - 1, SIZE_MAX };
    for (int k = 0; k < 3; k++) {
        REFUSED(f->fmi2SetContinuousStates(c, x, wrong[k]), "nx = ");
        REFUSED(f->fmi2GetDerivatives(c, dx, wrong[k]), "nx = ");
        REFUSED(f->fmi2GetContinuousStates(c, x, wrong[k]), "nx = ");
        REFUSED(f->fmi2GetNominalsOfContinuousStates(c, x, wrong[k]), "nx = ");
        REFUSED(f->fmi2GetEventIndicators(c, x, wrong[k]), "ni = ");
    }
    /* Non-finite states and times: refused, the states unchanged. */
    const double bad[3] = { NAN, INFINITY, -INFINITY };
    for (int k = 0; k < 3; k++) {
        REFUSED(f->fmi2SetTime(c, bad[k]), "not finite");
        if (robot) {
            double y[4] = { 0.1, 0.2, 0.3, 0.4 };
            y[k + 1] = bad[k];
            REFUSED(f->fmi2SetContinuousStates(c, y, n), "not finite");
        }
    }
    double kept[8] = { 0 };
    CHECK(f->fmi2GetContinuousStates(c, kept, n) == fmi2OK && memcmp(kept, x, n * sizeof x[0]) == 0, "the states kept their values");
    /* Co-Simulation functions on a Model Exchange instance: illegal. */
    fmi2Status status;
    fmi2ValueReference in = vr(f, robot ? "u_F1" : "theta");
    fmi2Integer order = 1;
    fmi2Real value = 0;
    for (int k = 0; k < 5; k++) {
        int before_ = n_logged;
        fmi2Status s = k == 0 ? f->fmi2DoStep(c, 1e-3, 1e-3, fmi2True)
                     : k == 1 ? f->fmi2CancelStep(c)
                     : k == 2 ? f->fmi2GetStatus(c, fmi2DoStepStatus, &status)
                     : k == 3 ? f->fmi2SetRealInputDerivatives(c, &in, 1, &order, x)
                     : f->fmi2GetRealOutputDerivatives(c, &in, 1, &order, &value);
        CHECK(s == fmi2Error && n_logged == before_ + 1
              && strstr(last_text, "illegal call sequence (a Co-Simulation function"), "%d: %s", k, last_text);
        /* An illegal call leads to Error, from where Reset brings the instance back. */
        CHECK(f->fmi2Reset(c) == fmi2OK && init_me(f, c), "%s", last_text);
    }
    /* Still a working model: finite derivatives. */
    CHECK(f->fmi2SetTime(c, 1e-3) == fmi2OK && f->fmi2GetDerivatives(c, dx, n) == fmi2OK, "%s", last_text);
    for (size_t i = 0; i < n; i++) CHECK(isfinite(dx[i]), "der %u = %g", (unsigned)i, dx[i]);
    f->fmi2FreeInstance(c);

    /* Model Exchange functions on a Co-Simulation instance: illegal, each. */
    c = make(f, "co-simulation");
    CHECK(init(f, c), "%s", last_text);
    int before = n_logged;
    me_functions_refuse(f, c, "a Co-Simulation instance");
    CHECK(n_logged == before + 10 && strstr(last_text, "a Model Exchange function"), "%s", last_text);
    f->fmi2FreeInstance(c);
}

/* A freed instance: a contract violation of the host that the FMU's magic check catches while
 * the freed memory is intact. Run natively only: valgrind rightly calls the read invalid. */
static void freed_instances(const Fmu *f) {
    fmi2Component c = make_me(f, "freed");
    CHECK(init_me(f, c), "%s", last_text);
    f->fmi2FreeInstance(c);
    me_functions_refuse(f, c, "a freed Model Exchange instance");
    CHECK(f->fmi2DoStep(c, 0.0, 1e-3, fmi2True) == fmi2Error, "a freed instance");
    c = make(f, "freed-cs");
    CHECK(init(f, c), "%s", last_text);
    f->fmi2FreeInstance(c);
    me_functions_refuse(f, c, "a freed Co-Simulation instance");
}

/* ---- the cases ---- */

static void null_and_foreign_instances(const Fmu *f) {
    fmi2ValueReference r = 0;
    fmi2Real x = 0;
    fmi2Integer i = 0;
    fmi2Boolean b = 0;
    fmi2String s = NULL;
    fmi2FMUstate st = NULL;
    size_t n = 0;
    fmi2Status status;
    /* Zeroed and patterned memory of an instance's size: not an instance of ours. */
    void *foreign[2] = { calloc(1, 4096), malloc(4096) };
    memset(foreign[1], 0xA5, 4096);
    void *instances[3] = { NULL, foreign[0], foreign[1] };
    for (int k = 0; k < 3; k++) {
        fmi2Component c = instances[k];
        CHECK(f->fmi2SetDebugLogging(c, fmi2True, 0, NULL) == fmi2Error, "%d", k);
        CHECK(f->fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0) == fmi2Error, "%d", k);
        CHECK(f->fmi2EnterInitializationMode(c) == fmi2Error, "%d", k);
        CHECK(f->fmi2ExitInitializationMode(c) == fmi2Error, "%d", k);
        CHECK(f->fmi2Terminate(c) == fmi2Error, "%d", k);
        CHECK(f->fmi2Reset(c) == fmi2Error, "%d", k);
        CHECK(f->fmi2GetReal(c, &r, 1, &x) == fmi2Error, "%d", k);
        CHECK(f->fmi2GetInteger(c, &r, 1, &i) == fmi2Error, "%d", k);
        CHECK(f->fmi2GetBoolean(c, &r, 1, &b) == fmi2Error, "%d", k);
        CHECK(f->fmi2GetString(c, &r, 1, &s) == fmi2Error, "%d", k);
        CHECK(f->fmi2SetReal(c, &r, 1, &x) == fmi2Error, "%d", k);
        CHECK(f->fmi2SetInteger(c, &r, 1, &i) == fmi2Error, "%d", k);
        CHECK(f->fmi2SetBoolean(c, &r, 1, &b) == fmi2Error, "%d", k);
        CHECK(f->fmi2SetString(c, &r, 1, &s) == fmi2Error, "%d", k);
        CHECK(f->fmi2GetFMUstate(c, &st) == fmi2Error && st == NULL, "%d", k);
        CHECK(f->fmi2SetFMUstate(c, foreign[0]) == fmi2Error, "%d", k);
        CHECK(f->fmi2FreeFMUstate(c, &st) == fmi2Error, "%d", k);
        CHECK(f->fmi2SerializedFMUstateSize(c, foreign[0], &n) == fmi2Error, "%d", k);
        CHECK(f->fmi2SerializeFMUstate(c, foreign[0], (fmi2Byte *)foreign[1], 16) == fmi2Error, "%d", k);
        CHECK(f->fmi2DeSerializeFMUstate(c, (fmi2Byte *)foreign[1], 16, &st) == fmi2Error, "%d", k);
        CHECK(f->fmi2GetDirectionalDerivative(c, &r, 1, &r, 1, &x, &x) == fmi2Error, "%d", k);
        CHECK(f->fmi2SetRealInputDerivatives(c, &r, 1, &i, &x) == fmi2Error, "%d", k);
        CHECK(f->fmi2GetRealOutputDerivatives(c, &r, 1, &i, &x) == fmi2Error, "%d", k);
        CHECK(f->fmi2DoStep(c, 0.0, 1e-3, fmi2True) == fmi2Error, "%d", k);
        CHECK(f->fmi2CancelStep(c) == fmi2Error, "%d", k);
        CHECK(f->fmi2GetStatus(c, fmi2DoStepStatus, &status) == fmi2Error, "%d", k);
        CHECK(f->fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &x) == fmi2Error, "%d", k);
        CHECK(f->fmi2GetIntegerStatus(c, fmi2DoStepStatus, &i) == fmi2Error, "%d", k);
        CHECK(f->fmi2GetBooleanStatus(c, fmi2Terminated, &b) == fmi2Error, "%d", k);
        CHECK(f->fmi2GetStringStatus(c, fmi2PendingStatus, &s) == fmi2Error, "%d", k);
        me_functions_refuse(f, c, "not an instance");
        f->fmi2FreeInstance(c); /* ignored: not ours */
    }
    /* A valid instance refuses a foreign FMU state object the same way. */
    fmi2Component c = make(f, "foreign-state");
    CHECK(f->fmi2SetFMUstate(c, foreign[0]) == fmi2Error, "%s", last_text);
    CHECK(f->fmi2SetFMUstate(c, foreign[1]) == fmi2Error, "%s", last_text);
    CHECK(f->fmi2SetFMUstate(c, NULL) == fmi2Error, "%s", last_text);
    f->fmi2FreeInstance(c);
    free(foreign[0]);
    free(foreign[1]);
}

static void instantiate_arguments(const Fmu *f) {
    int before = n_logged;
    CHECK(f->fmi2Instantiate(NULL, fmi2CoSimulation, f->guid, "", &callbacks, 0, 0) == NULL, "NULL name");
    CHECK(n_logged == before + 1 && strstr(last_text, "instanceName is NULL"), "%s", last_text);
    CHECK(f->fmi2Instantiate("x", fmi2CoSimulation, "", "", &callbacks, 0, 0) == NULL, "empty GUID");
    CHECK(f->fmi2Instantiate("x", fmi2CoSimulation, NULL, "", &callbacks, 0, 0) == NULL, "NULL GUID");
    fmi2Component me = f->fmi2Instantiate("x", fmi2ModelExchange, f->guid, "", &callbacks, 0, 0);
    CHECK(me != NULL, "Model Exchange: %s", last_text);
    f->fmi2FreeInstance(me);
    CHECK(f->fmi2Instantiate("x", (fmi2Type)7, f->guid, "", &callbacks, 0, 0) == NULL, "type 7");
    CHECK(f->fmi2Instantiate("x", fmi2CoSimulation, f->guid, "", NULL, 0, 0) == NULL, "NULL callbacks");
    fmi2CallbackFunctions no_logger = { NULL, calloc, free, NULL, NULL };
    CHECK(f->fmi2Instantiate("x", fmi2CoSimulation, f->guid, "", &no_logger, 0, 0) == NULL, "no logger");
    /* visible and loggingOn are fine; with logging on the calls are traced. */
    fmi2Component c = f->fmi2Instantiate("x", fmi2CoSimulation, f->guid, "", &callbacks, fmi2True, fmi2True);
    CHECK(c != NULL, "%s", last_text);
    before = n_logged;
    CHECK(init(f, c), "%s", last_text);
    CHECK(n_logged > before && format_not_percent_s == 0, "traced calls");
    f->fmi2FreeInstance(c);
}

static void arrays(const Fmu *f) {
    fmi2Component c = make(f, "arrays");
    CHECK(init(f, c), "%s", last_text);
    fmi2ValueReference theta = vr(f, f->model[0] == 'r' ? "theta" : "u_F1");
    fmi2ValueReference in = vr(f, f->model[0] == 'r' ? "u_F1" : "theta");
    fmi2Real x[512];
    fmi2Integer ix = 0;
    fmi2Boolean bx = 0;
    fmi2String sx = NULL;
    /* nvr = 0: no array is touched, NULL is fine. */
    CHECK(f->fmi2GetReal(c, NULL, 0, NULL) == fmi2OK, "%s", last_text);
    CHECK(f->fmi2SetReal(c, NULL, 0, NULL) == fmi2OK, "%s", last_text);
    CHECK(f->fmi2GetInteger(c, NULL, 0, NULL) == fmi2OK, "%s", last_text);
    CHECK(f->fmi2SetInteger(c, NULL, 0, NULL) == fmi2OK, "%s", last_text);
    CHECK(f->fmi2GetBoolean(c, NULL, 0, NULL) == fmi2OK, "%s", last_text);
    CHECK(f->fmi2SetBoolean(c, NULL, 0, NULL) == fmi2OK, "%s", last_text);
    CHECK(f->fmi2GetString(c, NULL, 0, NULL) == fmi2OK, "%s", last_text);
    CHECK(f->fmi2SetString(c, NULL, 0, NULL) == fmi2OK, "%s", last_text);
    /* nvr > 0 with a NULL array: an error naming it. */
    CHECK(f->fmi2GetReal(c, NULL, 1, x) == fmi2Error && strstr(last_text, "vr is NULL"), "%s", last_text);
    CHECK(f->fmi2GetReal(c, &theta, 1, NULL) == fmi2Error && strstr(last_text, "value is NULL"), "%s", last_text);
    CHECK(f->fmi2SetReal(c, NULL, 2, x) == fmi2Error && strstr(last_text, "NULL"), "%s", last_text);
    CHECK(f->fmi2SetReal(c, &in, 1, NULL) == fmi2Error && strstr(last_text, "NULL"), "%s", last_text);
    CHECK(f->fmi2GetInteger(c, NULL, 3, &ix) == fmi2Error, "%s", last_text);
    CHECK(f->fmi2SetBoolean(c, &in, 1, NULL) == fmi2Error, "%s", last_text);
    CHECK(f->fmi2GetString(c, &in, 1, NULL) == fmi2Error, "%s", last_text);
    (void)bx;
    (void)sx;
    /* An impossible length is refused before any element is read. */
    CHECK(f->fmi2GetReal(c, &theta, SIZE_MAX, x) == fmi2Error && strstr(last_text, "impossible length"), "%s", last_text);
    CHECK(f->fmi2SetReal(c, &in, SIZE_MAX / 4, x) == fmi2Error, "%s", last_text);
    /* More references than the table has variables: fine when each is valid. */
    fmi2ValueReference many[512];
    for (int k = 0; k < 512; k++) many[k] = theta;
    CHECK(f->fmi2GetReal(c, many, 512, x) == fmi2OK, "%s", last_text);
    int same = 1;
    for (int k = 1; k < 512; k++) same &= memcmp(&x[k], &x[0], sizeof x[0]) == 0;
    CHECK(same, "512 reads of one variable agree");
    /* Unknown references, including the largest; one bad one and nothing is applied. */
    const fmi2ValueReference unknown[3] = { 9999, 0x7FFFFFFFu, 0xFFFFFFFFu };
    for (int k = 0; k < 3; k++) {
        char want[64];
        snprintf(want, sizeof want, "vr %u is not a variable", unknown[k]);
        CHECK(f->fmi2GetReal(c, &unknown[k], 1, x) == fmi2Error && strstr(last_text, want), "%s", last_text);
        CHECK(f->fmi2SetReal(c, &unknown[k], 1, x) == fmi2Error && strstr(last_text, want), "%s", last_text);
    }
    CHECK(set1(f, c, f->model[0] == 'r' ? "u_F1" : "theta", 0.125) == fmi2OK, "%s", last_text);
    const fmi2ValueReference mixed[2] = { in, 9999 };
    const fmi2Real mixed_x[2] = { 7.0, 1.0 };
    CHECK(f->fmi2SetReal(c, mixed, 2, mixed_x) == fmi2Error, "%s", last_text);
    CHECK(get1(f, c, f->model[0] == 'r' ? "u_F1" : "theta") == 0.125, "the call changed nothing");
    /* Duplicates: applied in order, the last one wins. */
    const fmi2ValueReference dup[3] = { in, in, in };
    const fmi2Real dup_x[3] = { 0.1, 0.2, 0.3 };
    CHECK(f->fmi2SetReal(c, dup, 3, dup_x) == fmi2OK, "%s", last_text);
    CHECK(get1(f, c, f->model[0] == 'r' ? "u_F1" : "theta") == 0.3, "last duplicate wins");
    CHECK(f->fmi2DoStep(c, 0.0, 1e-3, fmi2False) == fmi2OK, "%s", last_text);
    outputs_finite_or_error(f, c, "after the array checks");
    f->fmi2FreeInstance(c);
}

static void wrong_types(const Fmu *f) {
    fmi2Component c = make(f, "types");
    CHECK(init(f, c), "%s", last_text);
    int robot = f->model[0] == 'r';
    fmi2ValueReference real = vr(f, robot ? "theta" : "u_F1");
    fmi2ValueReference integer = vr(f, robot ? "disks" : "algorithm");
    fmi2Real x = 0;
    fmi2Integer i = 0;
    fmi2Boolean b = 0;
    fmi2String s = "x";
    CHECK(f->fmi2GetInteger(c, &real, 1, &i) == fmi2Error && strstr(last_text, "is of type Real, not Integer"), "%s", last_text);
    CHECK(f->fmi2GetBoolean(c, &real, 1, &b) == fmi2Error && strstr(last_text, "not Boolean"), "%s", last_text);
    CHECK(f->fmi2GetString(c, &real, 1, &s) == fmi2Error, "%s", last_text);
    CHECK(f->fmi2GetReal(c, &integer, 1, &x) == fmi2Error && strstr(last_text, "not Real"), "%s", last_text);
    CHECK(f->fmi2SetBoolean(c, &real, 1, &b) == fmi2Error, "%s", last_text);
    CHECK(f->fmi2SetString(c, &real, 1, &s) == fmi2Error, "%s", last_text);
    CHECK(f->fmi2SetInteger(c, &real, 1, &i) == fmi2Error, "%s", last_text);
    CHECK(f->fmi2GetInteger(c, &integer, 1, &i) == fmi2OK, "%s", last_text);
    CHECK(f->fmi2DoStep(c, 0.0, 1e-3, fmi2False) == fmi2OK, "%s", last_text);
    f->fmi2FreeInstance(c);
}

static void non_finite_values(const Fmu *f) {
    const double bad[3] = { NAN, INFINITY, -INFINITY };
    int robot = f->model[0] == 'r';
    const char *param = robot ? "mass_factor" : "theta_d_omega";
    const char *input = robot ? "u_F1" : "theta";
    fmi2Component c = make(f, "non-finite");
    for (int k = 0; k < 3; k++) {
        CHECK(set1(f, c, param, bad[k]) == fmi2Error && strstr(last_text, "not a finite number"), "%s", last_text);
        CHECK(set1(f, c, input, bad[k]) == fmi2Error, "%s", last_text);
    }
    CHECK(init(f, c), "%s", last_text);
    for (int k = 0; k < 3; k++) {
        CHECK(set1(f, c, input, bad[k]) == fmi2Error && strstr(last_text, "not a finite number"), "%s", last_text);
    }
    CHECK(get1(f, c, input) == 0.0, "the input kept its value");
    CHECK(f->fmi2DoStep(c, 0.0, 1e-3, fmi2False) == fmi2OK, "%s", last_text);
    outputs_finite_or_error(f, c, "after rejected non-finite inputs");
    /* Finite but absurd: 1e300 N (the 50 N actuator limit saturates it) or 1e300 rad. */
    CHECK(set1(f, c, input, 1e300) == fmi2OK, "%s", last_text);
    fmi2Status s = f->fmi2DoStep(c, 1e-3, 1e-3, fmi2False);
    CHECK(s == fmi2OK || s == fmi2Error, "status %d", s);
    outputs_finite_or_error(f, c, "after 1e300");
    f->fmi2FreeInstance(c);

    if (robot) {
        /* Without the actuator limit the state overflows: the step must fail, not report OK. */
        c = make(f, "unlimited");
        fmi2ValueReference lim = vr(f, "actuator_limit_enabled");
        fmi2Boolean off = fmi2False;
        CHECK(f->fmi2SetBoolean(c, &lim, 1, &off) == fmi2OK, "%s", last_text);
        CHECK(init(f, c), "%s", last_text);
        CHECK(set1(f, c, "u_F1", 1e308) == fmi2OK, "%s", last_text);
        double t = 0;
        for (int k = 0; k < 5 && s != fmi2Error; k++, t += 1e-3) s = f->fmi2DoStep(c, t, 1e-3, fmi2False);
        CHECK(s == fmi2Error && strstr(last_text, "non-finite"), "%s", last_text);
        outputs_finite_or_error(f, c, "after an overflowing step");
        /* In Error only Reset (or an FMU state) brings it back. */
        CHECK(f->fmi2DoStep(c, t, 1e-3, fmi2False) == fmi2Error && strstr(last_text, "illegal call sequence"), "%s", last_text);
        CHECK(f->fmi2Reset(c) == fmi2OK && init(f, c), "%s", last_text);
        CHECK(f->fmi2DoStep(c, 0.0, 1e-3, fmi2False) == fmi2OK, "%s", last_text);
        f->fmi2FreeInstance(c);
    }
}

static void step_sizes_and_points(const Fmu *f) {
    fmi2Component c = make(f, "steps");
    CHECK(init(f, c), "%s", last_text);
    const double bad_h[6] = { 0.0, -0.0, -1e-3, NAN, INFINITY, -INFINITY };
    for (int k = 0; k < 6; k++)
        CHECK(f->fmi2DoStep(c, 0.0, bad_h[k], fmi2False) == fmi2Error && strstr(last_text, "communicationStepSize"), "h = %g: %s", bad_h[k], last_text);
    /* A step that would take unbounded time is refused, not started. */
    const double huge_h[2] = { 1e300, 1e6 };
    for (int k = 0; k < 2; k++) {
        fmi2Status s = f->fmi2DoStep(c, 0.0, huge_h[k], fmi2False);
        if (f->model[0] == 'r')
            CHECK(s == fmi2Error && strstr(last_text, "internal steps"), "h = %g: %s", huge_h[k], last_text);
        else
            CHECK(s == fmi2OK || s == fmi2Error, "h = %g", huge_h[k]);
        if (s == fmi2OK) { CHECK(f->fmi2Reset(c) == fmi2OK && init(f, c), "%s", last_text); }
    }
    /* 1000 steps of 1e-12 s, then the time is where they lead. */
    double t = 0.0;
    for (int k = 0; k < 1000; k++, t += 1e-12)
        CHECK(f->fmi2DoStep(c, t, 1e-12, fmi2False) == fmi2OK, "k = %d: %s", k, last_text);
    fmi2Real last = -1;
    CHECK(f->fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &last) == fmi2OK && fabs(last - 1e-9) < 1e-20, "t = %.17g", last);
    outputs_finite_or_error(f, c, "after tiny steps");
    /* Out of order: back, forward, NaN, then the right point still works. */
    CHECK(f->fmi2DoStep(c, 0.0, 1e-3, fmi2False) == fmi2Error && strstr(last_text, "currentCommunicationPoint"), "%s", last_text);
    CHECK(f->fmi2DoStep(c, t + 1e-3, 1e-3, fmi2False) == fmi2Error, "%s", last_text);
    CHECK(f->fmi2DoStep(c, NAN, 1e-3, fmi2False) == fmi2Error, "%s", last_text);
    CHECK(f->fmi2DoStep(c, -INFINITY, 1e-3, fmi2False) == fmi2Error, "%s", last_text);
    CHECK(f->fmi2DoStep(c, t, 1e-3, fmi2False) == fmi2OK, "%s", last_text);
    t += 1e-3;
    /* A step below the time's resolution (t + h == t) neither hangs nor breaks anything. */
    CHECK(f->fmi2DoStep(c, t, 1e-300, fmi2False) == fmi2OK, "%s", last_text);
    outputs_finite_or_error(f, c, "after a 1e-300 step");
    f->fmi2FreeInstance(c);
}

static void names_and_resources(const Fmu *f) {
    const char *names[7] = {
        "robot with spaces", "percent %25 %41 100%", "Ünïcödé ロボット 機器人",
        "tab\tnew\nline", "%s%n%s%n%x%p", "", "caf\xe9 in Latin-1, not UTF-8",
    };
    const char *resources[8] = {
        "file:///tmp/with%20space/resources", "file:///tmp/with space/", "file:/tmp/short",
        "/tmp/no/scheme", "relative/path", "", NULL, "http://example.invalid/%ZZ",
    };
    for (int i = 0; i < 7; i++) {
        for (int j = 0; j < 8; j++) {
            fmi2Component c = f->fmi2Instantiate(names[i], fmi2CoSimulation, f->guid, resources[j],
                                                 &callbacks, fmi2False, fmi2False);
            CHECK(c != NULL, "name %d resource %d: %s", i, j, last_text);
            if (!c) continue;
            const fmi2ValueReference nowhere = 9999;
            const fmi2Real one = 1.0;
            CHECK(f->fmi2SetReal(c, &nowhere, 1, &one) == fmi2Error, "%d %d", i, j);
            CHECK(strcmp(last_instance, names[i]) == 0, "the name arrives intact: [%s]", last_instance);
            CHECK(init(f, c) && f->fmi2DoStep(c, 0.0, 1e-3, fmi2False) == fmi2OK, "%s", last_text);
            f->fmi2FreeInstance(c);
        }
    }
}

static void freed_name_buffer(const Fmu *f) {
    char *name = strdup("transient-name");
    fmi2Component c = f->fmi2Instantiate(name, fmi2CoSimulation, f->guid, "file:///tmp",
                                         &callbacks, fmi2False, fmi2False);
    /* The host reuses and frees its buffer at once; valgrind sees any later read of it. */
    memset(name, 'X', strlen(name));
    free(name);
    CHECK(c != NULL, "%s", last_text);
    const fmi2ValueReference nowhere = 9999;
    const fmi2Real one = 1.0;
    CHECK(f->fmi2SetReal(c, &nowhere, 1, &one) == fmi2Error, "bad vr");
    CHECK(strcmp(last_instance, "transient-name") == 0, "name kept: [%s]", last_instance);
    CHECK(init(f, c) && f->fmi2DoStep(c, 0.0, 1e-3, fmi2False) == fmi2OK, "%s", last_text);
    f->fmi2FreeInstance(c);
}

static void format_strings_in_messages(const Fmu *f) {
    fmi2Component c = make(f, "%s%n%s%n");
    const fmi2ValueReference nowhere = 4242;
    const fmi2Real one = 1.0;
    CHECK(f->fmi2SetReal(c, &nowhere, 1, &one) == fmi2Error, "bad vr");
    CHECK(strcmp(last_instance, "%s%n%s%n") == 0, "[%s]", last_instance);
    /* A category name is echoed in the error message: it must arrive as text. */
    fmi2String category = "%s%n%n%s%p%x";
    CHECK(f->fmi2SetDebugLogging(c, fmi2True, 1, &category) == fmi2Error, "bogus category");
    CHECK(strstr(last_text, "\"%s%n%n%s%p%x\"") != NULL, "literal: %s", last_text);
    CHECK(format_not_percent_s == 0, "the FMU always formats with \"%%s\"");
    f->fmi2FreeInstance(c);
}

static void state_objects(const Fmu *robot, const Fmu *ctrl) {
    fmi2Component p = make(robot, "plant");
    fmi2Component k = make(ctrl, "controller");
    CHECK(init(robot, p) && init(ctrl, k), "%s", last_text);
    fmi2FMUstate ps = NULL, ks = NULL;
    CHECK(robot->fmi2GetFMUstate(p, &ps) == fmi2OK && ctrl->fmi2GetFMUstate(k, &ks) == fmi2OK, "%s", last_text);
    /* Across two loaded copies of the library and two models: refused, not dereferenced. */
    CHECK(ctrl->fmi2SetFMUstate(k, ps) == fmi2Error && strstr(last_text, "not an FMU state of this instance"), "%s", last_text);
    CHECK(robot->fmi2SetFMUstate(p, ks) == fmi2Error, "%s", last_text);
    size_t n = 0;
    CHECK(robot->fmi2SerializedFMUstateSize(p, ps, &n) == fmi2OK && n > 0, "%s", last_text);
    fmi2Byte *bytes = malloc(n);
    CHECK(robot->fmi2SerializeFMUstate(p, ps, bytes, n) == fmi2OK, "%s", last_text);
    CHECK(robot->fmi2SerializeFMUstate(p, ps, NULL, n) == fmi2Error, "%s", last_text);
    CHECK(robot->fmi2SerializeFMUstate(p, ps, bytes, n + 1) == fmi2Error, "%s", last_text);
    fmi2FMUstate junk = NULL;
    CHECK(ctrl->fmi2DeSerializeFMUstate(k, bytes, n, &junk) == fmi2Error && junk == NULL, "%s", last_text);
    CHECK(robot->fmi2DeSerializeFMUstate(p, bytes, 0, &junk) == fmi2Error && junk == NULL, "%s", last_text);
    CHECK(robot->fmi2DeSerializeFMUstate(p, NULL, n, &junk) == fmi2Error && junk == NULL, "%s", last_text);
    CHECK(robot->fmi2DeSerializeFMUstate(p, bytes, n, NULL) == fmi2Error, "%s", last_text);
    CHECK(robot->fmi2DeSerializeFMUstate(p, bytes, n, &junk) == fmi2OK && junk != NULL, "%s", last_text);
    CHECK(robot->fmi2FreeFMUstate(p, &junk) == fmi2OK && junk == NULL, "%s", last_text);
    CHECK(robot->fmi2FreeFMUstate(p, &junk) == fmi2OK, "freeing NULL is a no-op");
    CHECK(robot->fmi2FreeFMUstate(p, NULL) == fmi2Error, "%s", last_text);
    free(bytes);
    CHECK(robot->fmi2FreeFMUstate(p, &ps) == fmi2OK && ctrl->fmi2FreeFMUstate(k, &ks) == fmi2OK, "%s", last_text);
    robot->fmi2FreeInstance(p);
    ctrl->fmi2FreeInstance(k);
}

/* FMU-state pointers the instance did not hand out or no longer holds, in every function that
 * takes one: each refused with a message, by membership in the instance's own list, never read
 * through (docs/reliability.md §1). The states the instance does hold survive all of it. */
static void foreign_state_pointers(const Fmu *f) {
    fmi2Component c = make(f, "owner"), other = make(f, "other");
    CHECK(init(f, c) && init(f, other), "%s", last_text);
    fmi2FMUstate st = NULL, gone = NULL, theirs = NULL;
    CHECK(f->fmi2GetFMUstate(c, &st) == fmi2OK && f->fmi2GetFMUstate(c, &gone) == fmi2OK
          && f->fmi2GetFMUstate(other, &theirs) == fmi2OK, "%s", last_text);
    const fmi2FMUstate freed = gone;
    CHECK(f->fmi2FreeFMUstate(c, &gone) == fmi2OK && gone == NULL, "%s", last_text);
    const struct { const char *what; fmi2FMUstate p; const char *text; } bad[] = {
        { "the address of the variable holding a state", (fmi2FMUstate)&st, "not an FMU state of this instance" },
        { "a pointer into the middle of a live state", (fmi2FMUstate)((char *)st + 8), "not an FMU state of this instance" },
        { "a freed state", freed, "not an FMU state of this instance" },
        { "another instance's state", theirs, "not an FMU state of this instance" },
    };
    fmi2Byte buf[64];
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        size_t n = 0;
        CHECK(f->fmi2SetFMUstate(c, bad[i].p) == fmi2Error && strstr(last_text, bad[i].text), "%s: %s", bad[i].what, last_text);
        CHECK(f->fmi2SerializedFMUstateSize(c, bad[i].p, &n) == fmi2Error && strstr(last_text, bad[i].text), "%s: %s", bad[i].what, last_text);
        CHECK(f->fmi2SerializeFMUstate(c, bad[i].p, buf, sizeof buf) == fmi2Error && strstr(last_text, bad[i].text), "%s: %s", bad[i].what, last_text);
        /* Free and get read the master's variable, then look up what it holds. */
        fmi2FMUstate slot = bad[i].p;
        CHECK(f->fmi2FreeFMUstate(c, &slot) == fmi2Error && slot == bad[i].p && strstr(last_text, bad[i].text), "%s: %s", bad[i].what, last_text);
        CHECK(f->fmi2GetFMUstate(c, &slot) == fmi2Error && slot == bad[i].p && strstr(last_text, bad[i].text), "%s: %s", bad[i].what, last_text);
    }
    /* The state itself, or a pointer into it, where the address of the master's variable belongs
     * (the mistake of fmusim's state-file options). */
    CHECK(f->fmi2FreeFMUstate(c, (fmi2FMUstate *)st) == fmi2Error && strstr(last_text, "points into an FMU state of this instance"), "%s", last_text);
    CHECK(f->fmi2FreeFMUstate(c, (fmi2FMUstate *)((char *)st + 8)) == fmi2Error && strstr(last_text, "points into an FMU state"), "%s", last_text);
    CHECK(f->fmi2GetFMUstate(c, (fmi2FMUstate *)st) == fmi2Error && strstr(last_text, "points into an FMU state"), "%s", last_text);
    /* Random aligned addresses, low, high and kernel-space among them. */
    unsigned long long x = 0x9E3779B97F4A7C15ull;
    for (int i = 0; i < 400; i++) {
        x ^= x << 13; x ^= x >> 7; x ^= x << 17;
        const unsigned long long a = (i % 4 == 0 ? x >> 40 : i % 4 == 1 ? x >> 16 : x) & ~7ull;
        fmi2FMUstate p = (fmi2FMUstate)(uintptr_t)a, slot = p;
        if (p == st || p == theirs || p == NULL) continue;
        size_t n = 0;
        CHECK(f->fmi2SetFMUstate(c, p) == fmi2Error, "%p: %s", p, last_text);
        CHECK(f->fmi2SerializedFMUstateSize(c, p, &n) == fmi2Error, "%p: %s", p, last_text);
        CHECK(f->fmi2SerializeFMUstate(c, p, buf, sizeof buf) == fmi2Error, "%p: %s", p, last_text);
        CHECK(f->fmi2FreeFMUstate(c, &slot) == fmi2Error && slot == p, "%p: %s", p, last_text);
    }
    /* Unharmed: the instance's own state restores and steps, each instance frees its own. */
    CHECK(f->fmi2SetFMUstate(c, st) == fmi2OK && f->fmi2DoStep(c, 0.0, 1e-3, fmi2True) == fmi2OK, "%s", last_text);
    CHECK(f->fmi2FreeFMUstate(other, &st) == fmi2Error && st != NULL, "freed by another instance: %s", last_text);
    CHECK(f->fmi2FreeFMUstate(c, &st) == fmi2OK && f->fmi2FreeFMUstate(other, &theirs) == fmi2OK, "%s", last_text);
    f->fmi2FreeInstance(c);
    f->fmi2FreeInstance(other);
}

/* 10^6 closed-loop steps of 1 ms (1000 s of the paper scenario), plant and AFTC. */
static void long_run(const Fmu *robot, const Fmu *ctrl) {
    fmi2Component p = make(robot, "plant");
    fmi2Component k = make(ctrl, "controller");
    CHECK(init(robot, p) && init(ctrl, k), "%s", last_text);
    const fmi2ValueReference px[4] = { vr(robot, "theta"), vr(robot, "phi"), vr(robot, "theta_dot"), vr(robot, "phi_dot") };
    const fmi2ValueReference kx[4] = { vr(ctrl, "theta"), vr(ctrl, "phi"), vr(ctrl, "theta_dot"), vr(ctrl, "phi_dot") };
    const fmi2ValueReference ku[3] = { vr(ctrl, "u_F1"), vr(ctrl, "u_F2"), vr(ctrl, "e1_1") };
    const fmi2ValueReference pu[2] = { vr(robot, "u_F1"), vr(robot, "u_F2") };
    const long steps = 1000000;
    const double h = 1e-3;
    double worst = 0.0;
    long bad = 0;
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (long n = 0; n < steps && bad == 0; n++) {
        const double t = (double)n * h;
        fmi2Real x[4], u[3];
        bad += robot->fmi2GetReal(p, px, 4, x) != fmi2OK;
        bad += ctrl->fmi2SetReal(k, kx, 4, x) != fmi2OK;
        bad += ctrl->fmi2GetReal(k, ku, 3, u) != fmi2OK;
        bad += robot->fmi2SetReal(p, pu, 2, u) != fmi2OK;
        bad += robot->fmi2DoStep(p, t, h, fmi2True) != fmi2OK;
        bad += ctrl->fmi2DoStep(k, t, h, fmi2True) != fmi2OK;
        if (!isfinite(u[0]) || !isfinite(u[1]) || !isfinite(u[2])) bad++;
        if (fabs(u[2]) > worst) worst = fabs(u[2]);
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    CHECK(bad == 0, "%s", last_text);
    fmi2Real end = 0;
    CHECK(robot->fmi2GetRealStatus(p, fmi2LastSuccessfulTime, &end) == fmi2OK && fabs(end - 1000.0) < 1e-9, "t = %.17g", end);
    printf("long run: %ld closed-loop steps to t = %.6f s in %.2f s, max |e1_1| = %.3g rad\n",
           steps, end, (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec), worst);
    robot->fmi2FreeInstance(p);
    ctrl->fmi2FreeInstance(k);
}

int main(int argc, char **argv) {
    if (argc < 6) {
        fprintf(stderr, "usage: %s all|long ROBOT.so GUID CONTROLLER.so GUID name=vr...\n", argv[0]);
        return 100;
    }
    n_vrs = argc - 6;
    vr_args = argv + 6;
    Fmu robot, ctrl;
    load(&robot, argv[2], argv[3], "robot");
    load(&ctrl, argv[4], argv[5], "ctrl");
    if (strcmp(argv[1], "long") == 0) {
        long_run(&robot, &ctrl);
    } else if (strcmp(argv[1], "freed") == 0) {
        freed_instances(&robot);
        freed_instances(&ctrl);
    } else {
        const Fmu *both[2] = { &robot, &ctrl };
        for (int m = 0; m < 2; m++) {
            null_and_foreign_instances(both[m]);
            instantiate_arguments(both[m]);
            arrays(both[m]);
            wrong_types(both[m]);
            non_finite_values(both[m]);
            step_sizes_and_points(both[m]);
            names_and_resources(both[m]);
            freed_name_buffer(both[m]);
            format_strings_in_messages(both[m]);
            foreign_state_pointers(both[m]);
            model_exchange(both[m]);
        }
        state_objects(&robot, &ctrl);
    }
    printf("hostile %s: %d failures, %d messages logged\n", argv[1], failures, n_logged);
    dl_close(robot.lib);
    dl_close(ctrl.lib);
    return failures;
}
