/* Transfer stage: line-of-sight integrals of the sources (include/cmb/transfer.h). */
#include "transfer.h"

#include "nonlinear.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "constants.h"
#include "hyperspherical.h"
#include "spline.h"

static void precision_defaults(struct transfer_precision *pr) {
  pr->l_logstep = 1.12;
  pr->l_linstep = 30;
  pr->tensor_l_linstep = 10;
  pr->q_linstep = 0.25;
  pr->q_logstep = 0.02;
  pr->bessel_x_step = 0.25;
  pr->bessel_j_cut = 1e-10;
  pr->l_switch_limber = 40;
  pr->phi_points_per_period = 6;
  pr->phi_q_max_over_l = 0.01;
  pr->points_per_period = 6;
  pr->late_q_max = 0.05;
  pr->taper_periods = 3;
  pr->late_q_blend = 1.25;
}

int transfer_read(struct transfer *tr, struct ini *ini, vf_err *err) {
  memset(tr, 0, sizeof *tr);
  struct transfer_precision *pr = &tr->pr;
  precision_defaults(pr);
  char where[256];
  const struct {
    const char *key;
    double *value;
    double lo, hi;
  } reals[] = {
      {"l_logstep", &pr->l_logstep, 1.001, 2.},
      {"q_linstep", &pr->q_linstep, 1e-3, 2.},
      {"q_logstep", &pr->q_logstep, 1e-3, 1.},
      {"bessel_x_step", &pr->bessel_x_step, 1e-3, 1.},
      {"bessel_j_cut", &pr->bessel_j_cut, 0., 1e-2},
      {"phi_points_per_period", &pr->phi_points_per_period, 2., 1000.},
      {"phi_q_max_over_l", &pr->phi_q_max_over_l, 1e-5, 1.},
      {"transfer_points_per_period", &pr->points_per_period, 2., 1000.},
      {"transfer_late_q_max", &pr->late_q_max, 0., 10.},
      {"transfer_taper_periods", &pr->taper_periods, 0.5, 1000.},
      {"transfer_late_q_blend", &pr->late_q_blend, 1.01, 100.},
  };
  for (size_t i = 0; i < sizeof reals / sizeof reals[0]; i++) {
    VF_TRY(err, ini_get_double(ini, reals[i].key, reals[i].value, NULL, err));
    VF_CHECK(err, *reals[i].value >= reals[i].lo && *reals[i].value <= reals[i].hi, "%s: %g must be in [%g, %g]",
             ini_where(ini, reals[i].key, where, sizeof where), *reals[i].value, reals[i].lo, reals[i].hi);
  }
  VF_TRY(err, ini_get_int(ini, "l_linstep", &pr->l_linstep, NULL, err));
  VF_CHECK(err, pr->l_linstep >= 1 && pr->l_linstep <= 1000, "%s: %d must be in [1, 1000]",
           ini_where(ini, "l_linstep", where, sizeof where), pr->l_linstep);
  VF_TRY(err, ini_get_int(ini, "tensor_l_linstep", &pr->tensor_l_linstep, NULL, err));
  VF_CHECK(err, pr->tensor_l_linstep >= 1 && pr->tensor_l_linstep <= 1000, "%s: %d must be in [1, 1000]",
           ini_where(ini, "tensor_l_linstep", where, sizeof where), pr->tensor_l_linstep);
  VF_TRY(err, ini_get_int(ini, "l_switch_limber", &pr->l_switch_limber, NULL, err));
  VF_CHECK(err, pr->l_switch_limber >= 2, "%s: %d must be at least 2",
           ini_where(ini, "l_switch_limber", where, sizeof where), pr->l_switch_limber);
  VF_TRY(err, ini_get_int(ini, "transfer_verbose", &tr->verbose, NULL, err));
  /* physics switches of the temperature source */
  char list[256] = "";
  int found;
  VF_TRY(err, ini_get_string(ini, "temperature contributions", list, sizeof list, &found, err));
  tr->switch_sw = tr->switch_eisw = tr->switch_lisw = tr->switch_dop = tr->switch_pol = !found;
  char *save = NULL;
  for (char *item = strtok_r(list, ", \t", &save); found && item != NULL; item = strtok_r(NULL, ", \t", &save)) {
    int *sw = strcmp(item, "tsw") == 0 ? &tr->switch_sw : strcmp(item, "eisw") == 0 ? &tr->switch_eisw
            : strcmp(item, "lisw") == 0 ? &tr->switch_lisw : strcmp(item, "dop") == 0 ? &tr->switch_dop
            : strcmp(item, "pol") == 0 ? &tr->switch_pol : NULL;
    VF_CHECK(err, sw != NULL, "%s: '%s' is not one of tsw, eisw, lisw, dop, pol",
             ini_where(ini, "temperature contributions", where, sizeof where), item);
    *sw = 1;
  }
  tr->z_isw = 50;
  VF_TRY(err, ini_get_double(ini, "early/late isw redshift", &tr->z_isw, NULL, err));
  VF_CHECK(err, tr->z_isw >= 0 && tr->z_isw < 1e4, "%s: %g must be in [0, 1e4)",
           ini_where(ini, "early/late isw redshift", where, sizeof where), tr->z_isw);
  return VF_OK;
}

