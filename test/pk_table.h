/* The tests' P(k) reference files: a column against k, log-log interpolation, and compare_pk.py's
 * measure (../shared/tools/compare_pk.py: each spectrum on the sparser of the two grids). */
#ifndef VF_PK_TABLE_H
#define VF_PK_TABLE_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define PK_TABLE_MAX 4096

struct pk_table {
  int n;
  double k[PK_TABLE_MAX], v[PK_TABLE_MAX];
  char title_line[8192]; /* the last header line */
};

/* Column col (0 = k) of a whitespace-separated file with k in column 0; '#' lines are headers. */
static inline int pk_table_load(const char *path, int col, struct pk_table *t) {
  FILE *f = fopen(path, "r");
  if (f == NULL) return 0;
  char line[8192];
  t->n = 0;
  t->title_line[0] = 0;
  while (fgets(line, sizeof line, f) && t->n < PK_TABLE_MAX) {
    if (line[0] == '#') {
      snprintf(t->title_line, sizeof t->title_line, "%s", line);
      continue;
    }
    char *p = line, *end;
    double values[64];
    int n = 0;
    while (n < 64) {
      double x = strtod(p, &end);
      if (end == p) break;
      values[n++] = x;
      p = end;
    }
    if (n > col) {
      t->k[t->n] = values[0];
      t->v[t->n++] = values[col];
    }
  }
  fclose(f);
  return t->n > 1;
}

/* points per decade */
static inline double pk_table_density(const struct pk_table *t) {
  return (t->n - 1) / log10(t->k[t->n - 1] / t->k[0]);
}

/* log-log between the bracketing rows (|v|: a transfer function may change sign) */
static inline double pk_table_at(const struct pk_table *t, double k) {
  int i = 0;
  while (i < t->n - 2 && t->k[i + 1] < k) i++;
  double u = log(k / t->k[i]) / log(t->k[i + 1] / t->k[i]);
  return exp((1 - u) * log(fabs(t->v[i]) + 1e-300) + u * log(fabs(t->v[i + 1]) + 1e-300));
}

/* compare_pk.py: rms and largest |P/P_ref - 1| on the sparser grid, 1e-4 <= k <= 10 (the files' units) */
static inline void pk_table_compare(const struct pk_table *ours, const struct pk_table *ref, double *rms, double *worst) {
  const struct pk_table *grid = pk_table_density(ours) <= pk_table_density(ref) ? ours : ref;
  const struct pk_table *other = grid == ours ? ref : ours;
  double sum = 0;
  int n = 0;
  *worst = 0;
  for (int i = 0; i < grid->n; i++) {
    double k = grid->k[i];
    if (k < 1e-4 || k > 10 || k < other->k[0] || k > other->k[other->n - 1]) continue;
    double p = pk_table_at(other, k), e = grid == ours ? grid->v[i] / p - 1 : p / grid->v[i] - 1;
    sum += e * e;
    n++;
    *worst = fmax(*worst, fabs(e));
  }
  *rms = n > 0 ? sqrt(sum / n) : INFINITY;
}

#endif
