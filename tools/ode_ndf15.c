/* Variable-order (1-5) numerical differentiation formulas in backward-difference form, after
 * Shampine & Reichelt, "The MATLAB ODE suite", SIAM J. Sci. Comput. 18 (1997) 1.
 *
 * The solution history is kept as backward differences dif_1..dif_{k+2} at the current point;
 * the NDF of order k for y_{n+1} = pred + d (pred = y_n + sum_j dif_j) reads
 *   (1 - kappa_k) gamma_k d = h f(t_{n+1}, y_{n+1}) - sum_{j<=k} gamma_j dif_j,
 * solved by a simplified Newton iteration with the matrix I - h/((1-kappa_k) gamma_k) J. The step
 * size stays constant as long as possible (quasi-constant step size: changing h rescales the
 * differences), J is reused over many steps and refreshed only when Newton converges too slowly,
 * its LU factors are kept while h/((1-kappa) gamma) changes by less than LU_REUSE, and the order
 * goes up or down by one when that allows a larger step. The local error is erconst_k |d|. The
 * iteration matrix is factorised with its rows and columns in a fill-reducing order, found from the
 * pattern of J whenever that pattern changes (lu_min_degree_order).
 *
 * Three choices differ from ode15s, so that a tight Newton stop (which makes the result a smooth
 * function of the problem's parameters, as a sampler that differences it needs) is honest and cheap:
 *  - a refreshed J is evaluated at the end of the step being retried, at the predicted solution
 *    (as CVODE does), not at its start: for the linear, time-dependent systems of perturbation
 *    theory it is then exact for that step and less stale for the next ones;
 *  - the first iteration may stop on the convergence rate of earlier steps (one call of f per step
 *    instead of two), but that rate is scaled by how much staler J has become since it was
 *    measured, |t - t_J| h / ((1-kappa) gamma): a rate measured just after a refresh would
 *    otherwise vouch for a J grown far older;
 *  - at a tight stop (newton_tol <= JAC_REFRESH_TOL) J is also refreshed when an accepted step
 *    converged slower than JAC_REFRESH_RATE: the iterations it saves are worth more than a J (for
 *    large systems whose J keeps long, massive neutrinos, 2.7 iterations a step became 2.3). */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "linalg.h"
#include "ode.h"

#define MAXK 5
#define MAXIT 4 /* Newton iterations before the step is declared too slow */
#define LU_REUSE 0.3 /* relative change of h/((1-kappa) gamma) that keeps the old LU factors */
/* below this relative change the factors count as made for the current step: h = t_new - t carries
 * the rounding of t, and an exact comparison made the choice between a new LU and a new J turn on
 * those last bits (a change of 1e-7 in a cosmology then changed the step sequence after it) */
#define LU_EXACT 1e-8
#define JAC_REFRESH_RATE 0.15 /* an accepted step's Newton rate above which the next step gets a new J, */
#define JAC_REFRESH_TOL 0.1   /* when the Newton stop is at most this fraction of the error test */

static const double kappa[MAXK] = {-37.0 / 200, -1.0 / 9, -0.0823, -0.0415, 0.0};
static const double gam[MAXK] = {1.0, 3.0 / 2, 11.0 / 6, 25.0 / 12, 137.0 / 60}; /* sum 1/j */

struct ndf15 {
  double *dif;  /* (MAXK + 2) columns of n: backward differences, in units of the step hdif */
  double *y, *ynew, *pred, *psi, *d, *del, *w, *f0;
  double *J, *M; /* Jacobian and LU factors of the iteration matrix (in the order perm) */
  int *piv;
  int *perm;           /* row and column i of M are those of variable perm[i] */
  int *nz_M, *nz_J;    /* the non-zeros of J: their places in M (column-major, in the order perm) and in J */
  int n_nz;            /* how many; -1: to be found again (a new J or a new order) */
  int perm_valid;      /* perm was found in this integration, for the pattern of version perm_version */
  long perm_version;
  uint64_t *order_work;
  double *b_perm;      /* a right-hand side in the order perm */
  double hdif;      /* |h| the differences are scaled to */
  double absh;      /* |h| proposed for the next step */
  int k;            /* order proposed for the next step */
  int nconhk;       /* steps taken with the current h and k */
  int j_current;    /* J was evaluated for the step being tried */
  int lu_valid;     /* M holds the factors for hinvGak = lu_hinvGak */
  double lu_hinvGak;
  int have_rate;    /* a Newton convergence rate is known for the current M */
  double rate;
  double t_J;        /* where J was evaluated */
  double rate_stale; /* |t - t_J| h / ((1-kappa) gamma) of the step where rate was measured */
  int want_j;        /* the next step begins with a new J */
  double t_acc, h_acc; /* last accepted step (its end and signed size) and its order, for interp */
  int k_acc;
  void *mem;
};

