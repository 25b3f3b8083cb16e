# cython: language_level=3, boundscheck=False, wraparound=False
"""classy: the Python interface of vfclass, with the methods of CLASS's classy.

    from classy import Class
    cosmo = Class()
    cosmo.set({'h': 0.67, 'omega_cdm': 0.0, 'Omega_vf': 0.26, 'm_vf': 1e-22,
               'gamma_k': [0, 1.5708], 'output': 'mPk', 'P_k_max_1/Mpc': 1.0})
    cosmo.compute()
    cosmo.Hubble(0.5), cosmo.angular_distance(1.0), cosmo.get_background()['H [1/Mpc]']
    cosmo.pk(0.1, 0.0, gamma_k=1.5708), cosmo.sigma8()
    cosmo.struct_cleanup()

Units are classy's: k in 1/Mpc, P in Mpc^3, H in 1/Mpc, distances in Mpc, ages in Gyr.
Every value comes from the same C code as ./class (no global state: several Class objects
can live in one process, and compute() releases the GIL).
"""

cimport cvfclass as C
from libc.math cimport exp, expm1, log
from libc.stdlib cimport calloc, free

import numbers
import os
from collections import namedtuple
import tempfile

import numpy as np

from classfile import column_titles  # python/classfile.py, beside this module

# Cobaya's classy theory refuses a classy older than CLASS v3.3.3 (packaging.version.parse). This
# module implements the classy interface of CLASS v3.3.4, whose outputs are our references: the
# public version is that one, with vfclass's own release as the local label (PEP 440, "+...").
VFCLASS_VERSION = "0.2.0"
__version__ = "3.3.4+vfclass." + VFCLASS_VERSION

# The name of the "file" the parameters come from, in error messages: "<python>:LINE: key ..."
# where LINE is the parameter's position in the order set() received it.
cdef const char *_SOURCE = b"<python>"


class CosmoError(Exception):
    """Any error from vfclass."""


class CosmoSevereError(CosmoError):
    """Bad input: the message is the one the command line prints for the same ini file."""


class CosmoComputationError(CosmoError):
    """A computation that failed (no convergence, NaN, ...): the message carries the C error trail."""


class CallableFloat(float):
    """A number that is also a method: classy's properties (cosmo.h) work as calls (cosmo.h())."""

    def __call__(self):
        return self


class AngleFloat(float):
    """The value for the first angle of gamma_k, callable for any angle: cosmo.sigma8,
    cosmo.sigma8(), cosmo.sigma8(gamma_k=1.5708)."""

    def __new__(cls, of_angle):
        value = float.__new__(cls, of_angle(None))
        value._of_angle = of_angle
        return value

    def __call__(self, gamma_k=None):
        return self if gamma_k is None else self._of_angle(gamma_k)


def format_value(value):
    """The ini-file text of a Python value: numbers exactly (shortest round-trip form), strings as
    they are, booleans as yes/no, lists, tuples and arrays as comma-separated lists."""
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, str):
        return value
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    if isinstance(value, (list, tuple, np.ndarray)):
        return ", ".join(format_value(v) for v in np.asarray(value, dtype=object).ravel())
    return str(value)


def read_table(path):
    """A CLASS-format output file as a dict of numpy arrays keyed by its column names (the last
    header line, written `N:name`: classfile.column_titles). Returns {} for a file without rows."""
    names = column_titles(path)
    data = np.loadtxt(path, comments="#", ndmin=2)
    if names is None:
        names = [str(i) for i in range(data.shape[1])]
    if data.size == 0:
        return {name: np.zeros(0) for name in names}
    if data.shape[1] != len(names):
        raise CosmoSevereError("%s: %d columns but %d names" % (path, data.shape[1], len(names)))
    return {name: np.ascontiguousarray(data[:, i]) for i, name in enumerate(names)}


# the thermodynamics numbers get_current_derived_parameters reads, as Python values
_Thermo = namedtuple("_Thermo", "YHe tau_reio z_reio z_star tau_star rs_star ra_star z_drag tau_drag rs_drag")


cdef str _message(C.vf_err *err):
    return (<bytes>err.msg[:err.len]).decode("utf-8", "replace")


