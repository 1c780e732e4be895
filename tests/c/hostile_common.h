/* What the two hostile hosts (tests/c/hostile.c for FMI 2.0, tests/c/hostile_fmi3.c for FMI 3.0)
 * share: the failure counter and CHECK, and the value references the test passes as
 * "<model>.<name>=vr" and "<model>.outputs=vr,vr,..." (read from each FMU's modelDescription.xml
 * by tests/python/test_hostile.py). */
#ifndef CRF_TEST_HOSTILE_COMMON_H
#define CRF_TEST_HOSTILE_COMMON_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int failures = 0;
#define CHECK(cond, ...)                                                      \
    do {                                                                      \
        if (!(cond)) {                                                        \
            failures++;                                                       \
            printf("FAIL %s:%d: %s: ", __func__, __LINE__, #cond);            \
            printf(__VA_ARGS__);                                              \
            printf("\n");                                                     \
        }                                                                     \
    } while (0)

static int n_vrs = 0;
static char **vr_args;

static unsigned int vr_of(const char *model, const char *name) {
    char key[256];
    snprintf(key, sizeof key, "%s.%s=", model, name);
    for (int i = 0; i < n_vrs; i++)
        if (strncmp(vr_args[i], key, strlen(key)) == 0)
            return (unsigned int)strtoul(vr_args[i] + strlen(key), NULL, 10);
    fprintf(stderr, "no value reference for %s\n", key);
    exit(100);
}

/* All floating-point outputs of the model, from the argument "<model>.outputs=vr,vr,...". */
static size_t outputs_of(const char *model, unsigned int *out, size_t cap) {
    char key[64];
    snprintf(key, sizeof key, "%s.outputs=", model);
    for (int i = 0; i < n_vrs; i++) {
        if (strncmp(vr_args[i], key, strlen(key)) != 0) continue;
        size_t n = 0;
        const char *p = vr_args[i] + strlen(key);
        while (*p && n < cap) {
            char *end;
            out[n++] = (unsigned int)strtoul(p, &end, 10);
            p = *end == ',' ? end + 1 : end;
        }
        return n;
    }
    fprintf(stderr, "no %s\n", key);
    exit(100);
}

#endif
