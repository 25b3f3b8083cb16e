/* Harmonic stage: unlensed C_l from the transfer functions, Limber's approximation for the lensing
 * potential at large l (include/cmb/harmonic.h). */
#include "harmonic.h"

#include "nonlinear.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "constants.h"
#include "spline.h"

int harmonic_read(struct harmonic *hr, struct ini *ini, vf_err *err) {
  memset(hr, 0, sizeof *hr);
  hr->limber_points = 400;
  char where[256];
  VF_TRY(err, ini_get_int(ini, "limber_points", &hr->limber_points, NULL, err));
  VF_CHECK(err, hr->limber_points >= 20 && hr->limber_points <= 100000, "%s: %d must be in [20, 1e5]",
           ini_where(ini, "limber_points", where, sizeof where), hr->limber_points);
  return VF_OK;
}

/* The pairs (X, Y) of transfer types behind each spectrum (-1: none). */
static const int pair_of[CL_N][2] = {
    [CL_TT] = {TR_T, TR_T}, [CL_EE] = {TR_E, TR_E}, [CL_TE] = {TR_T, TR_E}, [CL_BB] = {-1, -1},
    [CL_PP] = {TR_PHI, TR_PHI}, [CL_TP] = {TR_T, TR_PHI}, [CL_EP] = {TR_E, TR_PHI},
};

const char *const harmonic_coupling_name[HC_N] = {"tt", "ee", "pp", "te", "et", "tp", "pt", "ep", "pe"};
static const int coupling_types[HC_N][2] = {
    [HC_TT] = {TR_T, TR_T},     [HC_EE] = {TR_E, TR_E},   [HC_PP] = {TR_PHI, TR_PHI},
    [HC_TE] = {TR_T, TR_E},     [HC_ET] = {TR_E, TR_T},   [HC_TP] = {TR_T, TR_PHI},
    [HC_PT] = {TR_PHI, TR_T},   [HC_EP] = {TR_E, TR_PHI}, [HC_PE] = {TR_PHI, TR_E},
};

/* q/k^2 P_R(k) at q node iq of a curved space (the measure dk/k = dq q/k^2) */
static double q_factor(const struct transfer *tr, const struct primordial *pm, int iq) {
  double k = tr->k_of_q[iq];
  return tr->q[iq] / (k * k) * primordial_spectrum(pm, k);
}

/* The trapezoid weights of the q grid with P_R(q)/q (the integrands vanish at the lower end as q^(2l)).
 * Curved: dk/k P_R(k) = dq q/k^2 P_R(k), k = sqrt(q^2 - K). Closed, the sum over the integers
 * nu = q/sqrt(K): every term while transfer.c takes every nu, the first with its whole weight (CLASS's
 * correction), then the integral (transfer.c). */
static void q_weights(const struct transfer *tr, const struct primordial *pm, double *w_q) {
  for (int iq = 0; iq < tr->n_q; iq++) {
    double lo = iq > 0 ? tr->q[iq] - tr->q[iq - 1] : 0, hi = iq < tr->n_q - 1 ? tr->q[iq + 1] - tr->q[iq] : 0;
    if (tr->sgnK == 0) {
      w_q[iq] = 0.5 * (lo + hi) * primordial_spectrum(pm, tr->q[iq]) / tr->q[iq];
      continue;
    }
    if (iq == 0 && tr->sgnK > 0) lo = sqrt(tr->K);
    w_q[iq] = 0.5 * (lo + hi) * q_factor(tr, pm, iq);
  }
}

/* 4 pi int dq/q P_R Delta_l^X Delta_l'^Y, l and l' the sampled multipoles il and il2. */
static double q_integral2(const struct transfer *tr, const double *w_q, int x, int il, int y, int il2) {
  double sum = 0;
  for (int iq = 0; iq < tr->n_q; iq++) sum += w_q[iq] * transfer_delta(tr, x, il, iq) * transfer_delta(tr, y, il2, iq);
  return 4. * VF_PI * sum;
}

static double q_integral(const struct transfer *tr, const double *w_q, int x, int y, int il) {
  return q_integral2(tr, w_q, x, il, y, il);
}

/* Limber's approximation for phi phi and T phi at the sampled l >= l_switch_limber. */
struct limber {
  int n_chi, n_k;
  double *chi, *w;            /* nodes uniform in ln chi, trapezoid weights in chi */
  double *r;                  /* sinn(chi): chi when flat (background_sinn) */
  double *ln_k;
  double *lens, *lens_d2;     /* [ichi * n_k + ik]: -(phi+psi) W, and its spline in ln k */
  double *isw, *isw_d2;       /* e^-kappa (phi+psi)' */
};

