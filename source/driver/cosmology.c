#include "cosmology.h"

#include "outfile.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

/* The readers, in the chain's order (each may use what the earlier ones read). */
enum { READ_OUTPUT, READ_BACKGROUND, READ_THERMODYNAMICS, READ_PERTURBATIONS, READ_CMB, READ_NONLINEAR,
       READ_PRIMORDIAL, READ_ANISOTROPY, READ_VELOCITIES, READ_EPOCH_DERIVATIVE, N_READERS };

/* The CMB stages' keys (lensing, transfer, harmonic, the angles of a vector field), the multipoles
 * the sources serve, and format = camb's combinations with the outputs. */
static int read_cmb(struct cosmology *c, struct ini *ini, vf_err *err) {
  VF_TRY(err, cl_options_read(&c->co, ini, c->pt.output, c->op.format_camb, c->pt.l_max_cl, err));
  VF_TRY(err, transfer_read(&c->tr, ini, err));
  VF_TRY(err, harmonic_read(&c->hr, ini, err));
  c->pt.l_max_sources = c->pt.l_max_cl + (c->co.lensing ? c->co.delta_l_max_tp : 0);
  c->pt.l_max_sources_phi = c->pt.l_max_cl + (c->co.lensing ? c->co.pr.delta_l_max : 0);
  /* with a vector field (or a modulation) the sources depend on gamma_k: per-angle spectra, the
   * isotropic part and the couplings */
  int n_vf;
  background_mode_angles(&c->ba, &n_vf);
  VF_TRY(err, cl_angles_read(&c->cla, ini, n_vf, c->pt.output, c->pt.l_max_cl, err));
  char where[256];
  VF_CHECK(err, !c->op.format_camb || (c->pt.output & (PT_OUT_MTK | PT_OUT_CL)),
           "%s: format = camb changes the layout of the mTk and C_l files only: add mTk, tCl, pCl or lCl to 'output'",
           ini_where(ini, "format", where, sizeof where));
  VF_CHECK(err, !c->op.format_camb || !(c->pt.output & PT_OUT_VTK),
           "%s: format = camb writes CAMB's layout, which has its own velocity columns: drop vTk from 'output'",
           ini_where(ini, "format", where, sizeof where));
  return VF_OK;
}

/* Spatial curvature reaches every stage but the tensor modes: refused, naming the key. */
static int check_curvature(const struct cosmology *c, struct ini *ini, vf_err *err) {
  char where[256];
  if (c->ba.sgnK == 0) return VF_OK;
  ini_where(ini, "Omega_k", where, sizeof where);
  VF_CHECK(err, !c->pt.has_tensors, "%s: Omega_k = %g: tensor modes in a curved universe are not computed: "
           "modes = s only, or Omega_k = 0", where, c->ba.Omega0_k);
  return VF_OK;
}

static int read_one(struct cosmology *c, struct ini *ini, const char *first_file, int reader, vf_err *err) {
  switch (reader) {
  case READ_OUTPUT: return input_read_output(ini, first_file, &c->op, err);
  case READ_BACKGROUND: return input_read_background(ini, &c->ba, err);
  case READ_THERMODYNAMICS: return thermodynamics_read(&c->th, ini, err);
  case READ_PERTURBATIONS:
    VF_TRY(err, perturbations_read(&c->pt, ini, c->ba.h, err));
    return check_curvature(c, ini, err);
  case READ_CMB: return read_cmb(c, ini, err);
  case READ_NONLINEAR: return nonlinear_read(&c->nl, ini, &c->pt, err);
  case READ_PRIMORDIAL: return primordial_read(&c->pm, ini, err);
  case READ_ANISOTROPY:
    angle_modes_read(&c->am, &c->pt, &c->ba);
    return anisotropy_read(&c->an, ini, &c->ba, &c->am, err);
  case READ_VELOCITIES: return velocities_read(&c->vel, ini, &c->am, err);
  default: return epoch_derivative_read(&c->ed, ini, &c->ba, &c->pt, err);
  }
}

/* Runs one reader; each failure is recorded as a problem of the input, and when it names a key that
 * key is masked (its default is used) and the reader runs again, so every problem is found in one
 * run. Returns 1 when the reader got to its end (it looked up all its keys). */
