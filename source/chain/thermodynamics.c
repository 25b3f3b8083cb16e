/* Thermodynamics stage: see include/chain/thermodynamics.h.
 *
 * History of the gas, from the past to today:
 *  - z > z_fully_ionized: x_e = 1 + 2 fHe, Tm = Tr;
 *  - then, while Tr > T_ode_start (about z = 3700): Saha equilibrium of H, He I and He II, and the
 *    quasi-static Compton solution for Tr - Tm; at T_ode_start He II is gone (n_HeIII/n_He ~ 1e-9)
 *    and the He I and H rate equations, still at their Saha values, take over;
 *  - rate equations for x_H, x_He (RECFAST 1.5, recfast.c, or HyRec-2, hyrec.c) and dT = Tr - Tm
 *    (SSS99 eq. 3),
 *    integrated in N = ln a with the stiff solver down to z_low;
 *  - below z_low the same equations, with the reionised electrons x_e = reio(x_rec) heating the gas.
 * The optical depths follow by quadrature in ln(1+z) and the conformal-time derivatives of kappa'
 * by differentiating its spline. */
#include "thermodynamics.h"
#include "outfile.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "constants.h"
#include "ode.h"
#include "root.h"
#include "spline.h"

/* Columns of the table. */
enum {
  C_TAU,
  C_XE,
  C_DKAPPA,
  C_DDKAPPA,
  C_DDDKAPPA,
  C_EXPMK,
  C_G,
  C_DG,
  C_DDG,
  C_TB,
  C_DTB,
  C_WB,
  C_CB2,
  C_DCB2,
  C_TAUD,
  C_RATE,
  N_COL
};

/* Rate-equation unknowns: the H and He I ionisation, each as its neutral fraction (n_HI/n_H,
 * n_HeI/n_He) while that is below 1/2 and as its ionised fraction afterwards, so that the one that
 * is small is resolved (the neutral fraction starts near 1e-10) and the stiff equations stay
 * nearly linear in the unknown; and dT = Tr - Tm. */
enum { Y_H, Y_HE, Y_DT, N_Y };

struct rate_state {
  double y[N_Y];
  int neutral[2]; /* Y_H, Y_HE: 1 while the unknown is the neutral fraction */
};

/* ionised fraction x and neutral fraction 1 - x of unknown k */
static void fractions(const int *neutral, const double *y, int k, double *x, double *n1s) {
  *x = neutral[k] ? 1. - y[k] : y[k];
  *n1s = neutral[k] ? y[k] : 1. - y[k];
}

void thermodynamics_defaults(struct thermodynamics *th) {
  memset(th, 0, sizeof(*th));
  th->YHe = 0.245;
  th->recombination = REC_HYREC; /* CLASS v3's default */
  th->reio = REIO_CAMB;
  th->reio_from_tau = 0;
  th->z_reio = 7.67;
  th->tau_reio = 0.;
  th->reio_exponent = 1.5;
  th->reio_width = 0.5;
  th->He_reio_z = 3.5;
  th->He_reio_width = 0.5;
  th->verbose = 0;
  struct thermo_precision *pr = &th->pr;
  pr->z_fully_ionized = 5e6;
  pr->T_ode_start = 1e4;
  pr->z_low = 50.;
  pr->dz_low = 0.025;
  pr->z_mid = 1e4;
  pr->dlnz_mid = 2e-3;
  pr->dlnz_high = 0.05;
  pr->rtol = 1e-7;
  pr->newton_tol = 1e-3; /* 0.5 (MATLAB's) lets a 1e-9 change of the cosmology move x_e by 7e-7 */
  pr->reio_start_factor = 8.;
  pr->tau_reio_tol = 1e-4;
  /* RECFAST 1.5.2 with CLASS v3's defaults */
  pr->fudges.fudge_H = 1.14;
  pr->fudges.delta_fudge_H = -0.015;
  pr->fudges.A_gauss1 = -0.14;
  pr->fudges.A_gauss2 = 0.079;
  pr->fudges.z_gauss1 = 7.28;
  pr->fudges.z_gauss2 = 6.73;
  pr->fudges.w_gauss1 = 0.18;
  pr->fudges.w_gauss2 = 0.33;
  pr->fudges.fudge_He = 0.86;
}

/* ---- input ---- */

/* Reads a double that must satisfy lo <(=) value <(=) hi (open ends when *_open). */
static int read_in_range(struct ini *ini, const char *key, double *v, double lo, int lo_open, double hi,
                         int hi_open, vf_err *err) {
  int found;
  VF_TRY(err, ini_get_double(ini, key, v, &found, err));
  if (!found) return VF_OK;
  int ok = (lo_open ? *v > lo : *v >= lo) && (hi_open ? *v < hi : *v <= hi);
  char where[256];
  VF_CHECK(err, ok, "%s: %s = %g must be in %c%g, %g%c", ini_where(ini, key, where, sizeof where), key, *v,
           lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']');
  return VF_OK;
}

