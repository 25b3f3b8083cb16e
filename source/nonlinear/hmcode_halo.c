/* The halo-model pieces HMcode's versions share: see hmcode_halo.h. */
#include "hmcode_halo.h"

#include <math.h>
#include <stdlib.h>

#include "constants.h"
#include "spline.h"

/* Beyond this kR the window's square is replaced by its average over an oscillation. */
#define HM_X_AVG 60.0
/* The spline of ln P between two input wavenumbers may leave their range by at most this (a factor
 * 10 in P; beyond, linear: spline_limit1), as the spectra stage's. A light field's P beyond its Jeans
 * scale oscillates below the modes' spacing; the cubic through two nearby nodes there put e^34 times
 * the power between the next ones, sigma_8 = 13 instead of 0.81 (doc/hmcode.md). */
#define HM_LN_P_LIMIT 2.302585092994046
/* The smallest k of the integrals, h/Mpc: below, P k^3 is ~k^4 and negligible for every R used. */
#define HM_K_MIN_INT 1e-6

static double tophat(double x) {
  if (x < 1e-3) return 1.0 - x * x / 10.0;
  return 3.0 * (sin(x) - x * cos(x)) / (x * x * x);
}

static double ln_p_nowiggle(const struct hm_shape *sh, double k) {
  double t = hm_eh_nowiggle(k, sh->h, sh->omega_m, sh->omega_b, sh->T_cmb);
  return sh->n_s * log(k) + 2.0 * log(t);
}

int hm_linear_init(struct hm_linear *lin, int n, const double *k, const double *p,
                   const struct hm_shape *shape, double k_max_int, double dlnk, vf_err *err) {
  *lin = (struct hm_linear){0};
  lin->shape = *shape;
  VF_CHECK(err, n >= 4, "HMcode needs at least 4 wavenumbers of the linear P (got %d)", n);
  lin->n = n;
  VF_ALLOC(err, lin->ln_k, n);
  VF_ALLOC(err, lin->ln_p, n);
  VF_ALLOC(err, lin->d2, n);
  for (int i = 0; i < n; i++) {
    VF_CHECK(err, k[i] > 0 && p[i] > 0 && isfinite(p[i]),
             "HMcode: the linear P must be positive at every k (k = %g h/Mpc: P = %g)", k[i], p[i]);
    lin->ln_k[i] = log(k[i]);
    lin->ln_p[i] = log(p[i]);
  }
  VF_TRY(err, spline_init1(lin->ln_k, lin->ln_p, n, SPLINE_NOT_A_KNOT, lin->d2, err));
  spline_limit1(lin->ln_k, lin->ln_p, n, HM_LN_P_LIMIT, lin->d2);
  lin->slope_lo = (lin->ln_p[1] - lin->ln_p[0]) / (lin->ln_k[1] - lin->ln_k[0]);
  lin->ln_pnw_end = ln_p_nowiggle(shape, k[n - 1]);
  lin->k_max_int = fmax(k_max_int, k[n - 1]);

  double a = log(HM_K_MIN_INT), b = log(lin->k_max_int);
  int nq = 2 * (int)ceil((b - a) / (2 * dlnk)) + 1;
  double h = dlnk;
  lin->ln_k0 = a;
  lin->dlnk = h;
  lin->nq = nq;
  VF_ALLOC(err, lin->qk, nq);
  VF_ALLOC(err, lin->qw, nq);
  VF_ALLOC(err, lin->qp, nq);
  int hint = 0;
  for (int i = 0; i < nq; i++) {
    double kk = exp(a + i * h);
    lin->qk[i] = kk;
    lin->qw[i] = h / 3.0 * ((i == 0 || i == nq - 1) ? 1.0 : (i % 2 ? 4.0 : 2.0));
    lin->qp[i] = hm_linear_p(lin, kk, &hint) * kk * kk * kk / (2.0 * VF_PI * VF_PI);
  }
  return VF_OK;
}