/* 2, 3, ... with ratio l_logstep until the step reaches l_linstep, then linear; l_max last. With
 * l_neighbours_top > 0, also l + 2 and l + 4 for each of those l <= l_neighbours_top, and the top
 * itself with its two lower neighbours, so that the couplings of l to l + 2 and l + 4 are sampled
 * wherever C_l is (harmonic_couplings). */
static int build_l_list(struct transfer *tr, vf_err *err) {
  const struct transfer_precision *pr = &tr->pr;
  const int top = tr->l_neighbours_top < tr->l_max ? tr->l_neighbours_top : tr->l_max;
  char *want;
  VF_ALLOC(err, want, tr->l_max + 1);
  int last = 2; /* the last multipole of the steps below l_max */
  for (int l = 2; l < tr->l_max;) { /* 1: the C_l's multipoles, 2: a neighbour only */
    last = l;
    want[l] = 1;
    for (int d = 2; l <= top && d <= 4; d += 2)
      if (l + d <= tr->l_max && !want[l + d]) want[l + d] = 2;
    int step = (int)(l * (pr->l_logstep - 1.));
    if (step < 1) step = 1;
    if (step > pr->l_linstep) step = pr->l_linstep;
    l += step;
  }
  want[tr->l_max] = 1;
  want[(last + tr->l_max) / 2] = 1; /* the spline's end condition is poor over a full last step */
  for (int d = 0; top > 0 && d <= 4; d += 2)
    if (top - d >= 2 && !want[top - d]) want[top - d] = 2;
  tr->n_l = 0;
  for (int l = 2; l <= tr->l_max; l++) tr->n_l += want[l] != 0;
  tr->l = vf_calloc((size_t)tr->n_l, sizeof *tr->l, err);
  tr->l_neighbour_only = tr->l == NULL ? NULL : vf_calloc((size_t)tr->n_l, sizeof *tr->l_neighbour_only, err);
  for (int l = 2, n = 0; tr->l_neighbour_only != NULL && l <= tr->l_max; l++)
    if (want[l]) {
      tr->l_neighbour_only[n] = want[l] == 2;
      tr->l[n++] = l;
    }
  free(want);
  VF_CHECK(err, tr->l_neighbour_only != NULL, "transfer: no room for %d multipoles", tr->n_l);
  tr->n_l_phi = 0;
  while (tr->n_l_phi < tr->n_l && tr->l[tr->n_l_phi] < tr->pr.l_switch_limber) tr->n_l_phi++;
  return VF_OK;
}

/* What every q shares: the sources splined in k, the source times with their trapezoid weights
 * and e^-kappa, the Bessel table. */
struct los {
  const struct perturbations *pt;
  const double *sources;  /* the sources of the angle: n_k rows of n_tau * PT_N_SRC */
  const double *d2k;      /* their splines in k */
  const double *exp_m_kappa;
  const double *z_src;    /* z at the source times (with tr->nl) */
  int i_star;             /* first source time after tau_star */
  struct bessel_table own_bt; /* unless the caller's cache serves */
  const struct bessel_table *bt;
};

#define TR_Q_BLOCK 16 /* q values sharing a pass over the multipoles */

/* One thread's scratch. */
struct los_work {
  double *s;              /* the sources at q: n_tau * PT_N_SRC */
  double *pp, *pp_d2;     /* phi + psi and its spline in tau */
  double *pl, *pl_d2;     /* the lensing potential's: pp with the non-linear factor (tr->nl), its spline */
  double *tt, *tt_d2;     /* the temperature and polarisation sources (T0 with ISW, T1, PI) and their splines */
  int n_node, cap_node;   /* the integration nodes at this q: tau, weight, T0, T1, PI */
  double *node;
  double *coef;           /* per q of a block, per node: x and the coefficients of j and j' */
  int n_coef[TR_Q_BLOCK]; /* nodes with coefficients, per q of the block */
  int coef_cap;           /* nodes per q that coef has room for */
  double *phi[HYPERSPHERICAL_BATCH], *dphi[HYPERSPHERICAL_BATCH]; /* curved space: Phi_l^nu and dPhi_l/dchi at a
                                                                   * batch of nodes, l = 0 .. l_max + 1 */
  double *sum;            /* curved space: 2 n_l sums (T, E) */
  struct hyperspherical_coef hc; /* curved space: the recurrences' coefficients at this q's nu */
};

enum { NODE_TAU, NODE_W, NODE_T0, NODE_T1, NODE_PI, NODE_N };
enum { COEF_X, COEF_J, COEF_J_LL, COEF_DJ, COEF_E, COEF_N };

/* The coefficients of j_l and j_l' at the nodes of this q (into coef, COEF_N per node), with
 * j'' = -2 j'/x + (l(l+1)/x^2 - 1) j (Bessel's equation):
 *   T: j [w T0 - 2P + l(l+1) 3P/x^2] + j' [w T1 - 6P/x],  P = w PI/16 (pol switch),   E: j w PI/x^2.
 * Returns the number of nodes with x > 0. */
