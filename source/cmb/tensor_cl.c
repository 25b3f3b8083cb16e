/* Tensor C_l (include/cmb/tensor_cl.h). */
#include "tensor_cl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bessel.h"
#include "constants.h"
#include "spline.h"

enum { TT_T, TT_E, TT_B, TT_N };

/* 2, 3, ... with ratio l_logstep until the step reaches l_linstep (tensor_l_linstep: the tensor
 * spectra fall by orders of magnitude beyond l ~ 100, where the spline through steps of 30 misses
 * TT by 0.6 % at l ~ 280 and TE by 1 % near l = 500), then linear; l_max last. */
static int l_list(const struct transfer_precision *pr, int l_max, int **l, int *n_l, vf_err *err) {
  int n = 0;
  for (int pass = 0; pass < 2; pass++) {
    n = 0;
    for (int v = 2; v < l_max;) {
      if (pass == 1) (*l)[n] = v;
      n++;
      int step = (int)(v * (pr->l_logstep - 1.));
      v += step < 1 ? 1 : step > pr->tensor_l_linstep ? pr->tensor_l_linstep : step;
    }
    if (pass == 1) (*l)[n] = l_max;
    n++;
    if (pass == 0) VF_ALLOC(err, *l, n);
  }
  *n_l = n;
  return VF_OK;
}

/* The q grid of the harmonic integral: from the first mode, ratio 1 + q_logstep until that step
 * exceeds q_linstep 2 pi / tau_0, then uniform, to the last mode (Delta_l(q) oscillates with period
 * 2 pi / (tau_0 - tau_*)). */
static int q_list(const struct transfer_precision *pr, const struct perturbations *pt, double q_first, double q_end,
                  double **q, int *n_q, vf_err *err) {
  const double dq = pr->q_linstep * 2. * VF_PI / pt->tau_0;
  for (int pass = 0; pass < 2; pass++) {
    int n = 0;
    for (double v = q_first;; n++) {
      if (pass == 1) (*q)[n] = fmin(v, q_end);
      if (v >= q_end * (1. - 1e-12)) break;
      v = fmin(v * (1. + pr->q_logstep), v + dq);
    }
    *n_q = ++n;
    if (pass == 0) VF_ALLOC(err, *q, n);
  }
  return VF_OK;
}

/* What every q shares: the modes' T and P sources ([ik][it][2]) and their splines in k. */
struct los_shared {
  const struct perturbations *pt; /* the source times */
  const struct bessel_table *bt;
  const int *l;
  int n_l, n_q, n_k;
  const double *q, *k, *src, *d2k;
};

/* Per q (each thread its own): the source times kept, T and P there times their trapezoid weights;
 * then per time x/dx and the weights over powers of x the radial functions need. */
struct los_q {
  int *it, n;
  double *tau, *s;
  double *t, *a, *b, *c, *d;
};

/* The source times for q: after recombination the grid resolves 2 pi / k_max by
 * tensor_tau_points_per_period points (perturbations.c); at q < k_max the sources and j_l oscillate
 * with the longer period 2 pi / q, so the times are thinned to steps of that many points per 2 pi / q,
 * within what the grid allows without the cap (tau_src_h_free: the visibility, the late step). The
 * sources splined in k onto q there, times their weights. */
static int thin_times(const struct los_shared *ls, int iq, struct los_q *lq, int *hint, vf_err *err) {
  const struct perturbations *pt = ls->pt;
  const int n_tau = pt->n_tau_src;
  const double *tau = pt->tau_src, *h_free = pt->tau_src_h_free;
  const double q = ls->q[iq], h_q = 2. * VF_PI / (pt->pr.tensor_tau_points_per_period * q);
  int n = 0;
  lq->it[n++] = 0;
  for (int i = 0; i < n_tau - 1;) {
    int j = i + 1;
    const double h_max = fmin(h_q, h_free[i]);
    while (j + 1 < n_tau && tau[j + 1] - tau[i] <= fmin(h_max, h_free[j + 1])) j++;
    lq->it[n++] = i = j;
  }
  lq->n = n;
  int ik;
  VF_TRY(err, spline_find(ls->k, ls->n_k, q, &ik, hint, err));
  const double hk = ls->k[ik + 1] - ls->k[ik], b = (q - ls->k[ik]) / hk, a = 1. - b;
  const double ca = (a * a * a - a) * hk * hk / 6., cb = (b * b * b - b) * hk * hk / 6.;
  const double *y0 = ls->src + (size_t)ik * 2 * n_tau, *y1 = y0 + 2 * n_tau;
  const double *m0 = ls->d2k + (size_t)ik * 2 * n_tau, *m1 = m0 + 2 * n_tau;
  for (int s = 0; s < n; s++) {
    const int i = lq->it[s];
    lq->tau[s] = tau[i];
    for (int c = 0; c < 2; c++)
      lq->s[2 * s + c] = a * y0[2 * i + c] + b * y1[2 * i + c] + ca * m0[2 * i + c] + cb * m1[2 * i + c];
  }
  for (int s = 0; s < n; s++) {
    const double w = 0.5 * ((s > 0 ? lq->tau[s] - lq->tau[s - 1] : 0) + (s < n - 1 ? lq->tau[s + 1] - lq->tau[s] : 0));
    lq->s[2 * s] *= w;
    lq->s[2 * s + 1] *= w;
  }
  return VF_OK;
}

