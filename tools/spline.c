#include "spline.h"

#include <math.h>
#include <stdlib.h>

/* Row i of the interior system h_{i-1} M_{i-1} + 2(h_{i-1}+h_i) M_i + h_i M_{i+1} = r_i for the
 * second derivatives M, with the not-a-knot rows modified so that M_0 and M_{n-1} drop out. */
static void tridiag_row(const double *x, int n, enum spline_bc bc, int i, double *a, double *b,
                        double *c) {
  double hl = x[i] - x[i - 1], hr = x[i + 1] - x[i];
  *a = hl;
  *b = 2.0 * (hl + hr);
  *c = hr;
  if (bc != SPLINE_NOT_A_KNOT) return;
  if (i == 1) { /* M_0 = ((h0+h1) M_1 - h0 M_2)/h1 substituted */
    *a = 0.0;
    *b = (hl + hr) * (hl + 2.0 * hr) / hr;
    *c = (hr * hr - hl * hl) / hr;
  }
  if (i == n - 2) { /* M_{n-1} = ((hl+hr) M_{n-2} - hr M_{n-3})/hl substituted */
    *a = (hl * hl - hr * hr) / hl;
    *b = (hl + hr) * (2.0 * hl + hr) / hl;
    *c = 0.0;
  }
}

int spline_init(const double *x, const double *y, int n, int m, enum spline_bc bc, double *d2y,
                vf_err *err) {
  VF_CHECK(err, n >= 2 && m >= 1, "spline needs n >= 2 rows and m >= 1 columns (got n = %d, m = %d)",
           n, m);
  VF_CHECK(err, bc == SPLINE_NATURAL || bc == SPLINE_NOT_A_KNOT, "unknown spline boundary condition %d",
           (int)bc);
  for (int i = 0; i < n; i++) {
    VF_CHECK(err, isfinite(x[i]), "spline grid: x[%d] = %g is not finite", i, x[i]);
    VF_CHECK(err, i == 0 || x[i] > x[i - 1],
             "spline grid not strictly increasing: x[%d] = %.17g, x[%d] = %.17g", i - 1, x[i - 1], i,
             x[i]);
    for (int j = 0; j < m; j++)
      VF_CHECK(err, isfinite(y[i * m + j]), "spline data: y[%d] (column %d) = %g at x = %g", i, j,
               y[i * m + j], x[i]);
  }
  if (n == 2) {
    for (int k = 0; k < 2 * m; k++) d2y[k] = 0.0;
    return VF_OK;
  }
  if (n == 3 && bc == SPLINE_NOT_A_KNOT) { /* the parabola: constant second derivative */
    for (int j = 0; j < m; j++) {
      double d0 = (y[m + j] - y[j]) / (x[1] - x[0]), d1 = (y[2 * m + j] - y[m + j]) / (x[2] - x[1]);
      double c = 2.0 * (d1 - d0) / (x[2] - x[0]);
      d2y[j] = d2y[m + j] = d2y[2 * m + j] = c;
    }
    return VF_OK;
  }
  double *cp; /* the modified super-diagonal of the Thomas algorithm */
  VF_ALLOC(err, cp, n);
  /* Forward sweep over the interior rows 1..n-2, all columns at once; d2y holds the modified rhs. */
  for (int i = 1; i <= n - 2; i++) {
    double a, b, c;
    tridiag_row(x, n, bc, i, &a, &b, &c);
    double hl = x[i] - x[i - 1], hr = x[i + 1] - x[i];
    double denom = (i == 1) ? b : b - a * cp[i - 1];
    double inv = 1.0 / denom;
    cp[i] = c * inv;
    for (int j = 0; j < m; j++) {
      double r = 6.0 * ((y[(i + 1) * m + j] - y[i * m + j]) / hr - (y[i * m + j] - y[(i - 1) * m + j]) / hl);
      if (i > 1) r -= a * d2y[(i - 1) * m + j];
      d2y[i * m + j] = r * inv;
    }
  }
  for (int i = n - 3; i >= 1; i--)
    for (int j = 0; j < m; j++) d2y[i * m + j] -= cp[i] * d2y[(i + 1) * m + j];
  free(cp);
  double h0 = x[1] - x[0], h1 = x[2] - x[1], hl = x[n - 2] - x[n - 3], hr = x[n - 1] - x[n - 2];
  for (int j = 0; j < m; j++) {
    if (bc == SPLINE_NATURAL) {
      d2y[j] = 0.0;
      d2y[(n - 1) * m + j] = 0.0;
    } else {
      d2y[j] = ((h0 + h1) * d2y[m + j] - h0 * d2y[2 * m + j]) / h1;
      d2y[(n - 1) * m + j] = ((hl + hr) * d2y[(n - 2) * m + j] - hr * d2y[(n - 3) * m + j]) / hl;
    }
  }
  return VF_OK;
}