static int coefficients(const struct transfer *tr, const struct los_work *w, double q, double *coef) {
  const double pol_t = tr->switch_pol / 16., on_t = tr->has[TR_T], on_e = tr->has[TR_E];
  int n = 0;
  for (; n < w->n_node; n++) {
    const double *nd = w->node + (size_t)n * NODE_N;
    double x = q * (tr->tau_0 - nd[NODE_TAU]);
    if (x <= 0) break; /* tau_0 */
    double P = pol_t * nd[NODE_W] * nd[NODE_PI], inv_x = 1. / x, *c = coef + (size_t)n * COEF_N;
    c[COEF_X] = x;
    c[COEF_J] = on_t * (nd[NODE_W] * nd[NODE_T0] - 2. * P);
    c[COEF_J_LL] = on_t * 3. * P * inv_x * inv_x;
    c[COEF_DJ] = on_t * (nd[NODE_W] * nd[NODE_T1] - 6. * P * inv_x);
    c[COEF_E] = on_e * nd[NODE_W] * nd[NODE_PI] * inv_x * inv_x;
  }
  return n;
}

/* The same in a curved space (transfer.h): COEF_X holds chi = sqrt|K| (tau_0 - tau), 1/x becomes
 * X = sqrt|K| / (k sinK chi) in the j_l / x^2 terms and C = sqrt|K| cotK chi / k in the j' / x one,
 * and the terms of (3 j'' + j)/2 and E carry 1/s_2. */
static int coefficients_curved(const struct transfer *tr, const struct los_work *w, double q, double k,
                               double *coef) {
  const double pol_t = tr->switch_pol / 16., on_t = tr->has[TR_T], on_e = tr->has[TR_E];
  const double r = sqrt(fabs(tr->K)), inv_s2 = 1. / sqrt(1. - 3. * tr->K / (k * k));
  int n = 0;
  for (; n < w->n_node; n++) {
    const double *nd = w->node + (size_t)n * NODE_N;
    double chi = r * (tr->tau_0 - nd[NODE_TAU]);
    if (q * (tr->tau_0 - nd[NODE_TAU]) <= 0) break; /* tau_0 */
    double sK = tr->sgnK > 0 ? sin(chi) : sinh(chi), cK = (tr->sgnK > 0 ? cos(chi) : cosh(chi)) / sK;
    double X = r / (k * sK), C = r * cK / k;
    double P = pol_t * nd[NODE_W] * nd[NODE_PI] * inv_s2, *c = coef + (size_t)n * COEF_N;
    c[COEF_X] = chi;
    c[COEF_J] = on_t * (nd[NODE_W] * nd[NODE_T0] - 2. * P);
    c[COEF_J_LL] = on_t * 3. * P * X * X;
    c[COEF_DJ] = on_t * (nd[NODE_W] * nd[NODE_T1] - 6. * P * C);
    c[COEF_E] = on_e * nd[NODE_W] * nd[NODE_PI] * X * X * inv_s2;
  }
  return n;
}

/* nu = q / sqrt|K|; in a closed space an integer where q is one (the grid's first values) */
static double nu_of_q(const struct transfer *tr, double q) {
  double nu = q / sqrt(fabs(tr->K)), n = nearbyint(nu);
  return tr->sgnK > 0 && fabs(nu - n) < 1e-9 * nu ? n : nu;
}

/* Delta_l^T and Delta_l^E at one q of a curved space: Phi_l^nu(chi) and its derivative by their
 * recurrence at each node (up to the multipoles it reaches: Phi_l is negligible beyond
 * 1.3 nu sinK chi + 40, past its turning point nu sinK chi), summed into every sampled l. */
static int los_curved(const struct transfer *tr, struct los_work *w, const double *coef, int n_coef, double q,
                      double k, int iq, vf_err *err) {
  const double r = sqrt(fabs(tr->K)), dk = r / k;
  const double nu = nu_of_q(tr, q);
  double *sum_t = w->sum, *sum_e = w->sum + tr->n_l;
  for (int il = 0; il < tr->n_l; il++) sum_t[il] = sum_e[il] = 0;
  const int l_top = tr->l[tr->n_l - 1];
  /* the nodes in batches of HYPERSPHERICAL_BATCH (hyperspherical.h) */
  int idx[HYPERSPHERICAL_BATCH], cap[HYPERSPHERICAL_BATCH], n_b = 0;
  double chi_b[HYPERSPHERICAL_BATCH];
  for (int i = 0; i <= n_coef; i++) {
    if (i < n_coef) {
      double chi = coef[(size_t)i * COEF_N + COEF_X], sK = tr->sgnK > 0 ? sin(chi) : sinh(chi);
      double reach = 1.3 * nu * sK + 40.;
      int l_cap = reach < l_top ? (int)reach : l_top;
      if (l_cap < tr->l[0]) continue;
      idx[n_b] = i, cap[n_b] = l_cap, chi_b[n_b] = chi;
      if (++n_b < HYPERSPHERICAL_BATCH) continue;
    }
    if (n_b == 0) break;
    VF_TRY(err, hyperspherical_phi_batch(&w->hc, n_b, chi_b, cap, w->phi, w->dphi, tr->n_l, tr->l, err));
    for (int b = 0; b < n_b; b++) {
      const double *c = coef + (size_t)idx[b] * COEF_N, *phi = w->phi[b], *dphi = w->dphi[b];
      for (int il = 0; il < tr->n_l && tr->l[il] <= cap[b]; il++) {
        const int l = tr->l[il];
        double ph = phi[l], d = dk * dphi[l];
        sum_t[il] += ph * (c[COEF_J] + l * (l + 1.) * c[COEF_J_LL]) + d * c[COEF_DJ];
        sum_e[il] += ph * c[COEF_E];
      }
    }
    n_b = 0;
  }
  for (int il = 0; il < tr->n_l; il++) {
    const int l = tr->l[il];
    const double e_norm = sqrt((l + 2.) * (l + 1.) * l * (l - 1.)) * 3. / 16.;
    if (tr->has[TR_T]) tr->delta[((size_t)TR_T * tr->n_l + il) * tr->n_q + iq] = sum_t[il];
    if (tr->has[TR_E]) tr->delta[((size_t)TR_E * tr->n_l + il) * tr->n_q + iq] = e_norm * sum_e[il];
  }
  return VF_OK;
}

