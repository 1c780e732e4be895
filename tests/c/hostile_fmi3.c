/* A hostile FMI 3.0 host: loads ContinuumRobot.so and AftcController.so from the built FMI 3.0
 * FMUs (binaries/x86_64-linux) with dlopen and feeds every FMI 3.0 export what careless or
 * malicious importers pass: NULL and foreign instances, NULL arrays, impossible and mismatched
 * lengths, unknown value references, wrong types, NaN/Inf, absurd steps, NULL out-arguments,
 * calls in the wrong state, the capabilities the FMU declares absent, damaged and FMI 2.0 state
 * blobs, odd names, a freed name buffer, format strings. Each check prints "FAIL ..." when the
 * FMU misbehaves; the exit code is the number of failures. The policy is docs/reliability.md §1
 * with FMI 3.0's one difference: every fmi3Error leaves the instance in Terminated (FMI 3.0
 * §2.3), from where fmi3Reset recovers it. tests/python/test_hostile.py compiles this with
 * -Wall -Wextra -Werror -pedantic and runs it under valgrind. The Model Exchange functions get
 * the same: NULL, foreign and freed instances (with HOSTILE_FREED set, run natively), NULL
 * arrays, wrong lengths, NaN states, and calls of the other interface type.
 *
 *   hostile_fmi3 ROBOT.so ROBOT_TOKEN CONTROLLER.so CONTROLLER_TOKEN name=vr...
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dl.h"
#include "fmi2Functions.h"
#include "fmi3Functions.h"
#include "hostile_common.h"

#define FN(name) name##TYPE *name;
typedef struct {
    FN(fmi3GetVersion) FN(fmi3SetDebugLogging) FN(fmi3InstantiateModelExchange)
    FN(fmi3InstantiateCoSimulation) FN(fmi3InstantiateScheduledExecution) FN(fmi3FreeInstance)
    FN(fmi3EnterInitializationMode) FN(fmi3ExitInitializationMode) FN(fmi3EnterEventMode)
    FN(fmi3Terminate) FN(fmi3Reset) FN(fmi3GetFloat32) FN(fmi3GetFloat64) FN(fmi3GetInt8)
    FN(fmi3GetUInt8) FN(fmi3GetInt16) FN(fmi3GetUInt16) FN(fmi3GetInt32) FN(fmi3GetUInt32)
    FN(fmi3GetInt64) FN(fmi3GetUInt64) FN(fmi3GetBoolean) FN(fmi3GetString) FN(fmi3GetBinary)
    FN(fmi3GetClock) FN(fmi3SetFloat32) FN(fmi3SetFloat64) FN(fmi3SetInt8) FN(fmi3SetUInt8)
    FN(fmi3SetInt16) FN(fmi3SetUInt16) FN(fmi3SetInt32) FN(fmi3SetUInt32) FN(fmi3SetInt64)
    FN(fmi3SetUInt64) FN(fmi3SetBoolean) FN(fmi3SetString) FN(fmi3SetBinary) FN(fmi3SetClock)
    FN(fmi3GetNumberOfVariableDependencies) FN(fmi3GetVariableDependencies)
    FN(fmi3GetFMUState) FN(fmi3SetFMUState) FN(fmi3FreeFMUState)
    FN(fmi3SerializedFMUStateSize) FN(fmi3SerializeFMUState) FN(fmi3DeserializeFMUState)
    FN(fmi3GetDirectionalDerivative) FN(fmi3GetAdjointDerivative)
    FN(fmi3EnterConfigurationMode) FN(fmi3ExitConfigurationMode) FN(fmi3GetIntervalDecimal)
    FN(fmi3GetIntervalFraction) FN(fmi3GetShiftDecimal) FN(fmi3GetShiftFraction)
    FN(fmi3SetIntervalDecimal) FN(fmi3SetIntervalFraction) FN(fmi3SetShiftDecimal)
    FN(fmi3SetShiftFraction) FN(fmi3EvaluateDiscreteStates) FN(fmi3UpdateDiscreteStates)
    FN(fmi3EnterContinuousTimeMode) FN(fmi3CompletedIntegratorStep) FN(fmi3SetTime)
    FN(fmi3SetContinuousStates) FN(fmi3GetContinuousStateDerivatives) FN(fmi3GetEventIndicators)
    FN(fmi3GetContinuousStates) FN(fmi3GetNominalsOfContinuousStates)
    FN(fmi3GetNumberOfEventIndicators) FN(fmi3GetNumberOfContinuousStates) FN(fmi3EnterStepMode)
    FN(fmi3GetOutputDerivatives) FN(fmi3DoStep) FN(fmi3ActivateModelPartition)
    /* The same library's FMI 2.0 side, for a blob of the other standard. */
    FN(fmi2Instantiate) FN(fmi2FreeInstance) FN(fmi2GetFMUstate) FN(fmi2FreeFMUstate)
    FN(fmi2SerializedFMUstateSize) FN(fmi2SerializeFMUstate)
    dl_lib lib;
    const char *token;
    const char *model; /* "robot" or "ctrl": the prefix of its name=vr arguments */
} Fmu;

/* ---- the logger: every message, with the text it arrived with (FMI 3.0 passes it as is) ---- */

static char last_text[8192];
static fmi3Status last_status;
static int n_logged = 0;
static int wrong_env = 0;
static int logger_env; /* its address is the instanceEnvironment of every instance */

static void log_message(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                        fmi3String message) {
    if (env != &logger_env) wrong_env++;
    snprintf(last_text, sizeof last_text, "%s", message ? message : "(NULL)");
    last_status = status;
    n_logged++;
    (void)category;
}

static void fmi2_logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                        fmi2String category, fmi2String message, ...) {
    (void)env, (void)instance, (void)status, (void)category, (void)message;
}

static fmi3ValueReference vr(const Fmu *f, const char *name) { return vr_of(f->model, name); }
static int is_robot(const Fmu *f) { return f->model[0] == 'r'; }

