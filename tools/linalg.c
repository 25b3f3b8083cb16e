#include "linalg.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

/* Left-looking (column by column, Gilbert & Peierls' order of work): column j receives, in the order
 * k = 0..j-1, row k's swap and then the update by column k of L where its entry k is non-zero; then its
 * pivot is chosen and it is packed. Every entry thus sees the same operations in the same order as in
 * the textbook right-looking elimination, but only the non-zeros of L are touched, and each column of L
 * keeps the row order of its own step (lu_solve interleaves the swaps as this does). */
int lu_factor(double *a, int n, int *piv) {
  int *start = piv + n, *idx = piv + 3 * n + 1, m = 0;
  start[0] = 0;
  for (int j = 0; j < n; j++) {
    double *x = a + (size_t)j * n;
    /* packed to the front as they become final: U above the diagonal, 1/U_jj, L below it (scaled). A
     * write never overtakes the reads (m <= j n + i), and the packed columns k < j lie below column j. */
    for (int k = 0; k < j; k++) {
      int p = piv[k];
      if (p != k) {
        double t = x[k];
        x[k] = x[p];
        x[p] = t;
      }
      double xk = x[k]; /* final: the later steps change rows below k only */
      if (xk == 0.0) continue;
      for (int q = start[2 * k + 1] + 1; q < start[2 * k + 2]; q++) x[idx[q]] -= a[q] * xk;
      idx[m] = k;
      a[m++] = xk;
    }
    /* the first row of the largest |x_i|, i >= j: its value first (four independent maxima, no
     * dependence of one comparison on the last), then where it is */
    double mx[4] = {0.0, 0.0, 0.0, 0.0};
    int i = j;
    for (; i + 4 <= n; i += 4)
      for (int l = 0; l < 4; l++) mx[l] = fabs(x[i + l]) > mx[l] ? fabs(x[i + l]) : mx[l];
    for (; i < n; i++) mx[0] = fabs(x[i]) > mx[0] ? fabs(x[i]) : mx[0];
    double amax = fmax(fmax(mx[0], mx[1]), fmax(mx[2], mx[3]));
    if (amax == 0.0 || !isfinite(amax)) return j + 1;
    int p = j;
    while (fabs(x[p]) != amax) p++;
    piv[j] = p;
    if (p != j) {
      double t = x[j];
      x[j] = x[p];
      x[p] = t;
    }
    double inv = 1.0 / x[j];
    start[2 * j + 1] = m;
    idx[m] = j;
    a[m++] = inv;
    for (int i = j + 1; i < n; i++) { /* without branches: the slot m is overwritten when x_i = 0 */
      double v = x[i];
      idx[m] = i;
      a[m] = v * inv;
      m += v != 0.0;
    }
    start[2 * j + 2] = m; /* where the next column begins: the end of this one */
  }
  return 0;
}

int lu_nonzeros(int n, const int *piv) { return piv[3 * n]; }

/* bit sets of n bits in words of 64 */
static int bit_get(const uint64_t *set, int i) {
  return (set[i >> 6] >> (i & 63)) & 1u;
}

static void bit_set(uint64_t *set, int i) {
  set[i >> 6] |= (uint64_t)1 << (i & 63);
}

static void bit_clear(uint64_t *set, int i) {
  set[i >> 6] &= ~((uint64_t)1 << (i & 63));
}

void lu_min_degree_order(const double *a, int n, int *perm, uint64_t *work) {
  const size_t words = ((size_t)n + 63) / 64;
  uint64_t *alive = work, *nb = work + words; /* nb + i words: the neighbours of i */
  memset(work, 0, LU_ORDER_WORK(n) * sizeof(uint64_t));
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++)
      if (i != j && a[(size_t)j * n + i] != 0.0) {
        bit_set(nb + i * words, j);
        bit_set(nb + j * words, i);
      }
  for (int i = 0; i < n; i++) bit_set(alive, i);
  for (int step = 0; step < n; step++) {
    int best = -1, best_degree = n + 1;
    for (int i = 0; i < n; i++) {
      if (!bit_get(alive, i)) continue;
      int degree = 0;
      for (size_t w = 0; w < words; w++) degree += __builtin_popcountll(nb[i * words + w] & alive[w]);
      if (degree < best_degree) best_degree = degree, best = i;
    }
    perm[step] = best;
    bit_clear(alive, best);
    const uint64_t *nb_best = nb + best * words;
    for (int i = 0; i < n; i++) { /* elimination joins the neighbours of best */
      if (!bit_get(alive, i) || !bit_get(nb_best, i)) continue;
      for (size_t w = 0; w < words; w++) nb[i * words + w] |= nb_best[w] & alive[w];
      bit_clear(nb + i * words, i);
    }
  }
}

void lu_solve(const double *restrict lu, int n, const int *restrict piv, double *restrict b) {
  const int *start = piv + n, *idx = piv + 3 * n + 1;
  for (int j = 0; j < n; j++) { /* L y = P b, column by column, each after its row's swap */
    int p = piv[j];
    if (p != j) {
      double t = b[j];
      b[j] = b[p];
      b[p] = t;
    }
    double x = b[j];
    if (x == 0.0) continue;
    for (int q = start[2 * j + 1] + 1; q < start[2 * j + 2]; q++) b[idx[q]] -= x * lu[q];
  }
  for (int j = n - 1; j >= 0; j--) { /* U x = y; the diagonal holds 1/U_jj */
    int d = start[2 * j + 1];
    double x = b[j] *= lu[d];
    if (x == 0.0) continue;
    for (int q = start[2 * j]; q < d; q++) b[idx[q]] -= x * lu[q];
  }
}
