/*
 * Runs one co-simulation FMU (FMI 2.0 or 3.0) through FMI Library (modelon-community/fmi-library),
 * the import library of PyFMI: unpack and parse with fmi_import_context, load the binary, instantiate,
 * initialise, step over the FMU's default experiment (0 to 60 s at 1 ms when it has none), terminate.
 *
 *   fmil_run FMU [--outputs N]
 *
 * Prints the interfaces the model description declares and, when it declares Model Exchange, the
 * continuous states FMI Library found (the variables its derivatives are of); then the experiment,
 * the number of steps and the final values of the first N (default 6) Float64 outputs. Exit status: 0 when every call returned OK and FMI Library logged no warning or error
 * (from the parse, the binary's loading or the FMU's own log); 1 otherwise, with the reason on
 * stderr; 2 on a usage error. Built by scripts/reference-tools.sh against the library it builds.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <fmilib.h>

static int g_warnings;
static int g_errors;
static const char *g_stage = "setup";

static void logger(jm_callbacks *c, jm_string module, jm_log_level_enu_t level, jm_string message)
{
    (void)c;
    if (level <= jm_log_level_error) {
        g_errors++;
    } else if (level == jm_log_level_warning) {
        g_warnings++;
    } else {
        return;
    }
    fprintf(stderr, "fmil_run: FMIL %s during %s [%s]: %s\n", jm_log_level_to_string(level), g_stage,
            module, message);
}

static int fail(const char *what, int status)
{
    fprintf(stderr, "fmil_run: %s returned status %d (not OK)\n", what, status);
    return 1;
}

struct experiment {
    double start, stop, step;
    int from_model;
};

static void pick_experiment(struct experiment *e, int has_start, double start, int has_stop, double stop,
                            int has_step, double step)
{
    e->start = has_start ? start : 0.0;
    e->stop = has_stop ? stop : 60.0;
    e->step = has_step ? step : 1e-3;
    e->from_model = has_start || has_stop || has_step;
}

static void print_experiment(const char *version, const char *model, const struct experiment *e)
{
    printf("fmil_run: FMI %s %s, %s %g..%g s, step %g s\n", version, model,
           e->from_model ? "default experiment" : "no default experiment, using", e->start, e->stop,
           e->step);
}

/* Number of communication steps from start to stop: the step count is computed once, the
 * communication point as start + k * step, so no time drift accumulates over 60 000 steps. */
static long step_count(const struct experiment *e)
{
    double n = (e->stop - e->start) / e->step;
    long k = (long)(n + 0.5);
    return k;
}