static void limber_free(struct limber *lb) {
  free(lb->chi);
  free(lb->w);
  free(lb->r);
  free(lb->ln_k);
  free(lb->lens);
  free(lb->lens_d2);
  free(lb->isw);
  free(lb->isw_d2);
}

static int limber_init(struct limber *lb, const struct harmonic *hr, const struct background *ba,
                       const struct thermodynamics *th, const struct perturbations *pt, const struct transfer *tr,
                       vf_err *err) {
  const int n_k = pt->n_k, n_tau = pt->n_tau_src, n_chi = hr->limber_points;
  const double chi_star = tr->tau_0 - tr->tau_star, chi_lo = 1.;
  lb->n_chi = n_chi;
  lb->n_k = n_k;
  VF_ALLOC(err, lb->chi, n_chi);
  VF_ALLOC(err, lb->w, n_chi);
  VF_ALLOC(err, lb->r, n_chi);
  VF_ALLOC(err, lb->ln_k, n_k);
  VF_ALLOC(err, lb->lens, (size_t)n_chi * n_k);
  VF_ALLOC(err, lb->lens_d2, (size_t)n_chi * n_k);
  VF_ALLOC(err, lb->isw, (size_t)n_chi * n_k);
  VF_ALLOC(err, lb->isw_d2, (size_t)n_chi * n_k);
  for (int i = 0; i < n_chi; i++) lb->chi[i] = chi_lo * pow(chi_star / chi_lo, (i + 0.5) / n_chi);
  for (int i = 0; i < n_chi; i++) {
    double lo = i > 0 ? lb->chi[i] - lb->chi[i - 1] : lb->chi[i];
    double hi = i < n_chi - 1 ? lb->chi[i + 1] - lb->chi[i] : chi_star - lb->chi[i];
    lb->w[i] = 0.5 * (lo + hi);
    lb->r[i] = background_sinn(ba, lb->chi[i]);
  }
  const double r_star = background_sinn(ba, chi_star);
  for (int ik = 0; ik < n_k; ik++) lb->ln_k[ik] = log(pt->k[ik]);
  double *pp, *pp_d2, *emk;
  VF_ALLOC(err, pp, n_tau);
  VF_ALLOC(err, pp_d2, n_tau);
  VF_ALLOC(err, emk, n_chi);
  double *z_chi;
  VF_ALLOC(err, z_chi, n_chi);
  int status = VF_OK;
  for (int i = 0; i < n_chi && status == VF_OK; i++) {
    struct bg_point bg;
    struct thermo_point tp;
    status = background_at_tau(ba, tr->tau_0 - lb->chi[i], &bg, err);
    if (status == VF_OK) status = thermodynamics_at_z(th, bg.z < 0 ? 0 : bg.z, &tp, err);
    if (status == VF_OK) emk[i] = tp.exp_m_kappa, z_chi[i] = bg.z;
  }
  for (int ik = 0; ik < n_k && status == VF_OK; ik++) {
    for (int it = 0; it < n_tau; it++) pp[it] = perturbations_source(pt, tr->index_angle, ik, it, PT_SRC_PHI_PLUS_PSI);
    status = spline_init1(pt->tau_src, pp, n_tau, SPLINE_NOT_A_KNOT, pp_d2, err);
    int hint = 0;
    for (int i = n_chi - 1; i >= 0 && status == VF_OK; i--) {
      double v, dv, chi = lb->chi[i];
      status = spline_eval_deriv(pt->tau_src, pp, pp_d2, n_tau, 1, tr->tau_0 - chi, &v, &dv, NULL, &hint, err);
      /* the non-linear lensing potential (transfer.h: tr->nl); the late ISW stays linear */
      double nl = tr->nl != NULL ? nonlinear_density_factor(tr->nl, pt->k[ik], z_chi[i]) : 1.;
      /* curved: sinn(chi_* - chi) / (sinn(chi_*) sinn(chi)) */
      lb->lens[(size_t)i * n_k + ik] = ba->sgnK == 0 ? -v * nl * (chi_star - chi) / (chi_star * chi)
                                                     : -v * nl * background_sinn(ba, chi_star - chi) / (r_star * lb->r[i]);
      lb->isw[(size_t)i * n_k + ik] = emk[i] * dv;
    }
  }
  for (int i = 0; i < n_chi && status == VF_OK; i++) {
    status = spline_init1(lb->ln_k, lb->lens + (size_t)i * n_k, n_k, SPLINE_NOT_A_KNOT, lb->lens_d2 + (size_t)i * n_k, err);
    if (status == VF_OK)
      status = spline_init1(lb->ln_k, lb->isw + (size_t)i * n_k, n_k, SPLINE_NOT_A_KNOT, lb->isw_d2 + (size_t)i * n_k, err);
  }
  free(pp);
  free(pp_d2);
  free(emk);
  free(z_chi);
  if (status != VF_OK) vf_err_push(err, __FILE__, __LINE__, __func__);
  return status;
}