/* Delta_l^{T,E,B}(q_iq) for every sampled l, into delta[(type * n_l + il) * n_q + iq], on the times
 * of thin_times with trapezoid weights. x -> 0 (tau_0) has the limits of l = 2, the only multipole
 * with a local term (j_2/x^2 -> 1/15, the E function -> 1/5). For each l only the times with x >=
 * the table's x_min are summed (j_l is 0 below); the sums are split by power of x so that the loop
 * over times is the table's interpolation and six products. */
static int los_one_q(const struct los_shared *ls, int iq, struct los_q *lq, double *delta, int *hint, vf_err *err) {
  VF_TRY(err, thin_times(ls, iq, lq, hint, err));
  const struct bessel_table *bt = ls->bt;
  const int n = lq->n, n_l = ls->n_l, n_q = ls->n_q;
  const double q = ls->q[iq], tau_0 = ls->pt->tau_0, *s = lq->s;
  int n_x = n; /* the times with x > 0 (all but tau_0) */
  while (n_x > 0 && q * (tau_0 - lq->tau[n_x - 1]) < 1e-4) n_x--;
  for (int i = 0; i < n_x; i++) {
    const double x = q * (tau_0 - lq->tau[i]), ix = 1. / x, wP = s[2 * i + 1];
    lq->t[i] = x * bt->inv_dx;
    lq->a[i] = s[2 * i] * ix * ix;
    lq->b[i] = wP * ix;
    lq->c[i] = wP * ix * ix;
    lq->d[i] = wP;
  }
  const double *t = lq->t, *a = lq->a, *b = lq->b, *c = lq->c, *d = lq->d;
  for (int il = 0; il < n_l; il++) {
    const double ll = ls->l[il], ll1 = ll * (ll + 1.);
    const double c_t = sqrt(3. / 8. * (ll + 2.) * (ll + 1.) * ll * (ll - 1.));
    /* t decreases with i: the first m times are at or beyond the row's first node */
    const double t_min = bt->row[il].t_min;
    int m = 0, hi = n_x;
    while (hi > m) {
      int mid = (m + hi) / 2;
      if (t[mid] >= t_min) m = mid + 1; else hi = mid;
    }
    double s_aj = 0, s_bdj = 0, s_cj = 0, s_dj = 0, s_ddj = 0, s_bj = 0;
    for (int i = 0; i < m; i++) {
      double dj, j = bessel_table_hermite_(bt, t[i], il, &dj);
      s_aj += a[i] * j;
      s_cj += c[i] * j;
      s_dj += d[i] * j;
      s_bj += b[i] * j;
      s_bdj += b[i] * dj;
      s_ddj += d[i] * dj;
    }
    /* T: c_t j/x^2; E: (1/4) (2 j'/x + ((l(l+1) + 2)/x^2 - 2) j); B: (1/2) (j' + 2 j/x) */
    double sum_t = c_t * s_aj, sum_e = 0.25 * (2. * s_bdj + (ll1 + 2.) * s_cj - 2. * s_dj), sum_b = 0.5 * (s_ddj + 2. * s_bj);
    if (ls->l[il] == 2 && n_x < n) { /* the local term at tau_0 */
      sum_t += s[2 * (n - 1)] * c_t / 15.;
      sum_e += s[2 * (n - 1) + 1] * 0.2;
    }
    delta[((size_t)TT_T * n_l + il) * n_q + iq] = sum_t;
    delta[((size_t)TT_E * n_l + il) * n_q + iq] = sum_e;
    delta[((size_t)TT_B * n_l + il) * n_q + iq] = sum_b;
  }
  return VF_OK;
}