static int run_fmi2(fmi_import_context_t *ctx, const char *dir, int n_print)
{
    int rc = 1;
    fmi2_status_t st;
    g_stage = "parse";
    fmi2_import_t *fmu = fmi2_import_parse_xml(ctx, dir, NULL);
    if (!fmu) {
        fprintf(stderr, "fmil_run: fmi2_import_parse_xml failed\n");
        return 1;
    }
    fmi2_fmu_kind_enu_t kind = fmi2_import_get_fmu_kind(fmu);
    if (!(kind & fmi2_fmu_kind_cs)) {
        fprintf(stderr, "fmil_run: not a co-simulation FMU\n");
        fmi2_import_free(fmu);
        return 1;
    }
    printf("fmil_run: interfaces %s\n", fmi2_fmu_kind_to_string(kind));
    if (kind & fmi2_fmu_kind_me) {
        fmi2_import_variable_list_t *ders = fmi2_import_get_derivatives_list(fmu);
        size_t n_der = ders ? fmi2_import_get_variable_list_size(ders) : 0;
        printf("fmil_run: Model Exchange: %zu continuous state(s), %zu event indicator(s):", n_der,
               fmi2_import_get_number_of_event_indicators(fmu));
        for (size_t i = 0; i < n_der; i++) {
            fmi2_import_real_variable_t *d =
                fmi2_import_get_variable_as_real(fmi2_import_get_variable(ders, i));
            fmi2_import_real_variable_t *x = d ? fmi2_import_get_real_variable_derivative_of(d) : NULL;
            printf(" %s", x ? fmi2_import_get_variable_name((fmi2_import_variable_t *)x) : "(none)");
        }
        printf("\n");
        if (ders) {
            fmi2_import_free_variable_list(ders);
        }
    }
    struct experiment e;
    pick_experiment(&e, fmi2_import_get_default_experiment_has_start(fmu),
                    fmi2_import_get_default_experiment_start(fmu),
                    fmi2_import_get_default_experiment_has_stop(fmu),
                    fmi2_import_get_default_experiment_stop(fmu),
                    fmi2_import_get_default_experiment_has_step(fmu),
                    fmi2_import_get_default_experiment_step(fmu));
    print_experiment("2.0", fmi2_import_get_model_name(fmu), &e);

    g_stage = "load";
    if (fmi2_import_create_dllfmu(fmu, fmi2_fmu_kind_cs, NULL) != jm_status_success) {
        fprintf(stderr, "fmil_run: fmi2_import_create_dllfmu failed\n");
        fmi2_import_free(fmu);
        return 1;
    }
    g_stage = "simulation";
    if (fmi2_import_instantiate(fmu, "fmil_run", fmi2_cosimulation, NULL, fmi2_false) !=
        jm_status_success) {
        fprintf(stderr, "fmil_run: fmi2_import_instantiate failed\n");
        goto destroy;
    }
    st = fmi2_import_setup_experiment(fmu, fmi2_false, 0.0, e.start, fmi2_true, e.stop);
    if (st != fmi2_status_ok) {
        rc = fail("fmi2SetupExperiment", st);
        goto free_instance;
    }
    st = fmi2_import_enter_initialization_mode(fmu);
    if (st != fmi2_status_ok) {
        rc = fail("fmi2EnterInitializationMode", st);
        goto free_instance;
    }
    st = fmi2_import_exit_initialization_mode(fmu);
    if (st != fmi2_status_ok) {
        rc = fail("fmi2ExitInitializationMode", st);
        goto free_instance;
    }
    long n = step_count(&e);
    long k;
    for (k = 0; k < n; k++) {
        st = fmi2_import_do_step(fmu, e.start + (double)k * e.step, e.step, fmi2_true);
        if (st != fmi2_status_ok) {
            fprintf(stderr, "fmil_run: at t = %.17g: ", e.start + (double)k * e.step);
            rc = fail("fmi2DoStep", st);
            goto terminate;
        }
    }
    printf("fmil_run: %ld steps to t = %.17g s\n", n, e.start + (double)n * e.step);

    fmi2_import_variable_list_t *outs = fmi2_import_get_outputs_list(fmu);
    size_t n_out = outs ? fmi2_import_get_variable_list_size(outs) : 0;
    int printed = 0;
    for (size_t i = 0; i < n_out && printed < n_print; i++) {
        fmi2_import_variable_t *v = fmi2_import_get_variable(outs, i);
        if (fmi2_import_get_variable_base_type(v) != fmi2_base_type_real) {
            continue;
        }
        fmi2_value_reference_t vr = fmi2_import_get_variable_vr(v);
        fmi2_real_t x;
        st = fmi2_import_get_real(fmu, &vr, 1, &x);
        if (st != fmi2_status_ok) {
            fprintf(stderr, "fmil_run: %s: ", fmi2_import_get_variable_name(v));
            rc = fail("fmi2GetReal", st);
            fmi2_import_free_variable_list(outs);
            goto terminate;
        }
        printf("fmil_run: %s = %.17g\n", fmi2_import_get_variable_name(v), x);
        printed++;
    }
    if (outs) {
        fmi2_import_free_variable_list(outs);
    }
    rc = 0;
terminate:
    st = fmi2_import_terminate(fmu);
    if (st != fmi2_status_ok) {
        rc = fail("fmi2Terminate", st);
    }
free_instance:
    fmi2_import_free_instance(fmu);
destroy:
    fmi2_import_destroy_dllfmu(fmu);
    fmi2_import_free(fmu);
    return rc;
}