static int read_stage(struct cosmology *c, struct ini *ini, const char *first_file, int reader) {
  for (int attempt = 0; attempt < 64; attempt++) {
    vf_err e;
    vf_err_clear(&e);
    ini_blame_reset(ini);
    if (read_one(c, ini, first_file, reader, &e) == VF_OK) return 1;
    char reason[1024], named[INI_KEY_SIZE + 8];
    vf_err_reason(&e, reason, sizeof reason);
    ini_problem(ini, ini->absent, "%s", reason);
    int blamed = ini_blamed(ini);
    if (blamed < 0) return 0;
    snprintf(named, sizeof named, "key '%s'", ini->entry[blamed].key);
    if (strstr(reason, named) == NULL) return 0; /* not about that key: masking it would hide nothing */
    ini_mask(ini, blamed);
    if (reader == READ_BACKGROUND) background_free(&c->ba); /* the species read so far */
  }
  return 0;
}

/* The tensor modes' instance of the perturbations (its own k grid, splined onto the tensor C_l's q grid), and
 * notes for tensor keys in a run without them. */
static void tensors_read(struct cosmology *c, struct ini *ini) {
  char where[256];
  const struct primordial *pm = &c->pm;
  if (!c->pt.has_tensors) {
    const char *keys[3] = {pm->given_r ? "r" : NULL, pm->given_n_t ? "n_t" : NULL, pm->given_alpha_t ? "alpha_t" : NULL};
    for (int i = 0; i < 3; i++)
      if (keys[i] != NULL) ini_note(ini, "%s has no effect without t in 'modes'", ini_where(ini, keys[i], where, sizeof where));
    if (c->pt.gw_cl) { /* the sourced waves' C_l use the tensor modes' layout and source times, not their modes */
      ini_note(ini, "%s: without t in 'modes' the sourced waves' C_l are written to cl_gw.dat only, not added to cl.dat",
               ini_where(ini, "gw_cl", where, sizeof where));
      c->pt_t = c->pt;
      c->pt_t.tensor = c->pt_t.tensor_layout_only = 1;
    }
    return;
  }
  /* the waves do not depend on gamma_k: a tensor-only run has one spectrum, no per-angle ones */
  if (!c->pt.has_scalars) c->cla.active = 0;
  if (!(c->pt.output & (PT_OUT_TCL | PT_OUT_PCL)))
    ini_note(ini, "%s: tensor modes serve tCl and pCl only: none asked for in 'output'",
             ini_where(ini, "modes", where, sizeof where));
  c->pt_t = c->pt;
  c->pt_t.tensor = 1;
}

int cosmology_read(struct cosmology *c, struct ini *ini, const char *first_file, vf_err *err) {
  memset(c, 0, sizeof(*c));
  c->ini = ini;
  input_check_class_keys(ini);
  /* the species are allocated while they are read: freed by cosmology_free even if reading fails */
  c->stage = STAGE_READ_BACKGROUND;
  int complete = 1;
  for (int reader = 0; reader < N_READERS; reader++) complete &= read_stage(c, ini, first_file, reader);
  /* with a value replaced by its default, the budget would not be the input's */
  if (complete && !ini_any_masked(ini)) input_check_budget(ini, &c->ba);
  if (complete) tensors_read(c, ini);
  int status = ini_report(ini, complete, err);
  ini_unmask_all(ini);
  VF_TRY(err, status);
  ini_print_notes(ini, stderr); /* about an input that is accepted: with problems, those come first */
  return VF_OK;
}

int cosmology_check_outputs(struct cosmology *c, struct ini *ini, vf_err *err) {
  int writes_files = c->op.write_background || c->op.write_parameters || c->op.write_thermodynamics ||
                     c->op.write_primordial ||
                     c->pt.output != 0 || c->ed.wanted || c->an.want_multipoles || c->an.want_fit || c->vel.wanted;
  if (writes_files) VF_TRY(err, input_check_root(ini, &c->op, err));
  return VF_OK;
}

void cosmology_set_progress(struct cosmology *c, int progress) {
  c->pt.progress = progress;
  c->am.pt_input.progress = progress; /* the modes at extra angles, run by angle_modes */
}

/* The anisotropy stage, with the matching LCDM run it compares against when k_half_suppression asks
 * for one: a whole cosmology of its own, made here so that the stage never calls the driver. */
