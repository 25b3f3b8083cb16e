/* Tensor modes: one polarisation h of the gravitational wave h_ij, with the tensor parts of the
 * species' distributions (species_pt.h: tensor_*), in conformal time; the line-of-sight sources
 *   T = -h' e^-kappa + g P,   E/B = sqrt6 g P
 * (P: photon_tensor_P; Tram & Lesgourgues 2013 conventions, as CLASS), stored at PT_SRC_T0 and
 * PT_SRC_PI of the tensor instance of struct perturbations.
 *
 * The metric: h'' = -2 conf_H h' - k^2 h + sum_s tensor_stress_s. It starts at h = 1/sqrt6 outside
 * the horizon (the growing mode, to second order in k tau: pt_tensor_mode_solve), so that C_l = 4 pi int dk/k P_h
 * Delta_l^2 with P_h the primordial tensor spectrum A_t (k/k_pivot)^(n_t + ...) (CLASS's choice: its
 * perturbations.c explains the 1/sqrt6). conf_H is the background's, with the shear of a Bianchi I
 * background when there is one: the waves propagate on it (the shear's own coupling of tensors to the
 * field's perturbations is not included). The same switches as the scalar modes: tight coupling
 * (photons algebraic), radiation streaming (photons dropped), and from k tau =
 * ur_fluid_trigger_tau_over_tau_k on the neutrinos are dropped (ap.ufa_ur): their stress, ~ f_nu
 * (conf_H/k)^2 of k^2 h inside the horizon, changes the C_l by < 1e-4 there (test_tensors.c), and
 * the waves alone are two variables instead of ~30 to the end.
 *
 * Driven (pt_tensor_sourced_solve, output = gw with gw_cl): the same system with a source S(tau) on the
 * right of the wave equation and everything zero at the start, for the waves the scalar modes source
 * (perturbations_gw.h): the species respond to the driven h' exactly as to a primordial one. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ode.h"
#include "perturbations_mode.h"
#include "perturbations_table.h"
#include "photon_baryon.h"

enum { TS_GW, TS_GW_PRIME, TS_N_METRIC };

int pt_tensor_layout(struct perturbations *pt, const struct background *ba, vf_err *err) {
  pt->index_eta = TS_GW;
  pt->n_y = TS_N_METRIC;
  for (int s = 0; s < ba->n_species; s++) {
    const struct species_pt *spt = ba->type[s]->pt;
    pt->offset[s] = -1;
    if (spt == NULL || spt->tensor_n_vars == NULL) continue;
    if (pt->pr.tensor_method == PT_TENSOR_PHOTONS && s != ba->index_g) continue;
    pt->offset[s] = pt->n_y;
    pt->n_y += spt->tensor_n_vars(ba, s, &pt->pr);
  }
  VF_CHECK(err, ba->index_g >= 0 && pt->offset[ba->index_g] >= 0, "tensor modes need the photons");
  pt->sl.n = 0;
  return VF_OK;
}

struct pt_tensor_workspace {
  const struct perturbations *pt;
  const struct background *ba;
  struct pt_mode m;
  int hint;
  double tau_set;
  double *y, *dy, *ya, *atol, *y_out;
  int *is_active, *map, n_active;
  struct ode_driver *drv, *drv_ex;
  const struct pt_tensor_drive *drive; /* NULL: a primordial wave */
};

int pt_tensor_workspace_alloc(const struct perturbations *pt, struct pt_tensor_workspace **out, vf_err *err) {
  struct pt_tensor_workspace *w;
  VF_ALLOC(err, w, 1);
  *out = w;
  int n = pt->n_y;
  VF_ALLOC(err, w->y, n);
  VF_ALLOC(err, w->dy, n);
  VF_ALLOC(err, w->ya, n);
  VF_ALLOC(err, w->atol, n);
  VF_ALLOC(err, w->is_active, n);
  VF_ALLOC(err, w->map, n);
  VF_ALLOC(err, w->y_out, (size_t)pt->n_out * n);
  w->drv = ode_driver_alloc(&ode_ndf15, n, err);
  VF_CHECK(err, w->drv != NULL, "cannot allocate the stiff integrator for %d variables", n);
  w->drv_ex = ode_driver_alloc(&ode_dopri5, n, err);
  VF_CHECK(err, w->drv_ex != NULL, "cannot allocate the explicit integrator for %d variables", n);
  return VF_OK;
}

void pt_tensor_workspace_free(struct pt_tensor_workspace *w) {
  if (w == NULL) return;
  free(w->y);
  free(w->dy);
  free(w->ya);
  free(w->atol);
  free(w->is_active);
  free(w->map);
  free(w->y_out);
  if (w->drv != NULL) ode_driver_free(w->drv);
  if (w->drv_ex != NULL) ode_driver_free(w->drv_ex);
  free(w);
}

