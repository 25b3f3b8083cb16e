/* One perturbation mode (k, gamma_k): initial conditions, the Einstein equations, the
 * approximation switches, and the integration in conformal time with the stiff solver.
 *
 * The state vector is eta followed by the species' slices (layout in perturbations.c). In each
 * approximation regime only the active variables are handed to the solver (the frozen ones keep
 * their values), so the solver's system shrinks as the approximations switch on. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "constants.h"
#include "ode.h"
#include "perturbations_gw.h"
#include "perturbations_mode.h"
#include "photon_baryon.h"

enum { PT_N_CONSTRAINT_COLS = 7 }; /* einstein_residuals */

struct pt_mode_workspace {
  const struct perturbations *pt;
  const struct background *ba;
  struct pt_mode m;
  int hint;
  double tau_set;         /* the time m.bg and m.tp were set for (NAN: none) */
  double *y, *dy, *y_tmp; /* full state, its derivative, scratch (n_y each) */
  int *is_active, *map;   /* full mask; active index -> full index */
  int n_active;
  double *ya, *atol;      /* active state, its absolute tolerances */
  double *y_out;          /* active states at the output times (n_out * n_y) */
  struct ode_driver *drv;     /* stiff (ndf15) */
  struct ode_driver *drv_ex;  /* explicit (dopri5), for the pieces that are not stiff */
  struct pt_history *hist;
  double last_row_tau;
  int ic_mode;            /* the initial mode being integrated: 0 the adiabatic one, 1 + i the unit isocurvature
                             mode pt->ic_iso[i] (pt_mode_solve) */
  double *acc;            /* with isocurvature modes: the weighted sum of their samples and sources */
  int gw;                 /* output = gw: the source of the waves is recorded (perturbations_gw.h) */
  struct pt_gw_record gw_record;
  struct pt_tensor_workspace *gw_cl; /* gw_cl: the driven tensor modes' (pt->gw_cl_tensors's layout) */
  /* a piece's output times: the stage's (kind = their index) and, with gw, the times the waves' oscillating
   * source is read between the steps (kind = -1) */
  double *t_out;
  int *kind, cap_out;
  double *chk_y, *chk_dy; /* pt->history_constraints: a state off the solution and the tangent (einstein_residuals) */
};

/* the doubles one mode writes: its samples (which = 0) or its line-of-sight sources (1) */
static size_t mode_slice_size(const struct perturbations *pt, int which) {
  return which == 0 ? (pt->samples != NULL ? (size_t)pt->n_z * pt->sl.n : 0)
                    : (pt->sources != NULL ? (size_t)pt->n_tau_src * PT_N_SRC : 0);
}

int pt_workspace_alloc(const struct perturbations *pt, const struct background *ba, struct pt_mode_workspace **out,
                       vf_err *err) {
  struct pt_mode_workspace *w;
  VF_ALLOC(err, w, 1);
  *out = w;
  int n = pt->n_y;
  VF_ALLOC(err, w->y, n);
  VF_ALLOC(err, w->dy, n);
  VF_ALLOC(err, w->y_tmp, n);
  VF_ALLOC(err, w->is_active, n);
  VF_ALLOC(err, w->map, n);
  VF_ALLOC(err, w->ya, n);
  VF_ALLOC(err, w->atol, n);
  VF_ALLOC(err, w->y_out, (size_t)pt->n_out * n);
  if (pt->n_ic_iso > 0) VF_ALLOC(err, w->acc, (size_t)pt->n_comp * (mode_slice_size(pt, 0) + mode_slice_size(pt, 1)));
  w->cap_out = pt->n_out;
  VF_ALLOC(err, w->t_out, w->cap_out);
  VF_ALLOC(err, w->kind, w->cap_out);
  w->drv = ode_driver_alloc(&ode_ndf15, n, err);
  VF_CHECK(err, w->drv != NULL, "cannot allocate the stiff integrator for %d variables", n);
  w->drv_ex = ode_driver_alloc(&ode_dopri5, n, err);
  VF_CHECK(err, w->drv_ex != NULL, "cannot allocate the explicit integrator for %d variables", n);
  if (pt->history_constraints) {
    VF_ALLOC(err, w->chk_y, n);
    VF_ALLOC(err, w->chk_dy, n);
  }
  w->gw = pt->gw;
  if (w->gw) VF_TRY(err, pt_gw_record_alloc(&w->gw_record, pt, ba, err));
  if (w->gw && pt->gw_cl_n_k > 0) VF_TRY(err, pt_tensor_workspace_alloc(pt->gw_cl_tensors, &w->gw_cl, err));
  return VF_OK;
}

void pt_workspace_free(struct pt_mode_workspace *w) {
  if (w == NULL) return;
  free(w->y);
  free(w->dy);
  free(w->y_tmp);
  free(w->is_active);
  free(w->map);
  free(w->ya);
  free(w->atol);
  free(w->y_out);
  free(w->acc);
  free(w->t_out);
  free(w->kind);
  free(w->chk_y);
  free(w->chk_dy);
  if (w->drv != NULL) ode_driver_free(w->drv);
  if (w->drv_ex != NULL) ode_driver_free(w->drv_ex);
  pt_gw_record_free(&w->gw_record);
  pt_tensor_workspace_free(w->gw_cl);
  free(w);
}

/* ---- the equations ---- */

/* The background and thermodynamics at tau into w->m. The steppers call f many times at the same
 * time (Newton iterations, difference-quotient Jacobians): the last time's values are kept. */
static int set_time(struct pt_mode_workspace *w, double tau, vf_err *err) {
  if (tau == w->tau_set) return VF_OK;
  w->tau_set = NAN; /* until the new values are complete */
  w->m.tau = tau;
  VF_TRY(err, pt_time_table_at(&w->pt->table, w->ba, tau, &w->m.bg, &w->m.tp, &w->hint, err));
  for (int s = 0; s < w->ba->n_species; s++) {
    const struct species_pt *spt = w->ba->type[s]->pt;
    if (spt != NULL && spt->at_time != NULL) spt->at_time(&w->m, s, w->m.species_bg[s]);
  }
  w->tau_set = tau;
  return VF_OK;
}

/* One species' stress-energy perturbation (the fluids may read m->mt) and its term of eta' in the 0i
 * equation (species_pt.eta_prime). */
static void species_fluid(const struct pt_mode_workspace *w, int s, const double *y, struct pt_fluid *f,
                          double *eta_prime) {
  const struct pt_mode *m = &w->m;
  const struct species_pt *spt = w->ba->type[s]->pt;
  const double *ys = y + w->pt->offset[s];
  spt->fluid(m, s, ys, f);
  *eta_prime = spt->eta_prime != NULL ? spt->eta_prime(m, s, ys) : 1.5 * m->bg.a * m->bg.a * f->rho_plus_p_theta / m->k2;
}