/* C_l^phiphi and C_l^Tphi by Limber at nu = l + 1/2; modes beyond the computed k range add nothing. */
static int limber_cl(const struct limber *lb, const struct primordial *pm, double nu, double *pp, double *tp,
                     vf_err *err) {
  double sum_pp = 0, sum_tp = 0;
  for (int i = 0; i < lb->n_chi; i++) {
    double k = nu / lb->r[i], ln_k = log(k); /* curved: the transverse distance sinn(chi) */
    if (ln_k <= lb->ln_k[0] || ln_k >= lb->ln_k[lb->n_k - 1]) continue;
    double lens, isw;
    VF_TRY(err, spline_eval1(lb->ln_k, lb->lens + (size_t)i * lb->n_k, lb->lens_d2 + (size_t)i * lb->n_k, lb->n_k,
                             ln_k, &lens, NULL, err));
    VF_TRY(err, spline_eval1(lb->ln_k, lb->isw + (size_t)i * lb->n_k, lb->isw_d2 + (size_t)i * lb->n_k, lb->n_k,
                             ln_k, &isw, NULL, err));
    double f = lb->w[i] / (lb->r[i] * lb->r[i]) * primordial_spectrum(pm, k) / (k * k * k);
    sum_pp += f * lens * lens;
    sum_tp += f * isw * lens;
  }
  *pp = 2. * VF_PI * VF_PI * sum_pp;
  *tp = 2. * VF_PI * VF_PI * sum_tp;
  return VF_OK;
}

/* (l + s)(l + s + 1) C_l at the sampled multipoles l_s[0..n-1] splined to every l = 2 .. l_top into cl
 * (C_l); s = dl/2 for the couplings of l to l + dl. One sample (l_s[0] = l_top) is taken as it is. */
static int spline_to_every_l(const double *l_s, const double *v, int n, int l_top, double s, double *d2, double *cl,
                             vf_err *err) {
  if (n == 1) {
    cl[l_top] = v[0] / ((l_top + s) * (l_top + s + 1.));
    return VF_OK;
  }
  VF_TRY(err, spline_init1(l_s, v, n, n >= 4 ? SPLINE_NOT_A_KNOT : SPLINE_NATURAL, d2, err));
  int hint = 0;
  for (int l = 2; l <= l_top; l++) {
    double y;
    VF_TRY(err, spline_eval1(l_s, v, d2, n, (double)l, &y, &hint, err));
    cl[l] = y / ((l + s) * (l + s + 1.));
  }
  return VF_OK;
}

