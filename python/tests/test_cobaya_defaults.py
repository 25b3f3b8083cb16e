"""Cobaya 3.6.2's classy theory (cobaya/theories/classy/classy.py at v3.6.2), unchanged and with its
defaults, driven without Cobaya: its initialize() (non_linear absent -> 'hmcode', its
non_linear_default_code), must_provide() for every requirement it offers that vfclass computes, the
extra_args it builds (output as a joined set, lensing = yes, l_max_scalars, P_k_max_1/Mpc, z_pk
joined with spaces), set(), compute() and calculate()'s collector calls with their exact arguments.
Checked: every call succeeds and gives finite numbers, the non-linear grid is classy's pk(), and the
lensed C_l with HMcode against CLASS v3.3.4's with the same input at cl_ref.pre
(test/data/lcdm_cl_hmcode_k10h_clref.dat and lcdm_cl_hmcode_clref.dat: ../shared/reference/lcdm_cl_ref.ini
plus non_linear = hmcode, l_max_scalars = 2500; the first with CLASS's Limber integral taken to 10 h/Mpc
as ours, the second at CLASS's own reach)."""
from copy import deepcopy

import numpy as np
import pytest

from conftest import ROOT

from classy import Class

# the reference runs' cosmology (their recombination is RECFAST)
LCDM = {"h": 0.6736, "T_cmb": 2.7255, "omega_b": 0.02237, "N_ur": 3.046, "YHe": 0.245, "z_reio": 7.67,
        "A_s": 2.1e-9, "n_s": 0.9649, "k_pivot": 0.05, "omega_cdm": 0.12, "recombination": "RECFAST"}
L_MAX = 2500
Z = [0.5, 1.0]
Z_PK = [0.0, 0.5, 1.0, 2.0]
DERIVED = ["sigma8", "H0", "Omega_m", "omega_b", "theta_s_100", "z_star", "rs_drag", "age", "YHe", "tau_reio"]


class Collector:
    """cobaya.theory's Collector: a method name, its arguments, which of them are arrays, a post step."""

    def __init__(self, method, args=(), kwargs=None, arg_array=None, post=None):
        self.method, self.args, self.kwargs = method, list(args), kwargs or {}
        self.arg_array, self.post = arg_array, post


