/* A stand-in for libcrf_controller.a with the crf.h functions the firmware calls: a PD law on
 * q_d = 0. It exercises the link, the UART and the framing without the Rust library
 * (`make CONTROLLER=stub`); its e1 is not the AFTC's, so crf-pil's comparison fails with it. */
#include <string.h>

#include "crf.h"

struct CrfController {
    int sampled;
};

static struct CrfController the_controller;

CrfStatus crf_controller_default_params(struct CrfControllerParams *out) {
    memset(out, 0, sizeof *out);
    return CRF_OK;
}

CrfStatus crf_controller_create(const struct CrfControllerParams *params,
                                struct CrfController **out) {
    (void)params;
    the_controller.sampled = 0;
    *out = &the_controller;
    return CRF_OK;
}

void crf_controller_free(struct CrfController *c) { (void)c; }

CrfStatus crf_controller_sample(struct CrfController *c, double t_k, const double *q,
                                const double *q_dot, double *u_f, struct CrfDiagnostics *diag) {
    memset(diag, 0, sizeof *diag);
    diag->t = t_k;
    for (int j = 0; j < 2; j++) {
        diag->e1[j] = q[j];
        u_f[j] = -10.0 * q[j] - 1.0 * q_dot[j];
    }
    c->sampled = 1;
    return CRF_OK;
}

CrfStatus crf_controller_advance(struct CrfController *c, double h) {
    (void)h;
    if (!c->sampled) {
        return CRF_ERR_NOT_SAMPLED;
    }
    c->sampled = 0;
    return CRF_OK;
}

const char *crf_controller_last_error(const struct CrfController *c) {
    (void)c;
    return "";
}

const char *crf_last_error(void) { return ""; }

const char *crf_version(void) { return "stub"; }