static int run_fmi3(fmi_import_context_t *ctx, const char *dir, int n_print)
{
    int rc = 1;
    fmi3_status_t st;
    g_stage = "parse";
    fmi3_import_t *fmu = fmi3_import_parse_xml(ctx, dir, NULL);
    if (!fmu) {
        fprintf(stderr, "fmil_run: fmi3_import_parse_xml failed\n");
        return 1;
    }
    fmi3_fmu_kind_enu_t kind = fmi3_import_get_fmu_kind(fmu);
    if (!(kind & fmi3_fmu_kind_cs)) {
        fprintf(stderr, "fmil_run: not a co-simulation FMU\n");
        fmi3_import_free(fmu);
        return 1;
    }
    printf("fmil_run: interfaces %s\n", fmi3_fmu_kind_to_string(kind));
    if (kind & fmi3_fmu_kind_me) {
        fmi3_import_variable_list_t *ders = fmi3_import_get_continuous_state_derivatives_list(fmu);
        size_t n_der = ders ? fmi3_import_get_variable_list_size(ders) : 0;
        printf("fmil_run: Model Exchange: %zu continuous state(s):", n_der);
        for (size_t i = 0; i < n_der; i++) {
            fmi3_import_float64_variable_t *d =
                fmi3_import_get_variable_as_float64(fmi3_import_get_variable(ders, i));
            fmi3_import_float64_variable_t *x = d ? fmi3_import_get_float64_variable_derivative_of(d) : NULL;
            printf(" %s", x ? fmi3_import_get_variable_name((fmi3_import_variable_t *)x) : "(none)");
        }
        printf("\n");
        if (ders) {
            fmi3_import_free_variable_list(ders);
        }
    }
    struct experiment e;
    pick_experiment(&e, fmi3_import_get_default_experiment_has_start(fmu),
                    fmi3_import_get_default_experiment_start(fmu),
                    fmi3_import_get_default_experiment_has_stop(fmu),
                    fmi3_import_get_default_experiment_stop(fmu),
                    fmi3_import_get_default_experiment_has_step_size(fmu),
                    fmi3_import_get_default_experiment_step_size(fmu));
    print_experiment("3.0", fmi3_import_get_model_name(fmu), &e);

    g_stage = "load";
    if (fmi3_import_create_dllfmu(fmu, fmi3_fmu_kind_cs, NULL, NULL) != jm_status_success) {
        fprintf(stderr, "fmil_run: fmi3_import_create_dllfmu failed\n");
        fmi3_import_free(fmu);
        return 1;
    }
    g_stage = "simulation";
    if (fmi3_import_instantiate_co_simulation(fmu, "fmil_run", NULL, fmi3_false, fmi3_false, fmi3_false,
                                              fmi3_false, NULL, 0, NULL) != jm_status_success) {
        fprintf(stderr, "fmil_run: fmi3_import_instantiate_co_simulation failed\n");
        goto destroy;
    }
    st = fmi3_import_enter_initialization_mode(fmu, fmi3_false, 0.0, e.start, fmi3_true, e.stop);
    if (st != fmi3_status_ok) {
        rc = fail("fmi3EnterInitializationMode", st);
        goto free_instance;
    }
    st = fmi3_import_exit_initialization_mode(fmu);
    if (st != fmi3_status_ok) {
        rc = fail("fmi3ExitInitializationMode", st);
        goto free_instance;
    }
    long n = step_count(&e);
    long k;
    for (k = 0; k < n; k++) {
        fmi3_boolean_t event_needed = fmi3_false, terminate = fmi3_false, early = fmi3_false;
        fmi3_float64_t last = 0.0;
        double t = e.start + (double)k * e.step;
        st = fmi3_import_do_step(fmu, t, e.step, fmi3_true, &event_needed, &terminate, &early, &last);
        if (st != fmi3_status_ok) {
            fprintf(stderr, "fmil_run: at t = %.17g: ", t);
            rc = fail("fmi3DoStep", st);
            goto terminate;
        }
        if (terminate) {
            fprintf(stderr, "fmil_run: fmi3DoStep asked to terminate at t = %.17g\n", t);
            goto terminate;
        }
    }
    printf("fmil_run: %ld steps to t = %.17g s\n", n, e.start + (double)n * e.step);

    fmi3_import_variable_list_t *outs = fmi3_import_get_outputs_list(fmu);
    size_t n_out = outs ? fmi3_import_get_variable_list_size(outs) : 0;
    int printed = 0;
    for (size_t i = 0; i < n_out && printed < n_print; i++) {
        fmi3_import_variable_t *v = fmi3_import_get_variable(outs, i);
        if (fmi3_import_get_variable_base_type(v) != fmi3_base_type_float64 ||
            fmi3_import_variable_is_array(v)) {
            continue;
        }
        fmi3_value_reference_t vr = fmi3_import_get_variable_vr(v);
        fmi3_float64_t x;
        st = fmi3_import_get_float64(fmu, &vr, 1, &x, 1);
        if (st != fmi3_status_ok) {
            fprintf(stderr, "fmil_run: %s: ", fmi3_import_get_variable_name(v));
            rc = fail("fmi3GetFloat64", st);
            fmi3_import_free_variable_list(outs);
            goto terminate;
        }
        printf("fmil_run: %s = %.17g\n", fmi3_import_get_variable_name(v), x);
        printed++;
    }
    if (outs) {
        fmi3_import_free_variable_list(outs);
    }
    rc = 0;
terminate:
    st = fmi3_import_terminate(fmu);
    if (st != fmi3_status_ok) {
        rc = fail("fmi3Terminate", st);
    }
free_instance:
    fmi3_import_free_instance(fmu);
destroy:
    fmi3_import_destroy_dllfmu(fmu);
    fmi3_import_free(fmu);
    return rc;
}