int spline_find(const double *x, int n, double xv, int *i, int *hint, vf_err *err) {
  VF_CHECK(err, xv >= x[0] && xv <= x[n - 1], "x = %.17g is outside the spline range [%.17g, %.17g]",
           xv, x[0], x[n - 1]);
  int k = hint ? *hint : -1;
  if (k >= 0 && k <= n - 2 && xv >= x[k]) {
    if (xv > x[k + 1]) k = (k + 1 <= n - 2 && xv <= x[k + 2]) ? k + 1 : -1;
  } else {
    k = -1;
  }
  if (k < 0) {
    int lo = 0, hi = n - 1; /* invariant: x[lo] <= xv <= x[hi] */
    while (hi - lo > 1) {
      int mid = lo + (hi - lo) / 2;
      if (x[mid] <= xv)
        lo = mid;
      else
        hi = mid;
    }
    k = lo;
  }
  *i = k;
  if (hint) *hint = k;
  return VF_OK;
}

int spline_eval_deriv(const double *x, const double *y, const double *d2y, int n, int m, double xv,
                      double *out, double *dout, double *d2out, int *hint, vf_err *err) {
  int i;
  VF_TRY(err, spline_find(x, n, xv, &i, hint, err));
  double h = x[i + 1] - x[i];
  double a = (x[i + 1] - xv) / h, b = 1.0 - a;
  const double *y0 = y + i * m, *y1 = y0 + m, *m0 = d2y + i * m, *m1 = m0 + m;
  if (out) {
    double ca = (a * a * a - a) * h * h / 6.0, cb = (b * b * b - b) * h * h / 6.0;
    for (int j = 0; j < m; j++) out[j] = a * y0[j] + b * y1[j] + ca * m0[j] + cb * m1[j];
  }
  if (dout) {
    double ca = -(3.0 * a * a - 1.0) * h / 6.0, cb = (3.0 * b * b - 1.0) * h / 6.0;
    for (int j = 0; j < m; j++) dout[j] = (y1[j] - y0[j]) / h + ca * m0[j] + cb * m1[j];
  }
  if (d2out)
    for (int j = 0; j < m; j++) d2out[j] = a * m0[j] + b * m1[j];
  return VF_OK;
}

int spline_eval(const double *x, const double *y, const double *d2y, int n, int m, double xv,
                double *out, int *hint, vf_err *err) {
  VF_TRY(err, spline_eval_deriv(x, y, d2y, n, m, xv, out, NULL, NULL, hint, err));
  return VF_OK;
}

/* Integral over [x_i, x_i + u h] of the cubic on interval i, u in [0, 1]. */
static double piece_integral(double h, double u, double y0, double y1, double m0, double m1) {
  double a = 1.0 - u, a2 = a * a, u2 = u * u;
  double i_m0 = (1.0 - a2 * a2) / 4.0 - (1.0 - a2) / 2.0; /* of (a^3 - a) du */
  double i_m1 = u2 * u2 / 4.0 - u2 / 2.0;                  /* of (u^3 - u) du */
  return h * (y0 * (u - u2 / 2.0) + y1 * u2 / 2.0 + h * h / 6.0 * (m0 * i_m0 + m1 * i_m1));
}