static int init_anisotropy(struct cosmology *c, vf_err *err) {
  if (!c->an.want_k_half) return anisotropy_init(&c->an, &c->ba, &c->am, NULL, err);
  struct ini twin_ini;
  ini_init(&twin_ini);
  struct cosmology *twin = calloc(1, sizeof *twin);
  int status = VF_OK;
  if (twin == NULL) VF_FAIL_GOTO(err, status, done, "cosmology: out of memory for the LCDM twin");
  VF_TRY_GOTO(err, anisotropy_twin_input(&c->an, &c->ba, &twin_ini, err), status, done);
  VF_TRY_GOTO(err, cosmology_read(twin, &twin_ini, NULL, err), status, done);
  VF_TRY_GOTO(err, cosmology_compute(twin, err), status, done);
  VF_TRY_GOTO(err, anisotropy_init(&c->an, &c->ba, &c->am, &twin->sp, err), status, done);
done:
  if (twin != NULL) cosmology_free(twin);
  free(twin);
  ini_free(&twin_ini);
  return status;
}

/* A vector field's run: the tensor C_l (which do not depend on gamma_k) join the isotropic and the
 * per-angle spectra, and those are lensed again with them (one lensing more per spectrum); the
 * anisotropic couplings stay the scalars'. */
static int add_tensors_to_angles(struct cosmology *c, vf_err *err) {
  VF_TRY(err, tensor_cl_init(&c->tc, &c->tr.pr, &c->pt_t, &c->pm, err));
  VF_TRY(err, tensor_cl_add(&c->tc, &c->hr, err));
  for (int ia = 0; ia < c->cla.n_angles; ia++) VF_TRY(err, tensor_cl_add(&c->tc, &c->cla.hr[ia], err));
  /* the sourced waves' (gw_cl), angle by angle: cl_angles' angles are the modes' */
  if (c->gwc.n_angles > 0) {
    VF_CHECK(err, c->gwc.n_angles == c->cla.n_angles, "gw_cl: %d angles, the C_l have %d", c->gwc.n_angles, c->cla.n_angles);
    VF_TRY(err, tensor_cl_add(&c->gwc.iso, &c->hr, err));
    for (int ia = 0; ia < c->cla.n_angles; ia++) VF_TRY(err, tensor_cl_add(&c->gwc.angle[ia], &c->cla.hr[ia], err));
  }
  if (!c->co.lensing) return VF_OK;
  lensing_free(&c->le);
  VF_TRY(err, cl_lens(&c->co, &c->hr, c->pt.l_max_cl, &c->le, err));
  for (int ia = 0; ia < c->cla.n_angles; ia++) {
    lensing_free(&c->cla.le[ia]);
    VF_TRY(err, cl_lens(&c->co, &c->cla.hr[ia], c->pt.l_max_cl, &c->cla.le[ia], err));
  }
  return VF_OK;
}