/* l(l+1) C_l at the sampled l (v) to every l. */
static int spline_every_l(const int *l, const double *v, int n, int l_max, double *cl, vf_err *err) {
  double *ls, *d2;
  VF_ALLOC(err, ls, n);
  d2 = vf_malloc(sizeof(double) * n, err);
  if (d2 == NULL) {
    free(ls);
    vf_err_push(err, __FILE__, __LINE__, __func__);
    return VF_ERR;
  }
  for (int i = 0; i < n; i++) ls[i] = l[i];
  int status = spline_init1(ls, v, n, n >= 4 ? SPLINE_NOT_A_KNOT : SPLINE_NATURAL, d2, err);
  int hint = 0;
  for (int ll = 2; status == VF_OK && ll <= l_max; ll++) {
    double y;
    status = spline_eval1(ls, v, d2, n, (double)ll, &y, &hint, err);
    cl[ll] = y / (ll * (ll + 1.));
  }
  free(ls);
  free(d2);
  if (status != VF_OK) vf_err_push(err, __FILE__, __LINE__, __func__);
  return status;
}

/* scratch: q, the packed sources, their splines in k, delta, l(l+1) C_l at the sampled l */
enum { SC_Q, SC_SRC, SC_D2K, SC_DELTA, SC_V, SC_N };

/* The modes' sources: k (n_k), T and P_s packed [ik][it][2] (NULL: the primordial modes' pt->sources), the
 * spectrum they are per unit of (sourced: P_R / 3, see gw_cl.h). */
struct modes_in {
  const double *k, *src;
  int n_k, sourced;
};

static int compute(struct tensor_cl *tc, const struct transfer_precision *trp, const struct perturbations *pt,
                   const struct modes_in *in, const struct primordial *pm, int **l, double **sc, struct bessel_table *bt,
                   vf_err *err) {
  VF_CHECK(err, pt->tensor && pt->n_tau_src > 3 && in->n_k > 3, "tensor_cl: no tensor sources");
  tc->l_max = pt->l_max_tensors;
  tc->has_t = (pt->output & PT_OUT_TCL) != 0;
  tc->has_p = (pt->output & PT_OUT_PCL) != 0;
  int n_l, n_q;
  VF_TRY(err, l_list(trp, tc->l_max, l, &n_l, err));
  const int n_k = in->n_k, n_tau = pt->n_tau_src;
  /* to the tensor instance's last mode, as the primordial waves' (the driven modes' k reach it) */
  VF_TRY(err, q_list(trp, pt, in->k[0], pt->k[pt->n_k - 1], &sc[SC_Q], &n_q, err));
  const double *q = sc[SC_Q];
  VF_TRY(err, bessel_table_init(bt, *l, n_l, q[n_q - 1] * pt->tau_0 * 1.001 + 1., trp->bessel_x_step,
                                trp->bessel_j_cut, err));
  VF_ALLOC(err, sc[SC_SRC], (size_t)n_k * n_tau * 2);
  VF_ALLOC(err, sc[SC_D2K], (size_t)n_k * n_tau * 2);
  VF_ALLOC(err, sc[SC_DELTA], (size_t)TT_N * n_l * n_q);
  VF_ALLOC(err, sc[SC_V], 4 * n_l);
  double *src = sc[SC_SRC], *delta = sc[SC_DELTA], *v = sc[SC_V];
  for (size_t i = 0; i < (size_t)n_k * n_tau; i++) {
    src[2 * i] = in->src != NULL ? in->src[2 * i] : pt->sources[i * PT_N_SRC + PT_SRC_T0];
    src[2 * i + 1] = in->src != NULL ? in->src[2 * i + 1] : pt->sources[i * PT_N_SRC + PT_SRC_PI];
  }
  VF_TRY(err, spline_init(in->k, src, n_k, 2 * n_tau, SPLINE_NOT_A_KNOT, sc[SC_D2K], err));
  const struct los_shared ls = {pt, bt, *l, n_l, n_q, n_k, q, in->k, src, sc[SC_D2K]};
  int failed = 0;
  char reason[512] = "no memory";
#pragma omp parallel
  {
    vf_err local;
    vf_err_clear(&local);
    int hint = 0, ok = 1;
    struct los_q lq = {0};
    double *block = malloc(sizeof(double) * 8 * n_tau);
    lq.it = malloc(sizeof(int) * n_tau);
    if (block == NULL || lq.it == NULL) ok = 0;
    else {
      lq.tau = block, lq.s = block + n_tau, lq.t = block + 3 * n_tau, lq.a = block + 4 * n_tau;
      lq.b = block + 5 * n_tau, lq.c = block + 6 * n_tau, lq.d = block + 7 * n_tau;
    }
#pragma omp for schedule(dynamic, 4)
    for (int iq = 0; iq < n_q; iq++)
      if (ok && los_one_q(&ls, iq, &lq, delta, &hint, &local) != VF_OK) {
        ok = 0;
#pragma omp critical(tensor_cl_reason)
        vf_err_reason(&local, reason, sizeof reason);
      }
    if (!ok) {
#pragma omp atomic write
      failed = 1;
    }
    free(lq.it);
    free(block);
  }
  VF_CHECK(err, !failed, "tensor_cl: the line of sight on q = %g ... %g 1/Mpc: %s", q[0], q[n_q - 1], reason);
  /* 4 pi int dq/q P_h Delta Delta, trapezoid on the q grid, times l(l+1) for the spline */
  static const int pair[4][3] = {{CL_TT, TT_T, TT_T}, {CL_EE, TT_E, TT_E}, {CL_TE, TT_T, TT_E}, {CL_BB, TT_B, TT_B}};
  for (int p = 0; p < 4; p++) {
    int c = pair[p][0];
    if ((c == CL_TT && !tc->has_t) || (c != CL_TT && !tc->has_p) || (c == CL_TE && !tc->has_t)) continue;
    VF_ALLOC(err, tc->cl[c], tc->l_max + 1);
    for (int il = 0; il < n_l; il++) {
      const double *dx = delta + ((size_t)pair[p][1] * n_l + il) * n_q, *dy = delta + ((size_t)pair[p][2] * n_l + il) * n_q;
      double sum = 0;
      for (int iq = 0; iq < n_q; iq++) {
        double lo = iq > 0 ? q[iq] - q[iq - 1] : 0, hi = iq < n_q - 1 ? q[iq + 1] - q[iq] : 0;
        const double P = in->sourced ? primordial_spectrum(pm, q[iq]) / 3. : primordial_tensor_spectrum(pm, q[iq]);
        sum += 0.5 * (lo + hi) / q[iq] * P * dx[iq] * dy[iq];
      }
      v[p * n_l + il] = 4. * VF_PI * sum * (*l)[il] * ((*l)[il] + 1.);
    }
    VF_TRY(err, spline_every_l(*l, v + p * n_l, n_l, tc->l_max, tc->cl[c], err));
  }
  return VF_OK;
}

