"""The CMB from Python as Cobaya's classy theory asks for a Cl requirement (output = tCl pCl lCl,
lensing = yes, l_max_scalars, then lensed_cl and raw_cl): classy's dicts of C_l (not
l(l+1)C_l/2pi) against ./class's cl.dat and cl_lensed.dat for the same input, and the errors."""
import numpy as np
import pytest

from conftest import read_class_file, run_class_params

from classy import Class, CosmoSevereError

LCDM = {"h": 0.6736, "T_cmb": 2.7255, "omega_b": 0.02237, "N_ur": 3.046, "YHe": 0.245, "z_reio": 7.67,
        "A_s": 2.1e-9, "n_s": 0.9649, "k_pivot": 0.05, "omega_cdm": 0.12, "recombination": "RECFAST"}
CL = {"output": "tCl pCl lCl", "lensing": "yes", "l_max_scalars": 300, "delta_l_max": 300, "delta_l_max_tp": 300}


@pytest.fixture(scope="module")
def cosmo():
    c = Class()
    c.set(LCDM)
    c.set(CL)
    c.compute()
    yield c
    c.struct_cleanup()


def test_against_the_command_line(cosmo, class_bin, tmp_path):
    root = run_class_params({**LCDM, **CL}, tmp_path)
    for name, got in (("cl.dat", cosmo.raw_cl()), ("cl_lensed.dat", cosmo.lensed_cl())):
        f = read_class_file(root + name)
        ell = f["l"].astype(int)
        assert np.array_equal(got["ell"], np.arange(ell[-1] + 1))
        for key, col in (("tt", "TT"), ("ee", "EE"), ("te", "TE"), ("bb", "BB"), ("pp", "phiphi"), ("tp", "TPhi")):
            ours = ell * (ell + 1) * got[key][ell] / (2 * np.pi)
            scale = np.max(np.abs(f[col])) if key in ("te", "tp", "bb") else np.abs(f[col])
            assert np.max(np.abs(ours - f[col]) / np.maximum(scale, 1e-300)) < 1e-6, (name, key)
        assert got["tt"][0] == 0 and got["tt"][1] == 0


def test_lmax_and_keys(cosmo):
    assert set(cosmo.lensed_cl(100)) == {"ell", "tt", "ee", "te", "bb", "pp", "tp", "ep"}
    assert len(cosmo.lensed_cl(100)["tt"]) == 101
    assert len(cosmo.raw_cl()["tt"]) == 601  # l_max_scalars + delta_l_max_tp, as CLASS's raw_cl
    with pytest.raises(CosmoSevereError, match="lmax = 400 is beyond"):
        cosmo.lensed_cl(400)
    assert len(cosmo.lensed_cl(400, nofail=True)["tt"]) == 301
    assert cosmo.T_cmb() == 2.7255
    assert abs(cosmo.theta_s_100() - 1.0403) < 2e-4


def test_no_cl_is_an_error():
    c = Class()
    c.set(LCDM)
    c.set({"output": "mPk"})
    c.compute()
    with pytest.raises(CosmoSevereError, match="no C_l computed"):
        c.raw_cl()
    with pytest.raises(CosmoSevereError, match="no lensed C_l"):
        c.lensed_cl()
    c.struct_cleanup()


def test_vector_field_angles():
    """A vector field's C_l: the isotropic part by default, the per-angle spectra with gamma_k."""
    c = Class()
    c.set(LCDM)
    c.set({"omega_cdm": 0.0, "Omega_vf": 0.26447, "m_vf": 1e-24, "gamma_k": "0, 1.5707963267948966",
           "output": "tCl lCl", "l_max_scalars": 300})
    c.compute()
    iso, g0, g2 = c.raw_cl(), c.raw_cl(gamma_k=0), c.raw_cl(gamma_k=1.5707963267948966)
    lo, hi = np.minimum(g0["pp"], g2["pp"]), np.maximum(g0["pp"], g2["pp"])
    assert np.all(iso["pp"][2:] >= lo[2:]) and np.all(iso["pp"][2:] <= hi[2:])
    assert g0["pp"][300] > g2["pp"][300]
    with pytest.raises(CosmoSevereError, match="gamma_k"):
        c.raw_cl(gamma_k=0.3)
    c.struct_cleanup()


def test_cl_anisotropy(class_bin, tmp_path):
    """cl_anisotropy(lmax): the bipolar coefficients of cl_anisotropy.dat, A^00_ll = (-1)^l sqrt(2l+1) C_l,
    A^L0 = 0 for L < dl, and the error without a preferred direction."""
    vf = {"omega_cdm": 0.0, "Omega_vf": 0.26447, "m_vf": 1e-24, "output": "tCl lCl", "l_max_scalars": 200}
    c = Class()
    c.set(LCDM)
    c.set(vf)
    c.compute()
    an, iso = c.cl_anisotropy(), c.raw_cl()
    ell = an["ell"]
    assert set(an) == {"ell", "tt", "pp", "tp", "pt"}
    assert set(an["tt"]) == {(0, 0), (2, 0), (2, 2), (4, 0), (4, 2), (4, 4), (6, 0), (6, 2), (6, 4)}
    sign = np.where(ell % 2 == 0, 1.0, -1.0)
    assert np.allclose(an["tt"][(0, 0)][2:], (sign * np.sqrt(2 * ell + 1) * iso["tt"])[2:], rtol=1e-12, atol=0)
    assert np.all(an["pp"][(2, 2)][199:] == 0) and an["pp"][(2, 2)][198] != 0
    assert len(c.cl_anisotropy(100)["tt"][(2, 0)]) == 101
    root = run_class_params({**LCDM, **vf}, tmp_path)
    f = np.loadtxt(root + "cl_anisotropy.dat")
    assert np.array_equal(f[:, 0], ell[2:])
    col = 1
    for pair in ("tt", "pp", "tp", "pt"):
        for key in ((0, 0), (2, 0), (2, 2), (4, 0), (4, 2), (4, 4), (6, 0), (6, 2), (6, 4)):
            assert np.allclose(f[:, col], an[pair][key][2:], rtol=1e-10, atol=1e-300), (pair, key)
            col += 1
    c.struct_cleanup()
    lcdm = Class()
    lcdm.set(LCDM)
    lcdm.set({"output": "tCl", "l_max_scalars": 100})
    lcdm.compute()
    with pytest.raises(CosmoSevereError, match="vector field"):
        lcdm.cl_anisotropy()
    lcdm.struct_cleanup()


def test_get_sources(cosmo):
    """classy's get_sources: arrays on the modes and source times; t0 peaks at recombination."""
    sources, k, tau = cosmo.get_sources()
    assert set(sources) == {"t0", "t1", "t2", "p", "phi_plus_psi"}
    assert sources["t0"].shape == (len(k), len(tau)) and np.all(np.diff(tau) > 0) and np.all(np.diff(k) > 0)
    ik = np.argmin(np.abs(k - 0.01))
    it = np.argmax(np.abs(sources["t1"][ik]))
    assert 250 < tau[it] < 320  # the visibility function's peak (tau_* = 280 Mpc)
    assert np.allclose(sources["p"], 1.5 * sources["t2"])