/* The total of the species' fluids f (eta_prime_s their terms of eta'). The species that follow
 * the rest (species_pt.after_rest) are asked here, from y, once the others' sum is in m->rest. */
static void sum_fluids(struct pt_mode_workspace *w, const double *y, struct pt_fluid *f, double *eta_prime_s,
                       struct pt_fluid *tot, double *eta_prime) {
  struct pt_mode *m = &w->m;
  *tot = (struct pt_fluid){0, 0, 0, 0};
  *eta_prime = 0;
  double rho_plus_p = 0;
  for (int pass = 0; pass < 2; pass++) {
    for (int s = 0; s < w->ba->n_species; s++) {
      const struct species_pt *spt = w->ba->type[s]->pt;
      if (spt == NULL || spt->after_rest != pass) continue;
      if (pass == 1) species_fluid(w, s, y, &f[s], &eta_prime_s[s]);
      tot->delta_rho += f[s].delta_rho;
      tot->delta_p += f[s].delta_p;
      tot->rho_plus_p_theta += f[s].rho_plus_p_theta;
      tot->rho_plus_p_shear += f[s].rho_plus_p_shear;
      *eta_prime += eta_prime_s[s];
      rho_plus_p += m->bg.rho[s] + m->bg.p[s];
    }
    if (pass == 0) {
      m->rest = *tot;
      m->rest_rho_plus_p = rho_plus_p;
      m->rest_eta_prime = *eta_prime;
    }
  }
}

/* Einstein equations in the synchronous gauge, MB95 eqs. 21a-d with (8 pi G/3) rho:
 *   h' = 2 (k^2 eta + (3/2) a^2 delta_rho) / conf_H,   eta' = (3/2) a^2 (rho+p) theta / k^2
 *   (+ (3/2) sigma_par eta in a Bianchi I background, the VFDM paper's eq. einstein_0i_synch),
 *   h'' = -2 conf_H h' + 2 k^2 eta - 9 a^2 delta_p,
 *   alpha = (h' + 6 eta') / (2 k^2),   alpha' = -2 conf_H alpha + eta - (9/2) a^2 (rho+p) sigma / k^2. */
static void einstein(struct pt_mode *m, const struct pt_fluid *tot, double eta_prime) {
  double a2 = m->bg.a * m->bg.a, H = m->bg.conf_H;
  /* spatial curvature (Lesgourgues & Tram 2014, CLASS's form): k^2 eta becomes k^2 s_2^2 eta with
   * s_2^2 = 1 - 3K/k^2, and eta' = [(3/2) a^2 (rho+p) theta / k^2 + K h' / (2 k^2)] / s_2^2 */
  double K = m->ba->K, s2sq = 1. - 3. * K / m->k2;
  m->mt.h_prime = 2. * (m->k2 * s2sq * m->mt.eta + 1.5 * a2 * tot->delta_rho) / H;
  m->mt.eta_prime = K == 0 ? eta_prime : (eta_prime + 0.5 * K * m->mt.h_prime / m->k2) / s2sq;
  m->mt.k2_alpha = 0.5 * (m->mt.h_prime + 6. * m->mt.eta_prime);
  m->mt.alpha_prime = -2. * H * m->mt.k2_alpha / m->k2 + m->mt.eta - 4.5 * a2 * tot->rho_plus_p_shear / m->k2;
  m->mt.h_prime_prime = -2. * H * m->mt.h_prime + 2. * m->k2 * s2sq * m->mt.eta - 9. * a2 * tot->delta_p;
}

/* The metric at the current time from the state y. Under tight coupling, radiation streaming and
 * the species' own approximations some fluids depend on the metric (species_pt.fluid_uses_metric):
 * a first pass with h' = alpha = 0, then the final one with those fluids again. */
static void metric(struct pt_mode_workspace *w, const double *y, struct pt_fluid *tot) {
  struct pt_mode *m = &w->m;
  const struct background *ba = w->ba;
  m->mt = (struct pt_metric){0};
  m->mt.eta = y[w->pt->index_eta];
  struct pt_fluid f[BG_MAX_SPECIES];
  double eta_prime_s[BG_MAX_SPECIES], eta_prime;
  for (int s = 0; s < ba->n_species; s++)
    if (ba->type[s]->pt != NULL && !ba->type[s]->pt->after_rest) species_fluid(w, s, y, &f[s], &eta_prime_s[s]);
  sum_fluids(w, y, f, eta_prime_s, tot, &eta_prime);
  einstein(m, tot, eta_prime);
  int again = 0;
  for (int s = 0; s < ba->n_species; s++) {
    const struct species_pt *spt = ba->type[s]->pt;
    if (spt == NULL || spt->fluid_uses_metric == NULL || !spt->fluid_uses_metric(m, s)) continue;
    species_fluid(w, s, y, &f[s], &eta_prime_s[s]);
    again = 1;
  }
  if (again) {
    sum_fluids(w, y, f, eta_prime_s, tot, &eta_prime);
    einstein(m, tot, eta_prime);
  }
}

static int full_derivs(struct pt_mode_workspace *w, double tau, const double *y, double *dy, vf_err *err) {
  const struct background *ba = w->ba;
  const int *off = w->pt->offset;
  VF_TRY(err, set_time(w, tau, err));
  struct pt_fluid tot;
  metric(w, y, &tot);
  for (int s = 0; s < ba->n_species; s++) {
    const struct species_pt *spt = ba->type[s]->pt;
    if (spt == NULL) continue;
    VF_TRY(err, spt->derivs(&w->m, s, y + off[s], dy + off[s], err));
  }
  if (ba->index_g >= 0 && ba->index_b >= 0)
    thomson_coupling(&w->m, y + off[ba->index_g], y + off[ba->index_b], dy + off[ba->index_g],
                     dy + off[ba->index_b]);
  dy[w->pt->index_eta] = w->m.mt.eta_prime;
  return VF_OK;
}

static void expand(const struct pt_mode_workspace *w, const double *ya, double *y) {
  for (int i = 0; i < w->n_active; i++) y[w->map[i]] = ya[i];
}

/* Name of state variable i (full index). */
static void state_name(const struct pt_mode_workspace *w, int i, char *buf, size_t size) {
  const struct background *ba = w->ba;
  if (i == w->pt->index_eta) {
    snprintf(buf, size, "eta");
    return;
  }
  for (int s = ba->n_species - 1; s >= 0; s--)
    if (ba->type[s]->pt != NULL && i >= w->pt->offset[s]) {
      const struct species_pt *spt = ba->type[s]->pt;
      if (spt->var_name_of != NULL)
        spt->var_name_of(ba, s, i - w->pt->offset[s], buf, size);
      else
        spt->var_name(&w->pt->pr, i - w->pt->offset[s], buf, size);
      return;
    }
}