int thermodynamics_read(struct thermodynamics *th, struct ini *ini, vf_err *err) {
  thermodynamics_defaults(th);
  char where[256], buf[64];
  int found;

  const struct ini_entry *e = ini_lookup(ini, "YHe");
  th->YHe_from_bbn = e != NULL && strcasecmp(e->value, "BBN") == 0;
  if (!th->YHe_from_bbn) VF_TRY(err, read_in_range(ini, "YHe", &th->YHe, 0., 0, 1., 1, err));

  VF_TRY(err, ini_get_string(ini, "recombination", buf, sizeof buf, &found, err));
  if (found) {
    if (strcasecmp(buf, "HyRec") == 0)
      th->recombination = REC_HYREC;
    else if (strcasecmp(buf, "RECFAST") == 0)
      th->recombination = REC_RECFAST;
    else
      VF_FAIL(err, "%s: unknown recombination = %s (use HyRec or RECFAST)",
              ini_where(ini, "recombination", where, sizeof where), buf);
  }

  VF_TRY(err, ini_get_string(ini, "reio_parametrization", buf, sizeof buf, &found, err));
  if (found) {
    if (strcasecmp(buf, "reio_camb") == 0)
      th->reio = REIO_CAMB;
    else if (strcasecmp(buf, "reio_none") == 0)
      th->reio = REIO_NONE;
    else
      VF_FAIL(err, "%s: reio_parametrization = %s is unsupported (use reio_camb or reio_none)",
              ini_where(ini, "reio_parametrization", where, sizeof where), buf);
  }

  const char *reio_keys[] = {"z_reio", "tau_reio"};
  int which;
  VF_TRY(err, ini_get_one_of(ini, reio_keys, 2, &which, err));
  VF_CHECK(err, which < 0 || th->reio != REIO_NONE,
           "%s is given but reio_parametrization = reio_none: remove one of them",
           ini_where(ini, which >= 0 ? reio_keys[which] : "z_reio", where, sizeof where));
  VF_TRY(err, read_in_range(ini, "z_reio", &th->z_reio, 0., 0, 1e3, 0, err));
  VF_TRY(err, read_in_range(ini, "tau_reio", &th->tau_reio, 0., 1, 10., 0, err));
  th->reio_from_tau = which == 1;

  VF_TRY(err, read_in_range(ini, "reionization_exponent", &th->reio_exponent, 0., 1, 100., 0, err));
  VF_TRY(err, read_in_range(ini, "reionization_width", &th->reio_width, 0., 1, 100., 0, err));
  VF_TRY(err, read_in_range(ini, "helium_fullreio_redshift", &th->He_reio_z, 0., 0, 1e3, 0, err));
  VF_TRY(err, read_in_range(ini, "helium_fullreio_width", &th->He_reio_width, 0., 1, 100., 0, err));
  VF_TRY(err, ini_get_int(ini, "thermodynamics_verbose", &th->verbose, NULL, err));
  VF_TRY(err, ini_get_int(ini, "hyrec_verbose", &th->hyrec_verbose, NULL, err));

  /* precision, with CLASS's key names */
  struct thermo_precision *pr = &th->pr;
  VF_TRY(err, read_in_range(ini, "tol_thermo_integration", &pr->rtol, 0., 1, 1e-2, 0, err));
  VF_TRY(err, read_in_range(ini, "tol_thermo_newton", &pr->newton_tol, 0., 1, 0.5, 0, err));
  VF_TRY(err, read_in_range(ini, "reionization_z_start_max", &pr->z_low, 1., 0, 1e3, 0, err));
  VF_TRY(err, read_in_range(ini, "reionization_start_factor", &pr->reio_start_factor, 1., 0, 100., 0, err));
  VF_TRY(err, read_in_range(ini, "reionization_optical_depth_tol", &pr->tau_reio_tol, 0., 1, 0.1, 0, err));
  struct recfast_fudges *fu = &pr->fudges;
  VF_TRY(err, read_in_range(ini, "recfast_fudge_H", &fu->fudge_H, 0., 1, 10., 0, err));
  VF_TRY(err, read_in_range(ini, "recfast_delta_fudge_H", &fu->delta_fudge_H, -1., 0, 1., 0, err));
  VF_TRY(err, read_in_range(ini, "recfast_AGauss1", &fu->A_gauss1, -1., 0, 1., 0, err));
  VF_TRY(err, read_in_range(ini, "recfast_AGauss2", &fu->A_gauss2, -1., 0, 1., 0, err));
  VF_TRY(err, read_in_range(ini, "recfast_zGauss1", &fu->z_gauss1, 0., 1, 20., 0, err));
  VF_TRY(err, read_in_range(ini, "recfast_zGauss2", &fu->z_gauss2, 0., 1, 20., 0, err));
  VF_TRY(err, read_in_range(ini, "recfast_wGauss1", &fu->w_gauss1, 0., 1, 10., 0, err));
  VF_TRY(err, read_in_range(ini, "recfast_wGauss2", &fu->w_gauss2, 0., 1, 10., 0, err));
  VF_TRY(err, read_in_range(ini, "recfast_fudge_He", &fu->fudge_He, 0., 1, 10., 0, err));
  return VF_OK;
}

/* ---- reionisation (Lewis 2008, PRD 78 023002, eq. B3: tanh in y = (1+z)^exponent) ---- */

/* x_e with reionisation, from the electrons x_rec of the recombination history. */
static double reio_xe(const struct thermodynamics *th, double z, double x_rec) {
  if (th->reio == REIO_NONE || z >= th->z_reio_start) return x_rec;
  double p = th->reio_exponent;
  double arg = (pow(1. + th->z_reio, p) - pow(1. + z, p)) /
               (p * pow(1. + th->z_reio, p - 1.) * th->reio_width);
  double x = x_rec + (1. + th->fHe - x_rec) * 0.5 * (1. + tanh(arg));
  /* second helium electron, a tanh in z */
  return x + th->fHe * 0.5 * (1. + tanh((th->He_reio_z - z) / th->He_reio_width));
}

static void set_reio_start(struct thermodynamics *th) {
  double z_He = th->He_reio_z + th->pr.reio_start_factor * th->He_reio_width;
  double z_H = th->z_reio + th->pr.reio_start_factor * th->reio_width;
  th->z_reio_start = th->reio == REIO_NONE ? 0. : fmax(z_H, z_He);
}

/* ---- rate equations in N = ln a ---- */

struct rhs_params {
  const struct background *ba;
  const struct thermodynamics *th;
  const int *neutral;
};