static double inv_ga(int k) { return 1.0 / (gam[k - 1] * (1.0 - kappa[k - 1])); }
static double erconst(int k) { return kappa[k - 1] * gam[k - 1] + 1.0 / (k + 1); }

static void *ndf_alloc(int n_max, vf_err *err) {
  struct ndf15 *s = vf_calloc(1, sizeof(*s), err);
  if (s == NULL) return NULL;
  size_t nd = (size_t)n_max * (MAXK + 2 + 9) + 2 * (size_t)n_max * n_max;
  size_t n_words = LU_ORDER_WORK(n_max);
  s->mem = vf_calloc(nd * sizeof(double) + n_words * sizeof(uint64_t) +
                         ((size_t)LU_IWORK(n_max) + n_max + 2 * (size_t)n_max * n_max) * sizeof(int), 1, err);
  if (s->mem == NULL) {
    free(s);
    return NULL;
  }
  double *p = s->mem;
  s->dif = p, p += (size_t)n_max * (MAXK + 2);
  double **v[9] = {&s->y, &s->ynew, &s->pred, &s->psi, &s->d, &s->del, &s->w, &s->f0, &s->b_perm};
  for (int i = 0; i < 9; i++) *v[i] = p, p += n_max;
  s->J = p, p += (size_t)n_max * n_max;
  s->M = p, p += (size_t)n_max * n_max;
  s->order_work = (uint64_t *)p;
  s->piv = (int *)(s->order_work + n_words);
  s->perm = s->piv + LU_IWORK(n_max);
  s->nz_M = s->perm + n_max;
  s->nz_J = s->nz_M + (size_t)n_max * n_max;
  return s;
}

static void ndf_free(void *state) {
  struct ndf15 *s = state;
  free(s->mem);
  free(s);
}

/* Rescales dif_1..dif_k from step hdif to absh: dif <- dif R(absh/hdif) U (Shampine & Reichelt's
 * interpolation-based step change), with R(rho)_ij = prod_{m<=i} (m - 1 - j rho)/m and U = R(1). */
static void rescale(struct ndf15 *s, int n, double absh) {
  if (absh == s->hdif) return;
  int k = s->k;
  double rho = absh / s->hdif, R[MAXK][MAXK], U[MAXK][MAXK], RU[MAXK][MAXK];
  for (int j = 0; j < k; j++) {
    double r = 1.0, u = 1.0;
    for (int i = 0; i < k; i++) {
      r *= (i - (j + 1) * rho) / (i + 1);
      u *= (i - (j + 1.0)) / (i + 1);
      R[i][j] = r;
      U[i][j] = u;
    }
  }
  for (int i = 0; i < k; i++)
    for (int j = 0; j < k; j++) {
      RU[i][j] = 0.0;
      for (int l = 0; l < k; l++) RU[i][j] += R[i][l] * U[l][j];
    }
  for (int c = 0; c < n; c++) {
    double old[MAXK];
    for (int i = 0; i < k; i++) old[i] = s->dif[i * n + c];
    for (int j = 0; j < k; j++) {
      double v = 0.0;
      for (int i = 0; i < k; i++) v += old[i] * RU[i][j];
      s->dif[j * n + c] = v;
    }
  }
  s->hdif = absh;
}

static int ndf_start(void *state, struct ode_ctx *ctx, double t0, const double *y0, double t_end,
                     double *dydt0, vf_err *err) {
  struct ndf15 *s = state;
  int n = ctx->sys.n;
  VF_TRY(err, ode_rhs(ctx, t0, y0, s->f0, err));
  memcpy(dydt0, s->f0, n * sizeof(double));
  double h, dir = t_end >= t0 ? 1.0 : -1.0;
  if (ctx->ctl.h_init > 0.0)
    h = dir * fmin(ctx->ctl.h_init, fabs(t_end - t0));
  else
    VF_TRY(err, ode_initial_step(ctx, t0, y0, s->f0, t_end, 1, &h, err));
  memcpy(s->y, y0, n * sizeof(double));
  ode_weights(ctx, y0, y0, s->w);
  VF_TRY(err, ode_jacobian(ctx, t0, y0, s->f0, h, s->w, s->J, 0, err));
  s->t_J = t0;
  s->perm_valid = 0;
  s->n_nz = -1;
  memset(s->dif, 0, (size_t)n * (MAXK + 2) * sizeof(double));
  for (int i = 0; i < n; i++) s->dif[i] = h * s->f0[i];
  s->hdif = s->absh = fabs(h);
  s->k = s->k_acc = 1;
  s->nconhk = 0;
  s->j_current = 1;
  s->lu_valid = 0;
  s->have_rate = 0;
  s->want_j = 0;
  return VF_OK;
}