static int active_rhs(double tau, const double *ya, double *dya, void *params, vf_err *err) {
  struct pt_mode_workspace *w = params;
  expand(w, ya, w->y);
  VF_TRY(err, full_derivs(w, tau, w->y, w->dy, err));
  for (int i = 0; i < w->n_active; i++) {
    dya[i] = w->dy[w->map[i]];
    if (!isfinite(dya[i]) || !isfinite(ya[i])) {
      char name[64];
      state_name(w, w->map[i], name, sizeof name);
      VF_FAIL(err, "%s = %g has the derivative %g at tau = %g Mpc (z = %g)", name, ya[i], dya[i], tau,
              w->m.bg.z);
    }
  }
  return VF_OK;
}

/* Which variables the solver integrates in the current regime. */
static void build_active(struct pt_mode_workspace *w) {
  const struct background *ba = w->ba;
  const int *off = w->pt->offset;
  w->is_active[w->pt->index_eta] = 1;
  for (int s = 0; s < ba->n_species; s++)
    if (ba->type[s]->pt != NULL) ba->type[s]->pt->active(&w->m, w->is_active + off[s]);
  w->n_active = 0;
  for (int i = 0; i < w->pt->n_y; i++)
    if (w->is_active[i]) w->map[w->n_active++] = i;
}

/* ---- what is stored ---- */

/* The sampled quantities at the current time into out (pt->sl layout). */
static void transfer_row(struct pt_mode_workspace *w, const double *y, double *out) {
  const struct background *ba = w->ba;
  const struct pt_sample_layout *sl = &w->pt->sl;
  struct pt_mode *m = &w->m;
  struct pt_fluid tot;
  metric(w, y, &tot);
  double rho_m = 0, rho_plus_p_m = 0, delta_rho_m = 0, theta_m = 0, rho_all = 0, rho_plus_p_all = 0;
  double rho_cb = 0, rho_plus_p_cb = 0, delta_rho_cb = 0, theta_cb = 0; /* the cold species alone */
  for (int s = 0; s < ba->n_species; s++) {
    const struct species_pt *spt = ba->type[s]->pt;
    if (spt == NULL) continue;
    const double *ys = y + w->pt->offset[s];
    double delta, theta;
    spt->delta_theta(m, s, ys, &delta, &theta);
    out[sl->delta[s]] = delta;
    if (sl->theta[s] >= 0) out[sl->theta[s]] = theta;
    rho_all += m->bg.rho[s];
    rho_plus_p_all += m->bg.rho[s] + m->bg.p[s];
    if (ba->type[s]->kind != SPECIES_MATTER && ba->type[s]->kind != SPECIES_NONCOLD) continue;
    struct pt_fluid f;
    spt->fluid(m, s, ys, &f);
    rho_m += m->bg.rho[s];
    rho_plus_p_m += m->bg.rho[s] + m->bg.p[s];
    delta_rho_m += f.delta_rho;
    theta_m += f.rho_plus_p_theta;
    if (ba->type[s]->kind != SPECIES_MATTER) continue;
    rho_cb += m->bg.rho[s];
    rho_plus_p_cb += m->bg.rho[s] + m->bg.p[s];
    delta_rho_cb += f.delta_rho;
    theta_cb += f.rho_plus_p_theta;
  }
  theta_m /= rho_plus_p_m;
  theta_cb /= rho_plus_p_cb;
  /* gauge-invariant matter density contrast, as CLASS: delta_m + 3 conf_H theta_m / k^2 */
  out[sl->delta_m] = delta_rho_m / rho_m + 3. * m->bg.conf_H * theta_m / m->k2;
  out[sl->delta_cb] = delta_rho_cb / rho_cb + 3. * m->bg.conf_H * theta_cb / m->k2;
  out[sl->theta_m] = theta_m;
  out[sl->delta_tot] = tot.delta_rho / rho_all;
  out[sl->theta_tot] = tot.rho_plus_p_theta / rho_plus_p_all;
  double alpha = m->mt.k2_alpha / m->k2;
  out[sl->phi] = m->mt.eta - m->bg.conf_H * alpha; /* MB95 eq. 18 */
  out[sl->psi] = m->mt.alpha_prime + m->bg.conf_H * alpha;
  out[sl->alpha] = alpha;
}

/* The line-of-sight sources at the current time (perturbations.h, PT_SRC_*): the metric in the
 * Newtonian gauge and the photon-baryon fluid; g is the visibility function there. */
static void source_row(struct pt_mode_workspace *w, const double *y, double g, double *out) {
  const struct background *ba = w->ba;
  struct pt_mode *m = &w->m;
  struct pt_fluid tot;
  metric(w, y, &tot);
  const double H = m->bg.conf_H, alpha = m->mt.k2_alpha / m->k2;
  const double psi = m->mt.alpha_prime + H * alpha, phi = m->mt.eta - H * alpha;
  double delta_g, Pi;
  photon_cmb_moments(m, ba->index_g, y + w->pt->offset[ba->index_g], &delta_g, &Pi);
  double delta_b, theta_b;
  ba->type[ba->index_b]->pt->delta_theta(m, ba->index_b, y + w->pt->offset[ba->index_b], &delta_b, &theta_b);
  out[PT_SRC_T0] = g * (0.25 * delta_g - H * alpha + psi);
  out[PT_SRC_PHI_PLUS_PSI] = phi + psi;
  out[PT_SRC_T1] = g * (theta_b + m->mt.k2_alpha) / m->k;
  out[PT_SRC_PI] = g * Pi;
}

