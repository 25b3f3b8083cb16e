/* Cubic splines against exact answers: not-a-knot reproduces cubics (values, derivatives,
 * integrals), natural splines a hand-solved case, both converge as h^4 on smooth data, and bad
 * input fails with a message. */
#include <math.h>
#include <string.h>

#include "spline.h"
#include "testlib.h"

#define NR 9
#define NC 3

static double cubic(double x, int j) { /* the three columns: cubic, parabola, line */
  return j == 0 ? 2.0 * x * x * x - x * x + 3.0 * x - 5.0 : j == 1 ? 0.5 * x * x - 2.0 * x : 4.0 - x;
}
static double cubic_d(double x, int j) {
  return j == 0 ? 6.0 * x * x - 2.0 * x + 3.0 : j == 1 ? x - 2.0 : -1.0;
}
static double cubic_d2(double x, int j) { return j == 0 ? 12.0 * x - 2.0 : j == 1 ? 1.0 : 0.0; }
static double cubic_int(double x, int j) { /* from 0 */
  return j == 0 ? 0.5 * pow(x, 4) - x * x * x / 3.0 + 1.5 * x * x - 5.0 * x
       : j == 1 ? x * x * x / 6.0 - x * x
                : 4.0 * x - 0.5 * x * x;
}

static void test_not_a_knot_cubic(void) {
  double x[NR] = {0.0, 0.1, 0.35, 0.4, 0.9, 1.3, 1.31, 2.0, 2.5}; /* deliberately uneven */
  double y[NR * NC], d2y[NR * NC], cum[NR * NC];
  for (int i = 0; i < NR; i++)
    for (int j = 0; j < NC; j++) y[i * NC + j] = cubic(x[i], j);
  vf_err err;
  CHECK(spline_init(x, y, NR, NC, SPLINE_NOT_A_KNOT, d2y, &err) == VF_OK, "init: %s", err.msg);
  int hint = 0;
  for (int k = 0; k <= 100; k++) {
    double xv = 2.5 * k / 100.0, v[NC], d[NC], d2[NC], in[NC];
    CHECK(spline_eval_deriv(x, y, d2y, NR, NC, xv, v, d, d2, &hint, &err) == VF_OK, "eval: %s", err.msg);
    CHECK(spline_integral(x, y, d2y, NR, NC, xv, in, &hint, &err) == VF_OK, "integral: %s", err.msg);
    for (int j = 0; j < NC; j++) {
      CHECK_ABS(v[j], cubic(xv, j), 1e-12, "not-a-knot value");
      CHECK_ABS(d[j], cubic_d(xv, j), 1e-11, "not-a-knot derivative");
      CHECK_ABS(d2[j], cubic_d2(xv, j), 1e-10, "not-a-knot second derivative");
      CHECK_ABS(in[j], cubic_int(xv, j), 1e-12, "not-a-knot integral");
    }
  }
  spline_integral_nodes(x, y, d2y, NR, NC, cum);
  for (int i = 0; i < NR; i++)
    for (int j = 0; j < NC; j++) CHECK_ABS(cum[i * NC + j], cubic_int(x[i], j), 1e-12, "integral at nodes");
  /* n = 3 (the parabola) and n = 2 (the line) are exact for their degree */
  double yp[3], d2p[3], v;
  for (int i = 0; i < 3; i++) yp[i] = cubic(x[i], 1);
  CHECK(spline_init1(x, yp, 3, SPLINE_NOT_A_KNOT, d2p, &err) == VF_OK, "n=3: %s", err.msg);
  CHECK(spline_eval1(x, yp, d2p, 3, 0.2, &v, NULL, &err) == VF_OK, "n=3 eval: %s", err.msg);
  CHECK_ABS(v, cubic(0.2, 1), 1e-14, "n = 3 not-a-knot is the parabola");
  double yl[2] = {cubic(x[0], 2), cubic(x[1], 2)};
  CHECK(spline_init1(x, yl, 2, SPLINE_NATURAL, d2p, &err) == VF_OK, "n=2: %s", err.msg);
  CHECK(spline_eval1(x, yl, d2p, 2, 0.03, &v, NULL, &err) == VF_OK, "n=2 eval: %s", err.msg);
  CHECK_ABS(v, cubic(0.03, 2), 1e-14, "n = 2 is the line");
}