/* Delta_l^T and Delta_l^E for every sampled l at the n_b q values iq0 .. iq0 + n_b - 1 of a block,
 * multipole by multipole so that the window of the Bessel table each l reads is reused across the
 * block (it moves by dq (tau_0 - tau) from one q to the next). */
static void los_block(const struct transfer *tr, const struct los *ls, const struct los_work *w, int iq0, int n_b) {
  for (int il = 0; il < tr->n_l; il++) {
    const int l = tr->l[il];
    const double x_min = bessel_table_x_min(ls->bt, il), ll1 = l * (l + 1.);
    const double e_norm = sqrt((l + 2.) * (l + 1.) * l * (l - 1.)) * 3. / 16.;
    for (int b = 0; b < n_b; b++) {
      const double *coef = w->coef + (size_t)b * w->coef_cap * COEF_N;
      double sum_t = 0, sum_e = 0;
      for (int i = 0; i < w->n_coef[b]; i++) {
        const double *c = coef + (size_t)i * COEF_N;
        if (c[COEF_X] < x_min) break; /* x decreases along the nodes */
        double dj, j = bessel_table_j_and_dj(ls->bt, il, c[COEF_X], &dj);
        sum_t += j * (c[COEF_J] + ll1 * c[COEF_J_LL]) + dj * c[COEF_DJ];
        sum_e += j * c[COEF_E];
      }
      if (tr->has[TR_T]) tr->delta[((size_t)TR_T * tr->n_l + il) * tr->n_q + iq0 + b] = sum_t;
      if (tr->has[TR_E]) tr->delta[((size_t)TR_E * tr->n_l + il) * tr->n_q + iq0 + b] = e_norm * sum_e;
    }
  }
}

/* Delta_l^phi at one q for l < l_switch_limber: phi + psi splined in tau onto a grid of
 * phi_points_per_period points per 2 pi / q (the source times are too sparse for j_l there). */
static int los_lensing(const struct transfer *tr, const struct los *ls, struct los_work *w, double q, int iq,
                       vf_err *err) {
  if (q > tr->pr.phi_q_max_over_l * (tr->l[0] + 25.)) return VF_OK;
  const struct perturbations *pt = ls->pt;
  const double chi_star = tr->tau_0 - tr->tau_star;
  const double h_max = 2. * VF_PI / (q * tr->pr.phi_points_per_period);
  /* at least 400 steps: counted as such, since ceil(chi_star / (chi_star / 400)) is 400 or 401 by rounding, and that
   * flip moved C_2^phiphi by 7e-6 between cosmologies 1e-8 apart */
  const int n_f = (int)fmax(400., ceil(chi_star / h_max)) + 1;
  const double h = chi_star / (n_f - 1);
  for (int il = 0; il < tr->n_l_phi; il++) tr->delta[((size_t)TR_PHI * tr->n_l + il) * tr->n_q + iq] = 0;
  int hint = 0, n_l = 0; /* the multipoles that reach this q: q <= phi_q_max_over_l (l + 25) */
  while (n_l < tr->n_l_phi && q <= tr->pr.phi_q_max_over_l * (tr->l[n_l] + 25.)) n_l++;
  /* curved: sinn in the kernel and Phi_l^nu(sqrt|K| chi) (transfer.h) */
  const double r = sqrt(fabs(tr->K));
  const double sinn_star = tr->sgnK == 0 ? chi_star : (tr->sgnK > 0 ? sin(r * chi_star) : sinh(r * chi_star)) / r;
  for (int f = 1; f < n_f - 1; f++) { /* the kernel vanishes at both ends */
    double chi = f * h, tau = tr->tau_0 - chi, pp;
    vf_err ignore;
    spline_eval1(pt->tau_src, w->pl, w->pl_d2, pt->n_tau_src, tau, &pp, &hint, &ignore);
    if (tr->sgnK == 0) {
      double kernel = -h * pp * (chi_star - chi) / (chi_star * chi);
      double x = q * chi;
      for (int il = 0; il < n_l; il++)
        tr->delta[((size_t)TR_PHI * tr->n_l + il) * tr->n_q + iq] += kernel * bessel_table_j(ls->bt, il, x);
      continue;
    }
    double s = tr->sgnK > 0 ? sin(r * chi) / r : sinh(r * chi) / r;
    double s_to = tr->sgnK > 0 ? sin(r * (chi_star - chi)) / r : sinh(r * (chi_star - chi)) / r;
    double kernel = -h * pp * s_to / (sinn_star * s);
    if (n_l == 0) continue;
    VF_TRY(err, hyperspherical_phi_at(&w->hc, r * chi, tr->l[n_l - 1], w->phi[0], NULL, err));
    for (int il = 0; il < n_l; il++) tr->delta[((size_t)TR_PHI * tr->n_l + il) * tr->n_q + iq] += kernel * w->phi[0][tr->l[il]];
  }
  return VF_OK;
}