/* The Einstein equations the mode does not impose, on its solution (pt->history_constraints). h' and eta' are
 * the 00 and 0i equations' and every species conserves its energy and momentum, so the Bianchi identity
 * nabla_mu G^mu_nu = 0 makes the trace and the traceless k^ k^ equations hold as well (MB95 eqs. 21c, d):
 *   h'' = -2 conf_H h' + 2 k^2 eta - 9 a^2 delta_p,
 *   (k^2 alpha)' = -2 conf_H k^2 alpha + k^2 eta - (9/2) a^2 (rho+p) sigma,
 * the left sides being the derivatives of h'(tau, y(tau)) and k^2 alpha(tau, y(tau)) along the solution: central
 * differences along the tangent (1, y'(tau)) from the equations, so that neither the solver's error nor its
 * interpolation enters (truncation O(eps^2), eps = 1e-4 of the fastest time scale; one-sided at today).
 * In a Bianchi I background the mode's system is the VFDM paper's: its 0i equation has the shear term
 * (3/2) sigma_par eta in eta', and the species that makes the shear conserves its energy and momentum with its
 * background anisotropic stress Pi (delta rho' gains -(1/2)(h' + 6 eta') Pi c, c = cos^2 gamma_k - 1/3, and its
 * momentum -3 k^2 eta Pi c; Pi c = (sigma_par' + 2 conf_H sigma_par)/(3 a^2) by the background's shear equation).
 * The same steps as in FRW then give (doc/vfdm-gravitational-waves.md, "The Bianchi identity on the solutions")
 *   trace residual = [3 k^2 sigma_par eta - (1/2)(sigma_par' + 2 conf_H sigma_par)(h' + 6 eta')] / conf_H,
 *   traceless residual = (9/2) sigma_par eta' + trace residual / 2,
 * up to O(sigma^2) (the shear's energy in conf_H^2): the columns *_predicted, zero in FRW.
 * Columns: each residual, its equation's largest term, the residual the system predicts, and which
 * approximations are on (1 tight coupling, 2 massless neutrinos' fluid, 4 radiation streaming, 8 a species'
 * own, 16 a species' early one: they need not conserve energy and momentum).
 * Leaves w->m at (tau, y). */
static const char *const constraint_col_name[PT_N_CONSTRAINT_COLS] = {
    "trace_residual", "trace_scale", "par_residual", "par_scale", "trace_predicted", "par_predicted", "approx_on"};

/* sigma_par = k^ sigma k^ of the background shear at the mode's time: (3/2)(cos^2 gamma_k - 1/3) sigma_A, 0 in FRW */
static double shear_par(const struct pt_mode_workspace *w) {
  const struct pt_mode *m = &w->m;
  return 1.5 * (m->cos_gamma * m->cos_gamma - 1. / 3.) * background_metric_shear(w->ba, &m->bg);
}

static int einstein_residuals(struct pt_mode_workspace *w, const double *y, double *out, vf_err *err) {
  struct pt_mode *m = &w->m;
  const int n = w->pt->n_y;
  double rate = fmax(1. / m->tau, m->k); /* the fastest time scale: the mode's, the expansion's, a field's oscillation */
  for (int s = 0; s < w->ba->n_species; s++) {
    const struct species_pt *spt = w->ba->type[s]->pt;
    if (spt != NULL && spt->gw_source_frequency != NULL) rate = fmax(rate, spt->gw_source_frequency(m, s));
  }
  const double tau = m->tau, eps = 1e-4 / rate;
  for (int i = 0; i < n; i++) w->chk_dy[i] = 0;
  VF_TRY(err, full_derivs(w, tau, y, w->chk_dy, err));
  for (int i = 0; i < n; i++)
    if (!w->is_active[i]) w->chk_dy[i] = 0; /* frozen: the approximations give them from the rest */
  struct pt_fluid tot;
  metric(w, y, &tot);
  const struct pt_metric mt = m->mt;
  const double H = m->bg.conf_H, a2 = m->bg.a * m->bg.a, k2 = m->k2, sp = shear_par(w);
  /* central, or one-sided of the same order at the table's end (today) */
  const double tau_max = exp(w->pt->table.x[w->pt->table.n - 1]);
  const int central = tau + eps <= tau_max;
  const double at[3] = {-1., central ? 0. : -2., central ? 1. : 0.};
  const double weight[3] = {-0.5, 0., 0.5}, weight_end[3] = {-2., 0.5, 1.5};
  double hpp = 0, k2ap = 0, spp = 0;
  for (int j = 0; j < 3; j++) {
    const double c = central ? weight[j] : weight_end[j];
    if (c == 0) continue;
    double hp = mt.h_prime, ka = mt.k2_alpha, s = sp;
    if (at[j] != 0) {
      for (int i = 0; i < n; i++) w->chk_y[i] = y[i] + at[j] * eps * w->chk_dy[i];
      VF_TRY(err, set_time(w, tau + at[j] * eps, err));
      struct pt_fluid t;
      metric(w, w->chk_y, &t);
      hp = m->mt.h_prime;
      ka = m->mt.k2_alpha;
      s = shear_par(w);
    }
    hpp += c * hp / eps;
    k2ap += c * ka / eps;
    spp += c * s / eps;
  }
  out[0] = hpp - mt.h_prime_prime;
  out[1] = fmax(fmax(fabs(hpp), 2. * fabs(H * mt.h_prime)), fmax(2. * k2 * fabs(mt.eta), 9. * a2 * fabs(tot.delta_p)));
  out[2] = k2ap - k2 * mt.alpha_prime;
  out[3] = fmax(fmax(fabs(k2ap), 2. * fabs(H * mt.k2_alpha)),
                fmax(k2 * fabs(mt.eta), 4.5 * a2 * fabs(tot.rho_plus_p_shear)));
  out[4] = (3. * k2 * sp * mt.eta - 0.5 * (spp + 2. * H * sp) * (mt.h_prime + 6. * mt.eta_prime)) / H;
  out[5] = 4.5 * sp * mt.eta_prime + 0.5 * out[4];
  out[6] = (m->ap.tca ? 1 : 0) + (m->ap.ufa_ur ? 2 : 0) + (m->ap.rsa ? 4 : 0) + (m->ap.species ? 8 : 0) +
           (m->ap.species_early ? 16 : 0);
  VF_TRY(err, set_time(w, tau, err));
  metric(w, y, &tot);
  return VF_OK;
}

static int history_setup(struct pt_mode_workspace *w, vf_err *err) {
  struct pt_history *h = w->hist;
  const struct background *ba = w->ba;
  int n = (w->gw ? 6 : 4) + (w->pt->history_constraints ? PT_N_CONSTRAINT_COLS : 0);
  for (int s = 0; s < ba->n_species; s++)
    if (ba->type[s]->pt != NULL) n += ba->type[s]->pt->n_columns();
  h->n_col = n;
  h->n_rows = 0;
  h->cap_rows = 512;
  VF_ALLOC(err, h->col_name, n);
  VF_ALLOC(err, h->row, (size_t)h->cap_rows * n);
  int c = 0;
  snprintf(h->col_name[c++], sizeof h->col_name[0], "tau [Mpc]");
  snprintf(h->col_name[c++], sizeof h->col_name[0], "a");
  for (int s = 0; s < ba->n_species; s++) {
    const struct species_pt *spt = ba->type[s]->pt;
    if (spt == NULL) continue;
    for (int i = 0; i < spt->n_columns(); i++) snprintf(h->col_name[c++], sizeof h->col_name[0], "%s", spt->column_name(i));
  }
  snprintf(h->col_name[c++], sizeof h->col_name[0], "psi");
  snprintf(h->col_name[c++], sizeof h->col_name[0], "phi");
  if (w->pt->history_constraints)
    for (int i = 0; i < PT_N_CONSTRAINT_COLS; i++)
      snprintf(h->col_name[c++], sizeof h->col_name[0], "%s", constraint_col_name[i]);
  if (w->gw) { /* filled by pt_gw_solve after the mode */
    snprintf(h->col_name[c++], sizeof h->col_name[0], "H_plus_gw");
    snprintf(h->col_name[c++], sizeof h->col_name[0], "H_plus_prime_gw");
  }
  return VF_OK;
}

