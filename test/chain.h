/* The whole chain for the tests, through cosmology.c as ./class and classy run it: the reference
 * cosmology of ../shared/reference (with its recombination = RECFAST, while the default is HyRec), ini
 * text on top, optionally a precision file. */
#ifndef VF_TEST_CHAIN_H
#define VF_TEST_CHAIN_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cosmology.h"
#include "testlib.h"

#define CHAIN_COSMOLOGY                                                                            \
  "h = 0.6736\nT_cmb = 2.7255\nomega_b = 0.02237\nN_ur = 3.046\nYHe = 0.245\n"                     \
  "reio_parametrization = reio_camb\nz_reio = 7.67\nA_s = 2.1e-9\nn_s = 0.9649\nk_pivot = 0.05\n"   \
  "recombination = RECFAST\n"

/* Reads `text` (then `pre`) into ini (initialised here, freed by the caller) and c's input, not computed yet. */
static inline int chain_read(const char *text, const char *pre, struct ini *ini, struct cosmology *c, vf_err *err) {
  ini_init(ini);
  memset(c, 0, sizeof *c);
  vf_err_clear(err);
  int status = ini_load_string(ini, text, "<test>", err);
  if (status == VF_OK && pre != NULL) status = ini_load_file(ini, pre, err);
  if (status == VF_OK) status = cosmology_read(c, ini, NULL, err);
  return status;
}

/* chain_read, then c computed. */
static inline int chain_compute(const char *text, const char *pre, struct ini *ini, struct cosmology *c, vf_err *err) {
  int status = chain_read(text, pre, ini, c, err);
  if (status == VF_OK) status = cosmology_compute(c, err);
  return status;
}

/* chain_read with an ini of its own, kept in c->ini and released by chain_free: for a test that sets
 * members between reading and computing (cosmology_compute next). */
static inline int chain_read_own(const char *text, const char *pre, struct cosmology *c, vf_err *err) {
  struct ini *ini = malloc(sizeof *ini);
  if (ini == NULL) {
    memset(c, 0, sizeof *c);
    VF_FAIL(err, "out of memory");
  }
  int status = chain_read(text, pre, ini, c, err);
  c->ini = ini;
  return status;
}

/* The same computed. */
static inline int chain_compute_own(const char *text, const char *pre, struct cosmology *c, vf_err *err) {
  int status = chain_read_own(text, pre, c, err);
  if (status == VF_OK) status = cosmology_compute(c, err);
  return status;
}

static inline void chain_free(struct cosmology *c) {
  struct ini *ini = c->ini;
  cosmology_free(c);
  if (ini != NULL) {
    ini_free(ini);
    free(ini);
  }
  c->ini = NULL;
}

/* chain_compute_own for a test: a failure is a failed CHECK that names the input and its reason, and
 * frees c (chain_free may be called again); returns 1 when c holds a computed chain. */
static inline int chain_run(const char *text, struct cosmology *c) {
  vf_err err;
  if (chain_compute_own(text, NULL, c, &err) == VF_OK) return 1;
  char reason[1024];
  vf_err_reason(&err, reason, sizeof reason);
  CHECK(0, "chain failed for\n%s: %s", text, reason);
  chain_free(c);
  return 0;
}

/* chain_run on the reference cosmology with `extra` on top */
static inline int chain_run_ref(const char *extra, struct cosmology *c) {
  char text[8192];
  snprintf(text, sizeof text, "%s%s", CHAIN_COSMOLOGY, extra);
  return chain_run(text, c);
}

/* The first k_output history at angle index `angle` (NULL if none), a column's index in it (-1 if absent) */
static inline const struct pt_history *chain_history(const struct cosmology *r, int angle) {
  for (int i = 0; i < r->pt.n_history; i++)
    if (r->pt.history[i].index_angle == angle) return &r->pt.history[i];
  return NULL;
}

static inline int history_column(const struct pt_history *h, const char *name) {
  for (int c = 0; h != NULL && c < h->n_col; c++)
    if (strcmp(h->col_name[c], name) == 0) return c;
  return -1;
}

/* Column `name` of history h at scale factor a, linear in ln a between rows; with over_a, name/a is
 * interpolated and multiplied back (for a mode that grows as a). NAN where h, the column or a is absent. */
static inline double history_at(const struct pt_history *h, const char *name, double a, int over_a) {
  int ca = history_column(h, "a"), cx = history_column(h, name);
  if (ca < 0 || cx < 0) return NAN;
  for (int j = 0; j + 1 < h->n_rows; j++) {
    const double *r0 = h->row + (size_t)j * h->n_col, *r1 = r0 + h->n_col;
    if (r0[ca] <= a && a <= r1[ca]) {
      double u = log(a / r0[ca]) / log(r1[ca] / r0[ca]);
      if (over_a) return a * ((1 - u) * r0[cx] / r0[ca] + u * r1[cx] / r1[ca]);
      return (1 - u) * r0[cx] + u * r1[cx];
    }
  }
  return NAN;
}

/* The index of the species `name` in r's background, -1 if absent */
static inline int chain_species_index(const struct cosmology *r, const char *name) {
  for (int is = 0; is < r->ba.n_species; is++)
    if (strcmp(r->ba.type[is]->name, name) == 0) return is;
  return -1;
}

/* The vector field's sigma_A / conf_H at a; NAN without a field */
static inline double chain_vf_shear_over_H(const struct cosmology *r, double a) {
  struct bg_point pt;
  vf_err err;
  int is = chain_species_index(r, "vf");
  if (is < 0 || background_at_loga(&r->ba, log(a), &pt, &err) != VF_OK) return NAN;
  return r->ba.type[is]->metric_shear(r->ba.data[is], &r->ba, &pt, pt.var + r->ba.var_offset[is]) / pt.conf_H;
}

#endif