static int rhs(double N, const double *y, double *dy, void *params, vf_err *err) {
  const struct rhs_params *p = params;
  const struct recfast *rf = &p->th->rf;
  struct bg_point bg;
  VF_TRY(err, background_at_loga(p->ba, N, &bg, err));
  double z = exp(-N) - 1.;
  double H = bg.H * VF_C_SI / VF_MPC_SI; /* 1/s */
  double Tr = rf->T_cmb * (1. + z);
  double Tm = Tr - y[Y_DT];
  double x_H, n1s_H, x_He, n1s_He;
  fractions(p->neutral, y, Y_H, &x_H, &n1s_H);
  fractions(p->neutral, y, Y_HE, &x_He, &n1s_He);
  if (p->th->recombination == REC_HYREC)
    hyrec_rates(&p->th->hr, z, H, x_H, n1s_H, x_He, n1s_He, Tm, &dy[Y_H], &dy[Y_HE]);
  else
    recfast_rates(rf, z, H, x_H, n1s_H, x_He, n1s_He, Tm, &dy[Y_H], &dy[Y_HE]);
  for (int k = Y_H; k <= Y_HE; k++)
    if (p->neutral[k]) dy[k] = -dy[k];
  double x_e = reio_xe(p->th, z, x_H + rf->fHe * x_He);
  /* d(Tr - Tm)/dN from dTm/dN = -2 Tm + (Gamma/H)(Tr - Tm) and dTr/dN = -Tr (SSS99 eq. 3) */
  dy[Y_DT] = Tr - (2. + recfast_compton_rate(rf, Tr, x_e) / H) * y[Y_DT];
  return VF_OK;
}

/* Stops the integration when a neutral fraction passes 1/2, to change unknowns. */
static int switch_observer(double N, const double *y, const double *dy, void *params, vf_err *err) {
  (void)N, (void)dy, (void)err;
  const struct rhs_params *p = params;
  for (int k = Y_H; k <= Y_HE; k++)
    if (p->neutral[k] && y[k] > 0.5) return ODE_STOP;
  return VF_OK;
}

/* ---- building the table ---- */

/* Per-node scratch of init. */
struct nodes {
  int n;
  double *lnz, *z, *N, *tau, *aH, *H, *R; /* H in 1/s, aH in 1/Mpc */
  double *xrec, *Tm, *dTm;          /* recombination electrons, Tm and dTm/dN */
  double *f, *d2f, *cum;            /* quadrature scratch */
  int i_low, i_ode;                 /* first node with z >= z_low, first with z >= z_ode */
};

static void nodes_free(struct nodes *nd) {
  double **arrays[] = {&nd->lnz, &nd->z, &nd->N, &nd->tau, &nd->aH, &nd->H, &nd->R, &nd->xrec,
                       &nd->Tm, &nd->dTm, &nd->f, &nd->d2f, &nd->cum};
  for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++) {
    free(*arrays[i]);
    *arrays[i] = NULL;
  }
}

/* Nodes: uniform in z below z_low (reionisation), uniform in ln(1+z) above. */
static int nodes_make(const struct background *ba, const struct thermodynamics *th, struct nodes *nd,
                      vf_err *err) {
  const struct thermo_precision *pr = &th->pr;
  int n_low = (int)ceil(pr->z_low / pr->dz_low);
  double u_low = log1p(pr->z_low), u_mid = log1p(pr->z_mid), u_max = log1p(th->z_max);
  VF_CHECK(err, u_max > u_mid, "the background starts at z = %g, below z_mid = %g", th->z_max, pr->z_mid);
  int n_mid = (int)ceil((u_mid - u_low) / pr->dlnz_mid);
  int n_high = (int)ceil((u_max - u_mid) / pr->dlnz_high);
  nd->n = n_low + n_mid + n_high + 1;
  double **arrays[] = {&nd->lnz, &nd->z, &nd->N, &nd->tau, &nd->aH, &nd->H, &nd->R, &nd->xrec,
                       &nd->Tm, &nd->dTm, &nd->f, &nd->d2f, &nd->cum};
  for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++) VF_ALLOC(err, *arrays[i], nd->n);
  for (int i = 0; i <= n_low; i++) nd->lnz[i] = log1p(pr->z_low * i / n_low);
  for (int i = 1; i <= n_mid; i++) nd->lnz[n_low + i] = u_low + (u_mid - u_low) * i / n_mid;
  for (int i = 1; i <= n_high; i++) nd->lnz[n_low + n_mid + i] = u_mid + (u_max - u_mid) * i / n_high;
  nd->i_low = n_low;
  for (int i = 0; i < nd->n; i++) {
    nd->z[i] = expm1(nd->lnz[i]);
    nd->N[i] = -nd->lnz[i];
    struct bg_point bg;
    VF_TRY(err, background_at_loga(ba, nd->N[i], &bg, err));
    nd->tau[i] = bg.tau;
    nd->aH[i] = bg.conf_H;
    nd->H[i] = bg.H * VF_C_SI / VF_MPC_SI;
    nd->R[i] = 0.75 * bg.rho_b / bg.rho_g;
  }
  return VF_OK;
}

/* Equilibrium at z: Saha (or full ionisation) and the quasi-static Compton solution; st gets
 * the rate-equation unknowns there. */