/* One row of the perturbation file at the current time (w->m set for the state y). */
static int history_row(struct pt_mode_workspace *w, const double *y, vf_err *err) {
  struct pt_history *h = w->hist;
  if (h->n_rows == h->cap_rows) {
    double *grown = realloc(h->row, (size_t)2 * h->cap_rows * h->n_col * sizeof(double));
    VF_CHECK(err, grown != NULL, "out of memory for the perturbation history (%d rows)", h->n_rows);
    h->row = grown;
    h->cap_rows *= 2;
  }
  const struct background *ba = w->ba;
  const struct pt_mode *m = &w->m;
  double *row = h->row + (size_t)h->n_rows++ * h->n_col;
  int c = 0;
  row[c++] = m->tau;
  row[c++] = m->bg.a;
  for (int s = 0; s < ba->n_species; s++) {
    const struct species_pt *spt = ba->type[s]->pt;
    if (spt == NULL) continue;
    spt->columns(m, s, y + w->pt->offset[s], row + c);
    c += spt->n_columns();
  }
  double alpha = m->mt.k2_alpha / m->k2;
  row[c++] = m->mt.alpha_prime + m->bg.conf_H * alpha;
  row[c++] = m->mt.eta - m->bg.conf_H * alpha;
  if (w->pt->history_constraints) {
    VF_TRY(err, einstein_residuals(w, y, row + c, err));
    c += PT_N_CONSTRAINT_COLS;
  }
  if (w->gw) { /* H, H': pt_gw_solve after the mode */
    row[c++] = NAN;
    row[c++] = NAN;
  }
  return VF_OK;
}

/* The sourced waves' source at the current time (species_pt.gw_source), into the record. */
static int gw_record(struct pt_mode_workspace *w, const double *y, vf_err *err) {
  const struct background *ba = w->ba;
  double S = 0;
  for (int s = 0; s < ba->n_species; s++) {
    const struct species_pt *spt = ba->type[s]->pt;
    if (spt != NULL && spt->gw_source != NULL) S += spt->gw_source(&w->m, s, y + w->pt->offset[s]);
  }
  return pt_gw_record_add(&w->gw_record, w->m.tau, S, w->m.bg.conf_H, w->m.bg.a, err);
}

/* Observer: after each accepted step, one row of the perturbation file and the waves' source. It only
 * reads the state: the steps are those of a run without it. */
static int step_observer(double tau, const double *ya, const double *dya, void *params, vf_err *err) {
  (void)dya;
  struct pt_mode_workspace *w = params;
  if (tau <= w->last_row_tau) return VF_OK; /* the first point of a regime repeats the last row */
  w->last_row_tau = tau;
  memcpy(w->y_tmp, w->y, (size_t)w->pt->n_y * sizeof(double));
  expand(w, ya, w->y_tmp);
  VF_TRY(err, set_time(w, tau, err));
  struct pt_fluid tot;
  metric(w, w->y_tmp, &tot);
  if (w->hist != NULL) VF_TRY(err, history_row(w, w->y_tmp, err));
  if (w->gw) VF_TRY(err, gw_record(w, w->y_tmp, err));
  return VF_OK;
}

/* One more output time of the piece. */
static int add_output(struct pt_mode_workspace *w, int *n, double t, int kind, vf_err *err) {
  if (*n == w->cap_out) {
    int cap = 2 * w->cap_out + 64;
    double *t_out = realloc(w->t_out, sizeof(double) * cap);
    if (t_out != NULL) w->t_out = t_out;
    int *k = t_out != NULL ? realloc(w->kind, sizeof(int) * cap) : NULL;
    if (k != NULL) w->kind = k;
    double *y_out = k != NULL ? realloc(w->y_out, sizeof(double) * cap * w->pt->n_y) : NULL;
    VF_CHECK(err, y_out != NULL, "out of memory for %d output times", cap);
    w->y_out = y_out;
    w->cap_out = cap;
  }
  w->t_out[*n] = t;
  w->kind[(*n)++] = kind;
  return VF_OK;
}

/* The output times in (t_a, t_b]: the stage's iz0 .. iz-1, merged with, for the waves, gw_points_per_period
 * times per period of their source's own oscillation (species_pt.gw_source_frequency) where it has one. Dense
 * outputs: the steps are those of a run without them. */
static int output_times(struct pt_mode_workspace *w, double t_a, double t_b, int iz0, int iz, int *n_out, vf_err *err) {
  const struct perturbations *pt = w->pt;
  *n_out = 0;
  int j = iz0;
  for (double t = t_a; w->gw;) {
    VF_TRY(err, set_time(w, t, err));
    double omega = 0;
    for (int s = 0; s < w->ba->n_species; s++) {
      const struct species_pt *spt = w->ba->type[s]->pt;
      if (spt != NULL && spt->gw_source_frequency != NULL) omega = fmax(omega, spt->gw_source_frequency(&w->m, s));
    }
    if (omega <= 0) break;
    t += 2. * VF_PI / (pt->pr.gw_points_per_period * omega);
    if (t >= t_b) break;
    for (; j < iz && pt->tau_out[j] <= t; j++) VF_TRY(err, add_output(w, n_out, pt->tau_out[j], j, err));
    VF_TRY(err, add_output(w, n_out, t, -1, err));
  }
  for (; j < iz; j++) VF_TRY(err, add_output(w, n_out, pt->tau_out[j], j, err));
  return VF_OK;
}

/* ---- times ---- */

/* First tau in [lo, hi] where pred becomes false, by bisection in ln tau (pred(lo) true, pred(hi)
 * false, monotonic in between). */
typedef int (*time_predicate)(const struct pt_mode *m, const struct pt_precision *pr);

static int find_switch(struct pt_mode_workspace *w, time_predicate pred, double lo, double hi, double *tau,
                       vf_err *err) {
  double x_lo = log(lo), x_hi = log(hi);
  for (int it = 0; it < 100 && x_hi - x_lo > 1e-10; it++) {
    double x = 0.5 * (x_lo + x_hi);
    VF_TRY(err, set_time(w, exp(x), err));
    if (pred(&w->m, &w->pt->pr))
      x_lo = x;
    else
      x_hi = x;
  }
  *tau = exp(x_hi);
  return VF_OK;
}