static int harmonic_compute(struct harmonic *hr, const struct background *ba, const struct thermodynamics *th,
                            const struct perturbations *pt, const struct transfer *tr, const struct primordial *pm,
                            int l_max_pp, struct limber *lb, double **scratch, vf_err *err) {
  hr->l_max = tr->l_max;
  hr->l_max_pp = tr->has[TR_PHI] && l_max_pp > tr->l_max ? l_max_pp : tr->l_max;
  for (int c = 0; c < CL_N; c++) {
    hr->has[c] = c == CL_BB ? tr->has[TR_E] : (tr->has[pair_of[c][0]] && tr->has[pair_of[c][1]]);
    if (hr->has[c]) VF_ALLOC(err, hr->cl[c], hr->l_max_pp + 1);
  }
  /* the multipoles of the transfer stage, then (phi phi alone) every l_linstep to l_max_pp */
  const int n_l = tr->n_l, step = tr->pr.l_linstep;
  const int n_ext = n_l + (hr->l_max_pp - hr->l_max + step - 1) / step;
  VF_ALLOC(err, scratch[0], tr->n_q);
  VF_ALLOC(err, scratch[1], (size_t)CL_N * n_ext);
  VF_ALLOC(err, scratch[2], n_ext);
  VF_ALLOC(err, scratch[3], n_ext);
  double *w_q = scratch[0], *sampled = scratch[1], *d2 = scratch[2], *l_real = scratch[3];
  q_weights(tr, pm, w_q);
  if (tr->has[TR_PHI] && tr->n_l_phi < n_ext) VF_TRY(err, limber_init(lb, hr, ba, th, pt, tr, err));
  int j = 0, n_kept = 0; /* j: the samples kept (not the couplings' neighbours); n_kept of them below n_l */
  for (int il = 0; il < n_ext; il++) {
    if (il < n_l && tr->l_neighbour_only[il]) continue;
    int l = il < n_l ? tr->l[il] : (il + 1 - n_l) * step + hr->l_max;
    if (l > hr->l_max_pp) l = hr->l_max_pp;
    if (il < n_l) n_kept++;
    l_real[j] = l;
    for (int c = 0; c < CL_N; c++) {
      double *v = sampled + (size_t)c * n_ext + j;
      *v = 0;
      if (!hr->has[c] || c == CL_BB || (il >= n_l && c != CL_PP)) continue;
      int uses_phi = pair_of[c][0] == TR_PHI || pair_of[c][1] == TR_PHI;
      if (uses_phi && il >= tr->n_l_phi) {
        double pp, tp;
        VF_TRY(err, limber_cl(lb, pm, l + 0.5, &pp, &tp, err));
        *v = c == CL_PP ? pp : (c == CL_TP ? tp : 0);
      } else {
        *v = q_integral(tr, w_q, pair_of[c][0], pair_of[c][1], il);
      }
      *v *= l * (l + 1.);
    }
    j++;
  }
  for (int c = 0; c < CL_N; c++) {
    if (!hr->has[c]) continue;
    int n = c == CL_PP ? j : n_kept;
    VF_TRY(err, spline_to_every_l(l_real, sampled + (size_t)c * n_ext, n, c == CL_PP ? hr->l_max_pp : hr->l_max, 0.,
                                  d2, hr->cl[c], err));
  }
  return VF_OK;
}

int harmonic_init(struct harmonic *hr, const struct background *ba, const struct thermodynamics *th,
                  const struct perturbations *pt, const struct transfer *tr, const struct primordial *pm,
                  int l_max_pp, vf_err *err) {
  struct limber lb;
  memset(&lb, 0, sizeof lb);
  double *scratch[4] = {NULL, NULL, NULL, NULL};
  int status = harmonic_compute(hr, ba, th, pt, tr, pm, l_max_pp, &lb, scratch, err);
  limber_free(&lb);
  for (int i = 0; i < 4; i++) free(scratch[i]);
  if (status != VF_OK) {
    harmonic_free(hr);
    vf_err_push(err, __FILE__, __LINE__, __func__);
  }
  return status;
}

void harmonic_free(struct harmonic *hr) {
  for (int c = 0; c < CL_N; c++) {
    free(hr->cl[c]);
    hr->cl[c] = NULL;
  }
}

/* The couplings of one pair at dl into I (l_top + 1 values), sampled at the C_l's multipoles l (and
 * at l_top - dl) from Delta_l and the neighbour Delta_l+dl. */
static int couplings_of_pair(const struct transfer *tr, const struct primordial *pm, const struct limber *lb,
                             const double *w_q, int pair, int dl, int l_top, double *I, double **scratch,
                             vf_err *err) {
  const int x = coupling_types[pair][0], y = coupling_types[pair][1];
  const int uses_phi = x == TR_PHI || y == TR_PHI;
  double *l_s = scratch[0], *v = scratch[1], *d2 = scratch[2];
  int n = 0;
  for (int il = 0, il2 = 0; il < tr->n_l && tr->l[il] + dl <= l_top; il++) {
    const int l = tr->l[il];
    if (tr->l_neighbour_only[il] && l + dl != l_top) continue; /* sampled as the C_l are */
    while (il2 < tr->n_l && tr->l[il2] < l + dl) il2++;
    if (il2 == tr->n_l || tr->l[il2] != l + dl) continue;
    double value;
    if (uses_phi && il2 >= tr->n_l_phi) {
      double pp, tp;
      VF_TRY(err, limber_cl(lb, pm, sqrt((l + 0.5) * (l + dl + 0.5)), &pp, &tp, err));
      value = pair == HC_PP ? pp : (pair == HC_TP || pair == HC_PT) ? tp : 0;
    } else {
      value = q_integral2(tr, w_q, x, il, y, il2);
    }
    double l_m = l + 0.5 * dl;
    l_s[n] = l;
    v[n++] = l_m * (l_m + 1.) * value;
  }
  VF_CHECK(err, n >= 1 && l_s[n - 1] == l_top - dl,
           "harmonic_couplings: the transfer stage did not sample l + %d up to l = %d", dl, l_top);
  return spline_to_every_l(l_s, v, n, l_top - dl, 0.5 * dl, d2, I, err);
}

