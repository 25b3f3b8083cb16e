#include "linalg.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

/* The inner loop of lu_factor carries `omp simd`: the build uses -fopenmp, and at -O2 GCC would not vectorise
 * loops of unknown length by itself. */

int lu_factor(double *a, int n, int *piv) {
  for (int k = 0; k < n; k++) {
    double *ck = a + (size_t)k * n;
    int p = k;
    double amax = fabs(ck[k]);
    for (int i = k + 1; i < n; i++)
      if (fabs(ck[i]) > amax) amax = fabs(ck[i]), p = i;
    piv[k] = p;
    if (amax == 0.0 || !isfinite(amax)) return k + 1;
    if (p != k)
      for (int j = 0; j < n; j++) {
        double t = a[(size_t)j * n + k];
        a[(size_t)j * n + k] = a[(size_t)j * n + p];
        a[(size_t)j * n + p] = t;
      }
    double inv = 1.0 / ck[k];
    ck[k] = inv;
    int last = k; /* the last non-zero of this column of L: sparse systems stop early */
    for (int i = k + 1; i < n; i++)
      if (ck[i] != 0.0) {
        ck[i] *= inv;
        last = i;
      }
    for (int j = k + 1; j < n && last > k; j++) { /* column j -= a_kj * column k of L */
      double *restrict cj = a + (size_t)j * n;
      const double *restrict lk = ck;
      double akj = cj[k];
      if (akj == 0.0) continue;
#pragma omp simd
      for (int i = k + 1; i <= last; i++) cj[i] -= akj * lk[i];
    }
  }
  /* the final factors (later row swaps move entries of earlier columns) packed column by column to the
   * front of a, with their rows: U above the diagonal, 1/U_jj, L below it. lu_solve then reads its
   * values in sequence. A write never overtakes the reads (m <= j n + i), so the packing is in place. */
  int *start = piv + n, *idx = piv + 3 * n + 1, m = 0;
  for (int j = 0; j < n; j++) {
    const double *cj = a + (size_t)j * n;
    start[2 * j] = m;
    for (int i = 0; i < n; i++) {
      if (i == j) start[2 * j + 1] = m;
      if (cj[i] != 0.0 || i == j) {
        idx[m] = i;
        a[m++] = cj[i];
      }
    }
  }
  start[2 * n] = m;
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
  for (int k = 0; k < n; k++) {
    int p = piv[k];
    if (p != k) {
      double t = b[k];
      b[k] = b[p];
      b[p] = t;
    }
  }
  for (int j = 0; j < n; j++) { /* L y = P b, column by column */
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