#define LOAD(name)                                                                \
    f->name = (name##TYPE *)dl_sym(f->lib, #name);                                \
    if (!f->name) { fprintf(stderr, "missing %s in %s\n", #name, path); exit(101); }

static void load(Fmu *f, const char *path, const char *token, const char *model) {
    f->lib = dl_open(path);
    if (!f->lib) { fprintf(stderr, "%s\n", dl_error()); exit(101); }
    f->token = token;
    f->model = model;
    LOAD(fmi3GetVersion) LOAD(fmi3SetDebugLogging) LOAD(fmi3InstantiateModelExchange)
    LOAD(fmi3InstantiateCoSimulation) LOAD(fmi3InstantiateScheduledExecution)
    LOAD(fmi3FreeInstance) LOAD(fmi3EnterInitializationMode) LOAD(fmi3ExitInitializationMode)
    LOAD(fmi3EnterEventMode) LOAD(fmi3Terminate) LOAD(fmi3Reset) LOAD(fmi3GetFloat32)
    LOAD(fmi3GetFloat64) LOAD(fmi3GetInt8) LOAD(fmi3GetUInt8) LOAD(fmi3GetInt16)
    LOAD(fmi3GetUInt16) LOAD(fmi3GetInt32) LOAD(fmi3GetUInt32) LOAD(fmi3GetInt64)
    LOAD(fmi3GetUInt64) LOAD(fmi3GetBoolean) LOAD(fmi3GetString) LOAD(fmi3GetBinary)
    LOAD(fmi3GetClock) LOAD(fmi3SetFloat32) LOAD(fmi3SetFloat64) LOAD(fmi3SetInt8)
    LOAD(fmi3SetUInt8) LOAD(fmi3SetInt16) LOAD(fmi3SetUInt16) LOAD(fmi3SetInt32)
    LOAD(fmi3SetUInt32) LOAD(fmi3SetInt64) LOAD(fmi3SetUInt64) LOAD(fmi3SetBoolean)
    LOAD(fmi3SetString) LOAD(fmi3SetBinary) LOAD(fmi3SetClock)
    LOAD(fmi3GetNumberOfVariableDependencies) LOAD(fmi3GetVariableDependencies)
    LOAD(fmi3GetFMUState) LOAD(fmi3SetFMUState) LOAD(fmi3FreeFMUState)
    LOAD(fmi3SerializedFMUStateSize) LOAD(fmi3SerializeFMUState) LOAD(fmi3DeserializeFMUState)
    LOAD(fmi3GetDirectionalDerivative) LOAD(fmi3GetAdjointDerivative)
    LOAD(fmi3EnterConfigurationMode) LOAD(fmi3ExitConfigurationMode)
    LOAD(fmi3GetIntervalDecimal) LOAD(fmi3GetIntervalFraction) LOAD(fmi3GetShiftDecimal)
    LOAD(fmi3GetShiftFraction) LOAD(fmi3SetIntervalDecimal) LOAD(fmi3SetIntervalFraction)
    LOAD(fmi3SetShiftDecimal) LOAD(fmi3SetShiftFraction) LOAD(fmi3EvaluateDiscreteStates)
    LOAD(fmi3UpdateDiscreteStates) LOAD(fmi3EnterContinuousTimeMode)
    LOAD(fmi3CompletedIntegratorStep) LOAD(fmi3SetTime) LOAD(fmi3SetContinuousStates)
    LOAD(fmi3GetContinuousStateDerivatives) LOAD(fmi3GetEventIndicators)
    LOAD(fmi3GetContinuousStates) LOAD(fmi3GetNominalsOfContinuousStates)
    LOAD(fmi3GetNumberOfEventIndicators) LOAD(fmi3GetNumberOfContinuousStates)
    LOAD(fmi3EnterStepMode) LOAD(fmi3GetOutputDerivatives) LOAD(fmi3DoStep)
    LOAD(fmi3ActivateModelPartition)
    LOAD(fmi2Instantiate) LOAD(fmi2FreeInstance) LOAD(fmi2GetFMUstate) LOAD(fmi2FreeFMUstate)
    LOAD(fmi2SerializedFMUstateSize) LOAD(fmi2SerializeFMUstate)
}

static fmi3Instance instantiate(const Fmu *f, const char *name, fmi3Boolean event_mode,
                                fmi3Boolean early, const fmi3ValueReference *req, size_t n_req) {
    return f->fmi3InstantiateCoSimulation(name, f->token, "/tmp/", fmi3False, fmi3False,
                                          event_mode, early, req, n_req, &logger_env,
                                          log_message, NULL);
}

static fmi3Instance make(const Fmu *f, const char *name) {
    fmi3Instance c = instantiate(f, name, fmi3False, fmi3False, NULL, 0);
    if (!c) { printf("FAIL instantiate %s: %s\n", f->model, last_text); exit(102); }
    return c;
}

static int init(const Fmu *f, fmi3Instance c) {
    return f->fmi3EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0) == fmi3OK
        && f->fmi3ExitInitializationMode(c) == fmi3OK;
}

/* fmi3DoStep with the four out-arguments; *last gets lastSuccessfulTime. */
static fmi3Status step(const Fmu *f, fmi3Instance c, double t, double h, double *last) {
    fmi3Boolean ev = fmi3True, term = fmi3True, early = fmi3True;
    double l = NAN;
    fmi3Status s = f->fmi3DoStep(c, t, h, fmi3False, &ev, &term, &early, &l);
    if (s == fmi3OK) CHECK(!ev && !term && !early, "flags %d %d %d", ev, term, early);
    if (last) *last = l;
    return s;
}

/* After an fmi3Error the instance is Terminated: a step is an illegal call, and fmi3Reset plus
 * initialisation bring it back into Step Mode. */
static void terminated_then_reset(const Fmu *f, fmi3Instance c, const char *after) {
    int before = n_logged;
    CHECK(step(f, c, 0.0, 1e-3, NULL) == fmi3Error && strstr(last_text, "illegal call sequence")
          && strstr(last_text, "Terminated") && n_logged == before + 1,
          "after %s: %s", after, last_text);
    CHECK(f->fmi3Reset(c) == fmi3OK && init(f, c), "after %s: %s", after, last_text);
}

static double get1(const Fmu *f, fmi3Instance c, const char *name) {
    fmi3ValueReference r = vr(f, name);
    fmi3Float64 x = NAN;
    CHECK(f->fmi3GetFloat64(c, &r, 1, &x, 1) == fmi3OK, "%s: %s", name, last_text);
    return x;
}

static fmi3Status set1(const Fmu *f, fmi3Instance c, const char *name, double x) {
    fmi3ValueReference r = vr(f, name);
    return f->fmi3SetFloat64(c, &r, 1, &x, 1);
}

/* Every floating-point output is finite whenever the getter says fmi3OK. */
static void outputs_finite_or_error(const Fmu *f, fmi3Instance c, const char *when) {
    fmi3ValueReference out[256];
    fmi3Float64 x[256];
    size_t n = outputs_of(f->model, out, 256);
    fmi3Status s = f->fmi3GetFloat64(c, out, n, x, n);
    CHECK(s == fmi3OK || s == fmi3Error, "%s: status %d", when, s);
    if (s == fmi3OK)
        for (size_t i = 0; i < n; i++)
            CHECK(isfinite(x[i]), "%s: vr %u = %g with fmi3OK", when, out[i], x[i]);
}

/* ---- the cases ---- */

/* Every instance function given NULL or memory that is not an instance: fmi3Error, nothing read
 * through it (valgrind), nothing logged (there is no instance to log through). */
static void null_and_foreign_instances(const Fmu *f) {
    fmi3ValueReference r = 0;
    double x = 0, xs[4] = { 0 };
    float x32 = 0;
    int8_t i8 = 0; uint8_t u8 = 0; int16_t i16 = 0; uint16_t u16 = 0;
    int32_t i32 = 0; uint32_t u32 = 0; int64_t i64 = 0; uint64_t u64 = 0, u64b = 0;
    fmi3Boolean b = 0, b2 = 0, b3 = 0, b4 = 0, b5 = 0;
    fmi3String s = NULL;
    fmi3Binary bin = NULL;
    fmi3Clock clk = 0;
    fmi3FMUState st = NULL;
    fmi3IntervalQualifier q;
    fmi3DependencyKind kind;
    size_t n = 0, sz = 0;
    void *foreign[2] = { calloc(1, 4096), malloc(4096) };
    memset(foreign[1], 0xA5, 4096);
    void *instances[3] = { NULL, foreign[0], foreign[1] };
    int before = n_logged;
    for (int k = 0; k < 3; k++) {
        fmi3Instance c = instances[k];
#define E(call) CHECK((call) == fmi3Error, "instance %d", k)
        E(f->fmi3SetDebugLogging(c, fmi3True, 0, NULL));
        E(f->fmi3EnterInitializationMode(c, fmi3False, 0, 0, fmi3False, 0));
        E(f->fmi3ExitInitializationMode(c)); E(f->fmi3EnterEventMode(c));
        E(f->fmi3Terminate(c)); E(f->fmi3Reset(c));
        E(f->fmi3GetFloat32(c, &r, 1, &x32, 1)); E(f->fmi3GetFloat64(c, &r, 1, &x, 1));
        E(f->fmi3GetInt8(c, &r, 1, &i8, 1)); E(f->fmi3GetUInt8(c, &r, 1, &u8, 1));
        E(f->fmi3GetInt16(c, &r, 1, &i16, 1)); E(f->fmi3GetUInt16(c, &r, 1, &u16, 1));
        E(f->fmi3GetInt32(c, &r, 1, &i32, 1)); E(f->fmi3GetUInt32(c, &r, 1, &u32, 1));
        E(f->fmi3GetInt64(c, &r, 1, &i64, 1)); E(f->fmi3GetUInt64(c, &r, 1, &u64, 1));
        E(f->fmi3GetBoolean(c, &r, 1, &b, 1)); E(f->fmi3GetString(c, &r, 1, &s, 1));
        E(f->fmi3GetBinary(c, &r, 1, &sz, &bin, 1)); E(f->fmi3GetClock(c, &r, 1, &clk));
        E(f->fmi3SetFloat32(c, &r, 1, &x32, 1)); E(f->fmi3SetFloat64(c, &r, 1, &x, 1));
        E(f->fmi3SetInt8(c, &r, 1, &i8, 1)); E(f->fmi3SetUInt8(c, &r, 1, &u8, 1));
        E(f->fmi3SetInt16(c, &r, 1, &i16, 1)); E(f->fmi3SetUInt16(c, &r, 1, &u16, 1));
        E(f->fmi3SetInt32(c, &r, 1, &i32, 1)); E(f->fmi3SetUInt32(c, &r, 1, &u32, 1));
        E(f->fmi3SetInt64(c, &r, 1, &i64, 1)); E(f->fmi3SetUInt64(c, &r, 1, &u64, 1));
        E(f->fmi3SetBoolean(c, &r, 1, &b, 1)); E(f->fmi3SetString(c, &r, 1, &s, 1));
        E(f->fmi3SetBinary(c, &r, 1, &sz, &bin, 1)); E(f->fmi3SetClock(c, &r, 1, &clk));
        E(f->fmi3GetNumberOfVariableDependencies(c, r, &n));
        E(f->fmi3GetVariableDependencies(c, r, &n, &r, &n, &kind, 1));
        E(f->fmi3GetFMUState(c, &st)); CHECK(st == NULL, "no state handed out");
        E(f->fmi3SetFMUState(c, foreign[0])); E(f->fmi3FreeFMUState(c, &st));
        E(f->fmi3SerializedFMUStateSize(c, foreign[0], &n));
        E(f->fmi3SerializeFMUState(c, foreign[0], (fmi3Byte *)foreign[1], 16));
        E(f->fmi3DeserializeFMUState(c, (fmi3Byte *)foreign[1], 16, &st));
        E(f->fmi3GetDirectionalDerivative(c, &r, 1, &r, 1, &x, 1, &x, 1));
        E(f->fmi3GetAdjointDerivative(c, &r, 1, &r, 1, &x, 1, &x, 1));
        E(f->fmi3EnterConfigurationMode(c)); E(f->fmi3ExitConfigurationMode(c));
        E(f->fmi3GetIntervalDecimal(c, &r, 1, &x, &q));
        E(f->fmi3GetIntervalFraction(c, &r, 1, &u64, &u64b, &q));
        E(f->fmi3GetShiftDecimal(c, &r, 1, &x)); E(f->fmi3GetShiftFraction(c, &r, 1, &u64, &u64b));
        E(f->fmi3SetIntervalDecimal(c, &r, 1, &x));
        E(f->fmi3SetIntervalFraction(c, &r, 1, &u64, &u64b));
        E(f->fmi3SetShiftDecimal(c, &r, 1, &x)); E(f->fmi3SetShiftFraction(c, &r, 1, &u64, &u64b));
        E(f->fmi3EvaluateDiscreteStates(c));
        E(f->fmi3UpdateDiscreteStates(c, &b, &b2, &b3, &b4, &b5, &x));
        E(f->fmi3EnterContinuousTimeMode(c)); E(f->fmi3CompletedIntegratorStep(c, fmi3False, &b, &b2));
        E(f->fmi3SetTime(c, 0.0)); E(f->fmi3SetContinuousStates(c, xs, 4));
        E(f->fmi3GetContinuousStateDerivatives(c, xs, 4)); E(f->fmi3GetEventIndicators(c, xs, 4));
        E(f->fmi3GetContinuousStates(c, xs, 4)); E(f->fmi3GetNominalsOfContinuousStates(c, xs, 4));
        E(f->fmi3GetNumberOfEventIndicators(c, &n)); E(f->fmi3GetNumberOfContinuousStates(c, &n));
        E(f->fmi3EnterStepMode(c)); E(f->fmi3GetOutputDerivatives(c, &r, 1, &i32, &x, 1));
        E(f->fmi3DoStep(c, 0.0, 1e-3, fmi3True, &b, &b2, &b3, &x));
        E(f->fmi3ActivateModelPartition(c, r, 0.0));
#undef E
        f->fmi3FreeInstance(c); /* ignored: not ours (FMI 3.0: NULL is ignored) */
    }
    CHECK(n_logged == before, "a message without an instance to log through");
    free(foreign[0]);
    free(foreign[1]);
}

static void instantiate_arguments(const Fmu *f) {
    int before = n_logged;
    const fmi3ValueReference req[2] = { 0, 1 };
    CHECK(f->fmi3InstantiateCoSimulation(NULL, f->token, NULL, 0, 0, 0, 0, NULL, 0, &logger_env, log_message, NULL) == NULL, "NULL name");
    CHECK(n_logged == before + 1 && strstr(last_text, "instanceName is NULL"), "%s", last_text);
    CHECK(f->fmi3InstantiateCoSimulation("x", NULL, NULL, 0, 0, 0, 0, NULL, 0, &logger_env, log_message, NULL) == NULL
          && strstr(last_text, "instantiationToken is NULL"), "%s", last_text);
    CHECK(f->fmi3InstantiateCoSimulation("x", "{not-a-token}", NULL, 0, 0, 0, 0, NULL, 0, &logger_env, log_message, NULL) == NULL
          && strstr(last_text, "matches no model"), "%s", last_text);
    /* What the FMU cannot honour is refused with the reason. */
    CHECK(instantiate(f, "x", fmi3True, fmi3False, NULL, 0) == NULL && strstr(last_text, "eventModeUsed"), "%s", last_text);
    CHECK(instantiate(f, "x", fmi3False, fmi3True, NULL, 0) == NULL && strstr(last_text, "earlyReturnAllowed"), "%s", last_text);
    CHECK(instantiate(f, "x", fmi3False, fmi3False, req, 2) == NULL && strstr(last_text, "intermediate"), "%s", last_text);
    CHECK(f->fmi3InstantiateScheduledExecution("x", f->token, NULL, 0, 0, &logger_env, log_message, NULL, NULL, NULL) == NULL
          && strstr(last_text, "Scheduled Execution"), "%s", last_text);
    CHECK(last_status == fmi3Error && n_logged == before + 7, "one error message each: %d", n_logged - before);
    fmi3Instance me = f->fmi3InstantiateModelExchange("x", f->token, NULL, 0, 0, &logger_env, log_message);
    CHECK(me != NULL && n_logged == before + 7, "Model Exchange: %s", last_text);
    f->fmi3FreeInstance(me);
    /* Without a logger nothing can be said, but the instance works and refuses quietly. */
    fmi3Instance c = f->fmi3InstantiateCoSimulation("quiet", f->token, NULL, 0, 0, 0, 0, NULL, 0, NULL, NULL, NULL);
    CHECK(c != NULL, "NULL logMessage");
    CHECK(init(f, c) && step(f, c, 0.0, 1e-3, NULL) == fmi3OK, "quiet run");
    CHECK(step(f, c, 5.0, 1e-3, NULL) == fmi3Error, "quiet refusal");
    f->fmi3FreeInstance(c);
    /* loggingOn traces the calls. */
    c = f->fmi3InstantiateCoSimulation("traced", f->token, NULL, fmi3True, fmi3True, 0, 0, NULL, 0, &logger_env, log_message, NULL);
    before = n_logged;
    CHECK(c != NULL && init(f, c) && n_logged > before && last_status == fmi3OK, "%s", last_text);
    f->fmi3FreeInstance(c);
    f->fmi3FreeInstance(NULL);
}

static void arrays(const Fmu *f) {
    fmi3Instance c = make(f, "arrays");
    CHECK(init(f, c), "%s", last_text);
    const char *in_name = is_robot(f) ? "u_F1" : "theta";
    fmi3ValueReference out = vr(f, is_robot(f) ? "theta" : "u_F1");
    fmi3ValueReference in = vr(f, in_name);
    fmi3Float64 x[512];
    /* nValueReferences = 0: no array is touched, NULL is fine, and the state stays. */
    CHECK(f->fmi3GetFloat64(c, NULL, 0, NULL, 0) == fmi3OK, "%s", last_text);
    CHECK(f->fmi3SetFloat64(c, NULL, 0, NULL, 0) == fmi3OK, "%s", last_text);
    CHECK(f->fmi3GetBinary(c, NULL, 0, NULL, NULL, 0) == fmi3OK, "%s", last_text);
    CHECK(step(f, c, 0.0, 1e-3, NULL) == fmi3OK, "%s", last_text);
    CHECK(f->fmi3Reset(c) == fmi3OK && init(f, c), "%s", last_text);
    /* Each refusal below names what is wrong and leaves the instance Terminated. */
    struct { fmi3Status s; const char *want; } cases[12];
    int n = 0;
#define CASE(call, text) do { cases[n].s = (call); cases[n].want = (text); \
        CHECK(cases[n].s == fmi3Error && strstr(last_text, cases[n].want), "%s: %s", #call, last_text); \
        terminated_then_reset(f, c, #call); n++; } while (0)
    CASE(f->fmi3GetFloat64(c, NULL, 1, x, 1), "valueReferences is NULL");
    CASE(f->fmi3GetFloat64(c, &out, 1, NULL, 1), "values is NULL");
    CASE(f->fmi3SetFloat64(c, &in, 1, NULL, 1), "NULL");
    CASE(f->fmi3GetFloat64(c, &out, SIZE_MAX, x, SIZE_MAX), "impossible length");
    CASE(f->fmi3SetFloat64(c, &in, SIZE_MAX / 4, x, SIZE_MAX / 4), "impossible length");
    CASE(f->fmi3GetFloat64(c, &out, 1, x, 2), "nValues = 2");
    CASE(f->fmi3SetFloat64(c, &in, 1, x, 0), "nValues = 0");
    CASE(f->fmi3GetFloat64(c, &out, 1, x, SIZE_MAX), "nValues");
    /* Value references that name nothing, including the largest. */
    const fmi3ValueReference unknown[3] = { 9999, 0x7FFFFFFFu, 0xFFFFFFFFu };
    for (int k = 0; k < 3; k++) {
        char want[64];
        snprintf(want, sizeof want, "vr %u is not a variable", unknown[k]);
        CHECK(f->fmi3GetFloat64(c, &unknown[k], 1, x, 1) == fmi3Error && strstr(last_text, want), "%s", last_text);
        terminated_then_reset(f, c, want);
    }
#undef CASE
    /* More references than the table has variables: fine when each is valid. */
    fmi3ValueReference many[512];
    for (int k = 0; k < 512; k++) many[k] = out;
    CHECK(f->fmi3GetFloat64(c, many, 512, x, 512) == fmi3OK, "%s", last_text);
    /* One bad reference and nothing is applied; the refusal is an fmi3Error all the same. */
    CHECK(set1(f, c, in_name, 0.125) == fmi3OK, "%s", last_text);
    const fmi3ValueReference mixed[2] = { in, 9999 };
    const fmi3Float64 mixed_x[2] = { 7.0, 1.0 };
    CHECK(f->fmi3SetFloat64(c, mixed, 2, mixed_x, 2) == fmi3Error, "%s", last_text);
    CHECK(get1(f, c, in_name) == 0.125, "the refused call changed nothing");
    CHECK(f->fmi3Reset(c) == fmi3OK && init(f, c), "%s", last_text);
    /* Duplicates: applied in order, the last one wins. */
    const fmi3ValueReference dup[3] = { in, in, in };
    const fmi3Float64 dup_x[3] = { 0.1, 0.2, 0.3 };
    CHECK(f->fmi3SetFloat64(c, dup, 3, dup_x, 3) == fmi3OK && get1(f, c, in_name) == 0.3, "%s", last_text);
    CHECK(step(f, c, 0.0, 1e-3, NULL) == fmi3OK, "%s", last_text);
    outputs_finite_or_error(f, c, "after the array checks");
    f->fmi3FreeInstance(c);
}

static void wrong_types(const Fmu *f) {
    fmi3Instance c = make(f, "types");
    CHECK(init(f, c), "%s", last_text);
    fmi3ValueReference real = vr(f, is_robot(f) ? "theta" : "u_F1");
    fmi3ValueReference integer = vr(f, is_robot(f) ? "disks" : "algorithm");
    double x = 0;
    int32_t i = 0;
    int64_t i64 = 0;
    float x32 = 0;
    fmi3Boolean b = 0;
    fmi3String s = "x";
#define T(call, text) do { CHECK((call) == fmi3Error && strstr(last_text, text), "%s: %s", #call, last_text); \
        terminated_then_reset(f, c, #call); } while (0)
    T(f->fmi3GetInt32(c, &real, 1, &i, 1), "is of type Float64");
    T(f->fmi3GetBoolean(c, &real, 1, &b, 1), "is of type Float64");
    T(f->fmi3GetFloat32(c, &real, 1, &x32, 1), "is of type Float64");
    T(f->fmi3GetString(c, &real, 1, &s, 1), "is of type Float64");
    T(f->fmi3GetFloat64(c, &integer, 1, &x, 1), "not Real");
    T(f->fmi3SetInt64(c, &real, 1, &i64, 1), "is of type Float64");
#undef T
    /* The right getter of each: an Int32 (disks) or an Enumeration through Int64 (algorithm). */
    CHECK(is_robot(f) ? f->fmi3GetInt32(c, &integer, 1, &i, 1) == fmi3OK && i == 10
                      : f->fmi3GetInt64(c, &integer, 1, &i64, 1) == fmi3OK && i64 == 1, "%s", last_text);
    CHECK(step(f, c, 0.0, 1e-3, NULL) == fmi3OK, "%s", last_text);
    f->fmi3FreeInstance(c);
}

static void non_finite_values(const Fmu *f) {
    const double bad[3] = { NAN, INFINITY, -INFINITY };
    const char *param = is_robot(f) ? "mass_factor" : "theta_d_omega";
    const char *input = is_robot(f) ? "u_F1" : "theta";
    fmi3Instance c = make(f, "non-finite");
    for (int k = 0; k < 3; k++) {
        CHECK(set1(f, c, param, bad[k]) == fmi3Error && strstr(last_text, "not a finite number"), "%s", last_text);
        CHECK(f->fmi3Reset(c) == fmi3OK, "%s", last_text);
        CHECK(set1(f, c, input, bad[k]) == fmi3Error, "%s", last_text);
        CHECK(f->fmi3Reset(c) == fmi3OK, "%s", last_text);
    }
    CHECK(init(f, c), "%s", last_text);
    for (int k = 0; k < 3; k++) {
        CHECK(set1(f, c, input, bad[k]) == fmi3Error && strstr(last_text, "not a finite number"), "%s", last_text);
        CHECK(get1(f, c, input) == 0.0, "the input kept its value (readable in Terminated)");
        terminated_then_reset(f, c, "a non-finite input");
    }
    CHECK(step(f, c, 0.0, 1e-3, NULL) == fmi3OK, "%s", last_text);
    outputs_finite_or_error(f, c, "after refused non-finite inputs");
    /* Finite but absurd: 1e300 N (the 50 N actuator limit saturates it) or 1e300 rad. */
    CHECK(set1(f, c, input, 1e300) == fmi3OK, "%s", last_text);
    fmi3Status s = step(f, c, 1e-3, 1e-3, NULL);
    CHECK(s == fmi3OK || s == fmi3Error, "status %d", s);
    outputs_finite_or_error(f, c, "after 1e300");
    f->fmi3FreeInstance(c);
    if (is_robot(f)) {
        /* Without the actuator limit the state overflows: the step fails, never fmi3OK, and
         * lastSuccessfulTime stays at the step's start. */
        c = make(f, "unlimited");
        fmi3ValueReference lim = vr(f, "actuator_limit_enabled");
        fmi3Boolean off = fmi3False;
        CHECK(f->fmi3SetBoolean(c, &lim, 1, &off, 1) == fmi3OK, "%s", last_text);
        CHECK(init(f, c), "%s", last_text);
        CHECK(set1(f, c, "u_F1", 1e308) == fmi3OK, "%s", last_text);
        double t = 0, last = NAN;
        s = fmi3OK;
        for (int k = 0; k < 5 && s == fmi3OK; k++) {
            s = step(f, c, t, 1e-3, &last);
            if (s == fmi3OK) t += 1e-3;
        }
        CHECK(s == fmi3Error && strstr(last_text, "non-finite") && last == t, "%s (last %g, t %g)", last_text, last, t);
        outputs_finite_or_error(f, c, "after an overflowing step");
        terminated_then_reset(f, c, "an overflowing step");
        CHECK(step(f, c, 0.0, 1e-3, NULL) == fmi3OK, "%s", last_text);
        f->fmi3FreeInstance(c);
    }
}

static void steps_and_out_arguments(const Fmu *f) {
    fmi3Instance c = make(f, "steps");
    CHECK(init(f, c), "%s", last_text);
    fmi3Boolean ev, term, early;
    double last = -1;
    /* NULL out-arguments: refused before the step, the FMU's time unchanged. */
    CHECK(f->fmi3DoStep(c, 0.0, 1e-3, fmi3False, NULL, &term, &early, &last) == fmi3Error && strstr(last_text, "eventHandlingNeeded is NULL"), "%s", last_text);
    CHECK(f->fmi3Reset(c) == fmi3OK && init(f, c), "%s", last_text);
    CHECK(f->fmi3DoStep(c, 0.0, 1e-3, fmi3False, &ev, &term, &early, NULL) == fmi3Error && strstr(last_text, "lastSuccessfulTime is NULL"), "%s", last_text);
    terminated_then_reset(f, c, "a NULL lastSuccessfulTime");
    const double bad_h[6] = { 0.0, -0.0, -1e-3, NAN, INFINITY, -INFINITY };
    for (int k = 0; k < 6; k++) {
        CHECK(step(f, c, 0.0, bad_h[k], &last) == fmi3Error && strstr(last_text, "communicationStepSize") && last == 0.0,
              "h = %g: %s (last %g)", bad_h[k], last_text, last);
        terminated_then_reset(f, c, "a bad step size");
    }
    if (is_robot(f)) {
        CHECK(step(f, c, 0.0, 1e300, NULL) == fmi3Error && strstr(last_text, "internal steps"), "%s", last_text);
        terminated_then_reset(f, c, "a step of unbounded cost");
    }
    const double bad_cp[4] = { 1.0, -1.0, NAN, -INFINITY };
    for (int k = 0; k < 4; k++) {
        CHECK(step(f, c, bad_cp[k], 1e-3, &last) == fmi3Error && strstr(last_text, "currentCommunicationPoint") && last == 0.0,
              "cp %g: %s", bad_cp[k], last_text);
        terminated_then_reset(f, c, "a wrong communication point");
    }
    double t = 0.0;
    for (int k = 0; k < 1000; k++, t += 1e-12) CHECK(step(f, c, t, 1e-12, &last) == fmi3OK, "k = %d: %s", k, last_text);
    CHECK(fabs(last - 1e-9) < 1e-20, "lastSuccessfulTime = %.17g", last);
    CHECK(step(f, c, last, 1e-300, NULL) == fmi3OK, "%s", last_text);
    outputs_finite_or_error(f, c, "after tiny steps");
    /* A stop time is enforced. */
    CHECK(f->fmi3Reset(c) == fmi3OK && f->fmi3EnterInitializationMode(c, fmi3False, 0, 0, fmi3True, 1e-3) == fmi3OK
          && f->fmi3ExitInitializationMode(c) == fmi3OK, "%s", last_text);
    CHECK(step(f, c, 0.0, 1e-3, NULL) == fmi3OK, "%s", last_text);
    CHECK(step(f, c, 1e-3, 1e-3, NULL) == fmi3Error && strstr(last_text, "stopTime"), "%s", last_text);
    CHECK(f->fmi3Reset(c) == fmi3OK, "%s", last_text);
    CHECK(f->fmi3EnterInitializationMode(c, fmi3True, -1.0, 0, fmi3False, 0) == fmi3Error && strstr(last_text, "tolerance"), "%s", last_text);
    CHECK(f->fmi3Reset(c) == fmi3OK, "%s", last_text);
    CHECK(f->fmi3EnterInitializationMode(c, fmi3False, 0, NAN, fmi3False, 0) == fmi3Error && strstr(last_text, "startTime"), "%s", last_text);
    CHECK(f->fmi3Reset(c) == fmi3OK, "%s", last_text);
    CHECK(f->fmi3EnterInitializationMode(c, fmi3False, 0, 1.0, fmi3True, 0.5) == fmi3Error && strstr(last_text, "stopTime"), "%s", last_text);
    f->fmi3FreeInstance(c);
}

/* Calls in the wrong state and what the FMU declares absent: fmi3Error with the reason, then
 * Terminated. */
static void wrong_states_and_absent_capabilities(const Fmu *f) {
    fmi3Instance c = make(f, "states");
    double x = 0;
    fmi3ValueReference in = vr(f, is_robot(f) ? "u_F1" : "theta");
    fmi3ValueReference out = vr(f, is_robot(f) ? "theta" : "u_F1");
    CHECK(step(f, c, 0.0, 1e-3, NULL) == fmi3Error && strstr(last_text, "fmi3DoStep: illegal call sequence (the instance is in state Instantiated)"), "%s", last_text);
    CHECK(f->fmi3SetFloat64(c, &in, 1, &x, 1) == fmi3Error && strstr(last_text, "illegal call sequence (the instance is in state Terminated)"), "%s", last_text);
    CHECK(f->fmi3GetFloat64(c, &out, 1, &x, 1) == fmi3OK, "getters answer in Terminated: %s", last_text);
    CHECK(f->fmi3Reset(c) == fmi3OK && init(f, c), "%s", last_text);
    CHECK(f->fmi3ExitInitializationMode(c) == fmi3Error && strstr(last_text, "illegal"), "%s", last_text);
    CHECK(f->fmi3Reset(c) == fmi3OK && init(f, c), "%s", last_text);
    struct { fmi3Status s; const char *want; } absent[6];
    int32_t order = 1;
    absent[0].s = f->fmi3EnterEventMode(c); absent[0].want = "hasEventMode";
    CHECK(f->fmi3Reset(c) == fmi3OK && init(f, c), "%s", last_text);
    absent[1].s = f->fmi3GetDirectionalDerivative(c, &out, 1, &in, 1, &x, 1, &x, 1); absent[1].want = "providesDirectionalDerivatives";
    CHECK(f->fmi3Reset(c) == fmi3OK && init(f, c), "%s", last_text);
    absent[2].s = f->fmi3GetAdjointDerivative(c, &out, 1, &in, 1, &x, 1, &x, 1); absent[2].want = "providesAdjointDerivatives";
    CHECK(f->fmi3Reset(c) == fmi3OK && init(f, c), "%s", last_text);
    absent[3].s = f->fmi3GetOutputDerivatives(c, &out, 1, &order, &x, 1); absent[3].want = "maxOutputDerivativeOrder";
    CHECK(f->fmi3Reset(c) == fmi3OK && init(f, c), "%s", last_text);
    absent[4].s = f->fmi3EnterConfigurationMode(c); absent[4].want = "structural parameters";
    CHECK(f->fmi3Reset(c) == fmi3OK && init(f, c), "%s", last_text);
    absent[5].s = f->fmi3SetTime(c, 0.0); absent[5].want = "illegal call sequence";
    for (int k = 0; k < 6; k++) CHECK(absent[k].s == fmi3Error, "case %d (%s)", k, absent[k].want);
    CHECK(strstr(last_text, absent[5].want) != NULL, "%s", last_text);
    terminated_then_reset(f, c, "fmi3SetTime");
    /* Dependencies of a non-output: refused; of an output: the declared count. */
    size_t n = 99;
    CHECK(f->fmi3GetNumberOfVariableDependencies(c, in, &n) == fmi3Error && strstr(last_text, "only outputs"), "%s", last_text);
    CHECK(f->fmi3Reset(c) == fmi3OK && init(f, c), "%s", last_text);
    CHECK(f->fmi3GetNumberOfVariableDependencies(c, out, NULL) == fmi3Error && strstr(last_text, "nDependencies is NULL"), "%s", last_text);
    CHECK(f->fmi3Reset(c) == fmi3OK && init(f, c), "%s", last_text);
    CHECK(f->fmi3GetNumberOfVariableDependencies(c, out, &n) == fmi3OK && n < 64, "%s", last_text);
    fmi3DependencyKind kind[64];
    size_t ed[64], ei[64];
    fmi3ValueReference ind[64];
    CHECK(f->fmi3GetVariableDependencies(c, out, ed, ind, ei, kind, n + 1) == fmi3Error && strstr(last_text, "nDependencies"), "%s", last_text);
    CHECK(f->fmi3Reset(c) == fmi3OK && init(f, c), "%s", last_text);
    CHECK(n == 0 || f->fmi3GetVariableDependencies(c, out, NULL, ind, ei, kind, n) == fmi3Error, "%s", last_text);
    f->fmi3FreeInstance(c);
}

/* ---- Model Exchange ---- */

static fmi3Instance make_me(const Fmu *f, const char *name) {
    fmi3Instance c = f->fmi3InstantiateModelExchange(name, f->token, "/tmp/", fmi3False, fmi3False,
                                                     &logger_env, log_message);
    if (!c) { printf("FAIL instantiate %s for Model Exchange: %s\n", f->model, last_text); exit(102); }
    return c;
}

static size_t n_states(const Fmu *f) { return is_robot(f) ? 4 : 0; }

static fmi3Status update(const Fmu *f, fmi3Instance c) {
    fmi3Boolean b1, b2, b3, b4, b5;
    double next;
    return f->fmi3UpdateDiscreteStates(c, &b1, &b2, &b3, &b4, &b5, &next);
}

/* Initialised, the initial event settled, in Continuous-Time Mode. */
static int init_me(const Fmu *f, fmi3Instance c) {
    return init(f, c) && update(f, c) == fmi3OK && f->fmi3EnterContinuousTimeMode(c) == fmi3OK;
}

/* Every Model Exchange function, with valid-looking arguments, returns fmi3Error on `c`. */
static void me_functions_refuse(const Fmu *f, fmi3Instance c, const char *what) {
    double xs[4] = { 0 };
    fmi3Boolean b1 = 0, b2 = 0;
    size_t n = n_states(f), count = 0;
    CHECK(f->fmi3EnterEventMode(c) == fmi3Error, "%s", what);
    CHECK(update(f, c) == fmi3Error, "%s", what);
    CHECK(f->fmi3EnterContinuousTimeMode(c) == fmi3Error, "%s", what);
    CHECK(f->fmi3CompletedIntegratorStep(c, fmi3True, &b1, &b2) == fmi3Error, "%s", what);
    CHECK(f->fmi3SetTime(c, 0.0) == fmi3Error, "%s", what);
    CHECK(f->fmi3SetContinuousStates(c, xs, n) == fmi3Error, "%s", what);
    CHECK(f->fmi3GetContinuousStateDerivatives(c, xs, n) == fmi3Error, "%s", what);
    CHECK(f->fmi3GetEventIndicators(c, xs, 0) == fmi3Error, "%s", what);
    CHECK(f->fmi3GetContinuousStates(c, xs, n) == fmi3Error, "%s", what);
    CHECK(f->fmi3GetNominalsOfContinuousStates(c, xs, n) == fmi3Error, "%s", what);
    CHECK(f->fmi3GetNumberOfEventIndicators(c, &count) == fmi3Error, "%s", what);
    CHECK(f->fmi3GetNumberOfContinuousStates(c, &count) == fmi3Error, "%s", what);
}

/* An error naming `want` with one message; the instance is then Terminated (FMI 3.0 §2.3), and
 * fmi3Reset brings it back. */
#define ME_REFUSED(call, want)                                                                \
    do {                                                                                      \
        int before_ = n_logged;                                                               \
        CHECK((call) == fmi3Error && n_logged == before_ + 1 && last_status == fmi3Error      \
              && strstr(last_text, want), "%s: %s", #call, last_text);                        \
        CHECK(f->fmi3EnterContinuousTimeMode(c) == fmi3Error                                  \
              && strstr(last_text, "in state Terminated"), "after %s: %s", #call, last_text); \
        CHECK(f->fmi3Reset(c) == fmi3OK && init_me(f, c), "after %s: %s", #call, last_text);  \
    } while (0)

static void model_exchange(const Fmu *f) {
    int robot = is_robot(f);
    size_t n = n_states(f), count = 99;
    double x[8] = { 0 }, dx[8] = { 0 }, next = 0;
    fmi3Boolean b1 = 0, b2 = 0, b3 = 0, b4 = 0, b5 = 0;
    fmi3Instance c = make_me(f, "model-exchange");
    CHECK(f->fmi3GetNumberOfContinuousStates(c, &count) == fmi3OK && count == n, "%zu: %s", count, last_text);
    ME_REFUSED(f->fmi3GetContinuousStateDerivatives(c, dx, n), "illegal call sequence");
    CHECK(f->fmi3GetContinuousStates(c, x, n) == fmi3OK, "%s", last_text);
    /* NULL arrays with n > 0, NULL out-arguments. */
    if (robot) {
        ME_REFUSED(f->fmi3SetContinuousStates(c, NULL, n), "is NULL");
        ME_REFUSED(f->fmi3GetContinuousStateDerivatives(c, NULL, n), "derivatives is NULL");
        ME_REFUSED(f->fmi3GetContinuousStates(c, NULL, n), "continuousStates is NULL");
        ME_REFUSED(f->fmi3GetNominalsOfContinuousStates(c, NULL, n), "nominals is NULL");
    }
    ME_REFUSED(f->fmi3GetEventIndicators(c, NULL, 1), "nEventIndicators = 1");
    ME_REFUSED(f->fmi3CompletedIntegratorStep(c, fmi3True, NULL, &b2), "enterEventMode is NULL");
    ME_REFUSED(f->fmi3CompletedIntegratorStep(c, fmi3True, &b1, NULL), "terminateSimulation is NULL");
    ME_REFUSED(f->fmi3GetNumberOfContinuousStates(c, NULL), "nContinuousStates is NULL");
    CHECK(f->fmi3EnterEventMode(c) == fmi3OK, "%s", last_text);
    ME_REFUSED(f->fmi3UpdateDiscreteStates(c, NULL, &b2, &b3, &b4, &b5, &next), "discreteStatesNeedUpdate is NULL");
    CHECK(f->fmi3EnterEventMode(c) == fmi3OK, "%s", last_text);
    ME_REFUSED(f->fmi3UpdateDiscreteStates(c, &b1, &b2, &b3, &b4, &b5, NULL), "nextEventTime is NULL");
    /* Wrong lengths, the impossible one included. */
    const size_t wrong[3] = { n + 1, n == 0 ? 5 : n - 1, SIZE_MAX };
    for (int k = 0; k < 3; k++) {
        ME_REFUSED(f->fmi3SetContinuousStates(c, x, wrong[k]), "nContinuousStates = ");
        ME_REFUSED(f->fmi3GetContinuousStateDerivatives(c, dx, wrong[k]), "nContinuousStates = ");
        ME_REFUSED(f->fmi3GetContinuousStates(c, x, wrong[k]), "nContinuousStates = ");
        ME_REFUSED(f->fmi3GetNominalsOfContinuousStates(c, x, wrong[k]), "nContinuousStates = ");
        ME_REFUSED(f->fmi3GetEventIndicators(c, x, wrong[k]), "nEventIndicators = ");
    }
    /* Non-finite states and times: refused, the states unchanged. */
    CHECK(f->fmi3GetContinuousStates(c, x, n) == fmi3OK, "%s", last_text);
    const double bad[3] = { NAN, INFINITY, -INFINITY };
    for (int k = 0; k < 3; k++) {
        ME_REFUSED(f->fmi3SetTime(c, bad[k]), "not finite");
        if (robot) {
            double y[4] = { 0.1, 0.2, 0.3, 0.4 };
            y[k + 1] = bad[k];
            int before = n_logged;
            CHECK(f->fmi3SetContinuousStates(c, y, n) == fmi3Error && n_logged == before + 1
                  && strstr(last_text, "not finite"), "%s", last_text);
            double kept[4] = { 0 };
            CHECK(f->fmi3GetContinuousStates(c, kept, n) == fmi3OK && memcmp(kept, x, sizeof kept) == 0,
                  "the states kept their values: %s", last_text);
            CHECK(f->fmi3Reset(c) == fmi3OK && init_me(f, c), "%s", last_text);
        }
    }
    /* Co-Simulation functions on a Model Exchange instance: illegal. */
    fmi3ValueReference out = vr(f, robot ? "theta" : "u_F1");
    int32_t order = 1;
    ME_REFUSED(f->fmi3DoStep(c, 0.0, 1e-3, fmi3True, &b1, &b2, &b3, &next), "a Co-Simulation function");
    ME_REFUSED(f->fmi3EnterStepMode(c), "illegal call sequence");
    ME_REFUSED(f->fmi3GetOutputDerivatives(c, &out, 1, &order, x, 1), "a Co-Simulation function");
    /* Still a working model: finite derivatives. */
    CHECK(f->fmi3SetTime(c, 1e-3) == fmi3OK && f->fmi3GetContinuousStateDerivatives(c, dx, n) == fmi3OK, "%s", last_text);
    for (size_t i = 0; i < n; i++) CHECK(isfinite(dx[i]), "der %zu = %g", i, dx[i]);
    f->fmi3FreeInstance(c);

    /* Model Exchange functions on a Co-Simulation instance: illegal, each. */
    c = make(f, "co-simulation");
    CHECK(init(f, c), "%s", last_text);
    int before = n_logged;
    me_functions_refuse(f, c, "a Co-Simulation instance");
    CHECK(n_logged == before + 12 && strstr(last_text, "a Model Exchange function"), "%d: %s", n_logged - before, last_text);
    f->fmi3FreeInstance(c);
}

/* A freed instance: a contract violation of the importer that the FMU's magic check catches
 * while the freed memory is intact. Run natively only: valgrind rightly calls the read invalid. */
static void freed_instances(const Fmu *f) {
    fmi3Instance c = make_me(f, "freed");
    CHECK(init_me(f, c), "%s", last_text);
    f->fmi3FreeInstance(c);
    int before = n_logged;
    me_functions_refuse(f, c, "a freed Model Exchange instance");
    c = make(f, "freed-cs");
    CHECK(init(f, c), "%s", last_text);
    f->fmi3FreeInstance(c);
    me_functions_refuse(f, c, "a freed Co-Simulation instance");
    CHECK(step(f, c, 0.0, 1e-3, NULL) == fmi3Error, "a freed instance");
    CHECK(n_logged == before, "a message through a freed instance");
}

static void names(const Fmu *f) {
    const char *list[6] = {
        "robot with spaces", "percent %25 %41 100%", "Ünïcödé ロボット 機器人",
        "tab\tnew\nline", "%s%n%s%n%x%p", "",
    };
    for (int i = 0; i < 6; i++) {
        fmi3Instance c = make(f, list[i]);
        CHECK(init(f, c) && step(f, c, 0.0, 1e-3, NULL) == fmi3OK, "%s", last_text);
        f->fmi3FreeInstance(c);
    }
    char *name = strdup("transient-name");
    fmi3Instance c = make(f, name);
    /* The host reuses and frees its buffer at once; valgrind sees any later read of it. */
    memset(name, 'X', strlen(name));
    free(name);
    const fmi3ValueReference nowhere = 9999;
    double x = 1.0;
    CHECK(f->fmi3SetFloat64(c, &nowhere, 1, &x, 1) == fmi3Error, "bad vr");
    CHECK(f->fmi3Reset(c) == fmi3OK && init(f, c) && step(f, c, 0.0, 1e-3, NULL) == fmi3OK, "%s", last_text);
    /* A category name echoed in the message arrives as text, never as a format. */
    fmi3String category = "%s%n%n%s%p%x";
    CHECK(f->fmi3SetDebugLogging(c, fmi3True, 1, &category) == fmi3Error && strstr(last_text, "\"%s%n%n%s%p%x\""), "%s", last_text);
    CHECK(f->fmi3Reset(c) == fmi3OK, "%s", last_text);
    fmi3String null_category = NULL;
    CHECK(f->fmi3SetDebugLogging(c, fmi3True, 1, &null_category) == fmi3Error && strstr(last_text, "categories[0] is NULL"), "%s", last_text);
    f->fmi3FreeInstance(c);
}

/* FMU state objects across models and library copies, NULL and wrong sizes, damaged blobs and a
 * blob of the other standard from the same library. */
static void state_objects(const Fmu *robot, const Fmu *ctrl) {
    fmi3Instance p = make(robot, "plant"), k = make(ctrl, "controller");
    CHECK(init(robot, p) && init(ctrl, k), "%s", last_text);
    CHECK(step(robot, p, 0.0, 1e-3, NULL) == fmi3OK, "%s", last_text);
    fmi3FMUState ps = NULL, ks = NULL;
    CHECK(robot->fmi3GetFMUState(p, &ps) == fmi3OK && ctrl->fmi3GetFMUState(k, &ks) == fmi3OK, "%s", last_text);
    CHECK(ctrl->fmi3SetFMUState(k, ps) == fmi3Error && strstr(last_text, "not an FMU state of this instance"), "%s", last_text);
    CHECK(ctrl->fmi3Reset(k) == fmi3OK, "%s", last_text);
    CHECK(robot->fmi3SetFMUState(p, ks) == fmi3Error, "%s", last_text);
    CHECK(robot->fmi3SetFMUState(p, NULL) == fmi3Error, "%s", last_text);
    size_t n = 0;
    CHECK(robot->fmi3SerializedFMUStateSize(p, ps, &n) == fmi3OK && n > 0 && n < 1u << 20, "%s", last_text);
    fmi3Byte *bytes = malloc(n);
    CHECK(robot->fmi3SerializeFMUState(p, ps, bytes, n) == fmi3OK, "%s", last_text);
    CHECK(robot->fmi3SerializeFMUState(p, ps, NULL, n) == fmi3Error, "%s", last_text);
    CHECK(robot->fmi3SerializeFMUState(p, ps, bytes, n - 1) == fmi3Error, "%s", last_text);
    CHECK(robot->fmi3SerializedFMUStateSize(p, ps, NULL) == fmi3Error, "%s", last_text);
    fmi3FMUState junk = NULL;
    CHECK(ctrl->fmi3DeserializeFMUState(k, bytes, n, &junk) == fmi3Error && junk == NULL, "%s", last_text);
    CHECK(robot->fmi3DeserializeFMUState(p, bytes, 0, &junk) == fmi3Error && junk == NULL, "%s", last_text);
    CHECK(robot->fmi3DeserializeFMUState(p, NULL, n, &junk) == fmi3Error && junk == NULL, "%s", last_text);
    CHECK(robot->fmi3DeserializeFMUState(p, bytes, n, NULL) == fmi3Error, "%s", last_text);
    /* Every truncation and a bit flip at every 7th byte: refused, no state handed out. */
    for (size_t len = 0; len < n; len += 1 + len / 16) {
        CHECK(robot->fmi3DeserializeFMUState(p, bytes, len, &junk) == fmi3Error && junk == NULL
              && strstr(last_text, "rejected FMU state"), "length %zu: %s", len, last_text);
    }
    for (size_t i = 0; i < n; i += 7) {
        bytes[i] ^= 0x10;
        CHECK(robot->fmi3DeserializeFMUState(p, bytes, n, &junk) == fmi3Error && junk == NULL, "byte %zu", i);
        bytes[i] ^= 0x10;
    }
    CHECK(robot->fmi3DeserializeFMUState(p, bytes, n, &junk) == fmi3OK && junk != NULL, "%s", last_text);
    /* Intact: it restores even into a Terminated instance, back to Step Mode. */
    CHECK(robot->fmi3SetFMUState(p, junk) == fmi3OK, "%s", last_text);
    CHECK(step(robot, p, 1e-3, 1e-3, NULL) == fmi3OK, "%s", last_text);
    CHECK(robot->fmi3FreeFMUState(p, &junk) == fmi3OK && junk == NULL, "%s", last_text);
    CHECK(robot->fmi3FreeFMUState(p, &junk) == fmi3OK, "freeing NULL is a no-op");
    CHECK(robot->fmi3FreeFMUState(p, NULL) == fmi3Error, "%s", last_text);
    CHECK(robot->fmi3Reset(p) == fmi3OK && init(robot, p), "%s", last_text);
    /* An FMI 2.0 state of the same model from the same library: refused by FMI 3.0. */
    fmi2CallbackFunctions cb = { fmi2_logger, calloc, free, NULL, NULL };
    fmi2Component c2 = robot->fmi2Instantiate("fmi2", fmi2CoSimulation, robot->token, "", &cb, fmi2False, fmi2False);
    CHECK(c2 != NULL, "fmi2Instantiate with the same token");
    fmi2FMUstate s2 = NULL;
    size_t n2 = 0;
    CHECK(robot->fmi2GetFMUstate(c2, &s2) == fmi2OK && robot->fmi2SerializedFMUstateSize(c2, s2, &n2) == fmi2OK, "fmi2 state");
    fmi2Byte *b2 = malloc(n2);
    CHECK(robot->fmi2SerializeFMUstate(c2, s2, b2, n2) == fmi2OK, "fmi2 blob");
    CHECK(robot->fmi3DeserializeFMUState(p, (const fmi3Byte *)b2, n2, &junk) == fmi3Error && junk == NULL
          && strstr(last_text, "another FMI standard"), "%s", last_text);
    /* ... and an FMI 2.0 state object is not an FMI 3.0 one of this instance either way. */
    CHECK(robot->fmi3Reset(p) == fmi3OK, "%s", last_text);
    CHECK(robot->fmi2FreeFMUstate(c2, &s2) == fmi2OK, "free fmi2 state");
    robot->fmi2FreeInstance(c2);
    free(b2);
    free(bytes);
    CHECK(robot->fmi3FreeFMUState(p, &ps) == fmi3OK && ctrl->fmi3FreeFMUState(k, &ks) == fmi3OK, "%s", last_text);
    robot->fmi3FreeInstance(p);
    ctrl->fmi3FreeInstance(k);
}

/* FMU-state pointers the instance did not hand out or no longer holds, in every function that
 * takes one: each refused with a message, by membership in the instance's own list, never read
 * through (docs/reliability.md §1). Each refusal enters Terminated, where the FMU-state
 * functions stay legal; the states the instance does hold survive all of it. */
static void foreign_state_pointers(const Fmu *f) {
    fmi3Instance c = make(f, "owner"), other = make(f, "other");
    CHECK(init(f, c) && init(f, other), "%s", last_text);
    fmi3FMUState st = NULL, gone = NULL, theirs = NULL;
    CHECK(f->fmi3GetFMUState(c, &st) == fmi3OK && f->fmi3GetFMUState(c, &gone) == fmi3OK
          && f->fmi3GetFMUState(other, &theirs) == fmi3OK, "%s", last_text);
    const fmi3FMUState freed = gone;
    CHECK(f->fmi3FreeFMUState(c, &gone) == fmi3OK && gone == NULL, "%s", last_text);
    const struct { const char *what; fmi3FMUState p; const char *text; } bad[] = {
        { "the address of the variable holding a state", (fmi3FMUState)&st, "not an FMU state of this instance" },
        { "a pointer into the middle of a live state", (fmi3FMUState)((char *)st + 8), "not an FMU state of this instance" },
        { "a freed state", freed, "not an FMU state of this instance" },
        { "another instance's state", theirs, "not an FMU state of this instance" },
    };
    fmi3Byte buf[64];
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        size_t n = 0;
        CHECK(f->fmi3SetFMUState(c, bad[i].p) == fmi3Error && strstr(last_text, bad[i].text), "%s: %s", bad[i].what, last_text);
        CHECK(f->fmi3SerializedFMUStateSize(c, bad[i].p, &n) == fmi3Error && strstr(last_text, bad[i].text), "%s: %s", bad[i].what, last_text);
        CHECK(f->fmi3SerializeFMUState(c, bad[i].p, buf, sizeof buf) == fmi3Error && strstr(last_text, bad[i].text), "%s: %s", bad[i].what, last_text);
        /* Free and get read the master's variable, then look up what it holds. */
        fmi3FMUState slot = bad[i].p;
        CHECK(f->fmi3FreeFMUState(c, &slot) == fmi3Error && slot == bad[i].p && strstr(last_text, bad[i].text), "%s: %s", bad[i].what, last_text);
        CHECK(f->fmi3GetFMUState(c, &slot) == fmi3Error && slot == bad[i].p && strstr(last_text, bad[i].text), "%s: %s", bad[i].what, last_text);
    }
    /* The state itself, or a pointer into it, where the address of the master's variable belongs
     * (the mistake of fmusim's state-file options). */
    CHECK(f->fmi3FreeFMUState(c, (fmi3FMUState *)st) == fmi3Error && strstr(last_text, "points into an FMU state of this instance"), "%s", last_text);
    CHECK(f->fmi3FreeFMUState(c, (fmi3FMUState *)((char *)st + 8)) == fmi3Error && strstr(last_text, "points into an FMU state"), "%s", last_text);
    CHECK(f->fmi3GetFMUState(c, (fmi3FMUState *)st) == fmi3Error && strstr(last_text, "points into an FMU state"), "%s", last_text);
    /* Random aligned addresses, low, high and kernel-space among them. */
    unsigned long long x = 0x9E3779B97F4A7C15ull;
    for (int i = 0; i < 400; i++) {
        x ^= x << 13; x ^= x >> 7; x ^= x << 17;
        const unsigned long long a = (i % 4 == 0 ? x >> 40 : i % 4 == 1 ? x >> 16 : x) & ~7ull;
        fmi3FMUState p = (fmi3FMUState)(uintptr_t)a, slot = p;
        if (p == st || p == theirs || p == NULL) continue;
        size_t n = 0;
        CHECK(f->fmi3SetFMUState(c, p) == fmi3Error, "%p: %s", p, last_text);
        CHECK(f->fmi3SerializedFMUStateSize(c, p, &n) == fmi3Error, "%p: %s", p, last_text);
        CHECK(f->fmi3SerializeFMUState(c, p, buf, sizeof buf) == fmi3Error, "%p: %s", p, last_text);
        CHECK(f->fmi3FreeFMUState(c, &slot) == fmi3Error && slot == p, "%p: %s", p, last_text);
    }
    /* Unharmed: the instance's own state restores it to Step Mode and steps; each instance frees
     * its own. */
    CHECK(f->fmi3SetFMUState(c, st) == fmi3OK && step(f, c, 0.0, 1e-3, NULL) == fmi3OK, "%s", last_text);
    CHECK(f->fmi3FreeFMUState(other, &st) == fmi3Error && st != NULL, "freed by another instance: %s", last_text);
    CHECK(f->fmi3FreeFMUState(c, &st) == fmi3OK && f->fmi3FreeFMUState(other, &theirs) == fmi3OK, "%s", last_text);
    f->fmi3FreeInstance(c);
    f->fmi3FreeInstance(other);
}

int main(int argc, char **argv) {
    if (argc < 5) {
        fprintf(stderr, "usage: %s ROBOT.so TOKEN CONTROLLER.so TOKEN name=vr...\n", argv[0]);
        return 100;
    }
    n_vrs = argc - 5;
    vr_args = argv + 5;
    Fmu robot, ctrl;
    load(&robot, argv[1], argv[2], "robot");
    load(&ctrl, argv[3], argv[4], "ctrl");
    CHECK(strcmp(robot.fmi3GetVersion(), "3.0") == 0, "version");
    const Fmu *both[2] = { &robot, &ctrl };
    if (getenv("HOSTILE_FREED")) {
        freed_instances(&robot);
        freed_instances(&ctrl);
        printf("hostile fmi3 freed: %d failures, %d messages logged\n", failures, n_logged);
        return failures;
    }
    for (int m = 0; m < 2; m++) {
        null_and_foreign_instances(both[m]);
        instantiate_arguments(both[m]);
        arrays(both[m]);
        wrong_types(both[m]);
        non_finite_values(both[m]);
        steps_and_out_arguments(both[m]);
        wrong_states_and_absent_capabilities(both[m]);
        names(both[m]);
        foreign_state_pointers(both[m]);
        model_exchange(both[m]);
    }
    state_objects(&robot, &ctrl);
    CHECK(wrong_env == 0, "%d messages with another instanceEnvironment", wrong_env);
    printf("hostile fmi3: %d failures, %d messages logged\n", failures, n_logged);
    dl_close(robot.lib);
    dl_close(ctrl.lib);
    return failures;
}