static int equilibrium(const struct thermodynamics *th, double z, double H, struct rate_state *st, double *x_e,
                       double *dTm, vf_err *err) {
  const struct recfast *rf = &th->rf;
  double Tr = rf->T_cmb * (1. + z);
  struct recfast_saha sa = {.x_e = 1. + 2. * rf->fHe, .ln_rH = 700., .ln_rHe = 700.};
  if (z <= th->pr.z_fully_ionized) VF_TRY(err, recfast_saha(rf, Tr, rf->nH0 * pow(1. + z, 3), &sa, err));
  *x_e = sa.x_e;
  /* neutral fractions 1 / (1 + n_up/n_low), exact however small */
  st->y[Y_H] = 1. / (1. + exp(sa.ln_rH));
  st->y[Y_HE] = 1. / (1. + exp(sa.ln_rHe));
  st->neutral[Y_H] = st->neutral[Y_HE] = 1;
  /* tight coupling: dT = Tr - Tm ∝ 1/a, so dT/dN = -dT gives dT = Tr / (3 + Gamma/H) */
  double q = recfast_compton_rate(rf, Tr, *x_e) / H;
  st->y[Y_DT] = Tr / (3. + q);
  *dTm = -2. * Tr + (2. + q) * st->y[Y_DT];
  return VF_OK;
}

/* Moves the start onto the rate equations' own equilibrium, a Newton step or two per fraction on its
 * rate: the Saha start uses RECFAST's constants, and HyRec's (He I ionisation 198310.667 cm^-1 against
 * 198310.772) put their equilibrium 1.5e-5 away. Off equilibrium by that much, the start is a
 * transient on the rates' time scale, which at tol_thermo_integration = 1e-8 asks for steps below
 * the integrator's floor. */
static int settle_start(const struct background *ba, const struct thermodynamics *th, double N, struct rate_state *st,
                        vf_err *err) {
  struct rhs_params par = {ba, th, st->neutral};
  for (int k = Y_H; k <= Y_HE; k++)
    for (int it = 0; it < 3; it++) {
      double y1[N_Y], dy0[N_Y], dy1[N_Y];
      VF_TRY(err, rhs(N, st->y, dy0, &par, err));
      memcpy(y1, st->y, sizeof y1);
      const double dy = 1e-6 * st->y[k];
      y1[k] += dy;
      VF_TRY(err, rhs(N, y1, dy1, &par, err));
      const double slope = (dy1[k] - dy0[k]) / dy;
      /* a frozen rate (slope 0) or no stable equilibrium: the start stays Saha's */
      if (!(slope < 0.) || dy0[k] == 0.) break;
      const double step = -dy0[k] / slope;
      if (fabs(step) > 1e-3 * st->y[k]) break; /* only ever a small correction to Saha */
      st->y[k] += step;
    }
  return VF_OK;
}

/* Saha era: nodes at and above z_ode, and the initial values of the rate equations there. */
static int saha_era(const struct background *ba, const struct thermodynamics *th, struct nodes *nd,
                    double z_ode, struct rate_state *start, vf_err *err) {
  const struct recfast *rf = &th->rf;
  nd->i_ode = nd->n;
  while (nd->i_ode > 0 && nd->z[nd->i_ode - 1] >= z_ode) nd->i_ode--;
  for (int i = nd->i_ode; i < nd->n; i++) {
    struct rate_state st;
    VF_TRY(err, equilibrium(th, nd->z[i], nd->H[i], &st, &nd->xrec[i], &nd->dTm[i], err));
    nd->Tm[i] = rf->T_cmb * (1. + nd->z[i]) - st.y[Y_DT];
  }
  struct bg_point bg;
  VF_TRY(err, background_at_loga(ba, -log1p(z_ode), &bg, err));
  double x_e, dTm;
  VF_TRY(err, equilibrium(th, z_ode, bg.H * VF_C_SI / VF_MPC_SI, start, &x_e, &dTm, err));
  return settle_start(ba, th, -log1p(z_ode), start, err);
}

/* x_rec, Tm and dTm/dN at node i from the unknowns there. */
static int store_node(const struct rhs_params *par, struct nodes *nd, int i, const double *y, vf_err *err) {
  double dy[N_Y], x_H, x_He, n1s;
  VF_TRY(err, rhs(nd->N[i], y, dy, (void *)par, err));
  fractions(par->neutral, y, Y_H, &x_H, &n1s);
  fractions(par->neutral, y, Y_HE, &x_He, &n1s);
  double Tr = par->th->rf.T_cmb * (1. + nd->z[i]);
  nd->xrec[i] = x_H + par->th->rf.fHe * x_He;
  nd->Tm[i] = Tr - y[Y_DT];
  nd->dTm[i] = -Tr - dy[Y_DT];
  return VF_OK;
}

/* Integrates the rate equations from N0 (state st, overwritten) over the nodes i_hi-1 down to i_lo,
 * the last of which is the end point, storing x_rec, Tm and dTm/dN there. The integration
 * restarts where an unknown changes from neutral to ionised fraction. */
static int rate_era(const struct background *ba, const struct thermodynamics *th, struct nodes *nd,
                    struct ode_driver *drv, double N0, int i_hi, int i_lo, struct rate_state *st, vf_err *err) {
  int n_out = i_hi - i_lo;
  double *t_out = NULL, *y_out = NULL;
  int status = VF_OK;
  t_out = vf_malloc(sizeof(double) * (size_t)n_out, err);
  y_out = vf_malloc(sizeof(double) * (size_t)n_out * N_Y, err);
  if (t_out == NULL || y_out == NULL) VF_FAIL_GOTO(err, status, done, "out of memory");
  for (int k = 0; k < n_out; k++) t_out[k] = nd->N[i_hi - 1 - k];
  struct rhs_params par = {ba, th, st->neutral};
  struct ode_options opt = ode_default_options();
  opt.rtol = th->pr.rtol;
  opt.newton_tol = th->pr.newton_tol;
  /* fractions to 1e-12 at the default rtol (the neutral ones start near 1e-10), dT to 1e-8 K */
  const double atol[N_Y] = {1e-12 * th->pr.rtol / 1e-7, 1e-12 * th->pr.rtol / 1e-7, 1e-8};
  opt.atol_vec = atol;
  double N = N0, N1 = t_out[n_out - 1];
  int k0 = 0;
  while (N < N1) {
    struct ode_stats stats;
    VF_TRY_GOTO(err,
                ode_driver_integrate(drv, N_Y, rhs, NULL, &par, N, N1, st->y, &opt, n_out - k0, t_out + k0,
                                     y_out + (size_t)k0 * N_Y, switch_observer, &stats, err),
                status, done);
    N = stats.t_end;
    for (; k0 < n_out && t_out[k0] <= N; k0++)
      VF_TRY_GOTO(err, store_node(&par, nd, i_hi - 1 - k0, y_out + (size_t)k0 * N_Y, err), status, done);
    for (int k = Y_H; k <= Y_HE; k++)
      if (st->neutral[k] && st->y[k] > 0.5) {
        st->neutral[k] = 0;
        st->y[k] = 1. - st->y[k];
      }
  }
done:
  free(t_out);
  free(y_out);
  return status;
}

