/* What a C master pays per FMI call: dlopens the FMU library (target/release/libcrf.so or the
 * binary of an extracted FMU), instantiates ContinuumRobot and AftcController, and times
 * fmi2SetReal, fmi2GetReal and fmi2DoStep on each, and the whole closed loop per 1 ms step.
 *
 * Timing: clock_gettime(CLOCK_MONOTONIC) around batches of calls (one clock read costs about
 * as much as one call, so single calls are not timed); warm-up batches first; reported are the
 * median and the 99th percentile of the batch means. Every status is checked: a call that does
 * not return fmi2OK ends the run with exit code 3, so the quick mode (`--quick`, run by the
 * tests) proves the harness still drives the FMUs correctly.
 *
 *   cc -std=c99 -O2 -Wall -Wextra -Werror -I<fmi2 headers> fmi_overhead.c -ldl -o fmi_overhead
 *   ./fmi_overhead LIB PLANT_GUID CONTROLLER_GUID [--quick | NAME REPS]
 *
 * With NAME REPS it runs only that benchmark, REPS times and untimed, for callgrind
 * (benches/fmi_callgrind.sh): instruction counts do not depend on the machine's load.
 *
 * benches/fmi_overhead.sh builds it and takes the GUIDs from modelDescription/.
 */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fmi2Functions.h"

/* Value references of the closed loop (src/fmus/robot.rs, src/fmus/controller.rs). */
static const fmi2ValueReference PLANT_U[2] = {0, 1};        /* u_F1, u_F2 */
static const fmi2ValueReference PLANT_X[4] = {2, 3, 4, 5};  /* theta, phi, theta_dot, phi_dot */
static const fmi2ValueReference CTRL_X[4] = {0, 1, 2, 3};   /* theta, phi, theta_dot, phi_dot */
static const fmi2ValueReference CTRL_U[2] = {4, 5};         /* u_F1, u_F2 */

static const double H = 1e-3;

static struct {
    fmi2InstantiateTYPE *instantiate;
    fmi2FreeInstanceTYPE *free_instance;
    fmi2SetupExperimentTYPE *setup;
    fmi2EnterInitializationModeTYPE *enter_init;
    fmi2ExitInitializationModeTYPE *exit_init;
    fmi2ResetTYPE *reset;
    fmi2SetRealTYPE *set_real;
    fmi2GetRealTYPE *get_real;
    fmi2DoStepTYPE *do_step;
} fmi;

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    char text[2048];
    va_list args;
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args);
    va_end(args);
    (void)env;
    fprintf(stderr, "[%s] %s (status %d): %s\n", instance, category, (int)status, text);
}

static const fmi2CallbackFunctions CALLBACKS = {logger, calloc, free, NULL, NULL};

static void check(fmi2Status s, const char *what) {
    if (s != fmi2OK) {
        fprintf(stderr, "%s returned status %d, not fmi2OK\n", what, (int)s);
        exit(3);
    }
}
#define CHECK(call) check((call), #call)