def must_provide():
    """extra_args and the collectors classy.py's initialize() and must_provide() make."""
    extra = {}
    # initialize(): `non_linear` absent -> non_linear_default_code
    extra["non_linear"] = "hmcode"
    extra["output"] = ""
    collectors = {}
    cl = {"tt": L_MAX, "te": L_MAX, "ee": L_MAX, "bb": L_MAX, "pp": L_MAX}
    # Cl and unlensed_Cl (set_cl_reqs): tCl, pCl, l_max_scalars; Cl adds lCl and lensing
    extra["output"] += " tCl pCl"
    extra["l_max_scalars"] = L_MAX
    extra["output"] += " lCl"
    extra["lensing"] = "yes"
    collectors["Cl"] = Collector("lensed_cl", kwargs={"lmax": L_MAX})
    collectors["unlensed_Cl"] = Collector("raw_cl", kwargs={"lmax": L_MAX})
    # z-pool collectors (arg_array = 0: one call per z)
    collectors["Hubble"] = Collector("Hubble", args=[np.array(Z)], arg_array=0)
    collectors["angular_diameter_distance"] = Collector("angular_distance", args=[np.array(Z)], arg_array=0)
    collectors["comoving_radial_distance"] = Collector("z_of_r", args=[np.array(Z)], post=(lambda r, dzdr: r))
    pairs = np.array([[0.5, 1.0], [0.5, 2.0]])
    collectors["angular_diameter_distance_2"] = Collector("angular_distance_from_to",
                                                          args=[pairs[:, 0], pairs[:, 1]], arg_array=[0, 1])
    for name, method in (("Omega_b", "Om_b"), ("Omega_cdm", "Om_cdm"), ("Omega_nu_massive", "Om_ncdm")):
        collectors[name] = Collector(method, args=[np.array(Z)], arg_array=0)
    # Pk_grid, from Pk_interpolator {z, k_max = 5, nonlinear: (True, False)} for each pair
    extra["output"] += " mPk"
    extra["P_k_max_1/Mpc"] = 5.0
    for nonlinear in (True, False):
        for pair, only_cs in ((("delta_tot", "delta_tot"), False), (("delta_nonu", "delta_nonu"), True)):
            collectors[("Pk_grid", nonlinear) + pair] = Collector(
                "get_pk_and_k_and_z", kwargs={"nonlinear": nonlinear, "only_clustering_species": only_cs},
                post=(lambda P, kk, z: (kk, z, np.array(P).T)))
        extra["output"] += " mTk"
        collectors[("Pk_grid", nonlinear, "Weyl", "Weyl")] = Collector(
            "get_Weyl_pk_and_k_and_z", kwargs={"nonlinear": nonlinear}, post=(lambda P, kk, z: (kk, z, np.array(P).T)))
    collectors["sigma8_z"] = Collector("sigma", args=[8, np.array(Z)], kwargs={"h_units": True}, arg_array=1)
    collectors["fsigma8"] = Collector("effective_f_sigma8", args=[np.array(Z), 0.1], arg_array=0)
    for pair, method in ((("delta_tot", "delta_tot"), "sigma"), (("delta_nonu", "delta_nonu"), "sigma_cb")):
        collectors[("sigma_R",) + pair] = Collector(method, kwargs={"h_units": False},
                                                    args=[np.array([8., 12.]), np.array([0., 0.5])],
                                                    arg_array=[[0], [1]], post=(lambda R, z, sigma: (z, R, sigma.T)))
    for q in ("background", "thermodynamics", "primordial", "perturbations", "sources"):
        collectors["CLASS_" + q] = Collector("get_" + q)
    # the sigma8 derived parameter: mPk and P_k_max >= 1; z_pk from add_z_for_matter_power, joined by spaces
    extra["z_pk"] = " ".join("%g" % z for z in sorted(Z_PK, reverse=True))
    extra["output"] = " ".join(set(extra["output"].split()))
    return extra, collectors


def calculate(cosmo, collectors):
    """calculate()'s loop over the collectors, as classy.py v3.6.2 writes it."""
    state = {}
    for product, collector in collectors.items():
        method = getattr(cosmo, collector.method)
        arg_array = collector.arg_array
        if isinstance(arg_array, int):
            arg_array = np.atleast_1d(arg_array)
        if arg_array is None:
            state[product] = method(*collector.args, **collector.kwargs)
        elif len(np.array(arg_array).shape) == 1:
            arg_array = np.array(arg_array)
            n_values = len(collector.args[arg_array[0]])
            state[product] = np.zeros(n_values)
            args = deepcopy(list(collector.args))
            for i in range(n_values):
                for j in arg_array:
                    args[j] = collector.args[j][i]
                state[product][i] = method(*args, **collector.kwargs)
        else:
            arg_array = np.array(arg_array)
            x_and_y = np.array(np.meshgrid(collector.args[arg_array[0, 0]], collector.args[arg_array[1, 0]])).T
            args = deepcopy(list(collector.args))
            result = np.empty(shape=x_and_y.shape[:2])
            for i, row in enumerate(x_and_y):
                for j, element in enumerate(row):
                    args[arg_array[0, 0]], args[arg_array[1, 0]] = element[0], element[1]
                    result[i, j] = method(*args, **collector.kwargs)
            state[product] = (collector.args[arg_array[0, 0]], collector.args[arg_array[1, 0]], result)
        if collector.post:
            state[product] = collector.post(*state[product])
    state["derived"] = cosmo.get_current_derived_parameters(DERIVED)
    state["T_cmb"] = cosmo.T_cmb()
    state["rs_drag"] = cosmo.rs_drag()
    state["Omega_nu"] = cosmo.Omega_nu
    return state