static int set_time(struct pt_tensor_workspace *w, double tau, vf_err *err) {
  if (tau == w->tau_set) return VF_OK;
  w->tau_set = NAN;
  w->m.tau = tau;
  VF_TRY(err, pt_time_table_at(&w->pt->table, w->ba, tau, &w->m.bg, &w->m.tp, &w->hint, err));
  w->tau_set = tau;
  return VF_OK;
}

static int full_derivs(struct pt_tensor_workspace *w, double tau, const double *y, double *dy, vf_err *err) {
  VF_TRY(err, set_time(w, tau, err));
  struct pt_mode *m = &w->m;
  m->mt.gw = y[TS_GW];
  m->mt.gw_prime = y[TS_GW_PRIME];
  double stress = 0;
  for (int s = 0; s < w->ba->n_species; s++) {
    int o = w->pt->offset[s];
    if (o < 0) continue;
    const struct species_pt *spt = w->ba->type[s]->pt;
    spt->tensor_derivs(m, s, y + o, dy + o);
    stress += spt->tensor_stress(m, s, y + o);
  }
  dy[TS_GW] = y[TS_GW_PRIME];
  dy[TS_GW_PRIME] = -2. * m->bg.conf_H * y[TS_GW_PRIME] - m->k2 * y[TS_GW] + stress;
  if (w->drive != NULL) {
    double S;
    VF_TRY(err, w->drive->source(w->drive->ctx, tau, &S, err));
    dy[TS_GW_PRIME] += S;
  }
  return VF_OK;
}

static int active_rhs(double tau, const double *ya, double *dya, void *params, vf_err *err) {
  struct pt_tensor_workspace *w = params;
  for (int i = 0; i < w->n_active; i++) w->y[w->map[i]] = ya[i];
  VF_TRY(err, full_derivs(w, tau, w->y, w->dy, err));
  for (int i = 0; i < w->n_active; i++) {
    dya[i] = w->dy[w->map[i]];
    VF_CHECK(err, isfinite(dya[i]), "tensor mode k = %g 1/Mpc: variable %d has the derivative %g at tau = %g Mpc",
             w->m.k, w->map[i], dya[i], tau);
  }
  return VF_OK;
}

static void build_active(struct pt_tensor_workspace *w) {
  const struct background *ba = w->ba;
  for (int i = 0; i < w->pt->n_y; i++) w->is_active[i] = 1;
  for (int s = 0; s < ba->n_species; s++) {
    int o = w->pt->offset[s];
    if (o >= 0 && ba->type[s]->pt->tensor_active != NULL) ba->type[s]->pt->tensor_active(&w->m, s, w->is_active + o);
  }
  w->n_active = 0;
  for (int i = 0; i < w->pt->n_y; i++)
    if (w->is_active[i]) w->map[w->n_active++] = i;
}

/* ---- the switches, as the scalar modes' (perturbations_mode.c) ---- */
typedef int (*time_predicate)(const struct pt_mode *m, const struct pt_precision *pr);

static int find_switch(struct pt_tensor_workspace *w, time_predicate pred, double lo, double hi, double *tau,
                       vf_err *err) {
  double x_lo = log(lo), x_hi = log(hi);
  for (int it = 0; it < 100 && x_hi - x_lo > 1e-10; it++) {
    double x = 0.5 * (x_lo + x_hi);
    VF_TRY(err, set_time(w, exp(x), err));
    if (pred(&w->m, &w->pt->pr)) x_lo = x; else x_hi = x;
  }
  *tau = exp(x_hi);
  return VF_OK;
}

static int early_enough(const struct pt_mode *m, const struct pt_precision *pr) {
  return m->bg.conf_H / m->tp.dkappa < pr->start_small_k_at_tau_c_over_tau_h &&
         m->k / m->bg.conf_H < pr->start_large_k_at_tau_h_over_tau_k;
}

static int tightly_coupled(const struct pt_mode *m, const struct pt_precision *pr) {
  return m->bg.conf_H / m->tp.dkappa < pr->tight_coupling_trigger_tau_c_over_tau_h &&
         m->k / m->tp.dkappa < pr->tight_coupling_trigger_tau_c_over_tau_k;
}

static int before_free_streaming(const struct pt_mode *m, const struct pt_precision *pr) {
  return m->tp.dkappa * m->tau * pr->radiation_streaming_trigger_tau_c_over_tau > 1.;
}