int cosmology_compute(struct cosmology *c, vf_err *err) {
  VF_CHECK(err, c->stage == STAGE_READ_BACKGROUND, "cosmology_compute: the input was not read, or was computed already");
  VF_TRY(err, background_init(&c->ba, err));
  c->stage = STAGE_BACKGROUND;
  VF_TRY(err, thermodynamics_init(&c->ba, &c->th, err));
  c->stage = STAGE_THERMODYNAMICS;
  VF_TRY(err, shear_quadrupole_init(&c->sq, &c->ba, &c->th, err));
  c->stage = STAGE_PERTURBATIONS; /* a failed init leaves nothing to free */
  const struct perturbations pt_template = c->pt; /* the input as init gets it (epoch_derivative) */
  c->pt.gw = (c->pt.output & PT_OUT_GW) != 0;      /* the main run's modes only */
  const int tensor_cl = c->pt.has_tensors && (c->pt.output & (PT_OUT_TCL | PT_OUT_PCL));
  /* gw_cl: the scalar modes drive tensor modes on the tensor instance's layout and times, so it comes first */
  if (tensor_cl || c->pt.gw_cl) VF_TRY(err, perturbations_init(&c->pt_t, &c->ba, &c->th, err));
  if (c->pt.gw_cl) c->pt.gw_cl_tensors = &c->pt_t;
  VF_TRY(err, perturbations_init(&c->pt, &c->ba, &c->th, err));
  VF_TRY(err, primordial_init(&c->pm, err));
  c->stage = STAGE_PRIMORDIAL;
  if (c->op.primordial_verbose >= 1)
    printf("primordial: A_s = %.6g, n_s = %.6g, alpha_s = %g, k_pivot = %g 1/Mpc\n", c->pm.A_s, c->pm.n_s,
           c->pm.alpha_s, c->pm.k_pivot);
  if (c->op.primordial_verbose >= 1 && c->pt.has_tensors)
    printf("primordial: r = %.6g, n_t = %.6g, alpha_t = %.6g\n", c->pm.r, c->pm.n_t, c->pm.alpha_t);
  VF_TRY(err, spectra_init(&c->sp, &c->ba, &c->pt, &c->pm, err));
  c->stage = STAGE_SPECTRA;
  VF_TRY(err, spectra_gw_init(&c->gw, &c->pt, &c->ba, &c->pm, err));
  char gw_note[GW_NOTE_SIZE];
  spectra_gw_note(&c->gw, gw_note, sizeof gw_note);
  if (gw_note[0]) fprintf(stderr, "%s\n", gw_note);
  VF_TRY(err, epoch_derivative_init(&c->ed, &pt_template, &c->pt, &c->ba, &c->th, &c->pm, err));
  if (c->op.spectra_verbose >= 1 && c->pt.has_modes)
    printf("spectra: P(k) at %d modes x %d redshift(s) x %d angle(s), sigma8 = %.6g\n", c->sp.n_k, c->sp.n_z,
           c->sp.n_angles, c->sp.sigma8[0]);
  VF_TRY(err, nonlinear_init(&c->nl, &c->ba, &c->pt, &c->pm, &c->sp, err));
  c->stage = STAGE_NONLINEAR;
  /* the lensing potential's source scaled by sqrt(P_nl / P_lin) (transfer.h), as CLASS for lCl */
  c->tr.nl = c->nl.method != NL_NONE && (c->pt.output & PT_OUT_LCL) ? &c->nl : NULL;
  VF_TRY(err, angle_modes_init(&c->am, &c->pt, &c->sp, &c->ba, &c->th, &c->pm, err));
  c->stage = STAGE_ANGLE_MODES;
  VF_TRY(err, init_anisotropy(c, err));
  c->stage = STAGE_ANISOTROPY;
  VF_TRY(err, velocities_init(&c->vel, &c->ba, &c->am, &c->pm, err));
  c->stage = STAGE_VELOCITIES;
  if (c->pt.output & PT_OUT_CL) {
    if (c->cla.active) {
      const struct transfer tr_settings = c->tr;
      const struct harmonic hr_settings = c->hr;
      c->stage = STAGE_LENSING; /* cosmology_free releases what cl_angles_compute made, even on failure */
      VF_TRY(err, cl_angles_compute(&c->cla, &c->ba, &c->th, &c->pt, &c->am.pt_input, &c->pm, &tr_settings,
                                    &hr_settings, &c->co, &c->hr, &c->le, err));
      VF_TRY(err, gw_cl_init(&c->gwc, &c->tr.pr, &c->pt, &c->pt_t, &c->pm, err));
      if (tensor_cl) VF_TRY(err, add_tensors_to_angles(c, err));
    } else {
      c->stage = STAGE_TRANSFER;
      if (c->pt.has_scalars) {
        const struct transfer tr_settings = c->tr;
        const struct harmonic hr_settings = c->hr;
        VF_TRY(err, transfer_init(&c->tr, &c->ba, &c->th, &c->pt, 0, err));
        VF_TRY(err, harmonic_init(&c->hr, &c->ba, &c->th, &c->pt, &c->tr, &c->pm, c->pt.l_max_sources_phi, err));
        VF_TRY(err, harmonic_add_components(&c->hr, NULL, &hr_settings, &tr_settings, &c->ba, &c->th, &c->pt, 0, &c->pm,
                                            0, err));
      }
      c->stage = STAGE_HARMONIC;
      if (tensor_cl) {
        VF_TRY(err, tensor_cl_init(&c->tc, &c->tr.pr, &c->pt_t, &c->pm, err));
        VF_TRY(err, tensor_cl_add(&c->tc, &c->hr, err));
      }
      if (c->co.lensing) VF_TRY(err, cl_lens(&c->co, &c->hr, c->pt.l_max_cl, &c->le, err));
      c->stage = STAGE_LENSING;
    }
  }
  c->stage = STAGE_DONE;
  return VF_OK;
}

static int write_all(struct cosmology *c, vf_err *err);