/* Optical depth integrand in ln(1+z): dkappa = kappa' dtau, dtau = -d ln(1+z) / (aH). */
static double thomson_over_aH(const struct thermodynamics *th, const struct nodes *nd, int i) {
  return recfast_thomson_rate(&th->rf, nd->z[i], reio_xe(th, nd->z[i], nd->xrec[i])) / nd->aH[i];
}

/* kappa from today to the start of reionisation, from the nodes below z_low. */
static int reio_optical_depth(const struct thermodynamics *th, struct nodes *nd, double *tau, vf_err *err) {
  int n = nd->i_low + 1;
  for (int i = 0; i < n; i++) nd->f[i] = thomson_over_aH(th, nd, i);
  VF_TRY(err, spline_init1(nd->lnz, nd->f, n, SPLINE_NOT_A_KNOT, nd->d2f, err));
  VF_TRY(err, spline_integral(nd->lnz, nd->f, nd->d2f, n, 1, log1p(th->z_reio_start), tau, NULL, err));
  return VF_OK;
}

/* The reionisation era for the current z_reio, from the state at z_low. */
struct reio_run {
  const struct background *ba;
  struct thermodynamics *th;
  struct nodes *nd;
  struct ode_driver *drv;
  const struct rate_state *low; /* the state at z_low */
};

static int reio_era(struct reio_run *r, vf_err *err) {
  set_reio_start(r->th);
  VF_CHECK(err, r->th->z_reio_start < r->th->pr.z_low,
           "reionisation would start at z = %g, above reionization_z_start_max = %g", r->th->z_reio_start,
           r->th->pr.z_low);
  struct rate_state st = *r->low;
  VF_TRY(err, rate_era(r->ba, r->th, r->nd, r->drv, r->nd->N[r->nd->i_low], r->nd->i_low, 0, &st, err));
  return VF_OK;
}

static int tau_reio_residual(double z_reio, void *params, double *f, vf_err *err) {
  struct reio_run *r = params;
  r->th->z_reio = z_reio;
  VF_TRY(err, reio_era(r, err));
  double tau;
  VF_TRY(err, reio_optical_depth(r->th, r->nd, &tau, err));
  *f = tau - r->th->tau_reio;
  return VF_OK;
}

/* z_reio such that the optical depth is the input tau_reio. */
static int find_z_reio(struct reio_run *r, vf_err *err) {
  struct thermodynamics *th = r->th;
  double z_hi = th->pr.z_low - th->pr.reio_start_factor * th->reio_width;
  VF_CHECK(err, z_hi > 0, "reionization_width = %g is too wide for reionization_z_start_max = %g",
           th->reio_width, th->pr.z_low);
  z_hi *= 1. - 1e-9;
  double f_lo, f_hi;
  VF_TRY(err, tau_reio_residual(0., r, &f_lo, err));
  VF_CHECK(err, f_lo < 0, "tau_reio = %g is below %g, the optical depth of a universe reionised today",
           th->tau_reio, th->tau_reio + f_lo);
  VF_TRY(err, tau_reio_residual(z_hi, r, &f_hi, err));
  VF_CHECK(err, f_hi > 0, "tau_reio = %g is above %g, reached for reionisation at z = %g", th->tau_reio,
           th->tau_reio + f_hi, z_hi);
  /* tau grows a little faster than z_reio: a tenth of the tolerance in z is enough */
  double z;
  VF_TRY(err, root_brent_f(tau_reio_residual, r, 0., f_lo, z_hi, f_hi, 1e-8, 0.1 * th->pr.tau_reio_tol, 0,
                           &z, NULL, err));
  th->z_reio = z;
  VF_TRY(err, reio_era(r, err));
  return VF_OK;
}

/* d/dtau at the nodes of column c of the table (spline in ln(1+z), dlnz/dtau = -aH) into column d. */
static int tau_derivative(struct thermodynamics *th, struct nodes *nd, int c, int d, vf_err *err) {
  for (int i = 0; i < nd->n; i++) nd->f[i] = th->col[i * N_COL + c];
  VF_TRY(err, spline_init1(nd->lnz, nd->f, nd->n, SPLINE_NOT_A_KNOT, nd->d2f, err));
  int hint = 0;
  for (int i = 0; i < nd->n; i++) {
    double df;
    VF_TRY(err, spline_eval_deriv(nd->lnz, nd->f, nd->d2f, nd->n, 1, nd->lnz[i], NULL, &df, NULL, &hint, err));
    th->col[i * N_COL + d] = -nd->aH[i] * df;
  }
  return VF_OK;
}