static int init(struct tensor_cl *tc, const struct transfer_precision *trp, const struct perturbations *pt,
                const struct modes_in *in, const struct primordial *pm, vf_err *err) {
  memset(tc, 0, sizeof *tc);
  int *l = NULL;
  double *scratch[SC_N] = {NULL};
  struct bessel_table bt;
  memset(&bt, 0, sizeof bt);
  int status = compute(tc, trp, pt, in, pm, &l, scratch, &bt, err);
  free(l);
  for (int i = 0; i < SC_N; i++) free(scratch[i]);
  bessel_table_free(&bt);
  if (status != VF_OK) {
    tensor_cl_free(tc);
    vf_err_push(err, __FILE__, __LINE__, __func__);
  }
  return status;
}

int tensor_cl_init(struct tensor_cl *tc, const struct transfer_precision *trp, const struct perturbations *pt,
                   const struct primordial *pm, vf_err *err) {
  const struct modes_in in = {pt->k, NULL, pt->n_k, 0};
  return init(tc, trp, pt, &in, pm, err);
}

int tensor_cl_sourced_init(struct tensor_cl *tc, const struct transfer_precision *trp, const struct perturbations *pt,
                           const double *k, int n_k, const double *src, const struct primordial *pm, vf_err *err) {
  const struct modes_in in = {k, src, n_k, 1};
  return init(tc, trp, pt, &in, pm, err);
}

void tensor_cl_free(struct tensor_cl *tc) {
  for (int c = 0; c < CL_N; c++) {
    free(tc->cl[c]);
    tc->cl[c] = NULL;
  }
}

int tensor_cl_add(const struct tensor_cl *tc, struct harmonic *hr, vf_err *err) {
  if (hr->l_max == 0) hr->l_max = hr->l_max_pp = tc->l_max;
  for (int c = 0; c < CL_N; c++) {
    if (tc->cl[c] == NULL) continue;
    if (hr->cl[c] == NULL) {
      hr->cl[c] = vf_calloc((size_t)hr->l_max_pp + 1, sizeof(double), err);
      VF_CHECK(err, hr->cl[c] != NULL, "tensor_cl: no memory for C_l to l = %d", hr->l_max_pp);
    }
    hr->has[c] = 1;
    int top = tc->l_max < hr->l_max ? tc->l_max : hr->l_max;
    for (int l = 2; l <= top; l++) hr->cl[c][l] += tc->cl[c][l];
  }
  return VF_OK;
}
