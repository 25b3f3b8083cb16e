/* Hyperspherical Bessel functions (hyperspherical.h): upward recurrence in the oscillating region,
 * Miller's downward recurrence beyond the turning point. */
#include "hyperspherical.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>

#define NU_MAX 1e7
#define CHI_MAX_OPEN 50.
#define RESCALE 1e200
#define PI 3.14159265358979323846

/* Extra multipoles above the last one needed, where the downward recurrence starts: the growing
 * solution it picks up there decays relative to Phi_l by at least e^-2 per multipole a few
 * multipoles past the turning point, and ~sqrt(l) multipoles cover the slow start near it. */
static int miller_margin(int l_top) {
  return 40 + (int)(4. * sqrt((double)l_top));
}

/* the multipoles a table for l_max serves: to l_max + 1 (dPhi) and the downward start beyond it */
static int table_top(int l_max) {
  return l_max + 1 + miller_margin(l_max + 1) + 1;
}

/* One lane of a batch: Phi_l at one chi. */
struct lane {
  double chi, sK, cK, x, phi0, u_hi, u_lo, above, cur, s;
  int l_max, l_end, lc, L0, l_stop;
  double *out, extra; /* out[l] for l <= l_max, extra for l = l_max + 1 */
};

#define AT(ln, l) (*((l) <= (ln)->l_max ? &(ln)->out[l] : &(ln)->extra))

/* the upward recurrence of one lane from Phi_{l0-1}, Phi_{l0} to Phi_{lc} */
static void up(const double *c, const double *ic, struct lane *ln, int l0) {
  for (int l = l0; l < ln->lc; l++) AT(ln, l + 1) = ((2. * l + 1.) * ln->cK * AT(ln, l) - c[l] * AT(ln, l - 1)) * ic[l + 1];
}

/* one downward step of one lane at l, storing Phi_l and keeping the values below RESCALE */
static inline void down_step(const double *c, const double *ic, struct lane *ln, int l) {
  if (l <= ln->l_end) AT(ln, l) = ln->cur;
  double below = ((2. * l + 1.) * ln->cK * ln->cur - c[l + 1] * ln->above) * ic[l];
  ln->above = ln->cur;
  ln->cur = below;
  if (fabs(below) > RESCALE) {
    ln->above /= RESCALE;
    ln->cur /= RESCALE;
    for (int j = l; j <= ln->l_end; j++) AT(ln, j) /= RESCALE;
  }
}

/* Phi_l for l = 0..l_top (l_top = l_max or l_max + 1) in n lanes at once: the recurrences are chains
 * of dependent multiplications, so the lanes' chains run side by side (the cost is their latency).
 * Upward together to the lowest turning point, downward together from the highest start (a higher
 * start is only more accurate), each lane alone over the rest. */