static int add_node(struct los_work *w, double tau, double weight, const double *v, vf_err *err) {
  if (w->n_node == w->cap_node) {
    int cap = 2 * w->cap_node + 256;
    double *grown = realloc(w->node, sizeof(double) * NODE_N * cap);
    VF_CHECK(err, grown != NULL, "transfer: out of memory for %d integration nodes", cap);
    w->node = grown;

    w->cap_node = cap;
  }
  double *nd = w->node + (size_t)w->n_node++ * NODE_N;
  nd[NODE_TAU] = tau;
  nd[NODE_W] = weight;
  nd[NODE_T0] = v[0];
  nd[NODE_T1] = v[1];
  nd[NODE_PI] = v[2];
  return VF_OK;
}

/* The sources at q, with S_T0's ISW term e^-kappa (phi + psi)' from the spline in tau, as
 * integration nodes: the source times while their step resolves j_l (q h <= 2 pi /
 * points_per_period), then a grid of that step splined from the sources (reionisation, late ISW)
 * to tau_0, or beyond late_q_max to the end of a taper (below: these late sources oscillate many
 * times over a source that varies slowly, and cancel; late_q_max is measured in the tests). */
static int sources_at_q(const struct transfer *tr, const struct los *ls, struct los_work *w, double q, double k,
                        int *hint, vf_err *err) {
  const struct perturbations *pt = ls->pt;
  const int n_tau = pt->n_tau_src;
  VF_TRY(err, spline_eval(pt->k, ls->sources, ls->d2k, pt->n_k, n_tau * PT_N_SRC, k, w->s, hint, err));
  for (int i = 0; i < n_tau; i++) w->pp[i] = w->s[(size_t)i * PT_N_SRC + PT_SRC_PHI_PLUS_PSI];
  VF_TRY(err, spline_init1(pt->tau_src, w->pp, n_tau, SPLINE_NOT_A_KNOT, w->pp_d2, err));
  if (tr->nl != NULL && tr->has[TR_PHI] && q <= tr->pr.phi_q_max_over_l * (tr->l[0] + 25.)) {
    for (int i = 0; i < n_tau; i++) w->pl[i] = w->pp[i] * nonlinear_density_factor(tr->nl, k, ls->z_src[i]);
    VF_TRY(err, spline_init1(pt->tau_src, w->pl, n_tau, SPLINE_NOT_A_KNOT, w->pl_d2, err));
  }
  for (int i = 0; i < n_tau; i++) {
    int a = i < n_tau - 1 ? i : i - 1;
    double hh = pt->tau_src[a + 1] - pt->tau_src[a], slope = (w->pp[a + 1] - w->pp[a]) / hh;
    double pp_prime = i < n_tau - 1 ? slope - hh * (2. * w->pp_d2[a] + w->pp_d2[a + 1]) / 6.
                                    : slope + hh * (w->pp_d2[a] + 2. * w->pp_d2[a + 1]) / 6.;
    const double *s = w->s + (size_t)i * PT_N_SRC;
    int isw = pt->tau_src[i] < tr->tau_isw ? tr->switch_eisw : tr->switch_lisw;
    w->tt[3 * i] = tr->switch_sw * s[PT_SRC_T0] + isw * ls->exp_m_kappa[i] * pp_prime;
    w->tt[3 * i + 1] = tr->switch_dop * s[PT_SRC_T1];
    w->tt[3 * i + 2] = s[PT_SRC_PI];
  }
  const double h_res = 2. * VF_PI / (q * tr->pr.points_per_period);
  /* the source times through recombination (to tau_rec_end: there the sources are smooth, compact
   * in time, and the trapezoid rule converges fast), then those still resolving j_l */
  int i_c = 0;
  while (i_c < n_tau - 1 && (pt->tau_src[i_c + 1] <= pt->tau_rec_end || pt->tau_src[i_c + 1] - pt->tau_src[i_c] <= h_res))
    i_c++;
  /* then to tau_0 on a grid of that step, the sources splined. Beyond late_q_max the late sources
   * oscillate many times against j_l and cancel: the line of sight ends with a taper over
   * taper_periods of j_l from the end of recombination on, on the source times (an abrupt end would
   * leave the boundary term of the oscillating integral, S(tau_c)/q). The taper comes in smoothly in
   * q, from none at late_q_max to whole at late_q_blend late_q_max: the grid goes on beyond the
   * taper with the weight b, which falls from 1 to 0 as a half cosine, and the taper is
   * b + (1 - b) (1 + cos)/2. An abrupt switch is a jump in Delta_l(q) that the q grid samples where
   * its nodes happen to fall (2e-4 in TT at l ~ 650 between a flat and a nearly flat grid). */
  const double q_lo = tr->pr.late_q_max, q_hi = tr->pr.late_q_max * tr->pr.late_q_blend;
  double keep = 1., taper_end = tr->tau_0; /* b, and the taper's last source time */
  if (q > q_lo) {
    keep = q >= q_hi ? 0. : 0.5 * (1. + cos(VF_PI * (q - q_lo) / (q_hi - q_lo)));
    taper_end = pt->tau_rec_end + tr->pr.taper_periods * 2. * VF_PI / q;
    while (i_c < n_tau - 1 && pt->tau_src[i_c] < taper_end) i_c++;
    while (i_c > 0 && pt->tau_src[i_c - 1] >= taper_end) i_c--;
    taper_end = pt->tau_src[i_c];
  }
  w->n_node = 0;
  for (int i = 0; i <= i_c; i++) {
    double lo = i > 0 ? pt->tau_src[i] - pt->tau_src[i - 1] : 0;
    double hi = i < i_c ? pt->tau_src[i + 1] - pt->tau_src[i] : 0;
    VF_TRY(err, add_node(w, pt->tau_src[i], 0.5 * (lo + hi), w->tt + 3 * i, err));
  }
  if (keep > 0 && i_c < n_tau - 1) {
    VF_TRY(err, spline_init(pt->tau_src, w->tt, n_tau, 3, SPLINE_NOT_A_KNOT, w->tt_d2, err));
    const double tau_c = pt->tau_src[i_c], span = tr->tau_0 - tau_c;
    const int n_f = (int)ceil(span / h_res) + 1;
    const double h = span / (n_f - 1);
    w->node[(size_t)(w->n_node - 1) * NODE_N + NODE_W] += 0.5 * h;
    int hint_tau = i_c;
    for (int f = 1; f < n_f; f++) {
      double tau = f == n_f - 1 ? tr->tau_0 : tau_c + f * h, v[3];
      VF_TRY(err, spline_eval(pt->tau_src, w->tt, w->tt_d2, n_tau, 3, fmin(tau, pt->tau_src[n_tau - 1]), v, &hint_tau, err));
      VF_TRY(err, add_node(w, tau, f == n_f - 1 ? 0.5 * h : h, v, err));
    }
  }
  if (q > q_lo)
    for (int i = 0; i < w->n_node; i++) {
      double *nd = w->node + (size_t)i * NODE_N, tau = nd[NODE_TAU];
      if (tau <= pt->tau_rec_end) continue;
      double taper = tau >= taper_end ? 0. : 0.5 * (1. + cos(VF_PI * (tau - pt->tau_rec_end) / (taper_end - pt->tau_rec_end)));
      nd[NODE_W] *= keep + (1. - keep) * taper;
    }
  return VF_OK;
}