/* Each writer goes through tools/outfile.h: a temporary name renamed when complete. */
static int write_file(const struct cosmology *c, const char *suffix,
                      int (*write)(const struct cosmology *, const char *, vf_err *), vf_err *err) {
  char path[VF_PATH_SIZE + 64];
  snprintf(path, sizeof path, "%s%s", c->op.root, suffix);
  VF_TRY(err, write(c, path, err));
  return VF_OK;
}

static int write_background(const struct cosmology *c, const char *path, vf_err *err) {
  return background_write(&c->ba, path, c->op.headers, err);
}

/* CLASS's primordial_Pk.dat: the dimensionless spectrum of the curvature perturbation over the modes'
 * range (or 1e-6 to 1 1/Mpc without modes), 10 points per decade as CLASS's k_per_decade_primordial. */
static int write_primordial(const struct cosmology *c, const char *path, vf_err *err) {
  double k_min = 1e-6, k_max = 1.;
  if (c->pt.has_modes) k_min = c->pt.k[0], k_max = c->pt.k[c->pt.n_k - 1];
  int n = (int)ceil(10. * log10(k_max / k_min)) + 1;
  struct outfile out;
  VF_TRY(err, outfile_open(&out, path, err));
  if (c->op.headers) {
    fprintf(out.f, "# Dimensionless primordial spectrum, equal to [k^3/2pi^2] P(k)\n#");
    outfile_title(out.f, 1, "k [1/Mpc]");
    outfile_title(out.f, 2, "P_scalar(k)");
    fprintf(out.f, "\n");
  }
  for (int i = 0; i < n; i++) {
    double k = n > 1 ? k_min * pow(k_max / k_min, (double)i / (n - 1)) : k_min;
    fprintf(out.f, "%25.13e%25.13e\n", k, primordial_spectrum(&c->pm, k));
  }
  VF_TRY(err, outfile_commit(&out, err));
  return VF_OK;
}

static int write_thermodynamics(const struct cosmology *c, const char *path, vf_err *err) {
  return thermodynamics_write(&c->th, &c->ba, path, c->op.headers, err);
}

int cosmology_derived(const struct cosmology *c, struct derived_list *d) {
  d->n = 0;
  d->dropped = 0;
  const struct background *ba = &c->ba;
  derived_add(d, "h", ba->h, "");
  derived_add(d, "age", ba->age_Gyr, "Gyr");
  derived_add(d, "conformal_age", ba->conformal_age, "Mpc");
  derived_add(d, "Omega_m", ba->Omega0_m, "");
  derived_add(d, "Omega_r", ba->Omega0_r, "");
  derived_add(d, "Omega_k", ba->Omega0_k, "");
  for (int s = 0; s < ba->n_species; s++) {
    char name[64];
    snprintf(name, sizeof name, "Omega_%s", ba->type[s]->name);
    derived_add(d, name, ba->Omega0[s], "");
  }
  /* CLASS's definition: the radiation beyond the photons at the earliest time, in units of one
   * instantaneously decoupled neutrino */
  struct bg_point first;
  vf_err quiet_bg;
  if (c->stage >= STAGE_BACKGROUND && ba->index_g >= 0 &&
      background_at_loga(ba, ba->loga_min, &first, &quiet_bg) == VF_OK)
    derived_add(d, "Neff", (first.Omega_r * first.H * first.H - first.rho_g) / (7. / 8. * pow(4. / 11., 4. / 3.) * first.rho_g), "");
  for (int s = 0; c->stage >= STAGE_BACKGROUND && s < ba->n_species; s++)
    if (ba->type[s]->derived != NULL) ba->type[s]->derived(ba->data[s], ba, d);
  if (c->stage >= STAGE_THERMODYNAMICS) {
    const struct thermodynamics *th = &c->th;
    derived_add(d, "z_rec", th->z_star, "");
    derived_add(d, "tau_rec", th->tau_star, "Mpc");
    derived_add(d, "rs_rec", th->rs_star, "Mpc");
    derived_add(d, "100*theta_s", 100. * th->rs_star / th->ra_star, "");
    derived_add(d, "z_d", th->z_drag, "");
    derived_add(d, "rs_d", th->rs_drag, "Mpc");
    derived_add(d, "tau_reio", th->tau_reio, "");
    derived_add(d, "z_reio", th->z_reio, "");
    if (c->sq.has) { /* shear_quadrupole.h */
      derived_add(d, "shear_sigma_over_H0", c->sq.sigma_over_H_0, "");
      derived_add(d, "shear_int_sigma_dtau", c->sq.int_sigma_dtau, "");
      derived_add(d, "shear_a20", c->sq.a20, "");
      derived_add(d, "shear_a20_muK", c->sq.a20 * ba->T_cmb * 1e6, "muK");
      derived_add(d, "shear_a20_T_muK", c->sq.a20_T * ba->T_cmb * 1e6, "muK");
      derived_add(d, "shear_a20_E_muK", c->sq.a20_E * ba->T_cmb * 1e6, "muK");
    }
  }
  /* sigma8 today, for each angle, when the modes reach z = 0 */
  for (int ia = 0; c->stage >= STAGE_SPECTRA && c->pt.has_modes && ia < c->sp.n_angles; ia++) {
    vf_err quiet;
    double sigma8;
    if (spectra_sigma(&c->sp, 8. / ba->h, 0., ia, &sigma8, &quiet) != VF_OK) break;
    char name[48];
    if (ia == 0)
      snprintf(name, sizeof name, "sigma8");
    else
      snprintf(name, sizeof name, "sigma8_g%d", ia);
    derived_add(d, name, sigma8, "");
    if (!c->sp.has_cb || spectra_sigma_cb(&c->sp, 8. / ba->h, 0., ia, &sigma8, &quiet) != VF_OK) continue;
    if (ia == 0)
      snprintf(name, sizeof name, "sigma8_cb");
    else
      snprintf(name, sizeof name, "sigma8_cb_g%d", ia);
    derived_add(d, name, sigma8, "");
  }
  if (c->stage >= STAGE_ANISOTROPY) anisotropy_derived(&c->an, ba, d);
  if (c->stage >= STAGE_VELOCITIES) velocities_derived(&c->vel, d);
  return d->dropped ? VF_ERR : VF_OK;
}