/* The sources T and P_s at source time it (the state in w->y). */
static void tensor_sources(struct pt_tensor_workspace *w, int it, double *T, double *P_s) {
  const struct perturbations *pt = w->pt;
  struct pt_mode *m = &w->m;
  m->mt.gw = w->y[TS_GW];
  m->mt.gw_prime = w->y[TS_GW_PRIME];
  double P = photon_tensor_P(m, w->y + pt->offset[w->ba->index_g]), g = pt->src_g[it];
  *T = -m->mt.gw_prime * pt->src_exp_m_kappa[it] + g * P;
  *P_s = 2.44948974278317809820 * g * P;
}

/* Mode k from its start (the later of the tensor modes' start and drive->tau_start when driven) to the
 * end; the sources at source time it go to out[it * stride] (T) and out[it * stride + i_P] (P_s). */
static int solve(const struct perturbations *pt, const struct background *ba, const struct thermodynamics *th,
                 struct pt_tensor_workspace *w, double k, const struct pt_tensor_drive *drive, double *out, int stride,
                 int i_P, vf_err *err) {
  const struct pt_precision *pr = &pt->pr;
  struct pt_mode *m = &w->m;
  w->pt = pt;
  w->ba = ba;
  w->hint = 0;
  w->tau_set = NAN;
  w->drive = drive;
  memset(m, 0, sizeof *m);
  m->ba = ba;
  m->th = th;
  m->pr = pr;
  m->k = k;
  m->k2 = m->k * m->k;
  m->cos_gamma = 1;
  for (int s = 0; s < ba->n_species; s++) m->offset[s] = pt->offset[s];
  const double tau_table = exp(pt->table.x[0]), tau_end = pt->tau_out[pt->n_out - 1];
  VF_TRY(err, set_time(w, tau_table, err));
  VF_CHECK(err, early_enough(m, pr),
           "tensor mode k = %g 1/Mpc would start before tau = %g Mpc, the start of the table: set "
           "perturbations_a_min_table = %.1e", m->k, tau_table, pr->a_min_table / 10.);
  double tau_ini, tau_tca_off, tau_fs;
  VF_TRY(err, find_switch(w, early_enough, tau_table, pt->tau_switch_hi, &tau_ini, err));
  if (drive != NULL) tau_ini = fmax(tau_ini, drive->tau_start);
  VF_TRY(err, set_time(w, tau_ini, err));
  tau_tca_off = tau_ini;
  if (tightly_coupled(m, pr)) VF_TRY(err, find_switch(w, tightly_coupled, tau_ini, pt->tau_switch_hi, &tau_tca_off, err));
  VF_TRY(err, find_switch(w, before_free_streaming, tau_table, pt->tau_switch_hi, &tau_fs, err));
  double tau_rsa = fmax(pr->radiation_streaming_trigger_tau_over_tau_k / m->k, tau_fs);
  if (tau_rsa < tau_tca_off) tau_rsa = tau_tca_off;
  double tau_ufa = fmax(pr->ur_fluid_trigger_tau_over_tau_k / m->k, tau_ini);
  /* the pieces between the start, the switches and the end, in order */
  double edge[5] = {tau_ini, tau_tca_off, tau_rsa, tau_ufa, tau_end};
  for (int i = 1; i < 4; i++)
    for (int j = i + 1; j < 4; j++)
      if (edge[j] < edge[i]) {
        double t = edge[i];
        edge[i] = edge[j];
        edge[j] = t;
      }
  for (int i = 1; i < 4; i++) edge[i] = fmin(edge[i], tau_end);

  /* the growing mode outside the horizon in the radiation era, to O((k tau)^2): with h = h_ini (1 +
   * c x^2), x = k tau, the free-streaming species' F_0 = sqrt6 (h - h_ini) adds the stress
   * (4/15) f_fs k^2 h_ini (f_fs: their share of the radiation) to h'' + (2/tau) h' + k^2 h = 0, so
   * c = -(1 - 4 f_fs/15)/6. (h' = 0 at the start would leave an error of x^2/6 in the amplitude,
   * 0.2 % in C_l at l ~ 50 from a start at x = 0.07.) */
  double rho_r = 0, rho_fs = 0;
  for (int s = 0; s < ba->n_species; s++) {
    if (ba->type[s]->kind == SPECIES_RADIATION) rho_r += m->bg.rho[s];
    if (ba->type[s]->kind == SPECIES_NONCOLD) rho_r += 3. * m->bg.p[s];
    if (s != ba->index_g && pt->offset[s] >= 0) rho_fs += ba->type[s]->kind == SPECIES_NONCOLD ? 3. * m->bg.p[s] : m->bg.rho[s];
  }
  const double h_ini = 1. / 2.44948974278317809820, x = m->k * tau_ini, c = -(1. - 4. / 15. * rho_fs / rho_r) / 6.;
  memset(w->y, 0, (size_t)pt->n_y * sizeof(double));
  if (drive == NULL) { /* driven: everything starts at zero */
    w->y[TS_GW] = h_ini * (1. + c * x * x);
    w->y[TS_GW_PRIME] = 2. * c * h_ini * m->k * x;
    for (int s = 0; s < ba->n_species; s++)
      if (pt->offset[s] >= 0 && ba->type[s]->pt->tensor_initial != NULL)
        ba->type[s]->pt->tensor_initial(m, s, c * x * x * h_ini, w->y + pt->offset[s]);
  }
  struct ode_options opt = ode_default_options();
  opt.rtol = pr->tol;
  opt.newton_tol = pr->tol_newton;
  opt.atol_vec = w->atol;
  int iz = 0;
  for (int p = 0; p < 4; p++) {
    double t_a = edge[p], t_b = edge[p + 1];
    if (!(t_b > t_a * (1. + 1e-12))) continue;
    struct pt_approx from = m->ap;
    double t_mid = sqrt(t_a * t_b);
    m->ap = (struct pt_approx){.tca = t_mid < tau_tca_off, .rsa = t_mid > tau_rsa, .ufa_ur = t_mid > tau_ufa};
    VF_TRY(err, set_time(w, t_a, err));
    m->mt.gw = w->y[TS_GW];
    m->mt.gw_prime = w->y[TS_GW_PRIME];
    for (int s = 0; s < ba->n_species; s++)
      if (pt->offset[s] >= 0 && ba->type[s]->pt->tensor_switch_approx != NULL)
        ba->type[s]->pt->tensor_switch_approx(m, s, &from, w->y + pt->offset[s]);
    build_active(w);
    /* absolute tolerance: a fraction of the wave's initial amplitude; the photon moments that matter
     * (P, of order h'/kappa') are reached through the relative tolerance on h' */
    for (int i = 0; i < w->n_active; i++) {
      w->ya[i] = w->y[w->map[i]];
      w->atol[i] = pr->tol * pr->tol_perturbations_abs_over_rel * (drive != NULL ? drive->size : 1. / 2.44948974278317809820);
    }
    for (; iz < pt->n_out && pt->tau_out[iz] < t_a; iz++) /* driven, before its start: no wave yet */
      if (pt->out_index[iz] < 0) out[(size_t)(-1 - pt->out_index[iz]) * stride] = out[(size_t)(-1 - pt->out_index[iz]) * stride + i_P] = 0;
    int iz0 = iz;
    while (iz < pt->n_out && pt->tau_out[iz] <= t_b) iz++;
    /* stiff only while the photons scatter and are integrated */
    struct ode_driver *drv = m->ap.tca || m->ap.rsa ? w->drv_ex : w->drv;
    if (w->n_active == 0) continue;
    if (ode_driver_integrate(drv, w->n_active, active_rhs, NULL, w, t_a, t_b, w->ya, &opt, iz - iz0, pt->tau_out + iz0,
                             w->y_out, NULL, NULL, err) != VF_OK) {
      char reason[512];
      vf_err_reason(err, reason, sizeof reason);
      VF_FAIL(err, "tensor mode k = %g 1/Mpc (tca %d, rsa %d) between tau = %g and %g Mpc: %s", m->k, m->ap.tca,
              m->ap.rsa, t_a, t_b, reason);
    }
    for (int j = iz0; j < iz; j++) {
      const double *yo = w->y_out + (size_t)(j - iz0) * w->n_active;
      for (int i = 0; i < w->n_active; i++) w->y[w->map[i]] = yo[i];
      VF_TRY(err, set_time(w, pt->tau_out[j], err));
      const int it = -1 - pt->out_index[j];
      if (it < 0) continue;
      tensor_sources(w, it, out + (size_t)it * stride, out + (size_t)it * stride + i_P);
    }
    for (int i = 0; i < w->n_active; i++) w->y[w->map[i]] = w->ya[i];
  }
  return VF_OK;
}

int pt_tensor_mode_solve(struct perturbations *pt, const struct background *ba, const struct thermodynamics *th,
                         struct pt_tensor_workspace *w, int ik, vf_err *err) {
  double *out = pt->sources + (size_t)ik * pt->n_tau_src * PT_N_SRC;
  for (int it = 0; it < pt->n_tau_src; it++) out[it * PT_N_SRC + PT_SRC_PHI_PLUS_PSI] = out[it * PT_N_SRC + PT_SRC_T1] = 0;
  return solve(pt, ba, th, w, pt->k[ik], NULL, out + PT_SRC_T0, PT_N_SRC, PT_SRC_PI - PT_SRC_T0, err);
}

int pt_tensor_sourced_solve(const struct perturbations *pt, const struct background *ba, const struct thermodynamics *th,
                            struct pt_tensor_workspace *w, double k, const struct pt_tensor_drive *drive, double *out,
                            vf_err *err) {
  return solve(pt, ba, th, w, k, drive, out, 2, 1, err);
}
