/* The waves a scalar mode sources, integrated after the mode from its recorded source
 * (include/chain/perturbations_gw.h; the equation and its source: doc/vfdm-gravitational-waves.md).
 *
 * Why its own integration: inside the horizon the wave oscillates at k while the scalar mode changes on
 * the expansion's time; the stiff solver of the scalar mode takes steps long against 1/k there and damps
 * the wave, its absolute tolerance (set by delta_cdm) is far above a wave of O(sigma/H), and two more
 * variables in its system change its steps and so the scalar P(k). Here the source S is splined through
 * the scalar mode's accepted steps (which resolve it: S is made of variables the solver controls), and
 * the wave equation, which is not stiff, is integrated by Dormand-Prince 5(4) for u = a H,
 *   u'' + (k^2 - a''/a) u = a S,   a''/a = conf_H' + conf_H^2,
 * whose free wave keeps its size inside the horizon (H's falls as 1/a: with a fixed absolute tolerance
 * the late wave drifted, by 13x in energy at k = 0.05/Mpc), in units of the wave's size,
 * max |a S| min(tau^2, 1/k^2) (the driven solution outside and inside the horizon).
 *
 * The free-streaming species (massless and massive neutrinos: every species with a tensor perturbation but
 * the photons, which are tightly coupled while the waves are made) respond to the wave as to a primordial
 * one, and their stress damps it (Weinberg 2004): their tensor hierarchies (species_pt.tensor_*, driven by
 * H') are integrated with u, their stress added to S, until k tau = ur_fluid_trigger_tau_over_tau_k, where
 * the tensor modes drop them too (perturbations_tensor.c); tensor method = photons drops them here as there.
 * The photons' own tensor stress is left out.
 *
 * The hand-over. Once k tau >> 1 and the source changes only on the expansion's time scale, the wave is
 * u = a S/k^2 (the driven part, O((k tau)^-2) corrections) + a free wave u_f = a H_f with
 * u_f'' + (k^2 - a''/a) u_f = 0, and I = u_f'^2 + k^2 u_f^2 changes by O(a''/(a k^2)) = O((k tau)^-2): it is
 * carried to today unchanged (WKB), where (a_0 = 1) the free wave's H'^2 + k^2 H^2 = I up to
 * O(conf_H_0^2/k^2). A source that changes slowly excites no free wave (adiabatic theorem), so the
 * hand-over loses only what the source would do later at its own time scale: nothing is lost when it
 * has died, and for the vector field the time its oscillation is cut off (species_pt.gw_source_smooth_from)
 * is the latest time its source can still change fast. */
#include "perturbations_gw.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ode.h"
#include "perturbations_table.h"
#include "spline.h"

enum { GW_S, GW_CONF_H, GW_LN_A, GW_N_COL };