@pytest.fixture(scope="module")
def run():
    extra, collectors = must_provide()
    args = dict(LCDM)
    args.update(extra)
    cosmo = Class()
    cosmo.set(**args)
    cosmo.compute()
    return cosmo, calculate(cosmo, collectors), extra


def test_every_requirement(run):
    cosmo, state, extra = run
    assert extra["non_linear"] == "hmcode"
    def check(product, v):
        if isinstance(v, dict):
            for x in v.values():
                check(product, x)
        elif isinstance(v, (tuple, list)):
            for x in v:
                check(product, x)
        else:
            a = np.asarray(v)
            if a.dtype.kind in "fi":
                assert a.size > 0 and np.all(np.isfinite(a)), product

    for product, value in state.items():
        check(product, value)
    # the non-linear grid is classy's pk(); the linear one pk_lin(); they differ at k_nl
    k, z, pk = state[("Pk_grid", True, "delta_tot", "delta_tot")]
    kl, zl, pkl = state[("Pk_grid", False, "delta_tot", "delta_tot")]
    assert np.array_equal(k, kl)
    for zz in Z_PK:
        i, il = int(np.argmin(np.abs(z - zz))), int(np.argmin(np.abs(zl - zz)))
        assert abs(z[i] - zz) < 1e-12 and abs(zl[il] - zz) < 1e-12
        inner = slice(1, -1)
        assert np.allclose(pk[i, inner], cosmo.pk(k[inner], zz), rtol=1e-9, atol=0)
        assert np.allclose(pkl[il, inner], cosmo.pk_lin(k[inner], zz), rtol=1e-9, atol=0)
    i1 = np.argmin(np.abs(k - 1.0))
    assert pk[int(np.argmin(z)), i1] / pkl[int(np.argmin(zl)), i1] > 2
    assert cosmo.nonlinear_scale(np.array([0., 1.]), 2)[1] > cosmo.nonlinear_scale(np.array([0.]), 1)[0]
    assert state["derived"]["sigma8"] == pytest.approx(0.8228, rel=1e-3)


def stat(ours, ref):
    d = ours / ref - 1
    return np.sqrt(np.mean(d ** 2)), np.abs(d).max(), int(np.argmax(np.abs(d)))


def ripple(ls, cl, lo, hi):
    """rms of ln C_l about a quintic in l over lo <= l <= hi: an l-by-l noise a smooth spectrum lacks."""
    m = (ls >= lo) & (ls <= hi)
    x, y = ls[m] - 0.5 * (lo + hi), np.log(cl[m])
    return np.sqrt(np.mean((y - np.polyval(np.polyfit(x, y, 5), x)) ** 2))


def show(name, ls, s, what):
    print("%s with HMcode against CLASS v3.3.4 %s: rms %.3f %%, max %.3f %% (l = %d)"
          % (name, what, 100 * s[0], 100 * s[1], ls[s[2]]))