static int compute_all_q(struct transfer *tr, struct los *ls, vf_err *err) {
  const struct perturbations *pt = ls->pt;
  const int n_tau = pt->n_tau_src;
  int status = VF_OK;
#pragma omp parallel
  {
    struct los_work w = {0};
    vf_err local;
    vf_err_clear(&local);
    int ok = (w.s = malloc(sizeof(double) * n_tau * PT_N_SRC)) != NULL;
    ok = ok && (w.pp = malloc(sizeof(double) * n_tau)) != NULL && (w.pp_d2 = malloc(sizeof(double) * n_tau)) != NULL;
    if (tr->nl != NULL)
      ok = ok && (w.pl = malloc(sizeof(double) * n_tau)) != NULL && (w.pl_d2 = malloc(sizeof(double) * n_tau)) != NULL;
    else
      w.pl = w.pp, w.pl_d2 = w.pp_d2;
    ok = ok && (w.tt = malloc(sizeof(double) * 3 * n_tau)) != NULL && (w.tt_d2 = malloc(sizeof(double) * 3 * n_tau)) != NULL;
    /* at most every source time and the late grid of the largest q that has one */
    w.coef_cap = n_tau + (int)ceil(tr->tau_0 * tr->pr.points_per_period * tr->pr.late_q_max * tr->pr.late_q_blend /
                                   (2. * VF_PI)) + 4;
    ok = ok && (w.coef = malloc(sizeof(double) * COEF_N * TR_Q_BLOCK * w.coef_cap)) != NULL;
    if (tr->sgnK != 0) {
      for (int b = 0; b < HYPERSPHERICAL_BATCH; b++)
        ok = ok && (w.phi[b] = malloc(sizeof(double) * (tr->l_max + 2))) != NULL &&
             (w.dphi[b] = malloc(sizeof(double) * (tr->l_max + 2))) != NULL;
      ok = ok && (w.sum = malloc(sizeof(double) * 2 * tr->n_l)) != NULL;
    }
    if (!ok) vf_err_set(&local, __FILE__, __LINE__, __func__, "transfer: out of memory for %d source times", n_tau);
    int hint = 0;
    const int n_block = (tr->n_q + TR_Q_BLOCK - 1) / TR_Q_BLOCK;
#pragma omp for schedule(dynamic, 1)
    for (int blk = 0; blk < n_block; blk++) {
      int iq0 = blk * TR_Q_BLOCK, n_b = 0;
      for (int b = 0; b < TR_Q_BLOCK && iq0 + b < tr->n_q && ok; b++) {
        int iq = iq0 + b;
        double q = tr->q[iq], k = tr->k_of_q[iq];
        if (tr->sgnK != 0 &&
            hyperspherical_coef_set(&w.hc, tr->sgnK, nu_of_q(tr, q), tr->l[tr->n_l - 1], &local) != VF_OK) {
          ok = 0;
          break;
        }
        if (sources_at_q(tr, ls, &w, q, k, &hint, &local) != VF_OK ||
            (tr->has[TR_PHI] && los_lensing(tr, ls, &w, q, iq, &local) != VF_OK)) {
          ok = 0;
          break;
        }
        if (!(tr->has[TR_T] || tr->has[TR_E]) || q > tr->q_max_tp) continue;
        if (w.n_node > w.coef_cap) {
          vf_err_set(&local, __FILE__, __LINE__, __func__, "transfer: %d nodes at q = %g, room for %d", w.n_node, q,
                     w.coef_cap);
          ok = 0;
          break;
        }
        if (tr->sgnK != 0) { /* one q at a time: no table window to share */
          int n_c = coefficients_curved(tr, &w, q, k, w.coef);
          if (los_curved(tr, &w, w.coef, n_c, q, k, iq, &local) != VF_OK) {
            ok = 0;
            break;
          }
          continue;
        }
        w.n_coef[n_b] = coefficients(tr, &w, q, w.coef + (size_t)n_b * w.coef_cap * COEF_N);
        n_b++;
      }
      if (ok && n_b > 0) los_block(tr, ls, &w, iq0, n_b);
    }
    if (!ok) {
#pragma omp critical(transfer_error)
      {
        if (status == VF_OK) *err = local;
        status = VF_ERR;
      }
    }
    free(w.s);
    free(w.pp);
    free(w.pp_d2);
    if (tr->nl != NULL) {
      free(w.pl);
      free(w.pl_d2);
    }
    free(w.tt);
    free(w.tt_d2);
    free(w.node);
    free(w.coef);
    for (int b = 0; b < HYPERSPHERICAL_BATCH; b++) {
      free(w.phi[b]);
      free(w.dphi[b]);
    }
    free(w.sum);
    hyperspherical_coef_free(&w.hc);
  }
  if (status != VF_OK) vf_err_push(err, __FILE__, __LINE__, __func__);
  return status;
}

