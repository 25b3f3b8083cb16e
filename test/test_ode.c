/* ODE integrators against exact answers: LU solves; DOPRI5 on the harmonic oscillator (error
 * scaling with the tolerance, dense output, backward integration); NDF15 on exponentials, a stiff
 * linear system with eigenvalues -1, -1e3, -1e6 (exact via its eigen-decomposition), Robertson's
 * kinetics (reference values of the IVP test set) and van der Pol with mu = 1000 (reference from
 * DOPRI5 at rtol 1e-13, which also matches the test set's scaled problem); Rosenbrock23 on the
 * same stiff problems at looser tolerances; the driver's outputs,
 * observer, reuse, and its error messages (NaN, step underflow, too many steps, bad options); NDF15's
 * result as a smooth function of a parameter at a tight Newton stop. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "linalg.h"
#include "ode.h"
#include "testlib.h"

#define N_STEPPERS 3
static const struct ode_stepper_type *const steppers[N_STEPPERS] = {&ode_dopri5, &ode_ndf15, &ode_rosenbrock23};

/* ---- systems ---- */

static int f_osc(double t, const double *y, double *f, void *p, vf_err *err) { /* y = (cos, -sin) */
  (void)t, (void)p, (void)err;
  f[0] = y[1];
  f[1] = -y[0];
  return VF_OK;
}

static int f_exp(double t, const double *y, double *f, void *p, vf_err *err) { /* rates in p */
  (void)t, (void)err;
  const double *r = p;
  for (int i = 0; i < 3; i++) f[i] = r[i] * y[i];
  return VF_OK;
}

/* y' = A y, A = S diag(-1, -1e3, -1e6) S^-1 with S unit upper triangular (all ones). */
static const double lam[3] = {-1.0, -1e3, -1e6};
static const double S[3][3] = {{1, 1, 1}, {0, 1, 1}, {0, 0, 1}}, Si[3][3] = {{1, -1, 0}, {0, 1, -1}, {0, 0, 1}};
static void stiff_A(double A[9]) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      A[i * 3 + j] = 0.0;
      for (int k = 0; k < 3; k++) A[i * 3 + j] += S[i][k] * lam[k] * Si[k][j];
    }
}
static void stiff_exact(double t, const double y0[3], double y[3]) {
  double c[3];
  for (int k = 0; k < 3; k++) c[k] = (Si[k][0] * y0[0] + Si[k][1] * y0[1] + Si[k][2] * y0[2]) * exp(lam[k] * t);
  for (int i = 0; i < 3; i++) y[i] = S[i][0] * c[0] + S[i][1] * c[1] + S[i][2] * c[2];
}
static int f_stiff(double t, const double *y, double *f, void *p, vf_err *err) {
  (void)t, (void)p, (void)err;
  double A[9];
  stiff_A(A);
  for (int i = 0; i < 3; i++) f[i] = A[i * 3] * y[0] + A[i * 3 + 1] * y[1] + A[i * 3 + 2] * y[2];
  return VF_OK;
}
static int j_stiff(double t, const double *y, double *J, void *p, vf_err *err) {
  (void)t, (void)y, (void)p, (void)err;
  stiff_A(J);
  return VF_OK;
}