/* Early enough to start: tight coupling is excellent (tau_c conf_H small) and the mode is far
 * outside the horizon (k / conf_H small); the start is where the first of the two ends. */
static int early_enough(const struct pt_mode *m, const struct pt_precision *pr) {
  int coupled = m->tp.dkappa <= 0 || m->bg.conf_H / m->tp.dkappa < pr->start_small_k_at_tau_c_over_tau_h;
  if (!(coupled && m->k / m->bg.conf_H < pr->start_large_k_at_tau_h_over_tau_k)) return 0;
  for (int s = 0; s < m->ba->n_species; s++) { /* species whose initial conditions need an earlier start */
    const struct species_pt *spt = m->ba->type[s]->pt;
    if (spt != NULL && spt->can_start != NULL && !spt->can_start(m, s)) return 0;
  }
  return 1;
}

/* Before free streaming: tau_c / tau below the radiation-streaming trigger (k-independent). */
static int before_free_streaming(const struct pt_mode *m, const struct pt_precision *pr) {
  return m->tp.dkappa * m->tau * pr->radiation_streaming_trigger_tau_c_over_tau > 1.;
}

static int tightly_coupled(const struct pt_mode *m, const struct pt_precision *pr) {
  return m->bg.conf_H / m->tp.dkappa < pr->tight_coupling_trigger_tau_c_over_tau_h &&
         m->k / m->tp.dkappa < pr->tight_coupling_trigger_tau_c_over_tau_k;
}

/* ---- initial conditions ---- */

/* MB95 eq. 96 with the first corrections in om tau (om = a rho_m / sqrt(rho_r)), curvature R = 1. */
static void adiabatic(const struct pt_mode *m, const struct background *ba, struct pt_adiabatic *ic) {
  double rho_r = 0, rho_m = 0;
  for (int s = 0; s < ba->n_species; s++) {
    if (ba->type[s]->kind == SPECIES_RADIATION) rho_r += m->bg.rho[s];
    if (ba->type[s]->kind == SPECIES_MATTER) rho_m += m->bg.rho[s];
    if (ba->type[s]->kind == SPECIES_NONCOLD) { /* CLASS's split; relativistic here */
      rho_r += 3. * m->bg.p[s];
      rho_m += m->bg.rho[s] - 3. * m->bg.p[s];
    }
  }
  double tau = m->tau, k = m->k, kt = k * tau, kt2 = kt * kt, kt3 = kt2 * kt;
  double om = m->bg.a * rho_m / sqrt(rho_r);
  /* every radiation but the photons free-streams: massless neutrinos and relativistic relics */
  double fn = (rho_r - m->bg.rho_g) / rho_r, fb = rho_m > 0 ? m->bg.rho_b / rho_m : 0;
  double omt = om * tau;
  ic->om = om;
  ic->frac_nu = fn;
  ic->frac_b = fb;
  /* with curvature, CLASS's factors of s_2^2 = 1 - 3K/k^2 (R = eta outside the horizon still) */
  double s2sq = 1. - 3. * ba->K / m->k2;
  ic->eta = 1. - kt2 / (12. * (15. + 4. * fn)) *
                     (5. + 4. * s2sq * fn - (16. * fn * fn + 280. * fn + 325.) / (10. * (2. * fn + 15.)) * omt);
  ic->delta_g = -kt2 / 3. * (1. - omt / 5.) * s2sq;
  ic->theta_g = -k * kt3 / 36. * (1. - 3. * (1. + 5. * fb - fn) / (20. * (1. - fn)) * omt) * s2sq;
  ic->delta_ur = ic->delta_g;
  ic->theta_ur = -k * kt3 / 36. / (4. * fn + 15.) *
                 (4. * fn + 23. - 12. * (1. - s2sq) - 3. * (8. * fn * fn + 50. * fn + 275.) / (20. * (2. * fn + 15.)) * omt) *
                 s2sq;
  ic->shear_ur = (3. * s2sq - 1.) * kt2 / (45. + 12. * fn) * (1. + (4. * fn - 5.) / (4. * (2. * fn + 15.)) * omt);
  ic->F3_ur = 2. * kt3 / (7. * (12. * fn + 45.));
}

/* Initial mode w->ic_mode: the adiabatic one (or its derivative with respect to a_*), or a species' isocurvature mode
 * with unit amplitude, everything else, the metric included, at zero (the isocurvature mode's gravity builds the
 * rest: CLASS's isocurvature modes start on series whose leading terms are these). */
static int initial_state(struct pt_mode_workspace *w, vf_err *err) {
  const struct background *ba = w->ba;
  const struct perturbations *pt = w->pt;
  memset(w->y, 0, (size_t)pt->n_y * sizeof(double));
  if (w->ic_mode > 0) {
    for (int s = 0; s < ba->n_species; s++) {
      const struct species_pt *spt = ba->type[s]->pt;
      if (spt != NULL && spt->iso_name != NULL && strcasecmp(spt->iso_name, pt->ic_iso[w->ic_mode - 1]) == 0)
        VF_TRY(err, spt->iso_initial(&w->m, s, w->y + pt->offset[s], err));
    }
    return VF_OK;
  }
  struct pt_adiabatic ic;
  adiabatic(&w->m, ba, &ic);
  w->y[pt->index_eta] = ic.eta;
  for (int s = 0; s < ba->n_species; s++) {
    const struct species_pt *spt = ba->type[s]->pt;
    if (spt == NULL) continue;
    VF_TRY(err, spt->initial(&w->m, s, &ic, w->y + pt->offset[s], err));
  }
  if (pt->ic_epoch_derivative) { /* the species with the hook get their derivative; the rest starts at zero */
    memcpy(w->y_tmp, w->y, (size_t)pt->n_y * sizeof(double));
    memset(w->y, 0, (size_t)pt->n_y * sizeof(double));
    for (int s = 0; s < ba->n_species; s++) {
      const struct species_pt *spt = ba->type[s]->pt;
      if (spt == NULL || spt->epoch_derivative == NULL) continue;
      int n = spt->n_vars_of != NULL ? spt->n_vars_of(ba, s) : spt->n_vars(&pt->pr);
      memcpy(w->y + pt->offset[s], w->y_tmp + pt->offset[s], (size_t)n * sizeof(double));
      VF_TRY(err, spt->epoch_derivative(&w->m, s, &ic, w->y + pt->offset[s], err));
    }
  }
  return VF_OK;
}

/* ---- one mode ---- */

