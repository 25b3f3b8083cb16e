# C declarations of the vfclass library used by classy.pyx. Only the fields and functions the
# wrapper touches are declared; Cython compiles against the real headers, so their layout may grow.

cdef extern from "error.h":
    enum:
        VF_OK
        VF_ERR
    ctypedef struct vf_err:
        char *msg
        size_t len
    void vf_err_clear(vf_err *err)

cdef extern from "parser.h":
    struct ini:
        int n
    void ini_init(ini *ini)
    void ini_free(ini *ini)
    int ini_set(ini *ini, const char *key, const char *value, const char *file, int line,
                vf_err *err)

cdef extern from "species.h":
    enum species_kind:
        SPECIES_RADIATION
        SPECIES_MATTER
        SPECIES_OTHER
    struct species_type:
        const char *name
        int kind

cdef extern from "background.h":
    enum:
        BG_MAX_SPECIES
    struct bg_point:
        double loga, a, z, tau, t, H, conf_H, rs, D, f, Omega_r, Omega_m
        double rho_tot, p_tot
        double rho[12]
    struct background:
        double h, H0, T_cmb, Omega0_k, K
        int sgnK
        int n_species
        const species_type *type[12]
        double Omega0[12]
        int n
        double *loga
        double age_Gyr, conformal_age, Omega0_m, Omega0_r
    int background_at_z(const background *ba, double z, bg_point *out, vf_err *err)
    double background_sinn(const background *ba, double chi)
    int background_write(const background *ba, const char *path, int headers, vf_err *err)

cdef extern from "input.h":
    struct output_options:
        char *root
        int headers

cdef extern from "thermodynamics.h":
    struct thermodynamics:
        double YHe, z_reio, tau_reio
        double z_star, tau_star, rs_star, z_drag, tau_drag, rs_drag, ra_star
    struct thermo_point:
        double exp_m_kappa
    int thermodynamics_at_z(const thermodynamics *th, double z, thermo_point *out, vf_err *err)
    int thermodynamics_write(const thermodynamics *th, const background *ba, const char *path,
                             int headers, vf_err *err)

cdef extern from "perturbations.h":
    enum:
        PT_OUT_MPK
        PT_OUT_MTK
        PT_OUT_VTK
        PT_OUT_TCL
        PT_OUT_PCL
        PT_OUT_LCL
    struct pt_history:
        double k
        int index_angle
        int n_col, n_rows
        double *row
        char (*col_name)[32]
    struct pt_sample_layout:
        int n
        int delta[12]
        int theta[12]
        int delta_m, theta_m, delta_tot, theta_tot, phi, psi
    struct perturbations:
        int output
        int n_z_pk
        double z_pk[50]
        double z_max_pk, k_max_pk
        int n_comp
        int n_k_output
        double k_output[30]
        int n_angles
        double gamma_k[64]
        pt_sample_layout sl
        int has_modes
        int n_k
        double *k
        int n_z
        double *z
        double *samples
        int n_history
        pt_history *history
        int n_tau_src
        double *tau_src
        double *src_exp_m_kappa
        double *sources
    double perturbations_sample(const perturbations *pt, int ia, int ik, int iz, int j)
    enum:
        PT_SRC_T0, PT_SRC_PHI_PLUS_PSI, PT_SRC_T1, PT_SRC_PI, PT_N_SRC
    double perturbations_source(const perturbations *pt, int ia, int ik, int it, int j)

cdef extern from "primordial.h":
    struct primordial:
        double A_s, n_s, alpha_s, k_pivot
    double primordial_spectrum(const primordial *pm, double k)

cdef extern from "spectra.h":
    struct spectra:
        double h
        int n_k, n_z, n_angles
        double *ln_k
        double *ln_1pz
        double *ln_pk
        double *sigma8
        int has_cb
        double *ln_pk_cb
        double *sigma8_cb
    int spectra_pk_at(const spectra *sp, double k, double z, int ia, double *pk, vf_err *err) nogil
    int spectra_pk_cb_at(const spectra *sp, double k, double z, int ia, double *pk, vf_err *err) nogil
    int spectra_sigma_cb(const spectra *sp, double R, double z, int ia, double *sigma, vf_err *err)
    int spectra_sigma(const spectra *sp, double R, double z, int ia, double *sigma, vf_err *err)

cdef extern from "nonlinear.h":
    enum nl_method:
        NL_NONE, NL_HALOFIT, NL_HMCODE
    struct nonlinear:
        int method
        int n_k, n_z, n_angles, has_cb, n_computed
        double *ln_k
        double *ln_1pz
        double *ln_ratio
        double *ln_ratio_cb
        double *k_nl
        char note[1024]
    int nonlinear_pk_at(const nonlinear *nl, double k, double z, int ia, double *pk, vf_err *err) nogil
    int nonlinear_pk_cb_at(const nonlinear *nl, double k, double z, int ia, double *pk, vf_err *err) nogil
    int nonlinear_k_nl_at(const nonlinear *nl, double z, int ia, double *k_nl, vf_err *err)

cdef extern from "harmonic.h":
    enum:
        CL_TT, CL_EE, CL_TE, CL_BB, CL_PP, CL_TP, CL_EP, CL_N
    struct harmonic:
        int l_max
        int has[7]
        double *cl[7]

cdef extern from "lensing.h":
    struct lensing:
        int l_max
        double *tt
        double *ee
        double *te
        double *bb

cdef extern from "cl_output.h":
    struct cl_options:
        int lensing

cdef extern from "cl_anisotropy.h":
    struct cl_anisotropy:
        int l_max
        int has[9]
        double *A[9][3][4]

cdef extern from "cl_angles.h":
    struct cl_angles:
        int active
        int couplings
        cl_anisotropy an
        harmonic hr[64]
        lensing le[64]

cdef extern from "epoch_derivative.h":
    struct epoch_derivative:
        int wanted
        int n_k
        int n_angles
        double *k
        double *pk
        double *dpk

cdef extern from "spectra_gw.h":
    struct gw_spectrum:
        int n_k
        int n_angles
        double gamma_k[64]
        double *k
        double *f_hz
        double *omega
        double *omega_iso
        double *h_c
        double omega_A_max
        int unreliable
        double k_oscillating
    enum:
        GW_NOTE_SIZE
    void spectra_gw_note(const gw_spectrum *gw, char *buf, size_t size)

cdef extern from "tensor_cl.h":
    struct tensor_cl:
        int l_max
        double *cl[7]

cdef extern from "gw_cl.h":
    struct gw_cl:
        int n_angles
        double gamma_k[64]
        tensor_cl angle[64]
        tensor_cl iso

cdef extern from "cosmology.h":
    struct cosmology:
        gw_spectrum gw
        gw_cl gwc
        epoch_derivative ed
        cl_angles cla
        cl_options co
        harmonic hr
        lensing le
        output_options op
        background ba
        thermodynamics th
        perturbations pt
        primordial pm
        spectra sp
        nonlinear nl
        int stage
    int cosmology_read(cosmology *c, ini *ini, const char *first_file, vf_err *err)
    void cosmology_set_progress(cosmology *c, int progress)
    int cosmology_compute(cosmology *c, vf_err *err) nogil
    enum:
        DERIVED_MAX
    struct derived_list:
        int n
        char name[128][48]
        char unit[128][16]
        double value[128]
    int cosmology_derived(const cosmology *c, derived_list *d)
    void cosmology_free(cosmology *c)