int main(int argc, char **argv)
{
    const char *path = NULL;
    int n_print = 6;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--outputs") == 0 && i + 1 < argc) {
            n_print = atoi(argv[++i]);
        } else if (!path && argv[i][0] != '-') {
            path = argv[i];
        } else {
            path = NULL;
            break;
        }
    }
    if (!path) {
        fprintf(stderr, "usage: %s FMU [--outputs N]\n", argv[0]);
        return 2;
    }

    jm_callbacks cb;
    cb.malloc = malloc;
    cb.calloc = calloc;
    cb.realloc = realloc;
    cb.free = free;
    cb.logger = logger;
    cb.log_level = jm_log_level_warning;
    cb.context = NULL;

    char *dir = fmi_import_mk_temp_dir(&cb, NULL, "fmil_run_");
    if (!dir) {
        fprintf(stderr, "fmil_run: cannot make a temporary directory\n");
        return 1;
    }
    fmi_import_context_t *ctx = fmi_import_allocate_context(&cb);
    int rc = 1;
    g_stage = "unpack";
    fmi_version_enu_t version = fmi_import_get_fmi_version(ctx, path, dir);
    if (version == fmi_version_2_0_enu) {
        rc = run_fmi2(ctx, dir, n_print);
    } else if (version == fmi_version_3_0_enu) {
        rc = run_fmi3(ctx, dir, n_print);
    } else {
        fprintf(stderr, "fmil_run: %s: not an FMI 2.0 or 3.0 FMU (%s)\n", path,
                fmi_version_to_string(version));
    }
    fmi_import_free_context(ctx);
    g_stage = "cleanup";
    fmi_import_rmdir(&cb, dir);
    cb.free(dir);

    if (g_errors || g_warnings) {
        fprintf(stderr, "fmil_run: FMI Library logged %d error(s) and %d warning(s)\n", g_errors,
                g_warnings);
        rc = 1;
    }
    printf("fmil_run: %s\n", rc == 0 ? "OK" : "FAILED");
    return rc;
}