void hm_linear_free(struct hm_linear *lin) {
  free(lin->ln_k);
  free(lin->ln_p);
  free(lin->d2);
  free(lin->qk);
  free(lin->qw);
  free(lin->qp);
  *lin = (struct hm_linear){0};
}

double hm_linear_p(const struct hm_linear *lin, double k, int *hint) {
  double x = log(k);
  if (x <= lin->ln_k[0]) return exp(lin->ln_p[0] + lin->slope_lo * (x - lin->ln_k[0]));
  if (x >= lin->ln_k[lin->n - 1])
    return exp(lin->ln_p[lin->n - 1] + ln_p_nowiggle(&lin->shape, k) - lin->ln_pnw_end);
  double y;
  vf_err e; /* inside the table: cannot fail */
  spline_eval1(lin->ln_k, lin->ln_p, lin->d2, lin->n, x, &y, hint, &e);
  return exp(y);
}

/* W(x)^2 and d W^2 / d ln x of the top hat, averaged over an oscillation beyond HM_X_AVG */
static void window2(double x, double *w2, double *dw2) {
  if (x < HM_X_AVG) {
    double sn = sin(x), cs = cos(x);
    double W = x < 1e-3 ? 1.0 - x * x / 10.0 : 3.0 * (sn - x * cs) / (x * x * x);
    /* d W^2 / d ln x = 2 W x dW/dx, dW/dx = 3 [(x^2 - 3) sin x + 3 x cos x] / x^4 */
    double dW = x < 1e-3 ? -x / 5.0 : 3.0 * ((x * x - 3.0) * sn + 3.0 * x * cs) / (x * x * x * x);
    *w2 = W * W;
    *dw2 = 2.0 * W * x * dW;
  } else {
    /* averages of W^2 = 9 (sin x - x cos x)^2 / x^6 and of its ln x derivative */
    double x2 = x * x;
    *w2 = 4.5 * (x2 + 1.0) / (x2 * x2 * x2);
    *dw2 = -9.0 * (2.0 * x2 + 3.0) / (x2 * x2 * x2);
  }
}

void hm_sigma(const struct hm_linear *lin, double R, double *sigma, double *dlns2_dlnR) {
  double s2 = 0, ds2 = 0;
  for (int i = 0; i < lin->nq; i++) {
    double w2, dw2;
    window2(lin->qk[i] * R, &w2, &dw2);
    s2 += lin->qw[i] * lin->qp[i] * w2;
    ds2 += lin->qw[i] * lin->qp[i] * dw2;
  }
  *sigma = sqrt(s2);
  if (dlns2_dlnR) *dlns2_dlnR = ds2 / s2;
}

int hm_sigma_nodes(const struct hm_linear *lin, double ln_R0, int s, int count, double *sigma,
                   double *dlns2_dlnR, vf_err *err) {
  int nt = lin->nq + (count - 1) * s;
  double *w2 = malloc(2 * (size_t)nt * sizeof *w2);
  VF_CHECK(err, w2 != NULL, "HMcode: out of memory (sigma table)");
  double *dw2 = w2 + nt;
  for (int t = 0; t < nt; t++) window2(exp(lin->ln_k0 + ln_R0 + t * lin->dlnk), &w2[t], &dw2[t]);
  for (int j = 0; j < count; j++) {
    const double *a = w2 + j * s, *b = dw2 + j * s;
    double s2 = 0, ds2 = 0;
    for (int i = 0; i < lin->nq; i++) {
      double q = lin->qw[i] * lin->qp[i];
      s2 += q * a[i];
      ds2 += q * b[i];
    }
    sigma[j] = sqrt(s2);
    dlns2_dlnR[j] = ds2 / s2;
  }
  free(w2);
  return VF_OK;
}

double hm_sigma_v(const struct hm_linear *lin, double R) {
  double s = 0;
  for (int i = 0; i < lin->nq; i++) {
    double k = lin->qk[i], w2 = 1.0;
    if (R > 0) {
      double x = k * R;
      w2 = x < HM_X_AVG ? tophat(x) * tophat(x) : 4.5 * (x * x + 1.0) / pow(x, 6);
    }
    s += lin->qw[i] * lin->qp[i] * w2 / (k * k);
  }
  return sqrt(s / 3.0);
}