static int by_tau(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int pt_gw_record_alloc(struct pt_gw_record *r, const struct perturbations *pt, const struct background *ba,
                       vf_err *err) {
  memset(r, 0, sizeof *r);
  r->cap = 1024;
  VF_ALLOC(err, r->x, r->cap);
  VF_ALLOC(err, r->y, (size_t)r->cap * GW_N_COL);
  VF_ALLOC(err, r->d2y, (size_t)r->cap * GW_N_COL);
  r->n_y = 2;
  for (int s = 0; s < ba->n_species; s++) {
    const struct species_pt *spt = ba->type[s]->pt;
    r->offset[s] = -1;
    if (s == ba->index_g || spt == NULL || spt->tensor_n_vars == NULL || pt->pr.tensor_method == PT_TENSOR_PHOTONS)
      continue;
    r->offset[s] = r->n_y;
    r->n_y += spt->tensor_n_vars(ba, s, &pt->pr);
  }
  VF_ALLOC(err, r->y_ini, r->n_y);
  r->drv = ode_driver_alloc(&ode_dopri5, r->n_y, err);
  VF_CHECK(err, r->drv != NULL, "cannot allocate the integrator of the sourced waves");
  return VF_OK;
}

void pt_gw_record_free(struct pt_gw_record *r) {
  free(r->x);
  free(r->y);
  free(r->d2y);
  free(r->y_ini);
  if (r->drv != NULL) ode_driver_free(r->drv);
  memset(r, 0, sizeof *r);
}

void pt_gw_record_reset(struct pt_gw_record *r) {
  r->n = 0;
  r->splined = 0;
  r->H_size = 0;
}

int pt_gw_record_add(struct pt_gw_record *r, double tau, double S, double conf_H, double a, vf_err *err) {
  VF_CHECK(err, isfinite(S), "the source of the sourced waves is %g at tau = %g Mpc", S, tau);
  if (r->n == r->cap) {
    int cap = 2 * r->cap;
    double *x = realloc(r->x, sizeof(double) * cap), *y = x ? realloc(r->y, sizeof(double) * cap * GW_N_COL) : NULL;
    if (x) r->x = x;
    if (y) r->y = y;
    double *d2y = y ? realloc(r->d2y, sizeof(double) * cap * GW_N_COL) : NULL;
    if (d2y) r->d2y = d2y;
    VF_CHECK(err, d2y != NULL, "out of memory for the source of the sourced waves (%d times)", r->n);
    r->cap = cap;
  }
  r->x[r->n] = tau;
  double *row = r->y + (size_t)r->n * GW_N_COL;
  row[GW_S] = S;
  row[GW_CONF_H] = conf_H;
  row[GW_LN_A] = log(a);
  r->n++;
  return VF_OK;
}

/* by tau, once each (the steps' and the dense outputs' times arrive interleaved) */
static int record_sort(struct pt_gw_record *r, vf_err *err) {
  int sorted = 1;
  for (int i = 1; i < r->n && sorted; i++) sorted = r->x[i] > r->x[i - 1];
  if (sorted) return VF_OK;
  double *row;
  VF_ALLOC(err, row, (size_t)r->n * (GW_N_COL + 1));
  for (int i = 0; i < r->n; i++) {
    row[(size_t)i * (GW_N_COL + 1)] = r->x[i];
    memcpy(row + (size_t)i * (GW_N_COL + 1) + 1, r->y + (size_t)i * GW_N_COL, sizeof(double) * GW_N_COL);
  }
  qsort(row, (size_t)r->n, sizeof(double) * (GW_N_COL + 1), by_tau);
  int n = 0;
  for (int i = 0; i < r->n; i++) {
    const double *p = row + (size_t)i * (GW_N_COL + 1);
    if (n > 0 && p[0] <= r->x[n - 1]) continue;
    r->x[n] = p[0];
    memcpy(r->y + (size_t)n * GW_N_COL, p + 1, sizeof(double) * GW_N_COL);
    n++;
  }
  r->n = n;
  free(row);
  return VF_OK;
}

double pt_gw_tau_wkb(const struct perturbations *pt, double k, double tau_smooth) {
  return fmax(pt->pr.gw_wkb_k_tau / k, tau_smooth);
}

struct wave {
  const struct pt_gw_record *r;
  const struct perturbations *pt;
  double k2, inv_scale;
  int hint, hint_table;
  struct pt_mode m; /* the free-streaming species' view of the wave (m.ap.ufa_ur: dropped) */
};

/* (u, u', the free-streaming species' tensor hierarchies) / scale */
static int wave_rhs(double tau, const double *y, double *dy, void *params, vf_err *err) {
  struct wave *w = params;
  const struct pt_gw_record *r = w->r;
  double v[GW_N_COL], dv[GW_N_COL];
  VF_TRY(err, spline_eval_deriv(r->x, r->y, r->d2y, r->n, GW_N_COL, tau, v, dv, NULL, &w->hint, err));
  double a = exp(v[GW_LN_A]), app_over_a = dv[GW_CONF_H] + v[GW_CONF_H] * v[GW_CONF_H], stress = 0;
  for (int i = 2; i < r->n_y; i++) dy[i] = 0;
  if (r->n_y > 2 && !w->m.ap.ufa_ur) {
    struct pt_mode *m = &w->m;
    m->tau = tau;
    VF_TRY(err, pt_time_table_at(&w->pt->table, m->ba, tau, &m->bg, &m->tp, &w->hint_table, err));
    m->mt.gw = y[0] / a;
    m->mt.gw_prime = (y[1] - v[GW_CONF_H] * y[0]) / a;
    for (int s = 0; s < m->ba->n_species; s++) {
      if (r->offset[s] < 0) continue;
      const struct species_pt *spt = m->ba->type[s]->pt;
      spt->tensor_derivs(m, s, y + r->offset[s], dy + r->offset[s]);
      stress += spt->tensor_stress(m, s, y + r->offset[s]);
    }
  }
  dy[0] = y[1];
  dy[1] = a * (v[GW_S] * w->inv_scale + stress) - (w->k2 - app_over_a) * y[0];
  return VF_OK;
}

/* H, H' from u, u' at tau */
static int wave_H(const struct pt_gw_record *r, double tau, double u, double up, double *H, double *Hp, int *hint,
                  vf_err *err) {
  double v[GW_N_COL];
  VF_TRY(err, spline_eval(r->x, r->y, r->d2y, r->n, GW_N_COL, tau, v, hint, err));
  double a = exp(v[GW_LN_A]);
  *H = u / a;
  *Hp = (up - v[GW_CONF_H] * u) / a;
  return VF_OK;
}

/* The history's last two columns at its rows from index j0 on, after the hand-over at tau_h: the free wave
 * u_f from (u_h, u'_h) there, plus the driven part S/k^2. */
static int history_after(const struct pt_gw_record *r, struct pt_history *hist, int j0, double k, double tau_h,
                         double u_h, double up_h, vf_err *err) {
  int hint = 0;
  for (int j = j0; j < hist->n_rows; j++) {
    double *row = hist->row + (size_t)j * hist->n_col, v[GW_N_COL], dv[GW_N_COL];
    VF_TRY(err, spline_eval_deriv(r->x, r->y, r->d2y, r->n, GW_N_COL, row[0], v, dv, NULL, &hint, err));
    double phase = k * (row[0] - tau_h), c = cos(phase), s = sin(phase);
    double u = u_h * c + up_h / k * s, up = -k * u_h * s + up_h * c, a = exp(v[GW_LN_A]);
    row[hist->n_col - 2] = u / a + v[GW_S] / (k * k);
    row[hist->n_col - 1] = (up - v[GW_CONF_H] * u) / a + dv[GW_S] / (k * k);
  }
  return VF_OK;
}

int pt_gw_solve(struct perturbations *pt, const struct background *ba, struct pt_gw_record *r, int ia, int ik,
                double tau_smooth, struct pt_history *hist, vf_err *err) {
  const double k = pt->k[ik], k2 = k * k;
  const size_t at = (size_t)ia * pt->n_k + ik;
  VF_TRY(err, record_sort(r, err));
  VF_CHECK(err, r->n >= 4, "sourced waves: mode k = %g 1/Mpc has %d recorded times", k, r->n);
  const double tau_end = r->x[r->n - 1], tau_h = fmin(pt_gw_tau_wkb(pt, k, tau_smooth), tau_end);
  /* handed over before today, or integrated to today: else the invariant is not yet one */
  VF_CHECK(err, tau_h < tau_end || k * tau_end >= pt->pr.gw_wkb_k_tau || tau_end >= pt->tau_0 * (1. - 1e-9),
           "output = gw: mode k = %g 1/Mpc ends at tau = %g Mpc (k tau = %g) before today and before its hand-over "
           "(gw_wkb_k_tau = %g): add 0 to z_pk", k, tau_end, k * tau_end, pt->pr.gw_wkb_k_tau);
  pt->gw_tau_wkb[at] = tau_h;
  double scale = 0;
  for (int i = 0; i < r->n; i++) {
    const double *row = r->y + (size_t)i * GW_N_COL;
    scale = fmax(scale, fabs(exp(row[GW_LN_A]) * row[GW_S]) * fmin(r->x[i] * r->x[i], 1. / k2));
  }
  int n_before = 0;
  if (hist != NULL)
    while (n_before < hist->n_rows && hist->row[(size_t)n_before * hist->n_col] <= tau_h) n_before++;
  r->H_size = 0;
  for (int i = 0; i < r->n; i++) r->H_size = fmax(r->H_size, fabs(r->y[(size_t)i * GW_N_COL + GW_S]) * fmin(r->x[i] * r->x[i], 1. / k2));
  if (scale == 0) { /* nothing sourced (gamma_k = 0, no shear): exactly 0 */
    pt->gw_energy[at] = 0;
    for (int j = 0; hist != NULL && j < hist->n_rows; j++)
      hist->row[(size_t)j * hist->n_col + hist->n_col - 2] = hist->row[(size_t)j * hist->n_col + hist->n_col - 1] = 0;
    return VF_OK;
  }
  VF_TRY(err, spline_init(r->x, r->y, r->n, GW_N_COL, SPLINE_NOT_A_KNOT, r->d2y, err));
  r->splined = 1;
  struct wave w = {.r = r, .pt = pt, .k2 = k2, .inv_scale = 1. / scale};
  w.m.ba = ba;
  w.m.pr = &pt->pr;
  w.m.k = k;
  w.m.k2 = k2;
  struct ode_options opt = ode_default_options();
  opt.rtol = pt->pr.tol;
  opt.atol = pt->pr.tol * pt->pr.tol_perturbations_abs_over_rel;
  double *t_out = NULL, *y_out = NULL;
  if (n_before > 0) {
    VF_ALLOC(err, t_out, n_before);
    y_out = malloc(sizeof(double) * r->n_y * n_before);
    if (y_out == NULL) free(t_out);
    VF_CHECK(err, y_out != NULL, "out of memory for the sourced waves' history");
    for (int j = 0; j < n_before; j++) t_out[j] = hist->row[(size_t)j * hist->n_col];
  }
  double *y = r->y_ini;
  memset(y, 0, sizeof(double) * r->n_y);
  /* two pieces: with the free-streaming species, then without (from where the tensor modes drop them) */
  const double tau_fs = r->n_y > 2 ? fmin(fmax(pt->pr.ur_fluid_trigger_tau_over_tau_k / k, r->x[0]), tau_h) : r->x[0];
  int status = VF_OK, j0 = 0;
  for (int piece = 0; piece < 2 && status == VF_OK; piece++) {
    const double t_a = piece == 0 ? r->x[0] : tau_fs, t_b = piece == 0 ? tau_fs : tau_h;
    int j1 = j0;
    while (j1 < n_before && (piece == 1 || t_out[j1] <= tau_fs)) j1++;
    w.m.ap.ufa_ur = piece == 1;
    if (t_b > t_a)
      status = ode_driver_integrate(r->drv, r->n_y, wave_rhs, NULL, &w, t_a, t_b, y, &opt, j1 - j0,
                                    t_out != NULL ? t_out + j0 : NULL, y_out != NULL ? y_out + (size_t)j0 * r->n_y : NULL,
                                    NULL, NULL, err);
    else /* rows at the piece's single time */
      for (int j = j0; j < j1; j++) memcpy(y_out + (size_t)j * r->n_y, y, sizeof(double) * r->n_y);
    j0 = j1;
  }
  int hint = 0;
  for (int j = 0; status == VF_OK && j < n_before; j++) {
    double *row = hist->row + (size_t)j * hist->n_col;
    const double *yj = y_out + (size_t)j * r->n_y;
    status = wave_H(r, t_out[j], yj[0] * scale, yj[1] * scale, row + hist->n_col - 2, row + hist->n_col - 1, &hint, err);
  }
  free(t_out);
  free(y_out);
  VF_TRY(err, status);
  /* the free wave at the hand-over */
  double v[GW_N_COL], dv[GW_N_COL];
  hint = 0;
  VF_TRY(err, spline_eval_deriv(r->x, r->y, r->d2y, r->n, GW_N_COL, tau_h, v, dv, NULL, &hint, err));
  double a = exp(v[GW_LN_A]);
  double u = y[0] * scale - a * v[GW_S] / k2, up = y[1] * scale - a * (v[GW_CONF_H] * v[GW_S] + dv[GW_S]) / k2;
  pt->gw_energy[at] = up * up + k2 * u * u;
  if (hist != NULL) VF_TRY(err, history_after(r, hist, n_before, k, tau_h, u, up, err));
  return VF_OK;
}

int pt_gw_record_source(const struct pt_gw_record *r, double tau, double *S, int *hint, vf_err *err) {
  *S = 0;
  if (!r->splined || tau < r->x[0]) return VF_OK;
  if (tau >= r->x[r->n - 1]) {
    *S = r->y[(size_t)(r->n - 1) * GW_N_COL + GW_S];
    return VF_OK;
  }
  double v[GW_N_COL];
  VF_TRY(err, spline_eval(r->x, r->y, r->d2y, r->n, GW_N_COL, tau, v, hint, err));
  *S = v[GW_S];
  return VF_OK;
}

struct cl_drive {
  const struct pt_gw_record *r;
  double S_test; /* pt->gw_cl_test_source: this constant instead */
  int hint;
};

static int cl_drive_source(void *ctx, double tau, double *S, vf_err *err) {
  struct cl_drive *d = ctx;
  if (d->S_test != 0) {
    *S = d->S_test;
    return VF_OK;
  }
  return pt_gw_record_source(d->r, tau, S, &d->hint, err);
}

int pt_gw_cl_solve(struct perturbations *pt, const struct background *ba, const struct thermodynamics *th,
                   const struct pt_gw_record *r, struct pt_tensor_workspace *w, int ia, int ik, vf_err *err) {
  const struct perturbations *pt_t = pt->gw_cl_tensors;
  const double k = pt->k[ik];
  double *out = pt->gw_cl_sources + ((size_t)ia * pt->gw_cl_n_k + ik) * pt_t->n_tau_src * 2;
  struct cl_drive d = {.r = r, .S_test = pt->gw_cl_test_source ? -k * k / sqrt(2.) : 0};
  if (!r->splined && d.S_test == 0) { /* nothing sourced: exactly 0 */
    memset(out, 0, sizeof(double) * pt_t->n_tau_src * 2);
    return VF_OK;
  }
  const struct pt_tensor_drive drive = {cl_drive_source, &d, r->x[0], d.S_test != 0 ? 1. / sqrt(2.) : r->H_size};
  return pt_tensor_sourced_solve(pt_t, ba, th, w, k, &drive, out, err);
}