static void compute(const struct hyperspherical_coef *hc, int n, struct lane *lanes, int with_top) {
  const int K = hc->K;
  const double nu = hc->nu, *c = hc->c, *ic = hc->ic;
  const int l_nu = (int)ceil(nu) - 1; /* the last l < nu: Phi_l = 0 from l = nu on (integer nu) */
  int lc_min = INT_MAX, L0_max = -1, stop_max = -1; /* lc_min: also below every lane's l_max (no extra) */
  for (int b = 0; b < n; b++) {
    struct lane *ln = &lanes[b];
    const int l_top = ln->l_max + with_top;
    ln->l_end = K > 0 && l_top > l_nu ? l_nu : l_top;
    for (int l = ln->l_end + 1; l <= l_top; l++) AT(ln, l) = 0.;
    ln->lc = ln->L0 = -1;
    if (ln->l_end < 0) continue;
    ln->x = nu * ln->sK;
    ln->phi0 = sin(nu * ln->chi) / ln->x;
    /* the turning point: l (l + 1) = x^2 */
    int l_turn = (int)floor(0.5 * (-1. + sqrt(1. + 4. * ln->x * ln->x)));
    ln->lc = l_turn < ln->l_end ? l_turn : ln->l_end;
    AT(ln, 0) = ln->phi0;
    if (ln->lc >= 1) AT(ln, 1) = (ln->cK * sin(nu * ln->chi) - nu * cos(nu * ln->chi)) / ln->x * ic[1];
    lc_min = ln->lc < lc_min ? ln->lc : lc_min;
    lc_min = ln->l_max < lc_min ? ln->l_max : lc_min;
    if (ln->lc == ln->l_end) continue;
    /* downward from L0 with Phi_{L0+1} = 0, exact when L0 = nu - 1 (K = +1) */
    ln->L0 = ln->l_end + miller_margin(ln->l_end);
    if (K > 0 && ln->L0 > l_nu) ln->L0 = l_nu; /* exact for an integer nu, deep in the decaying region otherwise */
    ln->l_stop = ln->lc >= 1 ? ln->lc - 1 : 0;
    L0_max = ln->L0 > L0_max ? ln->L0 : L0_max;
    stop_max = ln->l_stop > stop_max ? ln->l_stop : stop_max;
  }
  if (lc_min == INT_MAX) return;
  /* upward, together to the lowest turning point */
  double *o[HYPERSPHERICAL_BATCH], ck[HYPERSPHERICAL_BATCH]; /* the active lanes, in locals the stores cannot alias */
  int n_act = 0;
  for (int b = 0; b < n; b++)
    if (lanes[b].lc >= 0) o[n_act] = lanes[b].out, ck[n_act++] = lanes[b].cK;
  for (int l = 1; l < lc_min; l++) {
    const double f = 2. * l + 1., cl = c[l], icl = ic[l + 1];
    for (int j = 0; j < n_act; j++) o[j][l + 1] = (f * ck[j] * o[j][l] - cl * o[j][l - 1]) * icl;
  }
  for (int b = 0; b < n; b++)
    if (lanes[b].lc >= 0) up(c, ic, &lanes[b], lc_min > 1 ? lc_min : 1);
  if (L0_max < 0) return;
  for (int b = 0; b < n; b++) {
    struct lane *ln = &lanes[b];
    if (ln->L0 < 0) continue;
    ln->L0 = L0_max;
    ln->u_hi = AT(ln, ln->lc);
    ln->u_lo = ln->lc >= 1 ? AT(ln, ln->lc - 1) : 0.;
    ln->above = 0.;
    ln->cur = 1.; /* Phi_{l+1}, Phi_l (unnormalised, kept below RESCALE) */
  }
  /* downward, together from the highest start to the highest stop */
  for (int l = L0_max; l > stop_max; l--)
    for (int b = 0; b < n; b++)
      if (lanes[b].L0 >= 0) down_step(c, ic, &lanes[b], l);
  for (int b = 0; b < n; b++) {
    struct lane *ln = &lanes[b];
    if (ln->L0 < 0) continue;
    for (int l = stop_max; l > ln->l_stop; l--) down_step(c, ic, ln, l);
    AT(ln, ln->l_stop) = ln->cur;
    const int lc = ln->lc;
    if (lc >= 1) {
      double dm = fmax(fabs(AT(ln, lc)), fabs(AT(ln, lc - 1))), d_hi = AT(ln, lc) / dm, d_lo = AT(ln, lc - 1) / dm;
      double s = (ln->u_hi * d_hi + ln->u_lo * d_lo) / (d_hi * d_hi + d_lo * d_lo) / dm;
      for (int l = lc + 1; l <= ln->l_end; l++) AT(ln, l) *= s;
      AT(ln, lc) = ln->u_hi;
      AT(ln, lc - 1) = ln->u_lo;
    } else {
      double s = ln->phi0 / ln->cur;
      for (int l = 1; l <= ln->l_end; l++) AT(ln, l) *= s;
      AT(ln, 0) = ln->phi0;
    }
  }
}

int hyperspherical_coef_set(struct hyperspherical_coef *hc, int K, double nu, int l_max, vf_err *err) {
  VF_CHECK(err, K == 1 || K == -1, "hyperspherical_phi: K = %d must be +1 or -1", K);
  VF_CHECK(err, l_max >= 0 && l_max <= HYPERSPHERICAL_L_MAX, "hyperspherical_phi: l_max = %d outside [0, %d]", l_max,
           HYPERSPHERICAL_L_MAX);
  VF_CHECK(err, nu > 0 && nu <= NU_MAX, "hyperspherical_phi: nu = %g outside (0, %g]", nu, NU_MAX);
  const int n = table_top(l_max) + 1;
  if (n > hc->cap) {
    double *grown = realloc(hc->c, sizeof(double) * 2 * (size_t)n);
    VF_CHECK(err, grown != NULL, "hyperspherical_phi: out of memory for %d coefficients", n);
    hc->c = grown;
    hc->cap = n;
  }
  hc->ic = hc->c + hc->cap;
  hc->K = K;
  hc->nu = nu;
  hc->l_max = l_max;
  /* sqrt(nu^2 - K l^2) and its inverse (0 from l = nu on when K = +1, where the recurrences stop) */
  for (int l = 0; l < n; l++) {
    double v = nu * nu - K * (double)l * l;
    hc->c[l] = v > 0 ? sqrt(v) : 0.;
    hc->ic[l] = v > 0 ? 1. / hc->c[l] : 0.;
  }
  return VF_OK;
}