/* The input as read (file and line of each value) and the derived parameters. */
static int write_parameters(const struct cosmology *c, const char *path, vf_err *err) {
  struct outfile out;
  VF_TRY(err, outfile_open(&out, path, err));
  FILE *f = out.f;
  fprintf(f, "# input parameters, with the place each was read from\n");
  for (int i = 0; c->ini && i < c->ini->n; i++) {
    const struct ini_entry *e = &c->ini->entry[i];
    fprintf(f, "%s = %s    # %s:%d\n", e->key, e->value, e->file, e->line);
  }
  struct derived_list d;
  if (cosmology_derived(c, &d) != VF_OK) {
    outfile_abort(&out);
    VF_FAIL(err, "write parameters: %d derived parameters beyond the %d of DERIVED_MAX (include/derived.h)",
            d.dropped, DERIVED_MAX);
  }
  fprintf(f, "\n# derived parameters\n");
  for (int i = 0; i < d.n; i++)
    fprintf(f, "# %s = %.17g%s%s\n", d.name[i], d.value[i], d.unit[i][0] ? " " : "", d.unit[i]);
  VF_TRY(err, outfile_commit(&out, err));
  return VF_OK;
}

static int by_name(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* output_verbose: every file the writers made. They are many modules, each naming its own files;
 * rather than each printing, the root's folder is listed after them for the files written since
 * `since` (the writers rename complete files into place, so a listed file is complete). */
static void print_written(const char *root, const struct timespec *since) {
  char dir[VF_PATH_SIZE];
  const char *slash = strrchr(root, '/');
  snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - root) : 1, slash ? root : ".");
  const char *prefix = slash ? slash + 1 : root;
  DIR *d = opendir(dir);
  if (d == NULL) return;
  char *names[512];
  int n = 0;
  for (struct dirent *e; (e = readdir(d)) != NULL && n < 512;) {
    if (strncmp(e->d_name, prefix, strlen(prefix)) != 0) continue;
    char path[2 * VF_PATH_SIZE];
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    struct stat st;
    if (stat(path, &st) != 0 || !S_ISREG(st.st_mode)) continue;
    if (st.st_mtim.tv_sec < since->tv_sec ||
        (st.st_mtim.tv_sec == since->tv_sec && st.st_mtim.tv_nsec < since->tv_nsec))
      continue;
    names[n] = strdup(e->d_name);
    if (names[n] != NULL) n++;
  }
  closedir(d);
  qsort(names, (size_t)n, sizeof names[0], by_name);
  for (int i = 0; i < n; i++) {
    printf("wrote %s%s%s\n", slash ? dir : "", slash ? "/" : "", names[i]);
    free(names[i]);
  }
}