/* A table built for these multipoles, step and cut, reaching x_max (a cache from an earlier call). */
static int table_serves(const struct bessel_table *bt, const struct transfer *tr, double x_max) {
  if (bt->n_l != tr->n_l || bt->l == NULL || bt->x_max < x_max || bt->dx != tr->pr.bessel_x_step ||
      bt->j_cut != tr->pr.bessel_j_cut)
    return 0;
  return memcmp(bt->l, tr->l, (size_t)tr->n_l * sizeof *tr->l) == 0;
}

static int transfer_compute(struct transfer *tr, const struct background *ba, const struct thermodynamics *th,
                            const struct perturbations *pt, struct los *ls, double **scratch, vf_err *err) {
  tr->has[TR_T] = (pt->output & PT_OUT_TCL) != 0;
  tr->has[TR_E] = (pt->output & PT_OUT_PCL) != 0;
  tr->has[TR_PHI] = (pt->output & PT_OUT_LCL) != 0;
  VF_CHECK(err, pt->n_tau_src > 3 && pt->n_k > 3, "transfer: the perturbations have no sources (output tCl, pCl, lCl)");
  VF_CHECK(err, tr->index_angle >= 0 && tr->index_angle < pt->n_angles, "transfer: angle index %d of %d",
           tr->index_angle, pt->n_angles);
  const double *sources = pt->sources + (size_t)tr->index_angle * pt->n_k * pt->n_tau_src * PT_N_SRC;
  tr->tau_0 = pt->tau_0;
  tr->tau_star = th->tau_star;
  struct bg_point bg_isw;
  VF_TRY(err, background_at_z(ba, tr->z_isw, &bg_isw, err));
  tr->tau_isw = bg_isw.tau;
  tr->l_max = pt->l_max_sources > 0 ? pt->l_max_sources : pt->l_max_cl;
  VF_TRY(err, build_l_list(tr, err));
  /* q: uniform from dq to the temperature modes' reach (the last mode for lensing alone) */
  double dq = tr->pr.q_linstep * 2. * VF_PI / tr->tau_0;
  double q_max = tr->has[TR_T] || tr->has[TR_E] ? perturbations_k_max_tp(pt) : 0;
  tr->q_max_tp = q_max;
  if (tr->has[TR_PHI] && tr->n_l_phi > 0)
    q_max = fmax(q_max, tr->pr.phi_q_max_over_l * (tr->l[tr->n_l_phi - 1] + 25.));
  q_max = fmin(q_max, pt->k[pt->n_k - 1]);
  /* with curvature q = sqrt(k^2 + K) from the first mode's; closed, every integer nu = q / sqrt(K)
   * below nu_c, then steps growing smoothly from 1 as the rule's, 1 + q_logstep (nu - nu_c), to the
   * linear step (the sum over nu is then the integral; Phi_l^nu at those nu is the smooth
   * interpolant between the integers, tools/hyperspherical.h, which needs nu_c above the turning
   * points of the line of sight's largest chi). Integer steps there (rounded) would change by jumps,
   * each leaving Euler-Maclaurin's error of the trapezoid: 0.1 - 1 % in the C_l at l < 100 with
   * |Omega_k| = 0.01. */
  tr->sgnK = ba->sgnK;
  tr->K = ba->K;
  const double r = sqrt(fabs(tr->K));
  double q_first = tr->sgnK == 0 ? pt->k[0] : sqrt(pt->k[0] * pt->k[0] + tr->K);
  /* closed: the first mode's nu is 3 unless the flat grid's first k is above it (nearly flat); then
   * the first integer nu above it, as the sum over the integers starts there */
  if (tr->sgnK > 0) q_first = r * ceil(q_first / r * (1. - 1e-12));
  if (tr->sgnK != 0) q_max = sqrt(q_max * q_max + tr->K), tr->q_max_tp = sqrt(tr->q_max_tp * tr->q_max_tp + tr->K);
  double nu_c = 1. / tr->pr.q_logstep;
  if (tr->sgnK > 0) {
    /* The interpolant needs nu_c past the turning points at the line of sight's largest sin chi, which move
     * out of reach as chi_max nears the equator: from there (Omega_k below about -0.2 at l = 2500) every nu
     * is an integer, exact, at a cost that grows as q_max / sqrt(K). chi_max < pi: perturbations.c. */
    const double chi_max = r * tr->tau_0, nu_all = q_max / r, s_max = chi_max < 0.5 * VF_PI ? sin(chi_max) : 1.;
    for (; nu_c < nu_all; nu_c *= 1.05) { /* hyperspherical.c's condition for a non-integer nu, with a margin */
      double l_nu = ceil(nu_c) - 1., x = nu_c * s_max, alpha = l_nu > x ? acosh(l_nu / x) : 0.;
      if (l_nu * (alpha - tanh(alpha)) >= 20.) break;
    }
  }
  /* logarithmic from the first mode (q_logstep), where Delta_l ~ q^l rises to its first peak at
   * q ~ l / tau_0, until that step exceeds dq */
  for (int pass = 0; pass < 2; pass++) {
    int n = 0;
    for (double q = q_first; q < q_max; n++) {
      if (pass == 1) tr->q[n] = q;
      if (tr->sgnK > 0) {
        double nu = q / r;
        q += r * (nu < nu_c ? 1. : fmin(1. + tr->pr.q_logstep * (nu - nu_c), dq / r));
        continue;
      }
      q = fmin(q * (1. + tr->pr.q_logstep), q + dq);
    }
    if (pass == 0) {
      tr->n_q = n;
      VF_CHECK(err, n >= 10, "transfer: only %d q values between the modes' k = %g and %g 1/Mpc", n, pt->k[0], q_max);
      VF_ALLOC(err, tr->q, n);
      VF_ALLOC(err, tr->k_of_q, n);
    }
  }
  /* the modes' k (inside their range despite rounding) */
  for (int iq = 0; iq < tr->n_q; iq++)
    tr->k_of_q[iq] = tr->sgnK == 0 ? tr->q[iq]
                                   : fmin(fmax(sqrt(tr->q[iq] * tr->q[iq] - tr->K), pt->k[0]), pt->k[pt->n_k - 1]);
  VF_ALLOC(err, tr->delta, (size_t)TR_N_TYPES * tr->n_l * tr->n_q);

  const int n_tau = pt->n_tau_src;
  VF_ALLOC(err, scratch[0], (size_t)pt->n_k * n_tau * PT_N_SRC);
  double *d2k = scratch[0];
  VF_TRY(err, spline_init(pt->k, sources, pt->n_k, n_tau * PT_N_SRC, SPLINE_NOT_A_KNOT, d2k, err));
  ls->pt = pt;
  ls->sources = sources;
  ls->d2k = d2k;
  ls->exp_m_kappa = pt->src_exp_m_kappa;
  const double x_max = q_max * tr->tau_0 * 1.001 + 1.;
  struct bessel_table *bt = tr->bessel_cache != NULL ? tr->bessel_cache : &ls->own_bt;
  if (tr->sgnK == 0 && !table_serves(bt, tr, x_max)) { /* curved space: Phi_l^nu, no table */
    bessel_table_free(bt);
    VF_TRY(err, bessel_table_init(bt, tr->l, tr->n_l, x_max, tr->pr.bessel_x_step, tr->pr.bessel_j_cut, err));
  }
  ls->bt = bt;
  VF_TRY(err, compute_all_q(tr, ls, err));
  if (tr->verbose >= 1)
    printf("transfer: %d multipoles to l = %d, %d q values to %g 1/Mpc, %d source times\n", tr->n_l, tr->l_max,
           tr->n_q, q_max, n_tau);
  return VF_OK;
}