/* Factorises M = I - hinvGak J (column-major) unless the current factors were made for a value
 * within LU_REUSE of it: Newton then still converges fast (see newton), and for large systems an
 * LU costs as much as dozens of steps. Returns 0 or the lu_factor code of a singular M. */
static int factorise(struct ndf15 *s, struct ode_ctx *ctx, double hinvGak, int force) {
  if (s->lu_valid && !force && fabs(hinvGak / s->lu_hinvGak - 1.0) <= LU_REUSE) return 0;
  int n = ctx->sys.n;
  if (!s->perm_valid || s->perm_version != ctx->pattern_version) { /* the order depends on the pattern only */
    lu_min_degree_order(s->J, n, s->perm, s->order_work);
    s->perm_valid = 1;
    s->perm_version = ctx->pattern_version;
    s->n_nz = -1;
  }
  const int *perm = s->perm;
  if (s->n_nz < 0) { /* once per J: then each LU writes only J's non-zeros */
    s->n_nz = 0;
    for (int j = 0; j < n; j++)
      for (int i = 0; i < n; i++) {
        int q = perm[i] * n + perm[j]; /* J is row-major: J_ab = J[a n + b] */
        if (s->J[q] != 0.0) s->nz_M[s->n_nz] = j * n + i, s->nz_J[s->n_nz++] = q;
      }
  }
  memset(s->M, 0, (size_t)n * n * sizeof(double));
  for (int q = 0; q < s->n_nz; q++) s->M[s->nz_M[q]] = -hinvGak * s->J[s->nz_J[q]];
  for (int i = 0; i < n; i++) s->M[i * n + i] += 1.0;
  ctx->stats.n_lu++;
  int sing = lu_factor(s->M, n, s->piv);
  s->lu_valid = sing == 0;
  s->lu_hinvGak = hinvGak;
  s->have_rate = 0;
  return sing;
}

/* The simplified Newton iteration for d at t_new; *ok = 0 when it converges too slowly. On
 * success fnew holds h f / ((1-kappa) gamma) implied by the corrector, i.e. psi + d. */
static int newton(struct ndf15 *s, struct ode_ctx *ctx, double t_new, double hinvGak, double *ynew,
                  int *ok, vf_err *err) {
  int n = ctx->sys.n;
  double minnrm = 100.0 * DBL_EPSILON * ode_norm(n, ynew, s->w), oldnrm = 0.0, tol = ctx->ctl.newton_tol;
  /* M was factorised for lu_hinvGak: scaling the correction by 2/(1 + rc) balances the error this
   * makes on stiff (factor 1/rc) and non-stiff (factor 1) components, as in VODE. */
  double rc = hinvGak / s->lu_hinvGak, scale = 2.0 / (1.0 + rc);
  double stale = fabs(t_new - s->t_J) * fabs(hinvGak);
  memset(s->d, 0, n * sizeof(double));
  *ok = 0;
  for (int iter = 1; iter <= MAXIT; iter++) {
    VF_TRY(err, ode_rhs(ctx, t_new, ynew, s->del, err));
    /* the residual in the order of M, the correction back from it (one pass each) */
    for (int i = 0; i < n; i++) {
      int v = s->perm[i];
      s->b_perm[i] = hinvGak * s->del[v] - (s->psi[v] + s->d[v]);
    }
    lu_solve(s->M, n, s->piv, s->b_perm);
    double newnrm = 0.0; /* ode_norm of the correction */
    for (int i = 0; i < n; i++) {
      int v = s->perm[i];
      double c = rc != 1.0 ? s->b_perm[i] * scale : s->b_perm[i], a = fabs(c) * s->w[v];
      if (a > newnrm) newnrm = a;
      s->d[v] += c;
      ynew[v] = s->pred[v] + s->d[v];
    }
    if (newnrm <= minnrm) {
      *ok = 1;
      return VF_OK;
    }
    if (iter == 1) {
      /* an earlier step's rate, grown with J's staleness since (linearly: the iteration's error
       * is h/((1-kappa) gamma) times J's), and a stricter test */
      double r = s->rate_stale > 0.0 ? fmin(0.9, s->rate * fmax(1.0, stale / s->rate_stale)) : 0.9;
      if (s->have_rate && newnrm * r / (1.0 - r) <= 0.1 * tol) {
        *ok = 1;
        return VF_OK;
      }
      if (!s->have_rate) s->rate = 0.0;
    } else if (newnrm > 0.9 * oldnrm) {
      return VF_OK; /* diverging or stalling */
    } else {
      s->rate = fmax(0.9 * s->rate, newnrm / oldnrm);
      s->have_rate = 1;
      s->rate_stale = stale;
      double errit = newnrm * s->rate / (1.0 - s->rate);
      if (errit <= tol) {
        *ok = 1;
        return VF_OK;
      }
      if (iter == MAXIT || tol < errit * pow(s->rate, MAXIT - iter)) return VF_OK;
    }
    oldnrm = newnrm;
  }
  return VF_OK;
}