void hyperspherical_coef_free(struct hyperspherical_coef *hc) {
  free(hc->c);
  hc->c = hc->ic = NULL;
  hc->cap = 0;
}

int hyperspherical_phi_batch(const struct hyperspherical_coef *hc, int n, const double *chi, const int *l_max,
                             double *const *phi, double *const *dphi, int n_dl, const int *dl, vf_err *err) {
  const int K = hc->K;
  const double nu = hc->nu;
  VF_CHECK(err, n >= 1 && n <= HYPERSPHERICAL_BATCH, "hyperspherical_phi: a batch of %d outside [1, %d]", n,
           HYPERSPHERICAL_BATCH);
  struct lane lanes[HYPERSPHERICAL_BATCH];
  int mirror[HYPERSPHERICAL_BATCH];
  for (int b = 0; b < n; b++) {
    VF_CHECK(err, l_max[b] >= 0 && l_max[b] <= hc->l_max, "hyperspherical_phi: l_max = %d outside the table's [0, %d]",
             l_max[b], hc->l_max);
    if (K > 0)
      VF_CHECK(err, chi[b] > 0 && (nu == floor(nu) ? chi[b] < PI : chi[b] < 0.5 * PI),
               "hyperspherical_phi: chi = %g outside (0, %s) (closed, nu = %g)", chi[b], nu == floor(nu) ? "pi" : "pi/2",
               nu);
    else
      VF_CHECK(err, chi[b] > 0 && chi[b] <= CHI_MAX_OPEN, "hyperspherical_phi: chi = %g outside (0, %g] (open)", chi[b],
               CHI_MAX_OPEN);
    /* a closed non-integer nu starts the downward recurrence at l = ceil(nu) - 1 from Phi = 0 there: right
     * when Phi_l has decayed by e^-15 from its turning point nu sin chi (Debye: l (alpha - tanh alpha),
     * cosh alpha = l / (nu sin chi)) */
    if (K > 0 && nu != floor(nu)) {
      double l_nu = ceil(nu) - 1., x = nu * sin(chi[b]);
      double alpha = l_nu > x ? acosh(l_nu / x) : 0.;
      VF_CHECK(err, l_nu * (alpha - tanh(alpha)) >= 15.,
               "hyperspherical_phi: closed non-integer nu = %g at chi = %g: l = %g is too close to the turning point "
               "nu sin chi = %g for the interpolant between integers", nu, chi[b], l_nu, x);
    }
    /* closed, beyond the equator: Phi_l(pi - chi) = (-1)^(nu - l - 1) Phi_l(chi) */
    mirror[b] = K > 0 && chi[b] > 0.5 * PI;
    struct lane *ln = &lanes[b];
    ln->chi = mirror[b] ? PI - chi[b] : chi[b];
    ln->sK = K > 0 ? sin(ln->chi) : sinh(ln->chi);
    ln->cK = K > 0 ? cos(ln->chi) / sin(ln->chi) : 1. / tanh(ln->chi);
    ln->l_max = l_max[b];
    ln->out = phi[b];
    ln->extra = 0.;
  }
  compute(hc, n, lanes, dphi != NULL);
  for (int b = 0; b < n; b++) {
    const struct lane *ln = &lanes[b];
    double *p = phi[b], *dp = dphi != NULL ? dphi[b] : NULL;
    for (int i = 0; dp != NULL && i < (dl != NULL ? n_dl : ln->l_max + 1); i++) {
      const int l = dl != NULL ? dl[i] : i;
      if (l > ln->l_max) break;
      dp[l] = l * ln->cK * p[l] - hc->c[l + 1] * (l < ln->l_max ? p[l + 1] : ln->extra);
    }
    if (mirror[b]) {
      long nn = (long)nu;
      for (int l = 0; l <= ln->l_max; l++) {
        double sign = ((nn - l - 1) % 2 == 0) ? 1. : -1.;
        p[l] *= sign;
        if (dp != NULL) dp[l] *= -sign;
      }
    }
  }
  return VF_OK;
}

int hyperspherical_phi_at(const struct hyperspherical_coef *hc, double chi, int l_max, double *phi, double *dphi,
                          vf_err *err) {
  return hyperspherical_phi_batch(hc, 1, &chi, &l_max, &phi, dphi != NULL ? &dphi : NULL, 0, NULL, err);
}

int hyperspherical_phi(int K, double nu, double chi, int l_max, double *phi, double *dphi, vf_err *err) {
  struct hyperspherical_coef hc = {0};
  int status = hyperspherical_coef_set(&hc, K, nu, l_max, err);
  if (status == VF_OK) status = hyperspherical_phi_at(&hc, chi, l_max, phi, dphi, err);
  hyperspherical_coef_free(&hc);
  return status;
}