static int f_rober(double t, const double *y, double *f, void *p, vf_err *err) {
  (void)t, (void)p, (void)err;
  f[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
  f[2] = 3e7 * y[1] * y[1];
  f[1] = -f[0] - f[2];
  return VF_OK;
}

static int f_vdp(double t, const double *y, double *f, void *p, vf_err *err) {
  (void)t, (void)err;
  double mu = *(const double *)p;
  f[0] = y[1];
  f[1] = mu * (1.0 - y[0] * y[0]) * y[1] - y[0];
  return VF_OK;
}

/* Heat equation u_t = D(t) u_xx on (0, 1), u = 0 at the ends, by central differences; the
 * diffusivity D = 1 + 300 t^2 makes the Jacobian change, so that it is re-evaluated. */
#define NH 50
static double heat_time(double t) { return t + 100.0 * t * t * t; } /* integral of D */
static int f_heat(double t, const double *y, double *f, void *p, vf_err *err) {
  (void)p, (void)err;
  double c = (NH + 1.0) * (NH + 1.0) * (1.0 + 300.0 * t * t);
  for (int i = 0; i < NH; i++) f[i] = c * ((i > 0 ? y[i - 1] : 0.0) - 2.0 * y[i] + (i < NH - 1 ? y[i + 1] : 0.0));
  return VF_OK;
}
/* The discrete modes sin(m pi x_i) decay exactly with rate 4 (N+1)^2 sin^2(m pi / (2(N+1))). */
static double heat_exact(int i, double t) {
  const double pi = 3.14159265358979323846;
  double x = (i + 1.0) / (NH + 1.0), r1 = 4.0 * (NH + 1.0) * (NH + 1.0) * pow(sin(pi / (2.0 * (NH + 1))), 2),
         r7 = 4.0 * (NH + 1.0) * (NH + 1.0) * pow(sin(7.0 * pi / (2.0 * (NH + 1))), 2);
  return sin(pi * x) * exp(-r1 * heat_time(t)) + 0.5 * sin(7.0 * pi * x) * exp(-r7 * heat_time(t));
}

static int f_nan(double t, const double *y, double *f, void *p, vf_err *err) {
  (void)p, (void)err;
  f[0] = -y[0];
  f[1] = t > 0.5 ? NAN : 1.0;
  return VF_OK;
}

static int f_blowup(double t, const double *y, double *f, void *p, vf_err *err) { /* y = 1/(1-t) */
  (void)t, (void)p, (void)err;
  f[0] = y[0] * y[0];
  return VF_OK;
}

static int f_cubic(double t, const double *y, double *f, void *p, vf_err *err) {
  (void)t, (void)p, (void)err;
  f[0] = -1e3 * y[0] * y[0] * y[0];
  return VF_OK;
}

static int f_fail(double t, const double *y, double *f, void *p, vf_err *err) {
  (void)y, (void)f, (void)p;
  if (t > 0.25) VF_FAIL(err, "species table broken at t = %g", t);
  f[0] = 0.0;
  return VF_OK;
}

/* ---- tests ---- */

static void test_linalg(void) {
  /* column-major A with a zero leading entry (pivoting needed); x = (1, 2, 3, 4) */
  double A[16] = {0, 2, 1, 3, /* column 0 */ 1, 1, 0, 2, /* column 1 */ 4, 0, 5, 1, 2, 1, 1, 6};
  double x[4] = {1, 2, 3, 4}, b[4] = {0}, lu[16];
  for (int j = 0; j < 4; j++)
    for (int i = 0; i < 4; i++) b[i] += A[j * 4 + i] * x[j];
  memcpy(lu, A, sizeof(A));
  int piv[LU_IWORK(4)];
  CHECK(lu_factor(lu, 4, piv) == 0, "LU of a regular matrix");
  lu_solve(lu, 4, piv, b);
  for (int i = 0; i < 4; i++) CHECK_ABS(b[i], x[i], 1e-14, "LU solve");
  /* a sparse one: tridiagonal, a dense last row and column and two far entries, so that the
   * columns of L and U have several runs of non-zeros (and pivoting swaps rows) */
  enum { NS = 16 };
  double S[NS * NS] = {0}, ls[NS * NS], xs[NS], bs[NS] = {0};
  for (int i = 0; i < NS; i++) {
    S[i * NS + i] = 0.5 + 0.1 * i;
    if (i > 0) S[i * NS + i - 1] = S[(i - 1) * NS + i] = 1.0;
    S[(NS - 1) * NS + i] = S[i * NS + NS - 1] = 0.3 + 0.01 * i;
    xs[i] = 1.0 + 0.5 * i;
  }
  S[2 * NS + 11] = 2.0;
  S[12 * NS + 1] = -3.0;
  for (int j = 0; j < NS; j++)
    for (int i = 0; i < NS; i++) bs[i] += S[j * NS + i] * xs[j];
  memcpy(ls, S, sizeof(S));
  int pivs[LU_IWORK(NS)];
  CHECK(lu_factor(ls, NS, pivs) == 0, "LU of a sparse regular matrix");
  lu_solve(ls, NS, pivs, bs);
  for (int i = 0; i < NS; i++) CHECK_ABS(bs[i], xs[i], 1e-12, "sparse LU solve");
  /* the fill-reducing order: an arrow matrix whose first variable is coupled to all, plus a chain.
   * Eliminated first, it fills L and U completely; the order puts it last, where nothing fills. */
  enum { NA = 24 };
  double Ar[NA * NA] = {0}, la[NA * NA], xa[NA], ba[NA] = {0}, bp[NA];
  for (int i = 0; i < NA; i++) {
    Ar[i * NA + i] = 4.0 + 0.1 * i;
    if (i > 1) Ar[i * NA + i - 1] = Ar[(i - 1) * NA + i] = 1.0;
    if (i > 0) Ar[i] = Ar[i * NA] = 0.5 + 0.01 * i;
    xa[i] = 1.0 - 0.05 * i;
  }
  for (int j = 0; j < NA; j++)
    for (int i = 0; i < NA; i++) ba[i] += Ar[j * NA + i] * xa[j];
  int perm[NA], pivo[LU_IWORK(NA)], seen[NA] = {0};
  uint64_t work[LU_ORDER_WORK(NA)];
  lu_min_degree_order(Ar, NA, perm, work);
  int is_perm = 1;
  for (int i = 0; i < NA; i++) {
    is_perm &= perm[i] >= 0 && perm[i] < NA && !seen[perm[i]];
    if (perm[i] >= 0 && perm[i] < NA) seen[perm[i]] = 1;
  }
  CHECK(is_perm, "lu_min_degree_order gives a permutation");
  /* ... once it has no more neighbours than the others: among the last three */
  int pos0 = 0;
  while (pos0 < NA && perm[pos0] != 0) pos0++;
  CHECK(pos0 >= NA - 3, "the variable coupled to all is eliminated at %d of %d", pos0, NA);
  int fill_natural, fill_ordered;
  memcpy(la, Ar, sizeof(Ar));
  CHECK(lu_factor(la, NA, pivo) == 0, "LU of the arrow matrix");
  fill_natural = lu_nonzeros(NA, pivo);
  for (int j = 0; j < NA; j++)
    for (int i = 0; i < NA; i++) la[j * NA + i] = Ar[perm[j] * NA + perm[i]];
  CHECK(lu_factor(la, NA, pivo) == 0, "LU of the reordered arrow matrix");
  fill_ordered = lu_nonzeros(NA, pivo);
  for (int i = 0; i < NA; i++) bp[i] = ba[perm[i]];
  lu_solve(la, NA, pivo, bp);
  for (int i = 0; i < NA; i++) CHECK_ABS(bp[i], xa[perm[i]], 1e-13, "reordered LU solve");
  printf("arrow matrix %d x %d: %d non-zeros in L and U in its order, %d in the fill-reducing one (A has %d)\n", NA, NA,
         fill_natural, fill_ordered, 5 * NA - 6);
  CHECK(fill_natural == NA * NA, "natural order fills completely: %d", fill_natural);
  CHECK(fill_ordered == 5 * NA - 6, "the fill-reducing order keeps the pattern of A: %d non-zeros", fill_ordered);
  double Z[9] = {1, 2, 3, 2, 4, 6, 0, 1, 1}; /* second column = 2 x first */
  CHECK(lu_factor(Z, 3, piv) == 2, "singular matrix detected at column 2");
}

/* Max error of DOPRI5 (or NDF15) on the oscillator over [0, 20]: at the end and at 997 dense
 * outputs. */
static void osc_errors(const struct ode_stepper_type *T, double rtol, double *e_end, double *e_dense,
                       long *steps) {
  double y[2] = {1.0, 0.0}, t_out[997], y_out[2 * 997];
  for (int i = 0; i < 997; i++) t_out[i] = 20.0 * (i + 0.5) / 997.0;
  struct ode_options o = ode_default_options();
  o.rtol = rtol;
  o.atol = rtol;
  struct ode_stats st;
  vf_err err;
  int s = ode_integrate(T, 2, f_osc, NULL, NULL, 0.0, 20.0, y, &o, 997, t_out, y_out, NULL, &st, &err);
  CHECK(s == VF_OK, "%s oscillator: %s", T->name, err.msg);
  *e_end = fmax(fabs(y[0] - cos(20.0)), fabs(y[1] + sin(20.0)));
  *e_dense = 0.0;
  for (int i = 0; i < 997; i++)
    *e_dense = fmax(*e_dense, fmax(fabs(y_out[2 * i] - cos(t_out[i])), fabs(y_out[2 * i + 1] + sin(t_out[i]))));
  *steps = st.n_steps;
}

static void test_oscillator(void) {
  double prev = 1.0;
  for (double rtol = 1e-4; rtol >= 1e-10; rtol *= 1e-2) {
    double e, ed;
    long steps;
    osc_errors(&ode_dopri5, rtol, &e, &ed, &steps);
    printf("dopri5 oscillator rtol %.0e: error %.2e, dense %.2e, %ld steps\n", rtol, e, ed, steps);
    CHECK(e < 30.0 * rtol, "dopri5 error %g at rtol %g", e, rtol);
    CHECK(ed < 30.0 * rtol, "dopri5 dense output error %g at rtol %g", ed, rtol);
    CHECK(e < prev / 20.0, "dopri5 error falls with the tolerance: %g after %g", e, prev);
    prev = e;
  }
  double e, ed;
  long steps;
  osc_errors(&ode_ndf15, 1e-8, &e, &ed, &steps);
  printf("ndf15 oscillator rtol 1e-8: error %.2e, dense %.2e, %ld steps\n", e, ed, steps);
  CHECK(e < 3e-6 && ed < 3e-6, "ndf15 oscillator errors %g, %g", e, ed);
}

static void test_exponential(void) {
  /* both steppers, both directions, outputs exactly at t0 and t1 */
  double rates[3] = {-1.0, 0.5, -3.0};
  for (int s = 0; s < N_STEPPERS; s++)
    for (int dir = -1; dir <= 1; dir += 2) {
      double t1 = 2.0 * dir, y[3] = {1.0, 2.0, -1.0}, t_out[3] = {0.0, 0.7 * dir, t1}, y_out[9];
      struct ode_options o = ode_default_options();
      o.rtol = 1e-9;
      o.atol = 1e-12;
      vf_err err;
      int st = ode_integrate(steppers[s], 3, f_exp, NULL, rates, 0.0, t1, y, &o, 3, t_out, y_out, NULL, NULL, &err);
      CHECK(st == VF_OK, "%s exponential: %s", steppers[s]->name, err.msg);
      double y0[3] = {1.0, 2.0, -1.0};
      for (int k = 0; k < 3; k++)
        for (int i = 0; i < 3; i++)
          CHECK_REL(y_out[3 * k + i], y0[i] * exp(rates[i] * t_out[k]), s == 0 ? 1e-8 : s == 1 ? 1e-6 : 1e-5,
                    dir > 0 ? "exponential forward" : "exponential backward");
      for (int i = 0; i < 3; i++) CHECK(y[i] == y_out[6 + i], "output at t1 is the final y");
    }
}

static void test_stiff_linear(void) {
  double y0[3] = {1.0, 2.0, 3.0}, t_out[50], y_out[150];
  for (int i = 0; i < 50; i++) t_out[i] = 1e-7 * pow(1e8, i / 49.0); /* 1e-7 .. 10 */
  for (int run = 0; run < 3; run++) {
    int analytic = run == 1;
    const struct ode_stepper_type *T = run < 2 ? &ode_ndf15 : &ode_rosenbrock23;
    double y[3] = {1.0, 2.0, 3.0};
    struct ode_options o = ode_default_options();
    o.rtol = 1e-7;
    o.atol = 1e-10;
    struct ode_stats st;
    vf_err err;
    if (run == 2) o.rtol = 1e-5, o.atol = 1e-8; /* second order: a looser tolerance */
    int s = ode_integrate(T, 3, f_stiff, analytic ? j_stiff : NULL, NULL, 0.0, 10.0, y, &o, 50, t_out, y_out,
                          NULL, &st, &err);
    CHECK(s == VF_OK, "stiff linear: %s", err.msg);
    double emax = 0.0, ex[3];
    for (int k = 0; k < 50; k++) {
      stiff_exact(t_out[k], y0, ex);
      for (int i = 0; i < 3; i++) emax = fmax(emax, fabs(y_out[3 * k + i] - ex[i]) / (o.atol + o.rtol * fabs(ex[i])));
    }
    stiff_exact(10.0, y0, ex);
    for (int i = 0; i < 3; i++) CHECK_ABS(y[i], ex[i], run < 2 ? 1e-8 : 1e-6, "stiff linear at t = 10");
    printf("%s stiff linear (%s Jacobian): worst error %.2f x tolerance; %ld steps, %ld rejected, "
           "%ld f, %ld J, %ld LU\n",
           T->name, analytic ? "analytic" : "numerical", emax, st.n_steps, st.n_rejected, st.n_rhs, st.n_jac, st.n_lu);
    /* global errors accumulate local ones: a few tens of the tolerance (order 2: more) */
    CHECK(emax < (run < 2 ? 20.0 : 100.0), "stiff linear dense outputs within 20x the tolerance (got %g)", emax);
    CHECK(st.n_steps < 1000, "stiff linear took %ld steps", st.n_steps);
    if (run < 2) CHECK(st.n_jac <= 10, "Jacobian reuse: %ld J", st.n_jac);
  }
}

static void test_heat(void) {
  /* tridiagonal and stiff (rates up to 1e4): the finite-difference Jacobian needs 3 calls of f
   * once its pattern is known, and the LU stays banded */
  double y[NH];
  for (int i = 0; i < NH; i++) y[i] = heat_exact(i, 0.0);
  struct ode_options o = ode_default_options();
  o.rtol = 1e-6;
  o.atol = 1e-9;
  struct ode_stats st;
  vf_err err;
  int s = ode_integrate(&ode_ndf15, NH, f_heat, NULL, NULL, 0.0, 0.2, y, &o, 0, NULL, NULL, NULL, &st, &err);
  CHECK(s == VF_OK, "heat equation: %s", err.msg);
  double emax = 0.0;
  for (int i = 0; i < NH; i++) emax = fmax(emax, fabs(y[i] - heat_exact(i, 0.2)));
  printf("ndf15 heat equation (n = %d): max error %.2e; %ld steps, %ld rejected, %ld f (%ld for J), %ld J, %ld "
         "LU\n",
         NH, emax, st.n_steps, st.n_rejected, st.n_rhs, st.n_rhs_jac, st.n_jac, st.n_lu);
  CHECK(emax < 1e-6, "heat equation error %g", emax);
  /* the first Jacobian costs NH calls, the next ones 3 (three groups of columns) */
  CHECK(st.n_jac >= 3 && st.n_rhs_jac == NH + 3 * (st.n_jac - 1), "grouped Jacobian: %ld f for %ld J",
        st.n_rhs_jac, st.n_jac);
}

static void test_robertson(void) {
  double y[3] = {1.0, 0.0, 0.0}, t_out[2] = {40.0, 4e10}, y_out[6];
  struct ode_options o = ode_default_options();
  o.rtol = 1e-8;
  o.atol = 1e-20;
  struct ode_stats st;
  vf_err err;
  int s = ode_integrate(&ode_ndf15, 3, f_rober, NULL, NULL, 0.0, 1e11, y, &o, 2, t_out, y_out, NULL, &st, &err);
  CHECK(s == VF_OK, "Robertson: %s", err.msg);
  CHECK_REL(y_out[0], 0.7158270687, 1e-7, "Robertson y1(40)");
  CHECK_REL(y_out[1], 9.185534764e-6, 1e-7, "Robertson y2(40)");
  CHECK_REL(y_out[2], 0.2841637457, 1e-7, "Robertson y3(40)");
  CHECK_REL(y[0], 0.2083340149701255e-07, 1e-6, "Robertson y1(1e11)");
  CHECK_REL(y[1], 0.8333360770334713e-13, 1e-6, "Robertson y2(1e11)");
  CHECK_REL(y[2], 0.9999999791665050, 1e-14, "Robertson y3(1e11)");
  CHECK_ABS(y_out[3] + y_out[4] + y_out[5], 1.0, 1e-12, "Robertson conserves y1+y2+y3 at 4e10");
  printf("ndf15 Robertson to 1e11, rtol 1e-8: %ld steps, %ld rejected, %ld f, %ld J, %ld LU\n", st.n_steps,
         st.n_rejected, st.n_rhs, st.n_jac, st.n_lu);
  CHECK(st.n_steps < 4000 && st.n_jac < 40, "Robertson cost: %ld steps, %ld J", st.n_steps, st.n_jac);
  /* the usual tolerance for the problem */
  double y2[3] = {1.0, 0.0, 0.0};
  o.rtol = 1e-4;
  o.atol = 1e-10;
  s = ode_integrate(&ode_ndf15, 3, f_rober, NULL, NULL, 0.0, 40.0, y2, &o, 0, NULL, NULL, NULL, &st, &err);
  CHECK(s == VF_OK, "Robertson: %s", err.msg);
  CHECK_REL(y2[0], 0.7158270687, 1e-3, "Robertson y1(40) at rtol 1e-4");
  CHECK_REL(y2[2], 0.2841637457, 1e-3, "Robertson y3(40) at rtol 1e-4");
  printf("ndf15 Robertson to 40, rtol 1e-4: %ld steps, %ld rejected, %ld f, %ld J, %ld LU\n", st.n_steps,
         st.n_rejected, st.n_rhs, st.n_jac, st.n_lu);
  double y3[3] = {1.0, 0.0, 0.0};
  s = ode_integrate(&ode_rosenbrock23, 3, f_rober, NULL, NULL, 0.0, 40.0, y3, &o, 0, NULL, NULL, NULL, &st, &err);
  CHECK(s == VF_OK, "Robertson: %s", err.msg);
  CHECK_REL(y3[0], 0.7158270687, 1e-3, "rosenbrock23 Robertson y1(40) at rtol 1e-4");
  CHECK_REL(y3[1], 9.185534764e-6, 1e-3, "rosenbrock23 Robertson y2(40) at rtol 1e-4");
  printf("rosenbrock23 Robertson to 40, rtol 1e-4: %ld steps, %ld rejected, %ld f, %ld J, %ld LU\n", st.n_steps,
         st.n_rejected, st.n_rhs, st.n_jac, st.n_lu);
}

static void test_van_der_pol(void) {
  double mu = 1000.0, t_out[1] = {2000.0}, y_out[2];
  for (int r = 0; r < 2; r++) {
    double y[2] = {2.0, 0.0};
    struct ode_options o = ode_default_options();
    o.rtol = r ? 1e-6 : 1e-4;
    o.atol = o.rtol;
    struct ode_stats st;
    vf_err err;
    int s = ode_integrate(&ode_ndf15, 2, f_vdp, NULL, &mu, 0.0, 3000.0, y, &o, 1, t_out, y_out, NULL, &st, &err);
    CHECK(s == VF_OK, "van der Pol: %s", err.msg);
    double tol = r ? 1e-4 : 3e-3;
    CHECK_REL(y_out[0], 1.706167732170613, tol, "van der Pol y1(2000)");
    CHECK_REL(y_out[1], -0.8928097010199102e-3, tol, "van der Pol y2(2000)");
    CHECK_REL(y[0], -1.510606936744272, tol, "van der Pol y1(3000)");
    CHECK_REL(y[1], 0.001178380000733714, 10 * tol, "van der Pol y2(3000)");
    printf("ndf15 van der Pol mu = 1000 on [0, 3000], rtol %.0e: %ld steps, %ld rejected, %ld f, %ld J, "
           "%ld LU\n",
           o.rtol, st.n_steps, st.n_rejected, st.n_rhs, st.n_jac, st.n_lu);
    CHECK(st.n_steps < (r ? 3000 : 1500), "van der Pol cost: %ld steps", st.n_steps);
  }
}

/* ---- driver behaviour ---- */

struct obs_data {
  int calls;
  double t_last, h_max_seen, t_stop;
  int fail;
};

static int observer(double t, const double *y, const double *dydt, void *p, vf_err *err) {
  struct obs_data *d = ((struct obs_data **)p)[0];
  if (d->calls > 0) d->h_max_seen = fmax(d->h_max_seen, fabs(t - d->t_last));
  CHECK(fabs(dydt[0] - y[1]) < 1e-5 && fabs(dydt[1] + y[0]) < 1e-5, "observer dydt consistent at t = %g", t);
  d->calls++;
  d->t_last = t;
  if (d->fail && t > 1.0) VF_FAIL(err, "observer refuses t = %g", t);
  return t >= d->t_stop ? ODE_STOP : VF_OK;
}
static int f_osc_obs(double t, const double *y, double *f, void *p, vf_err *err) {
  return f_osc(t, y, f, NULL, err) + 0 * (p != NULL);
}

static void test_driver(void) {
  vf_err err;
  for (int s = 0; s < N_STEPPERS; s++) {
    const struct ode_stepper_type *T = steppers[s];
    struct obs_data d = {0, 0.0, 0.0, 1e30, 0};
    struct obs_data *pd = &d;
    double y[2] = {1.0, 0.0};
    struct ode_options o = ode_default_options();
    o.rtol = 1e-8;
    o.h_max = 0.05;
    struct ode_stats st;
    int r = ode_integrate(T, 2, f_osc_obs, NULL, &pd, 0.0, 3.0, y, &o, 0, NULL, NULL, observer, &st, &err);
    CHECK(r == VF_OK, "%s observer run: %s", T->name, err.msg);
    CHECK(d.calls == st.n_steps + 1, "%s observer called at t0 and each step (%d vs %ld)", T->name, d.calls,
          st.n_steps);
    CHECK(d.h_max_seen <= 0.05 * (1 + 1e-12), "%s h_max respected (%g)", T->name, d.h_max_seen);
    CHECK(st.t_end == 3.0 && d.t_last == 3.0, "%s ends exactly on t1", T->name);
    /* ODE_STOP: ends successfully where the observer says */
    d = (struct obs_data){0, 0.0, 0.0, 1.0, 0};
    y[0] = 1.0, y[1] = 0.0;
    r = ode_integrate(T, 2, f_osc_obs, NULL, &pd, 0.0, 3.0, y, &o, 0, NULL, NULL, observer, &st, &err);
    CHECK(r == VF_OK && st.t_end >= 1.0 && st.t_end < 1.06, "%s ODE_STOP at %g", T->name, st.t_end);
    CHECK_ABS(y[0], cos(st.t_end), 1e-6, "state where the observer stopped");
    /* observer failure propagates */
    d = (struct obs_data){0, 0.0, 0.0, 1e30, 1};
    r = ode_integrate(T, 2, f_osc_obs, NULL, &pd, 0.0, 3.0, y, &o, 0, NULL, NULL, observer, &st, &err);
    CHECK(r == VF_ERR && strncmp(err.msg, "observer refuses t = 1.0", 24) == 0, "observer error: %s", err.msg);

    /* NaN in the right-hand side names the component and the time */
    double y2[2] = {1.0, 0.0};
    r = ode_integrate(T, 2, f_nan, NULL, NULL, 0.0, 1.0, y2, &o, 0, NULL, NULL, NULL, NULL, &err);
    CHECK(r == VF_ERR && strstr(err.msg, "right-hand side is nan in component 1 (dy[1]/dt) at t = 0.5") != NULL,
          "%s NaN message: %s", T->name, err.msg);
    /* a singularity at t = 1: step-size underflow there */
    double y1[1] = {1.0};
    o = ode_default_options();
    r = ode_integrate(T, 1, f_blowup, NULL, NULL, 0.0, 2.0, y1, &o, 0, NULL, NULL, NULL, &st, &err);
    const char *at = strstr(err.msg, "step size underflow at t = ");
    double t_fail = at ? atof(at + 27) : 0.0;
    CHECK(r == VF_ERR && fabs(t_fail - 1.0) < 1e-4, "%s underflow near t = 1: %s", T->name, err.msg);
    /* too many steps */
    y1[0] = 1.0;
    o.max_steps = 10;
    r = ode_integrate(T, 1, f_blowup, NULL, NULL, 0.0, 0.99, y1, &o, 0, NULL, NULL, NULL, &st, &err);
    CHECK(r == VF_ERR && strstr(err.msg, "too many steps (10) at t = ") != NULL, "%s max_steps: %s", T->name,
          err.msg);
    /* an error inside f is propagated with its trail */
    y1[0] = 1.0;
    o = ode_default_options();
    r = ode_integrate(T, 1, f_fail, NULL, NULL, 0.0, 1.0, y1, &o, 0, NULL, NULL, NULL, &st, &err);
    CHECK(r == VF_ERR && strncmp(err.msg, "species table broken at t = 0.", 30) == 0 &&
              strstr(err.msg, "in ode_driver_integrate") != NULL,
          "%s propagated error: %s", T->name, err.msg);
  }
  /* Newton cannot converge with a step held at h_min = 0.5 on y' = -1000 y^3 from 10 */
  double yc[1] = {10.0};
  struct ode_options oc = ode_default_options();
  oc.h_min = oc.h_init = 0.5;
  CHECK(ode_integrate(&ode_ndf15, 1, f_cubic, NULL, NULL, 0, 10, yc, &oc, 0, NULL, NULL, NULL, NULL, &err) == VF_ERR &&
            strstr(err.msg, "Newton iteration does not converge at t = 0 even with a fresh Jacobian and h = 0.5") != NULL,
        "Newton failure message: %s", err.msg);
  /* bad options and outputs */
  double y[2] = {1.0, 0.0}, t_out[2] = {0.5, 0.2}, y_out[4];
  struct ode_options o = ode_default_options();
  o.rtol = 0.0;
  CHECK(ode_integrate(&ode_dopri5, 2, f_osc, NULL, NULL, 0, 1, y, &o, 0, NULL, NULL, NULL, NULL, &err) == VF_ERR &&
            strstr(err.msg, "rtol = 0 must be in") != NULL,
        "rtol message: %s", err.msg);
  o = ode_default_options();
  CHECK(ode_integrate(&ode_dopri5, 2, f_osc, NULL, NULL, 0, 1, y, &o, 2, t_out, y_out, NULL, NULL, &err) == VF_ERR &&
            strstr(err.msg, "not monotonic") != NULL,
        "monotonic message: %s", err.msg);
  t_out[1] = 1.5;
  CHECK(ode_integrate(&ode_dopri5, 2, f_osc, NULL, NULL, 0, 1, y, &o, 2, t_out, y_out, NULL, NULL, &err) == VF_ERR &&
            strstr(err.msg, "t_out[1] = 1.5 is outside the interval [0, 1]") != NULL,
        "outside message: %s", err.msg);
}

static void test_reuse(void) {
  /* one driver, systems of different sizes, many times: same answers as fresh drivers */
  vf_err err;
  struct ode_driver *d = ode_driver_alloc(&ode_ndf15, 3, &err);
  CHECK(d != NULL, "driver alloc: %s", err.msg);
  if (d == NULL) return;
  struct ode_options o = ode_default_options();
  for (int rep = 0; rep < 3; rep++) {
    double a[3] = {1.0, 0.0, 0.0}, b[3] = {1.0, 0.0, 0.0};
    CHECK(ode_driver_integrate(d, 3, f_rober, NULL, NULL, 0.0, 100.0, a, &o, 0, NULL, NULL, NULL, NULL, &err) ==
              VF_OK,
          "%s", err.msg);
    CHECK(ode_integrate(&ode_ndf15, 3, f_rober, NULL, NULL, 0.0, 100.0, b, &o, 0, NULL, NULL, NULL, NULL, &err) ==
              VF_OK,
          "%s", err.msg);
    CHECK(a[0] == b[0] && a[1] == b[1] && a[2] == b[2], "reused driver gives identical results (3)");
    double c[2] = {1.0, 0.0}, e[2] = {1.0, 0.0};
    CHECK(ode_driver_integrate(d, 2, f_osc, NULL, NULL, 0.0, 5.0, c, &o, 0, NULL, NULL, NULL, NULL, &err) == VF_OK,
          "%s", err.msg);
    CHECK(ode_integrate(&ode_ndf15, 2, f_osc, NULL, NULL, 0.0, 5.0, e, &o, 0, NULL, NULL, NULL, NULL, &err) == VF_OK,
          "%s", err.msg);
    CHECK(c[0] == e[0] && c[1] == e[1], "reused driver gives identical results (2)");
  }
  double big[4] = {0};
  CHECK(ode_driver_integrate(d, 4, f_osc, NULL, NULL, 0.0, 1.0, big, &o, 0, NULL, NULL, NULL, NULL, &err) == VF_ERR &&
            strstr(err.msg, "n = 4 must be in [1, 3]") != NULL,
        "too large system: %s", err.msg);
  ode_driver_free(d);
}

/* A stiff linear system with time-dependent coefficients, as the cosmological perturbations are: a diffusion
 * chain whose rate grows with t, and decay rates, all proportional to p. */
#define NS 24
#define PI_ 3.141592653589793
static int f_chain(double t, const double *y, double *dy, void *par, vf_err *err) {
  (void)err;
  double p = *(const double *)par, c = 50.0 * p * (1.0 + 3.0 * t);
  for (int i = 0; i < NS; i++) {
    double l = i > 0 ? y[i - 1] : 0.0, r = i < NS - 1 ? y[i + 1] : 0.0;
    dy[i] = c * (l - 2.0 * y[i] + r) - 0.3 * p * y[i] * (i % 3);
  }
  return VF_OK;
}

/* d ln y / d ln p by differences at steps 1e-7 and 2e-7 agree where the result is smooth at that scale (their
 * difference is then O(1e-7)); a jump e between the runs shows as e / 1e-7. Measured over 40 values of p: 2.5e-4.
 * With the choice between a new LU and a new J made on the rounding of h (an exact comparison), and the first
 * iteration's stop trusting an old rate (main at 2c8cb13), it was 8.6 (a jump of 9e-7 at rtol 1e-6). */
static void test_smooth_in_parameter(void) {
  double worst = 0.0;
  for (int trial = 0; trial < 40; trial++) {
    double Y[3];
    for (int m = 0; m < 3; m++) {
      double p = (1.0 + 0.01 * trial) * (1.0 + m * 1e-7), y[NS];
      for (int i = 0; i < NS; i++) y[i] = sin(PI_ * (i + 1) / (NS + 1)) + 0.3 * sin(3.0 * PI_ * (i + 1) / (NS + 1));
      struct ode_options o = ode_default_options();
      o.newton_tol = 1e-2;
      vf_err err;
      CHECK(ode_integrate(&ode_ndf15, NS, f_chain, NULL, &p, 0.0, 2.0, y, &o, 0, NULL, NULL, NULL, NULL, &err) == VF_OK,
            "chain: %s", err.msg);
      Y[m] = y[NS / 2];
    }
    worst = fmax(worst, fabs((Y[1] / Y[0] - 1.0) / 1e-7 - (Y[2] / Y[0] - 1.0) / 2e-7));
  }
  printf("ndf15 at newton_tol 1e-2: d ln y / d ln p at steps 1e-7 and 2e-7 differ by %.2g at most\n", worst);
  CHECK(worst < 0.01, "ndf15 not smooth in a parameter: finite differences differ by %.3g", worst);
}

int main(void) {
  test_linalg();
  test_oscillator();
  test_exponential();
  test_stiff_linear();
  test_heat();
  test_robertson();
  test_van_der_pol();
  test_driver();
  test_reuse();
  test_smooth_in_parameter();
  TEST_END();
}