static int mode_error(const struct pt_mode_workspace *w, double t_a, double t_b, vf_err *err) {
  char reason[512];
  vf_err_reason(err, reason, sizeof reason);
  VF_FAIL(err, "perturbations: mode k = %g 1/Mpc, gamma_k = %g (tca %d, ufa %d, rsa %d) between tau = %g and %g Mpc: %s",
          w->m.k, w->pt->gamma_k[w->m.index_angle], w->m.ap.tca, w->m.ap.ufa_ur, w->m.ap.rsa, t_a, t_b, reason);
}

static int solve_one(struct perturbations *pt, const struct background *ba, const struct thermodynamics *th,
                     struct pt_mode_workspace *w, int ia, int ik, struct pt_history *hist, vf_err *err) {
  const struct pt_precision *pr = &pt->pr;
  struct pt_mode *m = &w->m;
  w->pt = pt;
  w->ba = ba;
  w->hint = 0;
  w->hist = hist;
  memset(m, 0, sizeof *m);
  w->tau_set = NAN;
  m->ba = ba;
  m->th = th;
  m->pr = pr;
  m->k = pt->k[ik];
  m->k2 = m->k * m->k;
  m->cos_gamma = cos(pt->gamma_k[ia]);
  m->index_angle = ia;
  for (int s = 0; s < ba->n_species; s++) m->offset[s] = pt->offset[s];
  const double tau_table = exp(pt->table.x[0]), tau_end = pt->tau_out[pt->n_out - 1];
  const int has_tca = ba->index_b >= 0 && ba->index_g >= 0;

  double tau_ini;
  VF_TRY(err, set_time(w, tau_table, err));
  VF_CHECK(err, early_enough(m, pr),
           "perturbations: mode k = %g 1/Mpc, gamma_k = %g would start before tau = %g Mpc (a = %g), the start of "
           "the table: set perturbations_a_min_table = %.1e",
           m->k, pt->gamma_k[ia], tau_table, pr->a_min_table, pr->a_min_table / 10.);
  VF_TRY(err, find_switch(w, early_enough, tau_table, pt->tau_switch_hi, &tau_ini, err));
  double tau_tca_off = tau_ini;
  if (has_tca) {
    VF_TRY(err, set_time(w, tau_ini, err));
    if (tightly_coupled(m, pr)) VF_TRY(err, find_switch(w, tightly_coupled, tau_ini, pt->tau_switch_hi, &tau_tca_off, err));
  }
  double tau_ufa = ba->index_ur >= 0 ? pr->ur_fluid_trigger_tau_over_tau_k / m->k : HUGE_VAL;
  double tau_free_streaming;
  VF_TRY(err, find_switch(w, before_free_streaming, tau_table, pt->tau_switch_hi, &tau_free_streaming, err));
  double tau_rsa = fmax(pr->radiation_streaming_trigger_tau_over_tau_k / m->k, tau_free_streaming);

  /* the species' own approximations (species_pt.approx_time), from the start's point of view */
  double tau_species[BG_MAX_SPECIES], tau_species_early[BG_MAX_SPECIES];
  VF_TRY(err, set_time(w, tau_ini, err));
  for (int s = 0; s < ba->n_species; s++) {
    const struct species_pt *spt = ba->type[s]->pt;
    tau_species[s] = spt != NULL && spt->approx_time != NULL ? spt->approx_time(m, s) : HUGE_VAL;
    tau_species_early[s] = spt != NULL && spt->early_approx_until != NULL ? spt->early_approx_until(m, s) : tau_ini;
  }

  /* pieces of constant regime, between the start, the switches and the end */
  double edge[5 + 2 * BG_MAX_SPECIES];
  int n_edge = 0;
  edge[n_edge++] = tau_ini;
  double cand[3 + 2 * BG_MAX_SPECIES] = {tau_tca_off, tau_ufa, tau_rsa};
  int n_cand = 3;
  for (int s = 0; s < ba->n_species; s++) {
    if (tau_species[s] < HUGE_VAL) cand[n_cand++] = tau_species[s];
    if (tau_species_early[s] > tau_ini) cand[n_cand++] = tau_species_early[s];
  }
  for (int i = 0; i < n_cand; i++) /* sort */
    for (int j = i + 1; j < n_cand; j++)
      if (cand[j] < cand[i]) {
        double t = cand[i];
        cand[i] = cand[j];
        cand[j] = t;
      }
  for (int i = 0; i < n_cand; i++)
    if (cand[i] > edge[n_edge - 1] * (1. + 1e-12) && cand[i] < tau_end * (1. - 1e-12)) edge[n_edge++] = cand[i];
  edge[n_edge++] = tau_end;

  VF_TRY(err, set_time(w, tau_ini, err));
  m->ap = (struct pt_approx){.tca = has_tca && tau_ini < tau_tca_off, .ufa_ur = 0, .rsa = 0};
  for (int s = 0; s < ba->n_species; s++)
    if (tau_ini < tau_species_early[s]) m->ap.species_early |= 1u << s;
  VF_TRY(err, initial_state(w, err));
  if (hist != NULL) VF_TRY(err, history_setup(w, err));
  w->last_row_tau = -1;
  if (w->gw) pt_gw_record_reset(&w->gw_record);

  struct ode_options opt = ode_default_options();
  opt.rtol = pr->tol;
  opt.newton_tol = pr->tol_newton;
  opt.atol_vec = w->atol;
  int iz = 0;
  for (int p = 0; p + 1 < n_edge; p++) {
    double t_a = edge[p], t_b = edge[p + 1], t_mid = sqrt(t_a * t_b);
    struct pt_approx from = m->ap;
    m->ap = (struct pt_approx){.tca = has_tca && t_mid < tau_tca_off,
                               .ufa_ur = t_mid > tau_ufa,
                               .rsa = t_mid > tau_rsa};
    for (int s = 0; s < ba->n_species; s++) {
      if (t_mid > tau_species[s]) m->ap.species |= 1u << s;
      if (t_mid < tau_species_early[s]) m->ap.species_early |= 1u << s;
    }
    if (p > 0) {
      /* the metric at the switch, in the regime that ends, then the new regime's variables */
      struct pt_approx now = m->ap;
      m->ap = from;
      VF_TRY(err, set_time(w, t_a, err));
      struct pt_fluid tot;
      metric(w, w->y, &tot);
      m->ap = now;
      for (int s = 0; s < ba->n_species; s++) {
        const struct species_pt *spt = ba->type[s]->pt;
        if (spt != NULL && spt->switch_approx != NULL) spt->switch_approx(m, s, &from, w->y + pt->offset[s]);
      }
    }
    build_active(w);
    /* absolute tolerance: a fraction of the matter perturbation at the start of the piece, which
     * only grows (the radiation moments that matter are at least comparable to it), or of the
     * change of eta in a Hubble time, tau eta', if larger: every perturbation is sourced at that
     * order. They are comparable for adiabatic modes (both O(k^2 tau^2) outside the horizon);
     * a vector field without the metric shear (vf_geometry = frw) makes eta' = O(Omega_A conf_H),
     * the perturbations leave O(k^2 tau^2) within a Hubble time, and a tolerance set by delta_cdm
     * alone sits at the rounding level of eta' (difference-quotient Jacobians, step underflow). */
    VF_TRY(err, full_derivs(w, t_a, w->y, w->dy, err));
    double scale = fmax(fabs(w->y[pt->offset[ba->index_cdm]]), t_a * fabs(w->dy[pt->index_eta]));
    for (int i = 0; i < w->n_active; i++) {
      w->ya[i] = w->y[w->map[i]];
      w->atol[i] = pr->tol * pr->tol_perturbations_abs_over_rel * scale;
    }
    /* output times inside this piece */
    int iz0 = iz;
    while (iz < pt->n_out && pt->tau_out[iz] <= t_b) iz++;
    /* under tight coupling nothing is stiff (the Thomson rates are approximated away): the
     * explicit stepper is cheaper there, above all on the fields' oscillations before the
     * cut-off, where the NDF drop to low order and take many small steps */
    struct ode_driver *drv = m->ap.tca ? w->drv_ex : w->drv;
    int n_out;
    VF_TRY(err, output_times(w, t_a, t_b, iz0, iz, &n_out, err));
    if (ode_driver_integrate(drv, w->n_active, active_rhs, NULL, w, t_a, t_b, w->ya, &opt, n_out, w->t_out, w->y_out,
                             hist != NULL || w->gw ? step_observer : NULL, NULL, err) != VF_OK)
      return mode_error(w, t_a, t_b, err);
    for (int i = 0; i < n_out; i++) {
      memcpy(w->y_tmp, w->y, (size_t)pt->n_y * sizeof(double));
      expand(w, w->y_out + (size_t)i * w->n_active, w->y_tmp);
      VF_TRY(err, set_time(w, w->t_out[i], err));
      if (w->kind[i] < 0) { /* the waves' source between the steps */
        struct pt_fluid tot;
        metric(w, w->y_tmp, &tot);
        VF_TRY(err, gw_record(w, w->y_tmp, err));
        continue;
      }
      int out = pt->out_index[w->kind[i]];
      if (out >= 0) {
        double *dst = pt->samples + (((size_t)ia * pt->n_k + ik) * pt->n_z + out) * pt->sl.n;
        transfer_row(w, w->y_tmp, dst);
      } else {
        int it = -1 - out;
        source_row(w, w->y_tmp, pt->src_g[it], pt->sources + (((size_t)ia * pt->n_k + ik) * pt->n_tau_src + it) * PT_N_SRC);
      }
    }
    expand(w, w->ya, w->y);
  }
  if (w->gw) {
    double tau_smooth = 0;
    for (int s = 0; s < ba->n_species; s++) {
      const struct species_pt *spt = ba->type[s]->pt;
      if (spt != NULL && spt->gw_source_smooth_from != NULL) tau_smooth = fmax(tau_smooth, spt->gw_source_smooth_from(ba, s));
    }
    if (pt_gw_solve(pt, ba, &w->gw_record, ia, ik, tau_smooth, hist, err) != VF_OK) return mode_error(w, tau_ini, tau_end, err);
    if (ik < pt->gw_cl_n_k && pt_gw_cl_solve(pt, ba, th, &w->gw_record, w->gw_cl, ia, ik, err) != VF_OK)
      return mode_error(w, tau_ini, tau_end, err);
  }
  return VF_OK;
}