static void test_natural_exact(void) {
  /* (0,0), (1,1), (2,0): M_1 = -3 by hand, so S(1/2) = 1/2 + 3 (1/2 - 1/8)/6 = 0.6875 */
  double x[3] = {0.0, 1.0, 2.0}, y[3] = {0.0, 1.0, 0.0}, d2y[3], v, d, d2;
  vf_err err;
  CHECK(spline_init1(x, y, 3, SPLINE_NATURAL, d2y, &err) == VF_OK, "init: %s", err.msg);
  CHECK_ABS(d2y[0], 0.0, 0.0, "natural M_0");
  CHECK_ABS(d2y[1], -3.0, 1e-15, "natural M_1");
  CHECK_ABS(d2y[2], 0.0, 0.0, "natural M_2");
  CHECK(spline_eval1(x, y, d2y, 3, 0.5, &v, NULL, &err) == VF_OK, "eval: %s", err.msg);
  CHECK_ABS(v, 0.6875, 1e-15, "natural S(1/2)");
  CHECK(spline_eval_deriv(x, y, d2y, 3, 1, 1.5, NULL, &d, &d2, NULL, &err) == VF_OK, "deriv: %s", err.msg);
  CHECK_ABS(d, -1.125, 1e-15, "natural S'(3/2)"); /* -1 + (3/4 - 1)(-3)/6 */
  CHECK_ABS(d2, -1.5, 1e-15, "natural S''(3/2)");
  double in;
  CHECK(spline_integral(x, y, d2y, 3, 1, 2.0, &in, NULL, &err) == VF_OK, "integral: %s", err.msg);
  CHECK_ABS(in, 1.0 + 0.25, 1e-15, "natural integral"); /* trapezoid 1 minus h^3/24 (M_i + M_i+1) */
}

/* Max error over [0, pi] of the splines of sin on n points, in the interior and overall. */
static double sin_error(int n, enum spline_bc bc, double margin) {
  double x[400], y[400], d2y[400];
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < n; i++) {
    x[i] = pi * i / (n - 1);
    y[i] = sin(x[i]);
  }
  vf_err err;
  if (spline_init1(x, y, n, bc, d2y, &err) != VF_OK) return 1.0;
  double emax = 0.0;
  int hint = 0;
  for (int k = 0; k <= 1000; k++) {
    double xv = margin + (pi - 2.0 * margin) * k / 1000.0, v;
    if (spline_eval1(x, y, d2y, n, xv, &v, &hint, &err) != VF_OK) return 1.0;
    emax = fmax(emax, fabs(v - sin(xv)));
  }
  return emax;
}

static void test_convergence(void) {
  /* not-a-knot: O(h^4) everywhere; natural on sin (whose second derivative vanishes at 0, pi)
   * too. Halving h must divide the error by ~16. */
  double e1 = sin_error(21, SPLINE_NOT_A_KNOT, 0.0), e2 = sin_error(41, SPLINE_NOT_A_KNOT, 0.0);
  CHECK(e1 < 3e-6 && e2 < e1 / 12.0, "not-a-knot convergence: %g, %g", e1, e2);
  double n1 = sin_error(21, SPLINE_NATURAL, 0.0), n2 = sin_error(41, SPLINE_NATURAL, 0.0);
  CHECK(n1 < 3e-6 && n2 < n1 / 12.0, "natural convergence: %g, %g", n1, n2);
}