/* Cumulative integral from today of integrand(i) over ln(1+z), into column c. */
static int integrate_nodes(struct thermodynamics *th, struct nodes *nd, int c, vf_err *err) {
  VF_TRY(err, spline_init1(nd->lnz, nd->f, nd->n, SPLINE_NOT_A_KNOT, nd->d2f, err));
  spline_integral_nodes(nd->lnz, nd->f, nd->d2f, nd->n, 1, nd->cum);
  for (int i = 0; i < nd->n; i++) th->col[i * N_COL + c] = nd->cum[i];
  return VF_OK;
}

static int fill_table(struct thermodynamics *th, struct nodes *nd, vf_err *err) {
  const struct recfast *rf = &th->rf;
  for (int i = 0; i < nd->n; i++) {
    double *row = th->col + i * N_COL;
    double z = nd->z[i];
    double x_e = reio_xe(th, z, nd->xrec[i]);
    row[C_TAU] = nd->tau[i];
    row[C_XE] = x_e;
    row[C_DKAPPA] = recfast_thomson_rate(rf, z, x_e);
    row[C_TB] = nd->Tm[i];
    row[C_DTB] = -nd->dTm[i] / (1. + z);
    row[C_WB] = recfast_kT_over_mH(nd->Tm[i]) * recfast_mu_inverse(th->YHe, x_e);
    /* c_b^2 = w_b (1 - dln Tb / dln a / 3), the variation of mu neglected as in CLASS */
    row[C_CB2] = row[C_WB] * (1. - nd->dTm[i] / (3. * nd->Tm[i]));
  }
  /* optical depth and e^-kappa, drag optical depth (kappa' / R) */
  for (int i = 0; i < nd->n; i++) nd->f[i] = th->col[i * N_COL + C_DKAPPA] / nd->aH[i];
  VF_TRY(err, integrate_nodes(th, nd, C_EXPMK, err));
  for (int i = 0; i < nd->n; i++) nd->f[i] /= nd->R[i];
  VF_TRY(err, integrate_nodes(th, nd, C_TAUD, err));
  VF_TRY(err, tau_derivative(th, nd, C_DKAPPA, C_DDKAPPA, err));
  VF_TRY(err, tau_derivative(th, nd, C_DDKAPPA, C_DDDKAPPA, err));
  VF_TRY(err, tau_derivative(th, nd, C_CB2, C_DCB2, err));
  for (int i = 0; i < nd->n; i++) {
    double *row = th->col + i * N_COL;
    double k1 = row[C_DKAPPA], k2 = row[C_DDKAPPA], k3 = row[C_DDDKAPPA];
    double e = exp(-row[C_EXPMK]);
    row[C_EXPMK] = e;
    /* g = (e^-kappa)' with kappa' = -dkappa/dtau */
    row[C_G] = k1 * e;
    row[C_DG] = (k2 + k1 * k1) * e;
    row[C_DDG] = (k3 + 3. * k1 * k2 + k1 * k1 * k1) * e;
    row[C_RATE] = sqrt(k1 * k1 + (k2 / k1) * (k2 / k1) + fabs(k3 / k1));
  }
  VF_TRY(err, spline_init(th->lnz, th->col, th->n, N_COL, SPLINE_NOT_A_KNOT, th->d2col, err));
  return VF_OK;
}

/* ---- derived numbers ---- */

static int dg_at(double z, void *params, double *f, vf_err *err) {
  struct thermo_point pt;
  VF_TRY(err, thermodynamics_at_z(params, z, &pt, err));
  *f = pt.dg;
  return VF_OK;
}

static int tau_d_minus_one(double z, void *params, double *f, vf_err *err) {
  struct thermo_point pt;
  VF_TRY(err, thermodynamics_at_z(params, z, &pt, err));
  *f = pt.tau_d - 1.;
  return VF_OK;
}

static int derived(const struct background *ba, struct thermodynamics *th, vf_err *err) {
  /* the visibility peak: largest g at the nodes, then dg = 0 between its neighbours */
  int i_max = 1;
  for (int i = 1; i < th->n - 1; i++)
    if (th->col[i * N_COL + C_G] > th->col[i_max * N_COL + C_G]) i_max = i;
  VF_TRY(err, root_brent(dg_at, th, expm1(th->lnz[i_max - 1]), expm1(th->lnz[i_max + 1]), 1e-10, 1e-12, 0,
                         &th->z_star, NULL, err));
  /* drag epoch: tau_d grows with z */
  int i_d = 1;
  while (i_d < th->n - 1 && th->col[i_d * N_COL + C_TAUD] < 1.) i_d++;
  VF_TRY(err, root_brent(tau_d_minus_one, th, expm1(th->lnz[i_d - 1]), expm1(th->lnz[i_d]), 1e-10, 1e-12, 0,
                         &th->z_drag, NULL, err));
  struct bg_point bg;
  VF_TRY(err, background_at_z(ba, th->z_star, &bg, err));
  th->tau_star = bg.tau;
  th->rs_star = bg.rs;
  th->ra_star = background_sinn(ba, ba->conformal_age - bg.tau); /* CLASS's ra_rec = (1 + z) d_A */
  VF_TRY(err, background_at_z(ba, th->z_drag, &bg, err));
  th->tau_drag = bg.tau;
  th->rs_drag = bg.rs;
  return VF_OK;
}

static void print_summary(const struct thermodynamics *th) {
  printf(" -> recombination (maximum of visibility function) at z = %f\n", th->z_star);
  printf("    corresponding to conformal time = %f Mpc\n", th->tau_star);
  printf("    with comoving sound horizon = %f Mpc\n", th->rs_star);
  printf("    angular diameter distance = %f Mpc\n", th->ra_star / (1. + th->z_star));
  printf("    sound horizon angle 100*theta_s = %f\n", 100. * th->rs_star / th->ra_star);
  printf(" -> baryon drag stops at z = %f\n", th->z_drag);
  printf("    corresponding to conformal time = %f Mpc\n", th->tau_drag);
  printf("    with comoving sound horizon rs = %f Mpc\n", th->rs_drag);
  if (th->reio == REIO_CAMB) {
    printf(" -> reionization at z = %f\n", th->z_reio);
    printf("    with optical depth = %f\n", th->tau_reio);
  }
}