static double now_ns(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

/* One instance with its clock, at t = 0 after initialisation. */
typedef struct {
    fmi2Component c;
    double t;
} Slave;

static void start(Slave *s) {
    CHECK(fmi.setup(s->c, fmi2False, 0.0, 0.0, fmi2False, 0.0));
    CHECK(fmi.enter_init(s->c));
    CHECK(fmi.exit_init(s->c));
    s->t = 0.0;
}

static void restart(Slave *s) {
    CHECK(fmi.reset(s->c));
    start(s);
}

static Slave instantiate(const char *name, const char *guid) {
    Slave s = {fmi.instantiate(name, fmi2CoSimulation, guid, "file:///tmp", &CALLBACKS,
                               fmi2False, fmi2False),
               0.0};
    if (!s.c) {
        fprintf(stderr, "fmi2Instantiate(%s) failed\n", name);
        exit(3);
    }
    start(&s);
    return s;
}

/* The measured operation: `n` repetitions per call, `prepare` (untimed) before each batch. */
typedef struct Bench Bench;
struct Bench {
    const char *name;
    const char *unit; /* "ns" per repetition or "us" */
    int batch;        /* repetitions per timed batch */
    void (*run)(Bench *b, int n);
    void (*prepare)(Bench *b); /* may be NULL */
    Slave *plant, *ctrl;
};

static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void measure(Bench *b, int warmup, int batches) {
    double *means = malloc(sizeof(double) * (size_t)batches);
    if (!means) exit(4);
    for (int i = 0; i < warmup; i++) {
        if (b->prepare) b->prepare(b);
        b->run(b, b->batch);
    }
    for (int i = 0; i < batches; i++) {
        if (b->prepare) b->prepare(b);
        double t0 = now_ns();
        b->run(b, b->batch);
        means[i] = (now_ns() - t0) / b->batch;
    }
    qsort(means, (size_t)batches, sizeof(double), cmp);
    double scale = strcmp(b->unit, "us") == 0 ? 1e-3 : 1.0;
    double median = means[batches / 2] * scale;
    double p99 = means[(int)(0.99 * (batches - 1))] * scale;
    printf("%-44s median %9.2f %s   p99 %9.2f %s   (%d batches of %d)\n", b->name, median,
           b->unit, p99, b->unit, batches, b->batch);
    free(means);
}

/* Per-call benchmarks. The values written are what the loop writes: a force, a state. */
static void plant_set_u(Bench *b, int n) {
    fmi2Real u[2] = {3.0, 1.0};
    for (int i = 0; i < n; i++) CHECK(fmi.set_real(b->plant->c, PLANT_U, 2, u));
}
static void plant_set_1(Bench *b, int n) {
    fmi2Real u = 3.0;
    for (int i = 0; i < n; i++) CHECK(fmi.set_real(b->plant->c, PLANT_U, 1, &u));
}
/* After the first call the outputs are current, so this is the getter's own cost. */
static void plant_get_x(Bench *b, int n) {
    fmi2Real x[4];
    for (int i = 0; i < n; i++) CHECK(fmi.get_real(b->plant->c, PLANT_X, 4, x));
}
static void plant_get_1(Bench *b, int n) {
    fmi2Real x;
    for (int i = 0; i < n; i++) CHECK(fmi.get_real(b->plant->c, PLANT_X, 1, &x));
}
static void ctrl_set_x(Bench *b, int n) {
    fmi2Real x[4] = {1e-3, 0.0, 0.01, 0.1};
    for (int i = 0; i < n; i++) CHECK(fmi.set_real(b->ctrl->c, CTRL_X, 4, x));
}
static void ctrl_set_1(Bench *b, int n) {
    fmi2Real x = 1e-3;
    for (int i = 0; i < n; i++) CHECK(fmi.set_real(b->ctrl->c, CTRL_X, 1, &x));
}
/* The first get after a set samples the control law (core cost); the prepare step does that
 * once, so the timed gets measure the adapter. */
static void ctrl_fresh(Bench *b) {
    fmi2Real u[2];
    CHECK(fmi.get_real(b->ctrl->c, CTRL_U, 2, u));
}
static void ctrl_get_u(Bench *b, int n) {
    fmi2Real u[2];
    for (int i = 0; i < n; i++) CHECK(fmi.get_real(b->ctrl->c, CTRL_U, 2, u));
}
static void ctrl_get_1(Bench *b, int n) {
    fmi2Real u;
    for (int i = 0; i < n; i++) CHECK(fmi.get_real(b->ctrl->c, CTRL_U, 1, &u));
}

/* The plant under a constant force (3, 1) N, restarted every 50 s as benches/core.rs does. */
static void plant_prepare(Bench *b) {
    if (b->plant->t > 50.0) restart(b->plant);
    fmi2Real u[2] = {3.0, 1.0};
    CHECK(fmi.set_real(b->plant->c, PLANT_U, 2, u));
}
static void plant_do_step(Bench *b, int n) {
    Slave *p = b->plant;
    for (int i = 0; i < n; i++) {
        CHECK(fmi.do_step(p->c, p->t, H, fmi2True));
        p->t += H;
    }
}

/* The controller with the measured state held at zero (the initial state), restarted after
 * each 0.2 s batch, inside the bounds throughout; benches/fmi2.rs times the core alike. */
static void ctrl_prepare(Bench *b) {
    restart(b->ctrl);
    fmi2Real x[4] = {0.0, 0.0, 0.0, 0.0};
    CHECK(fmi.set_real(b->ctrl->c, CTRL_X, 4, x));
}
static void ctrl_do_step(Bench *b, int n) {
    Slave *c = b->ctrl;
    for (int i = 0; i < n; i++) {
        CHECK(fmi.do_step(c->c, c->t, H, fmi2True));
        c->t += H;
    }
}

/* The paper scenario's loop (Gauss-Seidel, the native runner's order), from t = 0 over 60 s in
 * batches of 50 ms; both instances restart for each 60 s run. */
static void loop_prepare(Bench *b) {
    if (b->plant->t > 60.0 - 0.5 * H) {
        restart(b->plant);
        restart(b->ctrl);
    }
}
static void loop_step(Bench *b, int n) {
    Slave *p = b->plant, *c = b->ctrl;
    fmi2Real x[4], u[2];
    for (int i = 0; i < n; i++) {
        CHECK(fmi.get_real(p->c, PLANT_X, 4, x));
        CHECK(fmi.set_real(c->c, CTRL_X, 4, x));
        CHECK(fmi.get_real(c->c, CTRL_U, 2, u));
        CHECK(fmi.set_real(p->c, PLANT_U, 2, u));
        CHECK(fmi.do_step(p->c, p->t, H, fmi2True));
        CHECK(fmi.do_step(c->c, c->t, H, fmi2True));
        p->t += H;
        c->t += H;
    }
}

static void *load(void *lib, const char *name) {
    void *f = dlsym(lib, name);
    if (!f) {
        fprintf(stderr, "missing %s\n", name);
        exit(2);
    }
    return f;
}
#define LOAD(field, name) *(void **)(&fmi.field) = load(lib, name)

int main(int argc, char **argv) {
    int quick = argc == 5 && strcmp(argv[4], "--quick") == 0;
    const char *only = argc == 6 ? argv[4] : NULL;
    int reps = argc == 6 ? atoi(argv[5]) : 0;
    if (argc < 4 || argc > 6 || (argc == 5 && !quick) || (only && reps <= 0)) {
        fprintf(stderr, "usage: %s LIB PLANT_GUID CONTROLLER_GUID [--quick | NAME REPS]\n",
                argv[0]);
        return 1;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "%s\n", dlerror());
        return 2;
    }
    LOAD(instantiate, "fmi2Instantiate");
    LOAD(free_instance, "fmi2FreeInstance");
    LOAD(setup, "fmi2SetupExperiment");
    LOAD(enter_init, "fmi2EnterInitializationMode");
    LOAD(exit_init, "fmi2ExitInitializationMode");
    LOAD(reset, "fmi2Reset");
    LOAD(set_real, "fmi2SetReal");
    LOAD(get_real, "fmi2GetReal");
    LOAD(do_step, "fmi2DoStep");

    Slave plant = instantiate("plant", argv[2]);
    Slave ctrl = instantiate("controller", argv[3]);
    /* Batch sizes: a batch takes 50-200 us, far above the clock's resolution and short
     * against a scheduler time slice, so on a loaded machine most batches run unpreempted and
     * the median is theirs. */
    Bench calls[] = {
        {"plant fmi2SetReal (u_F, 2 values)", "ns", 10000, plant_set_u, NULL, &plant, &ctrl},
        {"plant fmi2SetReal (1 value)", "ns", 10000, plant_set_1, NULL, &plant, &ctrl},
        {"plant fmi2GetReal (state, 4 values)", "ns", 10000, plant_get_x, NULL, &plant, &ctrl},
        {"plant fmi2GetReal (1 value)", "ns", 10000, plant_get_1, NULL, &plant, &ctrl},
        {"controller fmi2SetReal (state, 4 values)", "ns", 10000, ctrl_set_x, NULL, &plant,
         &ctrl},
        {"controller fmi2SetReal (1 value)", "ns", 10000, ctrl_set_1, NULL, &plant, &ctrl},
        {"controller fmi2GetReal (u_F, 2 values)", "ns", 10000, ctrl_get_u, ctrl_fresh, &plant,
         &ctrl},
        {"controller fmi2GetReal (1 value)", "ns", 10000, ctrl_get_1, ctrl_fresh, &plant, &ctrl},
        {"plant fmi2DoStep (1 ms)", "ns", 50, plant_do_step, plant_prepare,
         &plant, &ctrl},
        {"controller fmi2DoStep (AFTC, 1 ms)", "ns", 200, ctrl_do_step, ctrl_prepare, &plant,
         &ctrl},
    };
    int n = (int)(sizeof calls / sizeof calls[0]);
    Bench loop = {"closed loop per 1 ms step (plant + AFTC)", "us", 50, loop_step,
                  loop_prepare, &plant, &ctrl};
    if (only) {
        /* One benchmark, untimed, for an instruction count:
         * valgrind --tool=callgrind --toggle-collect=fmi2SetReal ./fmi_overhead ... NAME REPS */
        for (int i = 0; i <= n; i++) {
            Bench *b = i < n ? &calls[i] : &loop;
            if (strcmp(b->name, only) != 0) continue;
            if (b->prepare) b->prepare(b);
            b->run(b, reps);
            printf("ran %s %d times\n", only, reps);
            return 0;
        }
        fprintf(stderr, "no benchmark named \"%s\"\n", only);
        return 1;
    }
    for (int i = 0; i < n; i++) {
        if (quick) calls[i].batch = 10;
        measure(&calls[i], quick ? 1 : 20, quick ? 3 : 1000);
    }
    restart(&plant);
    restart(&ctrl);
    if (quick) loop.batch = 10;
    /* 20 warm-up seconds, then 5 runs of the 60 s scenario. */
    measure(&loop, quick ? 1 : 400, quick ? 3 : 6000);

    fmi.free_instance(plant.c);
    fmi.free_instance(ctrl.c);
    dlclose(lib);
    printf("all calls returned fmi2OK\n");
    return 0;
}