int spline_integral(const double *x, const double *y, const double *d2y, int n, int m, double xv,
                    double *out, int *hint, vf_err *err) {
  int i;
  VF_TRY(err, spline_find(x, n, xv, &i, hint, err));
  for (int j = 0; j < m; j++) {
    double s = 0.0;
    for (int k = 0; k < i; k++)
      s += piece_integral(x[k + 1] - x[k], 1.0, y[k * m + j], y[(k + 1) * m + j], d2y[k * m + j],
                          d2y[(k + 1) * m + j]);
    double h = x[i + 1] - x[i];
    s += piece_integral(h, (xv - x[i]) / h, y[i * m + j], y[(i + 1) * m + j], d2y[i * m + j],
                        d2y[(i + 1) * m + j]);
    out[j] = s;
  }
  return VF_OK;
}

void spline_integral_nodes(const double *x, const double *y, const double *d2y, int n, int m,
                           double *cum) {
  for (int j = 0; j < m; j++) cum[j] = 0.0;
  for (int k = 0; k + 1 < n; k++)
    for (int j = 0; j < m; j++)
      cum[(k + 1) * m + j] = cum[k * m + j] + piece_integral(x[k + 1] - x[k], 1.0, y[k * m + j],
                                                             y[(k + 1) * m + j], d2y[k * m + j],
                                                             d2y[(k + 1) * m + j]);
}

int spline_init1(const double *x, const double *y, int n, enum spline_bc bc, double *d2y,
                 vf_err *err) {
  VF_TRY(err, spline_init(x, y, n, 1, bc, d2y, err));
  return VF_OK;
}

int spline_eval1(const double *x, const double *y, const double *d2y, int n, double xv,
                 double *out, int *hint, vf_err *err) {
  VF_TRY(err, spline_eval_deriv(x, y, d2y, n, 1, xv, out, NULL, NULL, hint, err));
  return VF_OK;
}

/* How far the cubic of interval i leaves [min(y_i, y_i+1), max(y_i, y_i+1)]: its extrema are the
 * roots in (0, 1) of dy/du = c + b u + a u^2 (u = (x - x_i) / h). */
static double piece_excursion(double h, double y0, double y1, double m0, double m1) {
  const double a = 0.5 * h * h * (m1 - m0), b = h * h * m0, c = y1 - y0 - h * h / 6.0 * (2.0 * m0 + m1);
  const double lo = fmin(y0, y1), hi = fmax(y0, y1);
  double roots[2], out = 0.0;
  int nr = 0;
  if (fabs(a) > 1e-14 * (fabs(b) + fabs(c))) {
    double disc = b * b - 4.0 * a * c;
    if (disc >= 0) {
      double q = -0.5 * (b + copysign(sqrt(disc), b));
      roots[nr++] = q / a;
      if (q != 0) roots[nr++] = c / q;
    }
  } else if (b != 0) {
    roots[nr++] = -c / b;
  }
  for (int r = 0; r < nr; r++) {
    double u = roots[r];
    if (!(u > 0 && u < 1)) continue;
    double v = 1.0 - u, y = v * y0 + u * y1 + ((v * v * v - v) * m0 + (u * u * u - u) * m1) * h * h / 6.0;
    out = fmax(out, fmax(y - hi, lo - y));
  }
  return out;
}

int spline_limit1(const double *x, const double *y, int n, double margin, double *d2y) {
  int zeroed = 0;
  for (int changed = 1; changed;) {
    changed = 0;
    for (int i = 0; i + 1 < n; i++) {
      if (d2y[i] == 0 && d2y[i + 1] == 0) continue;
      if (piece_excursion(x[i + 1] - x[i], y[i], y[i + 1], d2y[i], d2y[i + 1]) <= margin) continue;
      zeroed += (d2y[i] != 0) + (d2y[i + 1] != 0);
      d2y[i] = d2y[i + 1] = 0;
      changed = 1;
    }
  }
  return zeroed;
}