cdef class Class:
    """One cosmology. set() the ini keys, compute(), ask, struct_cleanup()."""
    cdef C.cosmology *c
    cdef C.ini *ini
    cdef int allocated      # c and ini hold a read (maybe computed) cosmology
    cdef public object _pars
    cdef public bint computed
    cdef object _computed_pars

    def __cinit__(self, default=False):
        self.c = <C.cosmology *>calloc(1, sizeof(C.cosmology))
        self.ini = <C.ini *>calloc(1, sizeof(C.ini))
        if self.c == NULL or self.ini == NULL:
            raise MemoryError()
        self.allocated = 0
        self._pars = {}
        self.computed = False
        self._computed_pars = None

    def __dealloc__(self):
        self._free()
        free(self.c)
        free(self.ini)

    cdef void _free(self):
        if self.allocated:
            C.cosmology_free(self.c)
            C.ini_free(self.ini)
            self.allocated = 0
        self.computed = False

    # -- parameters -------------------------------------------------------------------------------

    def set(self, *pars, **kars):
        """Sets ini keys from a dict and/or keyword arguments (numbers, strings, lists)."""
        if len(pars) == 1:
            if not hasattr(pars[0], "items"):
                raise CosmoSevereError("set() takes a dict of parameters, got %r" % (pars[0],))
            self._pars.update(pars[0])
        elif len(pars) > 1:
            raise CosmoSevereError("set() takes one dict of parameters and/or keyword arguments")
        self._pars.update(kars)
        self.computed = False
        return True

    def pars(self):
        """The parameters set so far (a copy)."""
        return dict(self._pars)

    def empty(self):
        """Forgets every parameter (the computed structures stay until struct_cleanup)."""
        self._pars = {}
        self.computed = False

    def ini_text(self):
        """The parameters as the ini file the command line would read (one key per line, in the
        order they were set: error messages name these lines)."""
        return "".join("%s = %s\n" % (k, format_value(v)) for k, v in self._pars.items())

    # -- computation ------------------------------------------------------------------------------

    def compute(self, level=None, progress=False):
        """Reads the parameters (CosmoSevereError for bad input, with the command line's message)
        and computes the cosmology (CosmoComputationError with the C error trail if it fails).
        `level` is accepted for compatibility with classy and ignored: everything is computed.
        `progress=True` shows the progress of the modes on stderr (a counter on a terminal, one
        line per 10 % of the work otherwise)."""
        cdef C.vf_err err
        cdef int status
        if self.computed and self._computed_pars == self._pars:
            return
        self._free()
        C.vf_err_clear(&err)
        C.ini_init(self.ini)
        self.allocated = 1
        line = 0
        for key, value in self._pars.items():
            line += 1
            k = str(key).encode()
            v = format_value(value).encode()
            if C.ini_set(self.ini, k, v, _SOURCE, line, &err) != C.VF_OK:
                msg = _message(&err)
                self._free()
                raise CosmoSevereError(msg)
        if C.cosmology_read(self.c, self.ini, NULL, &err) != C.VF_OK:
            msg = _message(&err)
            self._free()
            raise CosmoSevereError(msg)
        C.cosmology_set_progress(self.c, 1 if progress else 0)
        with nogil:
            status = C.cosmology_compute(self.c, &err)
        if status != C.VF_OK:
            msg = _message(&err)
            self._free()
            raise CosmoComputationError(msg)
        self.computed = True
        self._computed_pars = dict(self._pars)

    def struct_cleanup(self):
        """Frees the computed structures (the parameters stay)."""
        self._free()

    cdef void _check(self) except *:
        if not self.computed:
            raise CosmoSevereError("call compute() first")

    # -- background -------------------------------------------------------------------------------

    cdef C.bg_point _at_z(self, double z) except *:
        cdef C.vf_err err
        cdef C.bg_point pt
        self._check()
        C.vf_err_clear(&err)
        if C.background_at_z(&self.c.ba, z, &pt, &err) != C.VF_OK:
            raise CosmoSevereError(_message(&err))
        return pt

    # which: 0 H, 1 D_A, 2 D_L, 3 chi, 4 D, 5 f, 6 tau, 7 r_s, 8 Omega_m(z), 9 the abundance at z of
    # the species in `species` (rho / rho_crit, rho_crit = H^2 as in the background file)
    def _map_z(self, z, int which, species=()):
        cdef C.bg_point pt
        cdef double chi, rho
        zs = np.asarray(z, dtype=float)
        out = np.empty(zs.shape)
        flat_in = zs.ravel()
        flat_out = out.reshape(-1)
        for i in range(flat_in.shape[0]):
            pt = self._at_z(flat_in[i])
            chi = self.c.ba.conformal_age - pt.tau
            if which == 0:
                flat_out[i] = pt.H
            elif which == 1:
                flat_out[i] = C.background_sinn(&self.c.ba, chi) * pt.a
            elif which == 2:
                flat_out[i] = C.background_sinn(&self.c.ba, chi) / pt.a
            elif which == 3:
                flat_out[i] = chi
            elif which == 4:
                flat_out[i] = pt.D
            elif which == 5:
                flat_out[i] = pt.f
            elif which == 6:
                flat_out[i] = pt.tau
            elif which == 7:
                flat_out[i] = pt.rs
            elif which == 8:
                flat_out[i] = pt.Omega_m
            elif which == 9:
                rho = 0.
                for s in species:
                    rho += pt.rho[s]
                flat_out[i] = rho / (pt.H * pt.H)
        if zs.ndim == 0:
            return float(out)
        return out

    def Hubble(self, z):
        """H(z) in 1/Mpc (z a number or an array)."""
        return self._map_z(z, 0)

    def angular_distance(self, z):
        """Angular diameter distance in Mpc."""
        return self._map_z(z, 1)

    def angular_distance_from_to(self, z1, z2):
        """Angular diameter distance in Mpc of an object at z2 seen from z1: sinn of the conformal
        distance between them over 1 + z2 (CLASS's); 0 when z1 >= z2, as in classy."""
        if z1 >= z2:
            return 0.
        self._check()
        return C.background_sinn(&self.c.ba, self._map_z(z2, 3) - self._map_z(z1, 3)) / (1. + z2)

    def luminosity_distance(self, z):
        """Luminosity distance in Mpc."""
        return self._map_z(z, 2)

    def comoving_distance(self, z):
        """Comoving distance in Mpc."""
        return self._map_z(z, 3)

    def z_of_r(self, z):
        """classy's (misnamed) r(z): the comoving distance r in Mpc and dz/dr = H in 1/Mpc at
        redshift z; a pair of numbers for a number, of arrays for an array."""
        r, dzdr = self._map_z(np.atleast_1d(z), 3), self._map_z(np.atleast_1d(z), 0)
        return (float(r[0]), float(dzdr[0])) if np.isscalar(z) else (r, dzdr)

    def scale_independent_growth_factor(self, z):
        """Growth factor D(z), D = 1 today."""
        return self._map_z(z, 4)

    def scale_independent_growth_factor_f(self, z):
        """Growth rate f = dlnD/dlna."""
        return self._map_z(z, 5)

    def tau_of_z(self, z):
        """Conformal time in Mpc."""
        return self._map_z(z, 6)

    def rs_of_z(self, z):
        """Comoving sound horizon of the photon-baryon fluid in Mpc."""
        return self._map_z(z, 7)

    def _species_indices(self, name):
        """The species called `name`, or `name` and a number or index ("ncdm1", "ncdm[0]")."""
        self._check()
        names = [self.c.ba.type[s].name.decode() for s in range(self.c.ba.n_species)]
        return [s for s, n in enumerate(names)
                if n == name or (n.startswith(name) and not n[len(name)].isalpha())]

    def Om_m(self, z):
        """Omega_m(z): every species of kind matter (baryons, CDM, the fields) over rho_crit(z)."""
        return self._map_z(z, 8)

    def Om_b(self, z):
        """Omega_b(z) = rho_b(z) / rho_crit(z)."""
        return self._map_z(z, 9, self._species_indices("b"))

    def Om_cdm(self, z):
        """Omega_cdm(z) = rho_cdm(z) / rho_crit(z) (0 without CDM, e.g. when the field is the DM)."""
        return self._map_z(z, 9, self._species_indices("cdm"))

    def Om_ncdm(self, z):
        """Omega_ncdm(z) of the massive neutrinos (0: this run has none)."""
        return self._map_z(z, 9, self._species_indices("ncdm"))

    # classy's properties: numbers that also work as calls (cosmo.h and cosmo.h())

    @property
    def h(self):
        self._check()
        return CallableFloat(self.c.ba.h)

    @property
    def H0(self):
        """H0 in km/s/Mpc."""
        self._check()
        return CallableFloat(100. * self.c.ba.h)

    @property
    def Omega_m(self):
        """Matter abundance today (every species of kind matter: baryons, CDM, the fields)."""
        self._check()
        return CallableFloat(self.c.ba.Omega0_m)

    def Omega0_m(self):
        return self.Omega_m

    @property
    def Omega_r(self):
        self._check()
        return CallableFloat(self.c.ba.Omega0_r)

    def _Omega0(self, prefix):
        return CallableFloat(sum(self.c.ba.Omega0[s] for s in self._species_indices(prefix)))

    @property
    def Omega_b(self):
        return self._Omega0("b")

    @property
    def omega_b(self):
        return CallableFloat(self._Omega0("b") * self.c.ba.h ** 2)

    @property
    def Omega_g(self):
        return self._Omega0("g")

    @property
    def Omega_Lambda(self):
        return self._Omega0("lambda")

    @property
    def Omega_cdm(self):
        return self._Omega0("cdm")

    @property
    def Omega_fld(self):
        """The dark-energy fluid's abundance today (0: no fluid); callable, as classy's method."""
        return self._Omega0("fld")

    def Omega0_cdm(self):
        return self.Omega_cdm

    @property
    def Omega_nu(self):
        """Massive neutrinos' abundance today (0: this run has none)."""
        return self._Omega0("ncdm")

    @property
    def Omega_k(self):
        """The curvature's abundance today, Omega_k = -K / H0^2 (the input)."""
        self._check()
        return CallableFloat(self.c.ba.Omega0_k)

    @property
    def Neff(self):
        """Effective number of neutrinos at early times (massless and massive ones while relativistic),
        in units of one neutrino species, 7/8 (4/11)^(4/3) of the photons' density."""
        return CallableFloat(self._derived_value("Neff", 0.))

    def _derived_value(self, name, absent):
        """A derived parameter of the C side (cosmology_derived), or `absent` when the run has none."""
        cdef C.derived_list d
        self._check()
        if C.cosmology_derived(self.c, &d) != 0:
            raise CosmoSevereError("more derived parameters than DERIVED_MAX (include/derived.h)")
        for i in range(d.n):
            if d.name[i].decode() == name:
                return d.value[i]
        return absent

    @property
    def n_s(self):
        self._check()
        return CallableFloat(self.c.pm.n_s)

    def A_s(self):
        self._check()
        return self.c.pm.A_s

    def _cl_lmax(self, lmax, int top, nofail, what):
        if lmax is None or lmax == -1:
            return top
        lmax = int(lmax)
        if lmax > top:
            if nofail:
                return top
            raise CosmoSevereError("%s: lmax = %d is beyond the computed l_max = %d (set l_max_scalars)" % (what, lmax, top))
        if lmax < 2:
            raise CosmoSevereError("%s: lmax = %d is below 2" % (what, lmax))
        return lmax

    cdef int _cl_source(self, gamma_k, const C.harmonic **hr, const C.lensing **le) except -1:
        """The spectra of gamma_k (a vector field's per-angle spectra), or the run's own (None)."""
        cdef int ia
        if gamma_k is None:
            hr[0] = &self.c.hr
            le[0] = &self.c.le
            return 0
        if not self.c.cla.active:
            raise CosmoSevereError("gamma_k = %r: per-angle C_l exist only in runs with a vector field "
                                   "(or cl_modulation_g_star)" % (gamma_k,))
        ia = self._angle(gamma_k)
        hr[0] = &self.c.cla.hr[ia]
        le[0] = &self.c.cla.le[ia]
        return 0

    def raw_cl(self, lmax=-1, nofail=False, gamma_k=None):
        """Unlensed C_l (not l(l+1)C_l/2pi) as classy returns them: a dict of numpy arrays indexed by l
        from 0 ('ell', and those of tt, ee, te, bb, pp, tp, ep that were computed; 0 at l = 0, 1).
        With a vector field: the statistically isotropic part, or with gamma_k (radians, one of the
        run's angles) the spectra if every mode had that angle."""
        self._check()
        if not (self.c.pt.output & (C.PT_OUT_TCL | C.PT_OUT_PCL | C.PT_OUT_LCL)):
            raise CosmoSevereError("raw_cl: no C_l computed (output = tCl, pCl or lCl)")
        cdef const C.harmonic *hr
        cdef const C.lensing *le
        self._cl_source(gamma_k, &hr, &le)
        cdef int top = self._cl_lmax(lmax, hr.l_max, nofail, "raw_cl")
        cdef int i, l
        names = ("tt", "ee", "te", "bb", "pp", "tp", "ep")
        out = {"ell": np.arange(top + 1)}
        for i in range(7):
            if hr.has[i]:
                out[names[i]] = np.array([hr.cl[i][l] for l in range(top + 1)])
        return out

    def lensed_cl(self, lmax=-1, nofail=False, gamma_k=None):
        """Lensed C_l as classy returns them (tt, ee, te, bb lensed; pp, tp, ep as in raw_cl), numpy arrays
        indexed by l from 0; gamma_k as in raw_cl."""
        self._check()
        if not self.c.co.lensing:
            raise CosmoSevereError("lensed_cl: no lensed C_l computed (lensing = yes with lCl)")
        cdef const C.harmonic *hr
        cdef const C.lensing *le
        self._cl_source(gamma_k, &hr, &le)
        cdef int top = self._cl_lmax(lmax, le.l_max, nofail, "lensed_cl")
        cdef int l
        out = self.raw_cl(top, gamma_k=gamma_k)
        if "tt" in out:
            out["tt"] = np.array([le.tt[l] for l in range(top + 1)])
        if "ee" in out:
            out["ee"] = np.array([le.ee[l] for l in range(top + 1)])
        if "bb" in out:
            out["bb"] = np.array([le.bb[l] for l in range(top + 1)])
        if "te" in out:
            out["te"] = np.array([le.te[l] for l in range(top + 1)])
        return out

    def cl_anisotropy(self, lmax=-1, nofail=False):
        """The statistically anisotropic part of the unlensed CMB in the frame of the field's direction:
        bipolar spherical harmonic coefficients A^L0_{l,l+dl} (Hajian & Souradeep's convention,
        <a_lm a*_l'm'> = sum_L A^L0_ll' (-1)^m' C^L0_{l m l' -m'}; A^00_ll = (-1)^l sqrt(2l+1) C_l;
        dimensionless like raw_cl). A dict: 'ell' (numpy arange(lmax + 1)), and for each pair computed
        among tt, ee, pp, te, et, tp, pt, ep, pe (X at l, Y at l + dl; p the lensing potential) a dict
        keyed by (L, dl), L = 0, 2, 4, 6, dl = 0, 2, 4 <= L, of numpy arrays indexed by l (0 where l < 2 or
        l + dl > lmax). Runs with a vector field (or cl_modulation_g_star) and C_l; doc/cmb.md and
        include/anisotropic/cl_anisotropy.h give the formulas."""
        self._check()
        if not self.c.cla.active:
            raise CosmoSevereError("cl_anisotropy: computed only in C_l runs with a vector field (or cl_modulation_g_star)")
        if not self.c.cla.couplings:
            raise CosmoSevereError("cl_anisotropy: this run was asked for without them (cl_anisotropy = no)")
        cdef const C.cl_anisotropy *an = &self.c.cla.an
        cdef int top = self._cl_lmax(lmax, an.l_max, nofail, "cl_anisotropy")
        cdef int p, iL, d, l
        names = ("tt", "ee", "pp", "te", "et", "tp", "pt", "ep", "pe")
        out = {"ell": np.arange(top + 1)}
        for p in range(9):
            if not an.has[p]:
                continue
            pair = {}
            for iL in range(4):
                for d in range(min(iL, 2) + 1):
                    a = np.zeros(top + 1)
                    for l in range(2, top - 2 * d + 1):
                        a[l] = an.A[p][d][iL][l]
                    pair[(2 * iL, 2 * d)] = a
            out[names[p]] = pair
        return out

    def get_sources(self):
        """The line-of-sight sources as classy returns them: (sources, k, tau), sources a dict of
        arrays [index_k, index_tau] on the modes' k (1/Mpc) and the source times (Mpc), for the first
        angle. In the decomposition of the transfer stage (doc/cmb.md, include/cmb/transfer.h): 't0', 't1',
        't2' multiply j_l, j_l' and (3 j_l'' + j_l)/2: t0 = g (delta_g^N/4 + psi) + e^-kappa (phi + psi)'
        (the derivative by second-order differences here; the transfer stage splines it), t1 =
        g theta_b^N / k, t2 = g Pi / 8; 'p' = (3/16) g Pi multiplies sqrt((l+2)!/(l-2)!) j_l/x^2;
        'phi_plus_psi' is phi + psi, Newtonian gauge."""
        self._check()
        cdef const C.perturbations *pt = &self.c.pt
        if pt.n_tau_src == 0:
            raise CosmoSevereError("get_sources: no sources were computed (output = tCl, pCl or lCl)")
        if pt.n_comp > 1:
            raise CosmoSevereError("get_sources: the sources of one initial state, not of a partly correlated "
                                   "isocurvature mode (|c_ad_vfi| < 1)")
        cdef int ik, it
        k = np.array([pt.k[ik] for ik in range(pt.n_k)])
        tau = np.array([pt.tau_src[it] for it in range(pt.n_tau_src)])
        emk = np.array([pt.src_exp_m_kappa[it] for it in range(pt.n_tau_src)])
        get = lambda j: np.array([[C.perturbations_source(pt, 0, ik, it, j) for it in range(pt.n_tau_src)]
                                  for ik in range(pt.n_k)])
        pp, pi = get(C.PT_SRC_PHI_PLUS_PSI), get(C.PT_SRC_PI)
        sources = {"t0": get(C.PT_SRC_T0) + emk[None, :] * np.gradient(pp, tau, axis=1),
                   "t1": get(C.PT_SRC_T1), "t2": pi / 8., "p": 3. / 16. * pi, "phi_plus_psi": pp}
        return sources, k, tau

    def T_cmb(self):
        self._check()
        return self.c.ba.T_cmb

    @property
    def age(self):
        """Age of the universe in Gyr."""
        self._check()
        return CallableFloat(self.c.ba.age_Gyr)

    def conformal_age(self):
        """Conformal age in Mpc."""
        self._check()
        return self.c.ba.conformal_age

    def species(self):
        """Names and abundances today of the species of this run."""
        self._check()
        return {self.c.ba.type[s].name.decode(): self.c.ba.Omega0[s] for s in range(self.c.ba.n_species)}

    def get_background(self):
        """The background table: a dict of numpy arrays with the column names of background.dat."""
        self._check()
        return self._capture(0)

    def get_thermodynamics(self):
        """The thermodynamics table: a dict of numpy arrays with the column names of
        thermodynamics.dat (today first)."""
        self._check()
        return self._capture(1)

    # Tables are produced by the same writers as the output files, so names and values are
    # exactly those of ./class's files.
    def _capture(self, int which):
        cdef C.vf_err err
        cdef int status = C.VF_OK
        fd, path = tempfile.mkstemp(prefix="classy_", suffix=".dat")
        os.close(fd)
        try:
            bpath = path.encode()
            C.vf_err_clear(&err)
            if which == 0:
                status = C.background_write(&self.c.ba, bpath, 1, &err)
            elif which == 1:
                status = C.thermodynamics_write(&self.c.th, &self.c.ba, bpath, 1, &err)
            if status != C.VF_OK:
                raise CosmoComputationError(_message(&err))
            return read_table(path)
        finally:
            os.remove(path)

    # -- thermodynamics --------------------------------------------------------------------------

    @property
    def z_reio(self):
        self._check()
        return CallableFloat(self.c.th.z_reio)

    @property
    def tau_reio(self):
        self._check()
        return CallableFloat(self.c.th.tau_reio)

    def z_rec(self):
        """Redshift of the maximum of the visibility function (CLASS's z_rec)."""
        self._check()
        return self.c.th.z_star

    def rs_rec(self):
        self._check()
        return self.c.th.rs_star

    def z_drag(self):
        self._check()
        return self.c.th.z_drag

    @property
    def rs_drag(self):
        """Comoving sound horizon at the baryon drag epoch, Mpc."""
        self._check()
        return CallableFloat(self.c.th.rs_drag)

    @property
    def theta_s_100(self):
        """100 theta_s = 100 r_s(z_rec) / D_M(z_rec), z_rec the maximum of the visibility."""
        self._check()
        return CallableFloat(100. * self.c.th.rs_star / self.c.th.ra_star)

    cdef double _exp_m_kappa(self, double z) except? -1:
        cdef C.vf_err err
        cdef C.thermo_point tp
        C.vf_err_clear(&err)
        if C.thermodynamics_at_z(&self.c.th, z, &tp, &err) != C.VF_OK:
            raise CosmoSevereError(_message(&err))
        return tp.exp_m_kappa

    def z_star(self):
        """CLASS's z_star: the redshift of photon decoupling, where the optical depth from today
        is 1 (bisection on e^-kappa, which falls with z, to 1e-13 relative)."""
        cdef double lo, hi, mid
        self._check()
        lo, hi = 0.5 * self.c.th.z_star, 2. * self.c.th.z_star
        if not (self._exp_m_kappa(lo) > exp(-1.) > self._exp_m_kappa(hi)):
            raise CosmoComputationError("z_star: the optical depth does not cross 1 between z = %g and %g"
                                        % (lo, hi))
        while hi - lo > 1e-13 * hi:
            mid = 0.5 * (lo + hi)
            if self._exp_m_kappa(mid) > exp(-1.):
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)

    def _at_star(self):
        """z_star and, there, tau, r_s and r_a = (1 + z) d_A (theta_star = r_s / r_a, as CLASS)."""
        z = self.z_star()
        return z, self._map_z(z, 6), self._map_z(z, 7), self._map_z(z, 1) * (1. + z)

    # -- perturbations and spectra ----------------------------------------------------------------

    def gamma_k(self):
        """The angles (radians) of this run, in the order of the 'gamma_k' list."""
        self._check()
        return np.array([self.c.pt.gamma_k[i] for i in range(self.c.pt.n_angles)])

    cdef int _angle(self, gamma_k) except -1:
        """Index of the requested angle gamma_k (None: the first one)."""
        cdef int i
        if gamma_k is None:
            return 0
        g = float(gamma_k)
        for i in range(self.c.pt.n_angles):
            if abs(self.c.pt.gamma_k[i] - g) <= 1e-10 * max(1.0, abs(g)):
                return i
        raise CosmoSevereError("gamma_k = %r was not computed: this run has gamma_k = %s (add it to the "
                               "'gamma_k' list)" % (gamma_k, ", ".join("%.10g" % x for x in self.gamma_k())))

    cdef int _need_pk(self) except -1:
        self._check()
        if not (self.c.pt.output & C.PT_OUT_MPK) or self.c.sp.n_k == 0:
            raise CosmoSevereError("no matter power spectrum was computed: add 'mPk' to 'output'")
        return 0

    def _pk_grid(self, k, z, gamma_k, int cb, int nonlinear=0):
        """P(k, z) (cb: of the clustering species; nonlinear: the non-linear stage's) on k and z
        broadcast together, in Mpc^3."""
        cdef C.vf_err err
        cdef double value
        cdef Py_ssize_t i
        cdef int ia, status
        self._need_pk()
        ia = self._angle(gamma_k)
        ks, zs = np.broadcast_arrays(np.asarray(k, dtype=float), np.asarray(z, dtype=float))
        cdef const double[::1] kf = np.ascontiguousarray(ks, dtype=float).ravel()
        cdef const double[::1] zf = np.ascontiguousarray(zs, dtype=float).ravel()
        out = np.empty(kf.shape[0])
        cdef double[::1] of = out
        C.vf_err_clear(&err)
        for i in range(kf.shape[0]):
            if nonlinear and cb:
                status = C.nonlinear_pk_cb_at(&self.c.nl, kf[i], zf[i], ia, &value, &err)
            elif nonlinear:
                status = C.nonlinear_pk_at(&self.c.nl, kf[i], zf[i], ia, &value, &err)
            elif cb:
                status = C.spectra_pk_cb_at(&self.c.sp, kf[i], zf[i], ia, &value, &err)
            else:
                status = C.spectra_pk_at(&self.c.sp, kf[i], zf[i], ia, &value, &err)
            if status != C.VF_OK:
                raise CosmoSevereError(_message(&err))
            of[i] = value
        if ks.ndim == 0:
            return float(out[0])
        return out.reshape(ks.shape)

    cdef int _has_nl(self):
        return self.c.nl.method != C.NL_NONE

    def pk(self, k, z, gamma_k=None):
        """The matter power spectrum P(k, gamma_k, z) in Mpc^3, k in 1/Mpc (numbers or arrays,
        broadcast together), gamma_k in radians (default: the first angle of the run). As classy:
        the non-linear spectrum when 'non_linear' is set, the linear one otherwise."""
        return self._pk_grid(k, z, gamma_k, 0, self._has_nl())

    def pk_dlna_star(self):
        """d P / d ln a_* of a vector-field run with vf_dpk_dlna_star = yes (one run; doc/vfdm-physics.md): the
        modes' k (1/Mpc), P and dP/dlna* (Mpc^3) at z_pk[0], arrays [gamma_k index, k]."""
        if self.c.stage == 0 or not self.c.ed.wanted:
            raise CosmoSevereError("pk_dlna_star: set vf_dpk_dlna_star = yes (with a vector field and output mPk)")
        n, na = self.c.ed.n_k, self.c.ed.n_angles
        k = np.array([self.c.ed.k[i] for i in range(n)])
        pk = np.array([self.c.ed.pk[i] for i in range(n * na)]).reshape(na, n)
        dpk = np.array([self.c.ed.dpk[i] for i in range(n * na)]).reshape(na, n)
        return k, pk, dpk

    def gw(self):
        """The gravitational waves the scalar modes source (output = gw; doc/vfdm-gravitational-waves.md), today:
        a dict of arrays 'k' (1/Mpc), 'f' (Hz), 'Omega_GW' (per ln k, averaged over the directions of k), 'h_c',
        'Omega_GW_gamma' [gamma_k index, k] and 'gamma_k' (radians), and 'note' (where it is not reliable, or '')."""
        if self.c.stage == 0 or self.c.gw.k == NULL:
            raise CosmoSevereError("gw: add gw to 'output' (with a vector field, Omega_vf > 0, in Bianchi I)")
        n, na = self.c.gw.n_k, self.c.gw.n_angles
        cdef char note[C.GW_NOTE_SIZE]
        C.spectra_gw_note(&self.c.gw, note, sizeof(note))
        return {"k": np.array([self.c.gw.k[i] for i in range(n)]),
                "f": np.array([self.c.gw.f_hz[i] for i in range(n)]),
                "Omega_GW": np.array([self.c.gw.omega_iso[i] for i in range(n)]),
                "h_c": np.array([self.c.gw.h_c[i] for i in range(n)]),
                "Omega_GW_gamma": np.array([self.c.gw.omega[i] for i in range(n * na)]).reshape(na, n),
                "gamma_k": np.array([self.c.gw.gamma_k[i] for i in range(na)]),
                "note": note.decode()}

    def gw_cl(self, lmax=-1, gamma_k=None):
        """The sourced gravitational waves' unlensed C_l (gw_cl = yes; doc/vfdm-gravitational-waves.md): a dict
        of numpy arrays indexed by l from 0, 'ell' and those of tt, ee, te, bb computed (as raw_cl), the
        isotropic part, or with gamma_k (radians, one of the run's angles) that angle's. With t in 'modes' they
        are also in raw_cl's totals."""
        self._check()
        if self.c.gwc.n_angles == 0:
            raise CosmoSevereError("gw_cl: the sourced waves' C_l were not asked for (gw_cl = yes, with gw and tCl or pCl in 'output')")
        cdef const C.tensor_cl *tc = &self.c.gwc.iso
        cdef int ia
        if gamma_k is not None:
            ia = self._angle(gamma_k)
            tc = &self.c.gwc.angle[ia]
        cdef int top = tc.l_max if lmax < 0 else lmax
        if top > tc.l_max or top < 2:
            raise CosmoSevereError("gw_cl: lmax = %d outside [2, %d] (l_max_tensors)" % (top, tc.l_max))
        cdef int i, l
        names = ("tt", "ee", "te", "bb")
        out = {"ell": np.arange(top + 1)}
        for i in range(4):
            if tc.cl[i] != NULL:
                out[names[i]] = np.array([tc.cl[i][l] if l >= 2 else 0. for l in range(top + 1)])
        return out

    def pk_lin(self, k, z, gamma_k=None):
        """The linear P(k, gamma_k, z) in Mpc^3, whatever 'non_linear' is."""
        return self._pk_grid(k, z, gamma_k, 0, 0)

    def pk_cb(self, k, z, gamma_k=None):
        """P(k, z) of the clustering species (all but massive neutrinos), in Mpc^3, non-linear when
        'non_linear' is set; without massive neutrinos the total one."""
        self._need_pk()
        return self._pk_grid(k, z, gamma_k, self.c.sp.has_cb, self._has_nl())

    def pk_cb_lin(self, k, z, gamma_k=None):
        """The linear pk_cb."""
        self._need_pk()
        return self._pk_grid(k, z, gamma_k, self.c.sp.has_cb, 0)

    def get_pk_all(self, k, z, nonlinear=True, cdmbar=False, z_axis_in_k_arr=0, interpolation_kind="cubic",
                   gamma_k=None):
        """classy's P(k, z) for arrays of k (1/Mpc) and z of any shape, in Mpc^3: one z and any k: the
        shape of k; a 1-d array of z and a 1-d k: [index_z, index_k]; k with more dimensions: one of
        them (z_axis_in_k_arr) runs along z, and the result has the shape of k. nonlinear: the
        non-linear spectrum where it was computed (linear above, as classy); cdmbar: the clustering
        species'. The spectra are splines in ln k (classy's interpolation_kind 'cubic')."""
        self._need_pk()
        if interpolation_kind != "cubic":
            raise CosmoSevereError("get_pk_all: interpolation_kind = %r: vfclass splines P in ln k "
                                   "(classy's 'cubic') only" % (interpolation_kind,))
        cb = 1 if (cdmbar and self.c.sp.has_cb) else 0
        nl = 1 if (nonlinear and self._has_nl()) else 0

        def at_z(karr, zz):
            return self._pk_grid(np.asarray(karr, dtype=float), float(zz), gamma_k, cb, nl)

        if not isinstance(z, (list, np.ndarray)):
            if not isinstance(k, (list, np.ndarray)):
                return self._pk_grid(float(k), float(z), gamma_k, cb, nl)
            return at_z(k, z)
        z_arr = np.array(z, dtype=float)
        if z_arr.ndim != 1:
            raise CosmoSevereError("get_pk_all: z must be a number or a one-dimensional array")
        if isinstance(k, (list, np.ndarray)) and len(k) > 0 and isinstance(k[0], (list, np.ndarray)) \
                and len(set(len(x) for x in k)) > 1:
            if len(k) != len(z_arr):
                raise CosmoSevereError("get_pk_all: %d k arrays for %d redshifts" % (len(k), len(z_arr)))
            return [at_z(k[i], z_arr[i]) for i in range(len(z_arr))]
        k_arr = np.array(k, dtype=float)
        if k_arr.ndim > 1:
            moved = np.moveaxis(k_arr, z_axis_in_k_arr, 0)
            if len(moved) != len(z_arr):
                raise CosmoSevereError("get_pk_all: the k array has %d entries along its z axis, z has %d"
                                       % (len(moved), len(z_arr)))
            out = np.array([at_z(moved[i], z_arr[i]) for i in range(len(z_arr))])
            return np.moveaxis(out, 0, z_axis_in_k_arr)
        return np.array([at_z(k_arr, zz) for zz in z_arr])

    def nonlinear_scale(self, z, z_size=None):
        """classy's k_nl(z) in 1/Mpc for an array of redshifts (z_size: their number, as classy
        takes it): the method's non-linear scale (halofit's k_sigma, HMcode's 1/R_nl)."""
        cdef C.vf_err err
        cdef double value
        self._need_pk()
        if not self._has_nl():
            raise CosmoSevereError("nonlinear_scale: no non-linear method was asked for: set 'non_linear'")
        zs = np.atleast_1d(np.asarray(z, dtype=float))
        if z_size is not None:
            zs = zs[:int(z_size)]
        out = np.empty(len(zs))
        C.vf_err_clear(&err)
        for i in range(len(zs)):
            if C.nonlinear_k_nl_at(&self.c.nl, zs[i], 0, &value, &err) != C.VF_OK:
                raise CosmoSevereError(_message(&err))
            out[i] = value
        return out

    def nonlinear_note(self):
        """The approximation the non-linear spectrum makes for this run's species ('' for CDM)."""
        self._check()
        return (<bytes>self.c.nl.note).decode()

    def get_pk_and_k_and_z(self, nonlinear=True, only_clustering_species=False, h_units=False, gamma_k=None):
        """The computed P(k, z) grid, in classy's layout: (pk[index_k, index_z], k, z), k in 1/Mpc
        (h/Mpc with h_units, then P in (Mpc/h)^3), z decreasing from max(z_pk, z_max_pk) (and a few
        samples beyond, more with the non-linear lensing potential) to 0 (every z_pk and the grid
        between them, z_pk_grid_step apart in ln(1+z)). nonlinear=True (classy's default): the
        non-linear spectrum on the samples where it was computed; without 'non_linear' it raises, as
        classy. Without massive neutrinos the clustering species' spectrum is the total one."""
        cdef int ia, ik, iz, j, n_k, n_z
        self._need_pk()
        if nonlinear and not self._has_nl():
            raise CosmoSevereError("get_pk_and_k_and_z(nonlinear=True): no non-linear P(k, z) was asked for: set "
                                   "'non_linear' to halofit or hmcode, or call get_pk_and_k_and_z(nonlinear=False)")
        cdef int cb = 1 if (only_clustering_species and self.c.sp.has_cb) else 0
        cdef const double *table = self.c.sp.ln_pk_cb if cb else self.c.sp.ln_pk
        cdef const double *ratio = NULL
        if nonlinear:
            ratio = self.c.nl.ln_ratio_cb if cb else self.c.nl.ln_ratio
        ia = self._angle(gamma_k)
        n_k, n_z = self.c.sp.n_k, self.c.sp.n_z
        n_out = self.c.nl.n_computed if nonlinear else n_z
        pk = np.empty((n_k, n_out))
        cdef double[:, ::1] pv = pk
        k = np.array([exp(self.c.sp.ln_k[ik]) for ik in range(n_k)])
        z = np.empty(n_out)
        for j in range(n_out):
            iz = n_out - 1 - j
            z[j] = expm1(self.c.sp.ln_1pz[iz])
            for ik in range(n_k):
                pv[ik, j] = exp(table[(ia * n_z + iz) * n_k + ik] + (ratio[(ia * n_z + iz) * n_k + ik] if ratio else 0.))
        if h_units:
            h = self.c.ba.h
            return pk * h ** 3, k / h, z
        return pk, k, z

    def get_Weyl_pk_and_k_and_z(self, nonlinear=False, h_units=False, gamma_k=None):
        """classy's Weyl-potential spectrum on the P(k, z) grid: P(k, z) [k^2 (phi + psi) / 2 / d_m]^2
        (k^4 P_Weyl, which has the shape of P), with (pk[index_k, index_z], k, z) as
        get_pk_and_k_and_z; k in h/Mpc and P in (Mpc/h)^3 with h_units, k^2 then in (h/Mpc)^2."""
        cdef int ia, ik, j, iz_pt
        cdef const C.perturbations *pt = &self.c.pt
        if pt.n_comp > 1:
            raise CosmoSevereError("get_Weyl_pk_and_k_and_z: the ratio of one initial state, not of a partly "
                                   "correlated isocurvature mode (|c_ad_vfi| < 1)")
        pk, k, z = self.get_pk_and_k_and_z(nonlinear=nonlinear, h_units=h_units, gamma_k=gamma_k)
        ia = self._angle(gamma_k)
        ratio = np.empty(pk.shape)
        # the spectra's z grid is the perturbations' samples, both decreasing; the non-linear grid
        # may stop below the top samples
        for j in range(pk.shape[1]):
            iz_pt = pt.n_z - pk.shape[1] + j
            for ik in range(pt.n_k):
                ratio[ik, j] = ((C.perturbations_sample(pt, ia, ik, iz_pt, pt.sl.phi)
                                 + C.perturbations_sample(pt, ia, ik, iz_pt, pt.sl.psi)) / 2.
                                / C.perturbations_sample(pt, ia, ik, iz_pt, pt.sl.delta_m))
        return pk * ratio ** 2 * (k ** 4)[:, None], k, z

    @property
    def sigma8(self):
        """sigma_8 today (spheres of 8 Mpc/h) for the first angle; sigma8(gamma_k=...) for another."""
        return AngleFloat(self._sigma8)

    @property
    def sigma8_cb(self):
        """sigma_8 of the clustering species (all but massive neutrinos; the total without them)."""
        if not self.c.sp.has_cb:
            return AngleFloat(self._sigma8)
        return AngleFloat(lambda gamma_k: self.sigma_cb(8., 0., h_units=True, gamma_k=gamma_k))

    @property
    def S8(self):
        """sigma8 (Omega_m / 0.3)^(1/2), first angle."""
        return CallableFloat(self._sigma8(None) * (self.c.ba.Omega0_m / 0.3) ** 0.5)

    def _sigma8(self, gamma_k):
        cdef int iz, ia
        self._need_pk()
        ia = self._angle(gamma_k)
        if exp(self.c.sp.ln_k[self.c.sp.n_k - 1]) < self.c.ba.h:
            raise CosmoSevereError("sigma8 needs k_max >= 1 h/Mpc: set 'P_k_max_h/Mpc' to 1 or more")
        for iz in range(self.c.sp.n_z):
            if self.c.sp.ln_1pz[iz] == 0.:
                return self.c.sp.sigma8[ia * self.c.sp.n_z + iz]
        raise CosmoSevereError("sigma8: the spectrum was not computed at z = 0")

    def _sigma_grid(self, R, z, h_units, gamma_k, int cb):
        """sigma (cb: of the clustering species) on the grid of z and R, as classy returns it."""
        cdef C.vf_err err
        cdef double value
        cdef int status
        self._need_pk()
        ia = self._angle(gamma_k)
        zs = np.atleast_1d(np.asarray(z, dtype=float)).ravel()
        Rs = np.atleast_1d(np.asarray(R, dtype=float)).ravel()
        if h_units:
            Rs = Rs / self.c.ba.h
        out = np.empty((len(zs), len(Rs)))
        C.vf_err_clear(&err)
        for i in range(len(zs)):
            for j in range(len(Rs)):
                if cb:
                    status = C.spectra_sigma_cb(&self.c.sp, Rs[j], zs[i], ia, &value, &err)
                else:
                    status = C.spectra_sigma(&self.c.sp, Rs[j], zs[i], ia, &value, &err)
                if status != C.VF_OK:
                    raise CosmoSevereError(_message(&err))
                out[i, j] = value
        if np.isscalar(z) and np.isscalar(R):
            return float(out[0, 0])
        return np.squeeze(out)

    def sigma(self, R, z, h_units=False, gamma_k=None):
        """rms density contrast in spheres of radius R (Mpc, or Mpc/h with h_units) at z, with the
        top-hat window, for the angle gamma_k. R and z numbers or arrays: as classy, a number for
        two numbers, else the grid sigma[index_z, index_R] squeezed."""
        return self._sigma_grid(R, z, h_units, gamma_k, 0)

    def sigma_cb(self, R, z, h_units=False, gamma_k=None):
        """sigma(R, z) of the clustering species (all but massive neutrinos; the total without them)."""
        self._need_pk()
        return self._sigma_grid(R, z, h_units, gamma_k, self.c.sp.has_cb)

    def effective_f_sigma8(self, z, z_step=0.1, gamma_k=None):
        """classy's f sigma_8 near k = 8 h/Mpc: d sigma_8 / d ln a = -(1 + z) d sigma_8 / dz from the
        two-sided difference over z +- z_step; for z < z_step the step shrinks to z, and below
        z_step / 10 the one-sided difference over z_step / 10 is used. z a number or an array."""
        if np.ndim(z) > 0:
            return np.array([self.effective_f_sigma8(x, z_step, gamma_k) for x in np.asarray(z, dtype=float)])
        z = float(z)
        if z < 0 or z_step <= 0:
            raise CosmoSevereError("effective_f_sigma8(z = %g, z_step = %g): needs z >= 0, z_step > 0" % (z, z_step))

        def s8(x):
            return self.sigma(8., x, h_units=True, gamma_k=gamma_k)

        if z >= z_step / 10.:
            step = min(z_step, z)
            return (s8(z - step) - s8(z + step)) / (2. * step) * (1. + z)
        step = z_step / 10.
        return (s8(z) - s8(z + step)) / step * (1. + z)

    def get_primordial(self):
        """The primordial curvature spectrum at the modes' k, as classy's dict:
        {'k [1/Mpc]': k, 'P_scalar(k)': P_R(k)} (no tensor modes here)."""
        cdef int ik
        self._check()
        if not self.c.pt.has_modes:
            raise CosmoSevereError("get_primordial: no modes were computed: add 'mPk' or 'mTk' to 'output'")
        k = np.array([self.c.pt.k[ik] for ik in range(self.c.pt.n_k)])
        return {"k [1/Mpc]": k, "P_scalar(k)": np.array([C.primordial_spectrum(&self.c.pm, x) for x in k])}

    def get_transfer(self, z=0., output_format="class", gamma_k=None):
        """Transfer functions at redshift z (one of the run's sample redshifts: z_pk, and the grid
        up to z_max_pk), normalised to initial curvature R = 1, as a dict of numpy arrays with the
        column names of the tk files ('k (h/Mpc)', 'd_g', ..., 'd_m', 'd_tot', 'phi', 'psi',
        't_g', ..., 't_tot'), for the angle gamma_k. Needs 'mTk' and/or 'vTk' in 'output'."""
        cdef int ia, iz, ik, s, j
        cdef const C.perturbations *pt = &self.c.pt
        self._check()
        if output_format != "class":
            raise CosmoSevereError("get_transfer: only output_format='class' is implemented")
        with_d = (pt.output & C.PT_OUT_MTK) != 0
        with_t = (pt.output & C.PT_OUT_VTK) != 0
        if not (with_d or with_t) or not pt.has_modes:
            raise CosmoSevereError("no transfer functions were computed: add 'mTk' and/or 'vTk' to 'output'")
        ia = self._angle(gamma_k)
        z = float(z)
        iz = -1
        for j in range(pt.n_z):
            if abs(pt.z[j] - z) <= 1e-10 * max(1.0, abs(z)):
                iz = j
                break
        if iz < 0:
            raise CosmoSevereError("get_transfer(z=%g): transfer functions exist at the sampled redshifts "
                                   "only (here z = %s): add %g to 'z_pk'"
                                   % (z, ", ".join("%g" % pt.z[j] for j in range(pt.n_z)), z))
        columns = []
        names = [self.c.ba.type[s].name.decode() for s in range(self.c.ba.n_species)]
        if with_d:
            columns += [("d_" + names[s], pt.sl.delta[s]) for s in range(self.c.ba.n_species) if pt.sl.delta[s] >= 0]
            columns += [("d_m", pt.sl.delta_m), ("d_tot", pt.sl.delta_tot), ("phi", pt.sl.phi), ("psi", pt.sl.psi)]
        if with_t:
            columns += [("t_" + names[s], pt.sl.theta[s]) for s in range(self.c.ba.n_species) if pt.sl.theta[s] >= 0]
            columns += [("t_tot", pt.sl.theta_tot)]
        out = {"k (h/Mpc)": np.array([pt.k[ik] / self.c.ba.h for ik in range(pt.n_k)])}
        for name, index in columns:
            out[name] = np.array([C.perturbations_sample(pt, ia, ik, iz, index) for ik in range(pt.n_k)])
        return out

    def get_perturbations(self, gamma_k=None):
        """The history of the modes of 'k_output_values' for the angle gamma_k, as classy gives it:
        {'scalar': [one dict of numpy arrays per k, keyed by the perturbation files' column names]}."""
        cdef int i, r, col
        cdef const C.pt_history *hist
        self._check()
        ia = self._angle(gamma_k)
        scalar = []
        for i in range(self.c.pt.n_history):
            hist = &self.c.pt.history[i]
            if hist.index_angle != ia:
                continue
            table = np.empty((hist.n_rows, hist.n_col))
            for r in range(hist.n_rows):
                for col in range(hist.n_col):
                    table[r, col] = hist.row[<size_t>r * hist.n_col + col]
            scalar.append({(<bytes>hist.col_name[col]).decode(): np.ascontiguousarray(table[:, col])
                           for col in range(hist.n_col)})
        return {"scalar": scalar}

    def k_output_values(self):
        """The modes of get_perturbations(), 1/Mpc."""
        self._check()
        return np.array([self.c.pt.k_output[i] for i in range(self.c.pt.n_k_output)])

    # -- for samplers -----------------------------------------------------------------------------

    def get_derived(self):
        """Every derived parameter the C code reports (those of `write parameters`), by name."""
        cdef C.derived_list *d
        self._check()
        d = <C.derived_list *>calloc(1, sizeof(C.derived_list))
        if d == NULL:
            raise MemoryError()
        try:
            if C.cosmology_derived(self.c, d) != 0:
                raise CosmoSevereError("more derived parameters than DERIVED_MAX (include/derived.h)")
            return {(<bytes>d.name[i]).decode(): d.value[i] for i in range(d.n)}
        finally:
            free(d)

    def get_current_derived_parameters(self, names):
        """A dict of derived parameters by name: those of get_derived(), and classy's names
        (H0, Omega0_m, omega_b, theta_s_100, z_star, YHe, Neff, sigma8_cb, ...; z_rec, rs_rec,
        ra_rec, da_rec at the maximum of the visibility, z_star, rs_star, ra_star, da_star where
        the optical depth is 1, z_d, rs_d at the baryon drag, as in classy). sigma8 is the first
        angle's; get_derived() has every angle's (sigma8_g1, ...)."""
        self._check()
        derived = self.get_derived()
        h = self.c.ba.h
        th = _Thermo(self.c.th.YHe, self.c.th.tau_reio, self.c.th.z_reio, self.c.th.z_star, self.c.th.tau_star,
                     self.c.th.rs_star, self.c.th.ra_star, self.c.th.z_drag, self.c.th.tau_drag, self.c.th.rs_drag)
        star = []

        def at_star(i):  # z_star costs a root search: done once, only when asked
            if not star:
                star.extend(self._at_star())
            return star[i]

        aliases = {
            "H0": lambda: 100. * h, "Omega0_m": lambda: self.Omega_m, "omega_m": lambda: self.Omega_m * h * h,
            "Omega_b": lambda: self.Omega_b, "omega_b": lambda: self.omega_b,
            "Omega_cdm": lambda: self.Omega_cdm, "Omega0_cdm": lambda: self.Omega_cdm,
            "omega_cdm": lambda: self.Omega_cdm * h * h,
            "Omega_Lambda": lambda: self.Omega_Lambda, "Omega0_lambda": lambda: self.Omega_Lambda,
            "Omega0_fld": lambda: self.Omega_fld,
            "Omega_k": lambda: self.Omega_k, "Omega0_k": lambda: self.Omega_k, "Omega_nu": lambda: self.Omega_nu, "Neff": lambda: self.Neff,
            "m_ncdm_tot": lambda: self._derived_value("m_ncdm_tot", 0.),
            "YHe": lambda: th.YHe, "tau_reio": lambda: th.tau_reio, "z_reio": lambda: th.z_reio,
            "z_rec": lambda: th.z_star, "tau_rec": lambda: th.tau_star, "rs_rec": lambda: th.rs_star,
            "rs_rec_h": lambda: th.rs_star * h, "ra_rec": lambda: th.ra_star,
            "da_rec": lambda: th.ra_star / (1. + th.z_star),
            "100*theta_s": lambda: 100. * th.rs_star / th.ra_star, "theta_s_100": lambda: 100. * th.rs_star / th.ra_star,
            "z_star": lambda: at_star(0), "tau_star": lambda: at_star(1), "rs_star": lambda: at_star(2),
            "ra_star": lambda: at_star(3), "da_star": lambda: at_star(3) / (1. + at_star(0)),
            "100*theta_star": lambda: 100. * at_star(2) / at_star(3),
            "theta_star_100": lambda: 100. * at_star(2) / at_star(3),
            "z_d": lambda: th.z_drag, "tau_d": lambda: th.tau_drag, "rs_d": lambda: th.rs_drag,
            "rs_drag": lambda: th.rs_drag, "rs_d_h": lambda: th.rs_drag * h,
            "A_s": lambda: self.c.pm.A_s, "ln10^{10}A_s": lambda: log(1e10 * self.c.pm.A_s),
            "ln_A_s_1e10": lambda: log(1e10 * self.c.pm.A_s), "n_s": lambda: self.c.pm.n_s,
            "alpha_s": lambda: self.c.pm.alpha_s, "exp_m_2_tau_As": lambda: exp(-2. * th.tau_reio) * self.c.pm.A_s,
            "sigma8": lambda: self._sigma8(None), "sigma8_cb": lambda: self.sigma8_cb, "S8": lambda: self.S8,
        }
        out = {}
        for name in names:
            if name in derived:
                out[name] = derived[name]
            elif name in aliases:
                out[name] = float(aliases[name]())
            else:
                raise CosmoSevereError("unknown derived parameter '%s' (known: %s)"
                                       % (name, ", ".join(sorted(set(derived) | set(aliases)))))
        return out