/* The weights of the unit isocurvature mode i in the mode's components (species_pt.iso_weights). */
static void iso_weights(const struct perturbations *pt, const struct background *ba, int i, double k, double *weight) {
  for (int s = 0; s < ba->n_species; s++) {
    const struct species_pt *spt = ba->type[s]->pt;
    if (spt != NULL && spt->iso_name != NULL && strcasecmp(spt->iso_name, pt->ic_iso[i]) == 0)
      spt->iso_weights(ba, s, k, pt->ic_ad, &weight[0], &weight[1]);
  }
}

/* CLASS's way with isocurvature modes: each initial mode is integrated with unit amplitude (the steps the error
 * control takes do not depend on the primordial amplitudes), and the mode's samples and sources are their sums
 * weighted by the amplitudes (everything stored is linear in the initial state): T_0 = T_ad + c_i s_i(k) T_i and,
 * with a partly correlated mode, T_1 = sqrt(1 - c_i^2) s_i(k) T_i. The history is the first mode of the list's, at
 * unit amplitude. */
int pt_mode_solve(struct perturbations *pt, const struct background *ba, const struct thermodynamics *th,
                  struct pt_mode_workspace *w, int ia, int ik, struct pt_history *hist, vf_err *err) {
  w->ic_mode = 0;
  if (pt->n_ic_iso == 0) return solve_one(pt, ba, th, w, ia, ik, hist, err);
  const size_t n[2] = {mode_slice_size(pt, 0), mode_slice_size(pt, 1)};
  double *slice[2][2], *acc[2][2]; /* [component][samples, sources] */
  for (int c = 0; c < pt->n_comp; c++) {
    const size_t m = (size_t)c * pt->n_angles * pt->n_k + (size_t)ia * pt->n_k + ik;
    slice[c][0] = pt->samples != NULL ? pt->samples + m * n[0] : NULL;
    slice[c][1] = pt->sources != NULL ? pt->sources + m * n[1] : NULL;
    acc[c][0] = w->acc + c * (n[0] + n[1]);
    acc[c][1] = acc[c][0] + n[0];
  }
  for (int j = pt->ic_ad ? 0 : 1, first = 1; j <= pt->n_ic_iso; j++, first = 0) {
    w->ic_mode = j;
    VF_TRY(err, solve_one(pt, ba, th, w, ia, ik, first ? hist : NULL, err));
    double weight[2] = {1., 0.};
    if (j > 0) iso_weights(pt, ba, j - 1, pt->k[ik], weight);
    for (int c = 0; c < pt->n_comp; c++)
      for (int b = 0; b < 2; b++)
        for (size_t i = 0; i < n[b]; i++) acc[c][b][i] = (first ? 0. : acc[c][b][i]) + weight[c] * slice[0][b][i];
  }
  for (int c = 0; c < pt->n_comp; c++)
    for (int b = 0; b < 2; b++)
      if (n[b] > 0) memcpy(slice[c][b], acc[c][b], n[b] * sizeof(double));
  return VF_OK;
}