int cosmology_write(struct cosmology *c, vf_err *err) {
  struct timespec start;
  clock_gettime(CLOCK_REALTIME, &start);
  /* file times come from the kernel's coarse clock, a few milliseconds behind this one */
  start.tv_nsec -= 20000000;
  if (start.tv_nsec < 0) {
    start.tv_nsec += 1000000000;
    start.tv_sec--;
  }
  VF_TRY(err, write_all(c, err));
  if (c->op.verbose >= 1) print_written(c->op.root, &start);
  return VF_OK;
}

static int write_gw(const struct cosmology *c, const char *path, vf_err *err) {
  return spectra_gw_write(&c->gw, path, c->op.headers, err);
}

static int write_gw_cl(const struct cosmology *c, const char *path, vf_err *err) {
  return gw_cl_write(&c->gwc, path, c->op.headers, err);
}

static int write_all(struct cosmology *c, vf_err *err) {
  if (c->op.write_parameters) VF_TRY(err, write_file(c, "parameters.ini", write_parameters, err));
  VF_CHECK(err, c->stage == STAGE_DONE, "cosmology_write: nothing computed");
  if (c->op.write_background) VF_TRY(err, write_file(c, "background.dat", write_background, err));
  if (c->op.write_thermodynamics)
    VF_TRY(err, write_file(c, "thermodynamics.dat", write_thermodynamics, err));
  if (c->op.write_primordial) VF_TRY(err, write_file(c, "primordial_Pk.dat", write_primordial, err));
  VF_TRY(err, spectra_write(&c->sp, &c->pt, &c->ba, c->op.root, c->op.headers, c->op.format_camb, err));
  VF_TRY(err, nonlinear_write(&c->nl, &c->pt, c->op.root, c->op.headers, err));
  VF_TRY(err, perturbations_write(&c->pt, c->op.root, c->op.headers, err));
  if (c->pt.gw) VF_TRY(err, write_file(c, "gw.dat", write_gw, err));
  VF_TRY(err, anisotropy_write(&c->an, c->op.root, c->op.headers, err));
  VF_TRY(err, velocities_write(&c->vel, c->op.root, c->op.headers, err));
  VF_TRY(err, epoch_derivative_write(&c->ed, c->op.root, c->op.headers, err));
  if (c->pt.output & PT_OUT_CL)
    VF_TRY(err, cl_write(&c->co, &c->hr, &c->le, c->ba.T_cmb, c->op.root, "", c->op.headers, c->op.verbose, err));
  if (c->cla.active) VF_TRY(err, cl_angles_write(&c->cla, &c->co, c->ba.T_cmb, c->op.root, c->op.headers, c->op.verbose, err));
  if (c->gwc.n_angles > 0) VF_TRY(err, write_file(c, "cl_gw.dat", write_gw_cl, err));
  return VF_OK;
}

void cosmology_free(struct cosmology *c) {
  if (c->stage >= STAGE_LENSING) {
    lensing_free(&c->le);
    cl_angles_free(&c->cla);
  }
  if (c->stage >= STAGE_HARMONIC) {
    harmonic_free(&c->hr);
    tensor_cl_free(&c->tc);
    gw_cl_free(&c->gwc);
  }
  if (c->stage >= STAGE_TRANSFER) transfer_free(&c->tr);
  if (c->stage >= STAGE_VELOCITIES) velocities_free(&c->vel);
  if (c->stage >= STAGE_ANISOTROPY) anisotropy_free(&c->an);
  if (c->stage >= STAGE_ANGLE_MODES) angle_modes_free(&c->am);
  if (c->stage >= STAGE_NONLINEAR) nonlinear_free(&c->nl);
  if (c->stage >= STAGE_SPECTRA) {
    spectra_free(&c->sp);
    spectra_gw_free(&c->gw);
    epoch_derivative_free(&c->ed);
  }
  if (c->stage >= STAGE_PRIMORDIAL) primordial_free(&c->pm);
  if (c->stage >= STAGE_PERTURBATIONS) {
    perturbations_free(&c->pt);
    perturbations_free(&c->pt_t);
  }
  if (c->stage >= STAGE_THERMODYNAMICS) thermodynamics_free(&c->th);
  if (c->stage >= STAGE_READ_BACKGROUND) background_free(&c->ba);
  c->stage = STAGE_NONE;
}