int transfer_init(struct transfer *tr, const struct background *ba, const struct thermodynamics *th,
                  const struct perturbations *pt, int index_angle, vf_err *err) {
  tr->index_angle = index_angle;
  struct los ls;
  memset(&ls, 0, sizeof ls);
  double *scratch[1] = {NULL}, *z_src = NULL;
  int status = VF_OK;
  if (tr->nl != NULL) {
    z_src = vf_calloc((size_t)pt->n_tau_src, sizeof *z_src, err);
    status = z_src == NULL ? VF_ERR : VF_OK;
    for (int i = 0; i < pt->n_tau_src && status == VF_OK; i++) {
      struct bg_point bg;
      if (pt->tau_src[i] >= pt->tau_0 * (1 - 1e-12)) continue; /* today (z = 0) */
      status = background_at_tau(ba, pt->tau_src[i], &bg, err);
      z_src[i] = bg.z;
    }
    ls.z_src = z_src;
  }
  if (status == VF_OK) status = transfer_compute(tr, ba, th, pt, &ls, scratch, err);
  bessel_table_free(&ls.own_bt);
  free(scratch[0]);
  free(z_src);
  if (status != VF_OK) {
    transfer_free(tr);
    vf_err_push(err, __FILE__, __LINE__, __func__);
  }
  return status;
}

void transfer_free(struct transfer *tr) {
  free(tr->l);
  free(tr->l_neighbour_only);
  free(tr->q);
  free(tr->k_of_q);
  free(tr->delta);
  tr->l = NULL;
  tr->l_neighbour_only = NULL;
  tr->q = NULL;
  tr->k_of_q = NULL;
  tr->delta = NULL;
  tr->n_l = tr->n_q = 0;
}