double hm_eh_nowiggle(double k, double h, double omega_m, double omega_b, double T_cmb) {
  double fb = omega_b / omega_m, theta = T_cmb / 2.7;
  double s = 44.5 * log(9.83 / omega_m) / sqrt(1.0 + 10.0 * pow(omega_b, 0.75)); /* Mpc, eq. 26 */
  double alpha = 1.0 - 0.328 * log(431.0 * omega_m) * fb + 0.38 * log(22.3 * omega_m) * fb * fb;
  double ks = 0.43 * k * h * s;
  double gamma = omega_m / h * (alpha + (1.0 - alpha) / (1.0 + ks * ks * ks * ks)); /* eq. 30 */
  double q = k * theta * theta / gamma;                                            /* eq. 28 */
  double L = log(2.0 * 2.718281828459045 + 1.8 * q), C = 14.2 + 731.0 / (1.0 + 62.5 * q);         /* eq. 29 */
  return L / (L + C * q * q);
}

/* The smoothing grid of the de-wiggling: uniform in ln k, from well below the BAO to e^2 beyond the
 * caller's largest k (the one-sided kernel at an edge would bias the smooth spectrum there). */
#define HM_DW_DLNK 0.01
#define HM_DW_WIDTH 0.25
#define HM_DW_HALF 100 /* the kernel's reach in steps: 4 widths, 4 x 0.25 / 0.01 */
#define HM_DW_K_MIN 1e-4

int hm_dewiggle(const struct hm_linear *lin, double h, double omega_m, double omega_b,
                double T_cmb, double n_s, double sigma_v, int n_k, const double *k, double *p_dw,
                vf_err *err) {
  double a = log(HM_DW_K_MIN), b = log(k[n_k - 1]) + 2.0;
  int n = (int)ceil((b - a) / HM_DW_DLNK) + 1;
  double *x = NULL, *r = NULL, *rs = NULL, *d2 = NULL;
  int status = VF_OK;
  x = malloc(n * sizeof *x);
  r = malloc(n * sizeof *r);
  rs = malloc(n * sizeof *rs);
  d2 = malloc(n * sizeof *d2);
  if (!x || !r || !rs || !d2) VF_FAIL_GOTO(err, status, done, "HMcode: out of memory (de-wiggling)");
  int hint = 0;
  for (int i = 0; i < n; i++) {
    x[i] = a + i * HM_DW_DLNK;
    double kk = exp(x[i]), t = hm_eh_nowiggle(kk, h, omega_m, omega_b, T_cmb);
    r[i] = hm_linear_p(lin, kk, &hint) / (pow(kk, n_s) * t * t);
  }
  /* Gaussian in ln k, truncated at 4 widths and renormalised at the edges */
  const int half = HM_DW_HALF;
  double gk[HM_DW_HALF + 1];
  for (int j = 0; j <= half; j++) {
    double u = j * HM_DW_DLNK / HM_DW_WIDTH;
    gk[j] = exp(-0.5 * u * u);
  }
  for (int i = 0; i < n; i++) {
    double s = 0, w = 0;
    for (int j = (i - half > 0 ? i - half : 0); j <= i + half && j < n; j++) {
      double g = gk[abs(j - i)];
      s += g * r[j];
      w += g;
    }
    rs[i] = s / w;
  }
  VF_TRY_GOTO(err, spline_init1(x, rs, n, SPLINE_NOT_A_KNOT, d2, err), status, done);
  hint = 0;
  int hint_p = 0;
  for (int i = 0; i < n_k; i++) {
    double p = hm_linear_p(lin, k[i], &hint_p);
    if (k[i] < HM_DW_K_MIN) { /* (1 - exp(-k^2 sigma_v^2)) < 1e-6 there */
      p_dw[i] = p;
      continue;
    }
    double ratio, t = hm_eh_nowiggle(k[i], h, omega_m, omega_b, T_cmb);
    VF_TRY_GOTO(err, spline_eval1(x, rs, d2, n, log(k[i]), &ratio, &hint, err), status, done);
    double p_smooth = ratio * pow(k[i], n_s) * t * t;
    p_dw[i] = p - (1.0 - exp(-k[i] * k[i] * sigma_v * sigma_v)) * (p - p_smooth);
  }
done:
  free(x);
  free(r);
  free(rs);
  free(d2);
  return status;
}