/* The fit of thermodynamics.h: sum of c[i][j] (omega_b - 0.0224)^i (Delta N)^j, least squares over
 * the table's points in the range (made for this code from the table's values). */
static const double bbn_fit[5][4] = {
    {2.4532521411e-01, 1.3380520621e-02, -9.9896562852e-04, 9.4411587998e-05},
    {4.2441119790e-01, -4.3885670471e-04, -4.8305664246e-04, 1.0067072679e-04},
    {-1.0298114447e+01, -1.0465519090e-01, 1.5699284262e-02, -3.3168763243e-03},
    {5.0060439699e+02, 1.6861372054e+01, -9.1787157359e-01, 2.0317254806e-01},
    {-2.7463738622e+04, -1.4475712440e+03, 6.0502023473e+01, 7.3384864343e-02},
};

int thermodynamics_YHe_bbn(double omega_b, double delta_N, double *YHe, vf_err *err) {
  VF_CHECK(err, omega_b >= 0.0100 && omega_b <= 0.0329 && delta_N >= -2. && delta_N <= 2.,
           "YHe = BBN: omega_b = %g and Delta N_eff = N_eff - 3.046 = %g are outside the BBN fit "
           "(omega_b in [0.0100, 0.0329], Delta N_eff in [-2, 2]): give YHe as a number", omega_b, delta_N);
  double x = omega_b - 0.0224, sum = 0.;
  for (int i = 4; i >= 0; i--) {
    double row = 0.;
    for (int j = 3; j >= 0; j--) row = row * delta_N + bbn_fit[i][j];
    sum = sum * x + row;
  }
  *YHe = sum;
  return VF_OK;
}

/* N_eff of HyRec's SWIFT correction (CLASS's background Neff): massless and massive neutrinos at
 * the start of the background, where both are radiation, in units of one massless neutrino. */
static int early_N_eff(const struct background *ba, double *N_eff, vf_err *err) {
  struct bg_point bg;
  VF_TRY(err, background_at_loga(ba, ba->loga_min, &bg, err));
  double rho_nu = 0.;
  for (int s = 0; s < ba->n_species; s++)
    if (strcmp(ba->type[s]->name, "ur") == 0 || strncmp(ba->type[s]->name, "ncdm", 4) == 0) rho_nu += bg.rho[s];
  *N_eff = rho_nu / (bg.rho_g * 7. / 8. * pow(4. / 11., 4. / 3.));
  return VF_OK;
}

int thermodynamics_init(const struct background *ba, struct thermodynamics *th, vf_err *err) {
  VF_CHECK(err, ba->index_b >= 0 && ba->index_g >= 0, "thermodynamics needs baryons and photons");
  double omega_b = ba->Omega0[ba->index_b] * ba->h * ba->h;
  if (th->YHe_from_bbn) {
    /* N_eff from the massless neutrinos: Omega_ur = N_eff (7/8) (4/11)^(4/3) Omega_g */
    double N_eff = ba->index_ur >= 0 ? ba->Omega0[ba->index_ur] / (ba->Omega0[ba->index_g] * 7. / 8. *
                                                                   pow(4. / 11., 4. / 3.))
                                     : 0.;
    VF_TRY(err, thermodynamics_YHe_bbn(omega_b, N_eff - 3.046, &th->YHe, err));
    if (th->verbose >= 1) printf(" -> YHe = %.6f from BBN (omega_b = %g, N_eff = %g)\n", th->YHe, omega_b, N_eff);
  }
  recfast_setup(&th->rf, th->YHe, omega_b, ba->T_cmb, &th->pr.fudges);
  th->fHe = th->rf.fHe;
  if (th->recombination == REC_HYREC) {
    /* omega_cb of the SWIFT correction sets H at recombination: every species that is matter
     * then (baryons, CDM, and a vector or scalar field, which CLASS's nfsm leaves out) */
    double omega_cb = 0.;
    for (int s = 0; s < ba->n_species; s++)
      if (ba->type[s]->kind == SPECIES_MATTER) omega_cb += ba->Omega0[s] * ba->h * ba->h;
    double N_eff;
    VF_TRY(err, early_N_eff(ba, &N_eff, err));
    hyrec_setup(&th->hr, th->fHe, th->rf.nH0, th->YHe, omega_b, omega_cb, N_eff, ba->T_cmb);
    if (th->hyrec_verbose > 0)
      printf(" -> HyRec-2 (SWIFT) with its published tables (hyrec_tables.c): omega_cb = %g, N_eff = %g\n",
             omega_cb, N_eff);
  }
  th->n_col = N_COL;
  /* the table spans the background, just inside its first point */
  th->z_max = expm1(-ba->loga_min * (1. - 1e-12));
  set_reio_start(th);

  struct nodes nd;
  memset(&nd, 0, sizeof nd);
  struct ode_driver *drv = NULL;
  int status = VF_OK;
  VF_TRY_GOTO(err, nodes_make(ba, th, &nd, err), status, done);
  th->n = nd.n;
  th->lnz = vf_malloc(sizeof(double) * (size_t)th->n, err);
  th->col = vf_calloc((size_t)th->n * N_COL, sizeof(double), err);
  th->d2col = vf_calloc((size_t)th->n * N_COL, sizeof(double), err);
  if (th->lnz == NULL || th->col == NULL || th->d2col == NULL) VF_FAIL_GOTO(err, status, done, "out of memory");
  memcpy(th->lnz, nd.lnz, sizeof(double) * (size_t)th->n);

  double z_ode = th->pr.T_ode_start / th->rf.T_cmb - 1.;
  if (z_ode <= th->pr.z_low || z_ode >= th->pr.z_fully_ionized)
    VF_FAIL_GOTO(err, status, done, "the rate equations would start at z = %g, outside (%g, %g)", z_ode,
                 th->pr.z_low, th->pr.z_fully_ionized);
  struct rate_state st;
  VF_TRY_GOTO(err, saha_era(ba, th, &nd, z_ode, &st, err), status, done);
  drv = ode_driver_alloc(&ode_ndf15, N_Y, err);
  if (drv == NULL) VF_FAIL_GOTO(err, status, done, "cannot allocate the stiff integrator");
  VF_TRY_GOTO(err, rate_era(ba, th, &nd, drv, -log1p(z_ode), nd.i_ode, nd.i_low, &st, err), status, done);

  struct reio_run run = {ba, th, &nd, drv, &st};
  if (th->reio_from_tau)
    VF_TRY_GOTO(err, find_z_reio(&run, err), status, done);
  else
    VF_TRY_GOTO(err, reio_era(&run, err), status, done);
  if (th->reio == REIO_CAMB) VF_TRY_GOTO(err, reio_optical_depth(th, &nd, &th->tau_reio, err), status, done);

  VF_TRY_GOTO(err, fill_table(th, &nd, err), status, done);
  VF_TRY_GOTO(err, derived(ba, th, err), status, done);
  if (th->verbose >= 1) print_summary(th);
done:
  ode_driver_free(drv);
  nodes_free(&nd);
  if (status != VF_OK) thermodynamics_free(th);
  return status;
}