static void test_hint_and_errors(void) {
  double x[5] = {1.0, 2.0, 4.0, 8.0, 16.0}, y[5] = {1.0, 0.5, 0.25, 0.125, 0.0625}, d2y[5];
  vf_err err;
  CHECK(spline_init1(x, y, 5, SPLINE_NATURAL, d2y, &err) == VF_OK, "init: %s", err.msg);
  /* sequential, backward and random lookups with a hint agree with bisection */
  int hint = 3;
  double xs[6] = {1.5, 1.7, 3.0, 15.0, 1.0, 16.0};
  for (int k = 0; k < 6; k++) {
    double a, b;
    int ok = spline_eval1(x, y, d2y, 5, xs[k], &a, &hint, &err) == VF_OK &&
             spline_eval1(x, y, d2y, 5, xs[k], &b, NULL, &err) == VF_OK;
    CHECK(ok && a == b, "hint lookup at %g: %g vs %g", xs[k], a, b);
  }
  double v;
  CHECK(spline_eval1(x, y, d2y, 5, 1.0, &v, NULL, &err) == VF_OK && v == 1.0, "exactly at x[0]");
  CHECK(spline_eval1(x, y, d2y, 5, 16.0, &v, NULL, &err) == VF_OK && v == 0.0625, "exactly at x[n-1]");
  CHECK(spline_eval1(x, y, d2y, 5, 16.5, &v, &hint, &err) == VF_ERR &&
            strstr(err.msg, "x = 16.5 is outside the spline range [1, 16]") != NULL,
        "out of range message: %s", err.msg);
  CHECK(spline_eval1(x, y, d2y, 5, 0.999, &v, NULL, &err) == VF_ERR, "below range");
  CHECK(spline_eval1(x, y, d2y, 5, NAN, &v, NULL, &err) == VF_ERR, "NaN abscissa");
  double xb[4] = {0.0, 1.0, 1.0, 2.0}, yb[4] = {0, 0, 0, 0}, d2b[4];
  CHECK(spline_init1(xb, yb, 4, SPLINE_NOT_A_KNOT, d2b, &err) == VF_ERR &&
            strstr(err.msg, "not strictly increasing: x[1] = 1, x[2] = 1") != NULL,
        "non-increasing grid message: %s", err.msg);
  double yn[4] = {0, NAN, 0, 0}, xg[4] = {0, 1, 2, 3};
  CHECK(spline_init1(xg, yn, 4, SPLINE_NATURAL, d2b, &err) == VF_ERR && strstr(err.msg, "y[1]") != NULL,
        "NaN data message: %s", err.msg);
  CHECK(spline_init1(xg, yb, 1, SPLINE_NATURAL, d2b, &err) == VF_ERR, "n = 1 refused");
}

/* The limiter (spline_limit1): smooth data leave d2y as it is; a jump between two nearby nodes
 * of an irregular grid (as a light field's P(k) beyond its Jeans scale, on the P(k) and CMB modes
 * merged) makes the cubic overshoot the next pieces by far more than the margin, and limited every
 * piece stays inside its nodes' range + margin and the nodes are still interpolated. */
static double worst_excursion(const double *x, const double *y, const double *d2y, int n) {
  double worst = 0, v;
  vf_err err;
  for (int i = 0; i + 1 < n; i++)
    for (int t = 1; t < 200; t++) {
      spline_eval1(x, y, d2y, n, x[i] + (x[i + 1] - x[i]) * t / 200., &v, NULL, &err);
      worst = fmax(worst, fmax(v - fmax(y[i], y[i + 1]), fmin(y[i], y[i + 1]) - v));
    }
  return worst;
}

static void test_limit(void) {
  enum { N = 12 };
  double x[N], y[N], d2y[N], d2_ref[N];
  vf_err err;
  for (int i = 0; i < N; i++) x[i] = 0.3 * i, y[i] = sin(x[i]) - 0.2 * x[i] * x[i];
  CHECK(spline_init1(x, y, N, SPLINE_NOT_A_KNOT, d2y, &err) == VF_OK, "init: %s", err.msg);
  memcpy(d2_ref, d2y, sizeof d2y);
  CHECK(spline_limit1(x, y, N, 0.01, d2y) == 0 && memcmp(d2y, d2_ref, sizeof d2y) == 0,
        "smooth data: the limiter changed the spline");
  /* ln P falling with a pair of nodes 1e-3 apart that differ by ln 5 */
  for (int i = 0; i < N; i++) x[i] = 0.15 * i, y[i] = -3.0 * x[i];
  x[6] = x[5] + 1e-3;
  y[6] = y[5] - log(5.0);
  CHECK(spline_init1(x, y, N, SPLINE_NOT_A_KNOT, d2y, &err) == VF_OK, "init: %s", err.msg);
  double before = worst_excursion(x, y, d2y, N);
  int zeroed = spline_limit1(x, y, N, log(10.0), d2y);
  double after = worst_excursion(x, y, d2y, N), node_err = 0, v;
  for (int i = 0; i < N; i++) {
    spline_eval1(x, y, d2y, N, x[i], &v, NULL, &err);
    node_err = fmax(node_err, fabs(v - y[i]));
  }
  printf("limiter: excursion %.3g before, %.3g after (%d second derivatives zeroed)\n", before, after, zeroed);
  CHECK(before > 10, "the case should overshoot the unlimited spline (%g)", before);
  CHECK(zeroed > 0 && after <= log(10.0) * (1 + 1e-12), "limited excursion %g > ln 10", after);
  CHECK(node_err < 1e-12, "limited spline misses a node by %g", node_err);
}

int main(void) {
  test_not_a_knot_cubic();
  test_natural_exact();
  test_convergence();
  test_hint_and_errors();
  test_limit();
  TEST_END();
}
