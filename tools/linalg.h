/* Linear algebra for the stiff integrators: LU factorisation with partial pivoting of a dense
 * column-major matrix (a[j*n+i] = A_ij, so that the inner loops run over contiguous memory), the
 * triangular solves that reuse it and skip its zeros, and a fill-reducing order. */
#ifndef VF_LINALG_H
#define VF_LINALG_H

#include <stdint.h>

/* Factorises the n x n column-major a in place into L (unit lower, below the diagonal) and U
 * (on and above it, with the diagonal stored as 1/U_kk: lu_solve then multiplies instead of
 * dividing), column by column (left-looking: each column is updated by the non-zeros of the
 * columns of L before it, so that the work follows the factors' non-zeros: sparse matrices in a
 * fill-reducing order, lu_min_degree_order, have a few per column), and packs the non-zeros of each
 * finished column to the front of a, for lu_solve alone. piv has LU_IWORK(n) entries: piv[k] is
 * the row swapped with row k at step k, then come where each packed column and its diagonal begin
 * and the row of each packed value (a column of L keeps the row order of its own step). Returns 0,
 * or 1 + the index of the first zero (or non-finite) pivot when the matrix is singular (a is then
 * left partly factorised and partly packed). */
#define LU_IWORK(n) ((n) * (n) + 4 * (n) + 1)
int lu_factor(double *a, int n, int *piv);

/* The number of values lu_factor packed (the non-zeros of L and U and the whole diagonal). */
int lu_nonzeros(int n, const int *piv);

/* Solves A x = b with the factors from lu_factor; b is overwritten by x. */
void lu_solve(const double *lu, int n, const int *piv, double *b);

/* An order of the rows and columns of a sparse matrix that keeps its LU factors sparse: minimum
 * degree on the symmetrised pattern of the n x n a (either layout; Tinney & Walker's scheme 2), the
 * variable with the fewest remaining neighbours eliminated first, its neighbours then joined
 * together. perm[i] is the original index of row and column i of the reordered matrix. Variables
 * coupled to everything (a metric) go last: eliminated first, they would fill whole rows and
 * columns. work has LU_ORDER_WORK(n) entries. */
#define LU_ORDER_WORK(n) (((size_t)(n) + 1) * (((size_t)(n) + 63) / 64))
void lu_min_degree_order(const double *a, int n, int *perm, uint64_t *work);

#endif