void hm_sici(double x, double *si, double *ci) {
  if (x <= 4.0) {
    /* Si = sum (-1)^n x^(2n+1) / ((2n+1) (2n+1)!), Ci = gamma + ln x + sum_{n>=1} (-1)^n x^(2n) /
     * (2n (2n)!); at x = 4 the terms fall below 1e-17 by n = 20 */
    double x2 = x * x, t = x, s = x, c = 0;
    for (int m = 1; m < 40; m++) {
      t *= -x2 / ((2.0 * m) * (2.0 * m + 1.0)); /* (-1)^m x^(2m+1) / (2m+1)! */
      double ts = t / (2.0 * m + 1.0);
      /* the Ci term of order 2m: (-1)^m x^(2m) / (2m (2m)!) = t (2m+1) / (x 2m) */
      double tc = t * (2.0 * m + 1.0) / (x * 2.0 * m);
      s += ts;
      c += tc;
      if (fabs(ts) < 1e-17 * fabs(s) && fabs(tc) < 1e-17 * (fabs(c) + 1.0)) break;
    }
    *si = s;
    *ci = 0.57721566490153286061 + log(x) + c;
    return;
  }
  /* E1(ix) = -Ci(x) + i (Si(x) - pi/2) by its continued fraction
   * E1(z) = e^-z / (z + 1 - 1^2 / (z + 3 - 2^2 / (z + 5 - ...))), modified Lentz, in real arithmetic
   * (b = br + i x; d, c, f complex as pairs) */
  double br = 1.0, den = br * br + x * x;
  double dr = br / den, di = -x / den; /* d = 1 / b */
  double cr = 1e300, ci_ = 0.0, fr = dr, fi = di;
  for (int j = 1; j < 200; j++) {
    double aj = -(double)j * j;
    br += 2.0;
    double tr = aj * dr + br, ti = aj * di + x; /* d = 1 / (aj d + b) */
    den = tr * tr + ti * ti;
    dr = tr / den;
    di = -ti / den;
    den = cr * cr + ci_ * ci_; /* c = b + aj / c */
    double ur = br + aj * cr / den, ui = x - aj * ci_ / den;
    cr = ur;
    ci_ = ui;
    double er = cr * dr - ci_ * di, ei = cr * di + ci_ * dr; /* del = c d */
    double nr = fr * er - fi * ei;
    fi = fr * ei + fi * er;
    fr = nr;
    if (fabs(er - 1.0) + fabs(ei) < 1e-15) break;
  }
  /* E1 = (cos x - i sin x) f */
  double cs = cos(x), sn = sin(x);
  *ci = -(cs * fr + sn * fi);
  *si = 0.5 * VF_PI + (cs * fi - sn * fr);
}

double hm_nfw_window(double krs, double c) {
  double si1, ci1, si2, ci2, x2 = (1.0 + c) * krs;
  hm_sici(krs, &si1, &ci1);
  hm_sici(x2, &si2, &ci2);
  double m = log(1.0 + c) - c / (1.0 + c);
  return (cos(krs) * (ci2 - ci1) + sin(krs) * (si2 - si1) - sin(c * krs) / x2) / m;
}

double hm_sheth_tormen(double nu) {
  const double A = 0.3222, a = 0.707, p = 0.3;
  double an2 = a * nu * nu;
  return A * sqrt(2.0 * a / VF_PI) * (1.0 + pow(an2, -p)) * exp(-0.5 * an2);
}
