/* The whole chain for one cosmology: input → background → thermodynamics → perturbations →
 * primordial → spectra → nonlinear → (angle modes, anisotropy, velocities, CMB) → output. No global state: several can live in one process. */
#ifndef VF_COSMOLOGY_H
#define VF_COSMOLOGY_H

#include "angle_modes.h"
#include "anisotropy.h"
#include "background.h"
#include "cl_angles.h"
#include "shear_quadrupole.h"
#include "cl_output.h"
#include "derived.h"
#include "epoch_derivative.h"
#include "gw_cl.h"
#include "harmonic.h"
#include "input.h"
#include "nonlinear.h"
#include "parser.h"
#include "perturbations.h"
#include "primordial.h"
#include "spectra.h"
#include "spectra_gw.h"
#include "tensor_cl.h"
#include "thermodynamics.h"
#include "transfer.h"
#include "velocities.h"

/* How far the chain went: cosmology_free releases exactly the stages that exist. */
enum cosmology_stage {
  STAGE_NONE,
  STAGE_READ_BACKGROUND, /* species allocated by the input stage */
  STAGE_BACKGROUND,
  STAGE_THERMODYNAMICS,
  STAGE_PERTURBATIONS,
  STAGE_PRIMORDIAL,
  STAGE_SPECTRA,
  STAGE_NONLINEAR,
  STAGE_ANGLE_MODES,
  STAGE_ANISOTROPY,
  STAGE_VELOCITIES,
  STAGE_TRANSFER,   /* the CMB stages exist only with output tCl, pCl or lCl */
  STAGE_HARMONIC,
  STAGE_LENSING,
  STAGE_DONE,
};

struct cosmology {
  struct ini *ini; /* the input it was read from (not owned), for `write parameters` */
  struct output_options op;
  struct background ba;
  struct thermodynamics th;
  struct perturbations pt;
  struct perturbations pt_t; /* the tensor modes (modes = t): a copy of pt's input with tensor = 1 */
  struct primordial pm;
  struct spectra sp;
  struct gw_spectrum gw; /* output = gw: the waves the scalar modes source */
  struct nonlinear nl;
  struct angle_modes am; /* modes at the angles the stages below need beyond gamma_k */
  struct anisotropy an;
  struct velocities vel;
  struct cl_options co;
  struct transfer tr;
  struct harmonic hr;
  struct tensor_cl tc; /* the tensor C_l, summed into hr */
  struct gw_cl gwc;    /* gw_cl: the sourced waves' C_l (summed into hr and cla with t in modes) */
  struct lensing le;
  struct cl_angles cla; /* with a vector field: per-angle spectra; hr and le hold the isotropic part */
  struct shear_quadrupole sq; /* the CMB quadrupole of the background shear (a vector field's) */
  struct epoch_derivative ed; /* d P / d ln a_* (vf_dpk_dlna_star) */
  enum cosmology_stage stage;
};

/* Reads every stage's keys from ini, checks them, and fails on keys never read. */
int cosmology_read(struct cosmology *c, struct ini *ini, const char *first_file, vf_err *err);
/* Checks that the requested output files can be written (before any work). */
int cosmology_check_outputs(struct cosmology *c, struct ini *ini, vf_err *err);
/* Between read and compute: 1 shows the progress of the modes on stderr whatever the verbosity (a
 * counter on a terminal, one line per 10 % elsewhere); 0 leaves it to perturbations_verbose. */
void cosmology_set_progress(struct cosmology *c, int progress);
int cosmology_compute(struct cosmology *c, vf_err *err);
int cosmology_write(struct cosmology *c, vf_err *err);
/* Derived parameters of a computed cosmology (age, z_star, sigma8, ...), by name (include/derived.h). */
int cosmology_derived(const struct cosmology *c, struct derived_list *d);

void cosmology_free(struct cosmology *c);

#endif