void thermodynamics_free(struct thermodynamics *th) {
  free(th->lnz);
  free(th->col);
  free(th->d2col);
  th->lnz = th->col = th->d2col = NULL;
  th->n = 0;
}

/* ---- lookups ---- */

int thermodynamics_at_z_hint(const struct thermodynamics *th, double z, int *hint, struct thermo_point *out,
                             vf_err *err) {
  VF_CHECK(err, th->col != NULL, "thermodynamics asked at z = %g before thermodynamics_init", z);
  VF_CHECK(err, z >= 0 && z <= th->z_max, "thermodynamics asked at z = %g, outside [0, %g]", z, th->z_max);
  double v[N_COL];
  VF_TRY(err, spline_eval(th->lnz, th->col, th->d2col, th->n, N_COL, log1p(z), v, hint, err));
  out->z = z;
  out->tau = v[C_TAU];
  out->x_e = v[C_XE];
  out->dkappa = v[C_DKAPPA];
  out->ddkappa = v[C_DDKAPPA];
  out->dddkappa = v[C_DDDKAPPA];
  out->exp_m_kappa = v[C_EXPMK];
  out->g = v[C_G];
  out->dg = v[C_DG];
  out->ddg = v[C_DDG];
  out->Tb = v[C_TB];
  out->dTb_dz = v[C_DTB];
  out->w_b = v[C_WB];
  out->cb2 = v[C_CB2];
  out->dcb2 = v[C_DCB2];
  out->tau_d = v[C_TAUD];
  out->rate = v[C_RATE];
  return VF_OK;
}

int thermodynamics_at_z(const struct thermodynamics *th, double z, struct thermo_point *out, vf_err *err) {
  VF_TRY(err, thermodynamics_at_z_hint(th, z, NULL, out, err));
  return VF_OK;
}

/* ---- output ---- */

int thermodynamics_write(const struct thermodynamics *th, const struct background *ba, const char *path,
                         int headers, vf_err *err) {
  (void)ba;
  struct outfile out;
  VF_TRY(err, outfile_open(&out, path, err));
  FILE *f = out.f;
  static const char *const names[] = {"scale factor a", "z",     "conf. time [Mpc]", "x_e",
                                      "kappa' [Mpc^-1]", "exp(-kappa)", "g [Mpc^-1]",  "Tb [K]",
                                      "dTb [K]",        "w_b",   "c_b^2",            "kappa_b"};
  const int n_names = (int)(sizeof names / sizeof names[0]);
  if (headers) {
    fprintf(f, "# Table of selected thermodynamics quantities\n"
               "# The following notation is used in column titles:\n"
               "#         x_e = electron ionization fraction\n"
               "#      -kappa = optical depth\n"
               "#      kappa' = Thomson scattering rate, prime denotes conformal time derivatives\n"
               "#           g = kappa' e^-kappa = visibility function \n"
               "#          Tb = baryon temperature \n"
               "#         w_b = baryon equation of state parameter \n"
               "#       c_b^2 = baryon sound speed squared \n"
               "#       tau_d = baryon drag optical depth \n#");
    /* CLASS's title layout: 25 characters per column */
    for (int j = 0; j < n_names; j++) outfile_title(f, j + 1, names[j]);
    fprintf(f, "\n");
  }
  for (int i = 0; i < th->n; i++) {
    const double *row = th->col + i * N_COL;
    double z = expm1(th->lnz[i]);
    double v[] = {1. / (1. + z), z, row[C_TAU], row[C_XE], row[C_DKAPPA], row[C_EXPMK], row[C_G],
                  row[C_TB], row[C_DTB], row[C_WB], row[C_CB2], row[C_TAUD]};
    for (int j = 0; j < n_names; j++) fprintf(f, "%25.12e", v[j]);
    fprintf(f, " \n");
  }
  VF_TRY(err, outfile_commit(&out, err));
  return VF_OK;
}