def test_lensed_cl_against_class_hmcode(run):
    """The issue's tolerances: lensed TT, EE 0.1 % rms / 0.3 % max, phiphi 0.1 / 0.3 % for l <= 2500,
    against CLASS at cl_ref.pre with its lensing potential's modes taken as far in k as ours, to
    nonlinear_lensing_k_max = 10 h/Mpc (test/data/lcdm_cl_hmcode_k10h_clref.dat). Measured: lensed TT
    0.016 % rms / 0.036 % max, EE 0.026 / 0.146 %, phiphi 0.039 / 0.19 % (l = 2). CLASS's own reach, its
    nonlinear_min_k_max = 5/Mpc (test/data/lcdm_cl_hmcode_clref.dat), leaves out HMcode's P between the
    two, which phiphi takes at high L: CLASS's own gain, checked below on the two files, is 0.38 % at
    L = 2000 (explanatory.ini, nonlinear_lensing_k_max). The l-by-l ripple of CLASS's cl_ref HMcode
    phiphi (7e-4, from its perturbations_sampling_stepsize = 0.01; its linear cl_ref phiphi and ours lack
    it) is checked on the file."""
    cosmo, state, _ = run
    ref = np.loadtxt(ROOT + "/test/data/lcdm_cl_hmcode_k10h_clref.dat")
    ls = ref[:, 0].astype(int)
    f = ls * (ls + 1) / (2 * np.pi)
    cl, raw = state["Cl"], state["unlensed_Cl"]
    for name, ours, col in (("lensed TT", cl["tt"][ls] * f, 1), ("lensed EE", cl["ee"][ls] * f, 2),
                            ("phiphi", raw["pp"][ls] * f, 4)):
        s = stat(ours, ref[:, col])
        show(name, ls, s, "(cl_ref, k to 10 h/Mpc), l <= %d" % L_MAX)
        assert s[0] < 1e-3 and s[1] < 3e-3, name
    short = np.loadtxt(ROOT + "/test/data/lcdm_cl_hmcode_clref.dat")
    assert np.array_equal(short[:, 0], ref[:, 0])
    i2000 = int(np.argmin(np.abs(ls - 2000)))
    gain = ref[i2000, 4] / short[i2000, 4] - 1
    print("CLASS cl_ref HMcode phiphi at L = 2000, modes to 10 h/Mpc over to 5/Mpc: %+.3f %%" % (100 * gain))
    assert 1e-3 < gain < 1e-2
    lin = np.loadtxt(ROOT + "/test/data/cl_ref_unlensed.dat")
    for lo, hi in ((1500, 1800), (2200, 2500)):
        r_nl, r_lin, r_ours = (ripple(ls, ref[:, 4], lo, hi), ripple(lin[:, 0], lin[:, 4], lo, hi),
                               ripple(ls, raw["pp"][ls] * f, lo, hi))
        print("l-by-l ripple of ln phiphi, l = %d-%d: CLASS cl_ref HMcode %.1e, CLASS cl_ref linear %.1e, ours %.1e"
              % (lo, hi, r_nl, r_lin, r_ours))
        assert r_nl > 2e-4 and r_lin < 2e-5 and r_ours < 5e-5


def test_lensed_bb_against_class_hmcode(run):
    """Lensed BB, the issue's 0.5 % rms / 2 % max against CLASS at cl_ref.pre, l <= 2500. cl_ref.pre
    sets delta_l_max = 1000: CLASS's lensed BB at l = 2500 takes phiphi to l = 3500 only. With
    HMcode the non-linear phiphi beyond it still adds to BB at high l, so our default (1500) is
    2.9 % above that reference at l = 2500 (and 2500 another 1.8 %): the reference is truncated there,
    not wrong at lower l. Compared at CLASS's delta_l_max, as the same physics."""
    cosmo_d, _, extra = run
    args = dict(LCDM, non_linear="hmcode", output="tCl, pCl, lCl", lensing="yes", l_max_scalars=L_MAX,
                delta_l_max=1000)
    cosmo = Class()
    cosmo.set(**args)
    cosmo.compute()
    ref = np.loadtxt(ROOT + "/test/data/lcdm_cl_hmcode_k10h_clref.dat")
    ls = ref[:, 0].astype(int)
    f = ls * (ls + 1) / (2 * np.pi)
    bb = cosmo.lensed_cl(L_MAX)["bb"][ls] * f
    s = stat(bb, ref[:, 3])
    show("lensed BB (delta_l_max = 1000)", ls, s, "(cl_ref), l <= %d" % L_MAX)
    assert s[0] < 5e-3 and s[1] < 2e-2, "lensed BB"
    bb_default = cosmo_d.lensed_cl(L_MAX)["bb"][ls] * f
    rise = bb_default[-1] / bb[-1] - 1
    print("lensed BB at l = %d, delta_l_max 1500 (default) over 1000: %+.2f %%" % (ls[-1], 100 * rise))
    assert rise > 0.01
    cosmo.struct_cleanup()