static int couplings_compute(const struct harmonic *hr_settings, const struct background *ba,
                             const struct thermodynamics *th, const struct perturbations *pt,
                             const struct transfer *tr, const struct primordial *pm, int l_top,
                             double *I[HC_N][HC_N_DL], struct limber *lb, double **scratch, vf_err *err) {
  VF_CHECK(err, l_top >= 6 && l_top <= tr->l_max, "harmonic_couplings: l_top = %d outside [6, %d]", l_top, tr->l_max);
  VF_ALLOC(err, scratch[0], tr->n_q);
  for (int i = 1; i < 4; i++) VF_ALLOC(err, scratch[i], tr->n_l);
  q_weights(tr, pm, scratch[0]);
  if (tr->has[TR_PHI] && tr->n_l_phi < tr->n_l) VF_TRY(err, limber_init(lb, hr_settings, ba, th, pt, tr, err));
  for (int p = 0; p < HC_N; p++) {
    if (!tr->has[coupling_types[p][0]] || !tr->has[coupling_types[p][1]]) continue;
    for (int d = 0; d < HC_N_DL; d++) {
      VF_ALLOC(err, I[p][d], l_top + 1);
      VF_TRY(err, couplings_of_pair(tr, pm, lb, scratch[0], p, 2 * d, l_top, I[p][d], scratch + 1, err));
    }
  }
  return VF_OK;
}

int harmonic_couplings(const struct harmonic *hr_settings, const struct background *ba,
                       const struct thermodynamics *th, const struct perturbations *pt, const struct transfer *tr,
                       const struct primordial *pm, int l_top, double *I[HC_N][HC_N_DL], vf_err *err) {
  for (int p = 0; p < HC_N; p++)
    for (int d = 0; d < HC_N_DL; d++) I[p][d] = NULL;
  struct limber lb;
  memset(&lb, 0, sizeof lb);
  double *scratch[4] = {NULL, NULL, NULL, NULL};
  int status = couplings_compute(hr_settings, ba, th, pt, tr, pm, l_top, I, &lb, scratch, err);
  limber_free(&lb);
  for (int i = 0; i < 4; i++) free(scratch[i]);
  if (status != VF_OK) {
    for (int p = 0; p < HC_N; p++)
      for (int d = 0; d < HC_N_DL; d++) {
        free(I[p][d]);
        I[p][d] = NULL;
      }
    vf_err_push(err, __FILE__, __LINE__, __func__);
  }
  return status;
}

static void add_component(struct harmonic *hr, double *I[HC_N][HC_N_DL], const struct harmonic *h,
                          double *J[HC_N][HC_N_DL], int l_top) {
  for (int c = 0; c < CL_N; c++)
    if (hr->has[c] && h->has[c])
      for (int l = 0; l <= hr->l_max_pp && l <= h->l_max_pp; l++) hr->cl[c][l] += h->cl[c][l];
  for (int p = 0; I != NULL && p < HC_N; p++)
    for (int d = 0; d < HC_N_DL; d++)
      if (I[p][d] != NULL && J[p][d] != NULL)
        for (int l = 0; l <= l_top; l++) I[p][d][l] += J[p][d][l];
}

int harmonic_add_components(struct harmonic *hr, double *I[HC_N][HC_N_DL], const struct harmonic *hr_settings,
                            const struct transfer *tr_settings, const struct background *ba,
                            const struct thermodynamics *th, const struct perturbations *pt, int ia,
                            const struct primordial *pm, int l_top, vf_err *err) {
  for (int ic = 1; ic < pt->n_comp; ic++) {
    const struct perturbations view = perturbations_component(pt, ic);
    struct transfer tr = *tr_settings;
    VF_TRY(err, transfer_init(&tr, ba, th, &view, ia, err));
    struct harmonic h = *hr_settings;
    double *J[HC_N][HC_N_DL] = {{NULL}};
    int status = harmonic_init(&h, ba, th, &view, &tr, pm, view.l_max_sources_phi, err);
    if (status == VF_OK && I != NULL) status = harmonic_couplings(hr_settings, ba, th, &view, &tr, pm, l_top, J, err);
    transfer_free(&tr);
    if (status == VF_OK) add_component(hr, I, &h, J, l_top);
    harmonic_free(&h);
    for (int p = 0; p < HC_N; p++)
      for (int d = 0; d < HC_N_DL; d++) free(J[p][d]);
    VF_TRY(err, status);
  }
  return VF_OK;
}