/* J at the end of the step being tried, at the predicted solution; full: ignoring the known pattern */
static int new_jacobian(struct ndf15 *s, struct ode_ctx *ctx, double t_new, double h, int full, vf_err *err) {
  VF_TRY(err, ode_rhs(ctx, t_new, s->pred, s->f0, err));
  VF_TRY(err, ode_jacobian(ctx, t_new, s->pred, s->f0, h, s->w, s->J, full, err));
  s->t_J = t_new;
  s->n_nz = -1;
  s->j_current = 1;
  s->lu_valid = 0;
  return VF_OK;
}

static int ndf_step(void *state, struct ode_ctx *ctx, double t_end, double *t, double *y, double *dydt,
                    vf_err *err) {
  struct ndf15 *s = state;
  int n = ctx->sys.n;
  double dir = t_end >= *t ? 1.0 : -1.0, hmin = ode_h_min(ctx, *t);
  double *ynew = s->ynew;
  double absh = fmin(ctx->ctl.h_max, fmax(hmin, s->absh));
  int done = 0;
  if (1.1 * absh >= fabs(t_end - *t)) { /* stretch (or cut) the step to land on t_end */
    absh = fabs(t_end - *t);
    done = 1;
  }
  if (absh != s->hdif || s->k != s->k_acc) s->nconhk = 0;
  rescale(s, n, absh);
  int nofailed = 1;
  double t_new, h, hinvGak, e;
  for (;;) {
    int k = s->k;
    t_new = done ? t_end : *t + dir * absh;
    h = t_new - *t;
    hinvGak = h * inv_ga(k);
    for (int i = 0; i < n; i++) {
      double p = s->y[i], q = 0.0;
      for (int j = 0; j < k; j++) {
        double dj = s->dif[j * n + i];
        p += dj;
        q += gam[j] * dj;
      }
      s->pred[i] = ynew[i] = p;
      s->psi[i] = q * inv_ga(k);
    }
    ode_weights(ctx, s->y, s->pred, s->w);
    if (s->want_j) {
      s->want_j = 0;
      VF_TRY(err, new_jacobian(s, ctx, t_new, h, 0, err));
    }
    int ok = factorise(s, ctx, hinvGak, 0) == 0;
    if (ok) VF_TRY(err, newton(s, ctx, t_new, hinvGak, ynew, &ok, err));
    if (!ok) { /* too slow (or a singular matrix): exact LU, fresh Jacobian, then a smaller step */
      ctx->stats.n_rejected++;
      if (s->lu_valid && fabs(hinvGak / s->lu_hinvGak - 1.0) > LU_EXACT) {
        factorise(s, ctx, hinvGak, 1);
        continue;
      }
      if (!s->j_current || !ctx->jac_last_full) { /* a grouped J may miss entries: then a full one */
        VF_TRY(err, new_jacobian(s, ctx, t_new, h, s->j_current, err));
        continue;
      }
      VF_CHECK(err, absh > hmin,
               "ndf15: Newton iteration does not converge at t = %.17g even with a fresh Jacobian and "
               "h = %.3g = h_min",
               *t, absh);
      absh = fmax(0.3 * absh, hmin);
      done = 0;
      rescale(s, n, absh);
      s->nconhk = 0;
      continue;
    }
    e = ode_norm(n, s->d, s->w) * erconst(k);
    if (e <= 1.0) break;
    /* error test failed: a smaller step, maybe one order lower */
    ctx->stats.n_rejected++;
    if (absh <= hmin) VF_TRY(err, ode_fail_underflow(ctx, *t, h, err));
    double absh_old = absh;
    if (nofailed) {
      nofailed = 0;
      double hopt = absh * fmax(0.1, 0.833 * pow(e, -1.0 / (k + 1)));
      if (k > 1) {
        for (int i = 0; i < n; i++) s->del[i] = s->dif[(k - 1) * n + i] + s->d[i];
        double ekm1 = ode_norm(n, s->del, s->w) * erconst(k - 1);
        double hkm1 = absh * fmax(0.1, 0.769 * pow(ekm1, -1.0 / k));
        if (hkm1 > hopt) {
          hopt = fmin(absh, hkm1);
          s->k = k - 1;
        }
      }
      absh = fmax(hmin, hopt);
    } else {
      absh = fmax(hmin, 0.5 * absh);
    }
    if (absh < absh_old) done = 0;
    rescale(s, n, absh);
    s->nconhk = 0;
  }
  /* accepted: update the differences to the new point */
  int k = s->k;
  double *dif = s->dif;
  for (int i = 0; i < n; i++) {
    dif[(k + 1) * n + i] = s->d[i] - dif[k * n + i];
    dif[k * n + i] = s->d[i];
  }
  for (int j = k - 1; j >= 0; j--)
    for (int i = 0; i < n; i++) dif[j * n + i] += dif[(j + 1) * n + i];
  for (int i = 0; i < n; i++) dydt[i] = (s->psi[i] + s->d[i]) / hinvGak;
  memcpy(s->y, ynew, n * sizeof(double));
  memcpy(y, ynew, n * sizeof(double));
  s->t_acc = t_new;
  s->h_acc = h;
  s->k_acc = k;
  *t = t_new;
  s->j_current = 0;
  s->want_j = ctx->ctl.newton_tol <= JAC_REFRESH_TOL && s->have_rate && s->rate > JAC_REFRESH_RATE;
  /* after k+2 steps at constant h and k, the order among k-1, k, k+1 that allows the largest step */
  s->absh = absh;
  if (++s->nconhk >= k + 2) {
    double temp = 1.2 * pow(e, 1.0 / (k + 1));
    double hopt = temp > 0.1 ? absh / temp : 10.0 * absh;
    int kopt = k;
    if (k > 1) {
      double ekm1 = ode_norm(n, dif + (k - 1) * n, s->w) * erconst(k - 1);
      temp = 1.3 * pow(ekm1, 1.0 / k);
      double hkm1 = temp > 0.1 ? absh / temp : 10.0 * absh;
      if (hkm1 > hopt) hopt = hkm1, kopt = k - 1;
    }
    if (k < MAXK) {
      double ekp1 = ode_norm(n, dif + (k + 1) * n, s->w) * erconst(k + 1);
      temp = 1.4 * pow(ekp1, 1.0 / (k + 2));
      double hkp1 = temp > 0.1 ? absh / temp : 10.0 * absh;
      if (hkp1 > hopt) hopt = hkp1, kopt = k + 1;
    }
    if (hopt > absh) {
      s->absh = hopt;
      s->k = kopt;
    }
  }
  return VF_OK;
}

/* The interpolating polynomial through the last k+1 points (Shampine & Reichelt's ntrp15). */
static void ndf_interp(const void *state, const struct ode_ctx *ctx, double t, double *y) {
  const struct ndf15 *s = state;
  int n = ctx->sys.n;
  double sv = (t - s->t_acc) / s->h_acc, c[MAXK], p = 1.0;
  for (int j = 0; j < s->k_acc; j++) {
    p *= (sv + j) / (j + 1);
    c[j] = p;
  }
  for (int i = 0; i < n; i++) {
    double v = s->y[i];
    for (int j = 0; j < s->k_acc; j++) v += c[j] * s->dif[j * n + i];
    y[i] = v;
  }
}

const struct ode_stepper_type ode_ndf15 = {"ndf15", 5, ndf_alloc, ndf_start, ndf_step, ndf_interp, ndf_free};
