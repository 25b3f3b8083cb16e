/* Cubic splines of tables: n rows sharing one strictly increasing x grid, m columns of y stored
 * row-major (y[i*m+j] is column j at x[i]). spline_init computes the second derivatives d2y
 * (caller-allocated, n*m, same layout); the evaluators then need x, y and d2y only, so a table
 * can be evaluated from many threads at once.
 *
 * `hint` (may be NULL) remembers the last interval: sequential lookups then cost O(1) instead of a
 * bisection. Give each thread its own hint. Out-of-range x is an error, except exactly at the ends. */
#ifndef VF_SPLINE_H
#define VF_SPLINE_H

#include "error.h"

enum spline_bc {
  SPLINE_NATURAL,    /* zero second derivative at both ends */
  SPLINE_NOT_A_KNOT, /* continuous third derivative at x[1] and x[n-2]: exact for cubics */
};

/* n >= 2 (with n == 2 the spline is linear, with n == 3 not-a-knot is the parabola). Fails on a
 * grid that is not strictly increasing or on non-finite values, naming the row. */
int spline_init(const double *x, const double *y, int n, int m, enum spline_bc bc, double *d2y,
                vf_err *err);

/* The m values at xv. */
int spline_eval(const double *x, const double *y, const double *d2y, int n, int m, double xv,
                double *out, int *hint, vf_err *err);

/* Values, first and second derivatives at xv; any of out, dout, d2out may be NULL. */
int spline_eval_deriv(const double *x, const double *y, const double *d2y, int n, int m, double xv,
                      double *out, double *dout, double *d2out, int *hint, vf_err *err);

/* The integrals of the m columns from x[0] to xv (O(n) each call; see spline_integral_nodes for
 * repeated use). */
int spline_integral(const double *x, const double *y, const double *d2y, int n, int m, double xv,
                    double *out, int *hint, vf_err *err);

/* cum[i*m+j] = integral of column j from x[0] to x[i] (cum is n*m, cum[0..m-1] = 0). */
void spline_integral_nodes(const double *x, const double *y, const double *d2y, int n, int m,
                           double *cum);

/* The interval i with x[i] <= xv <= x[i+1] (i in 0..n-2), or an error if xv is out of range. */
int spline_find(const double *x, int n, double xv, int *i, int *hint, vf_err *err);

/* A limiter for the spline of one column (d2y from spline_init1): every piece that leaves the range
 * of its two end values by more than margin is made linear, its two second derivatives set to 0,
 * until no piece does. A cubic spline through data that jump within a short interval (a
 * spectrum's oscillations sampled below their period by irregular nodes) can overshoot there by
 * orders of magnitude; smooth, well-sampled data do not trigger it, and then d2y is unchanged.
 * Still interpolates every node (continuous; C2 away from the pieces made linear). Returns the
 * number of second derivatives set to 0. */
int spline_limit1(const double *x, const double *y, int n, double margin, double *d2y);

/* Single-column conveniences (m = 1). */
int spline_init1(const double *x, const double *y, int n, enum spline_bc bc, double *d2y,
                 vf_err *err);
int spline_eval1(const double *x, const double *y, const double *d2y, int n, double xv,
                 double *out, int *hint, vf_err *err);

#endif
