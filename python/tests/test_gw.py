"""The sourced gravitational waves (output = gw, include/chain/spectra_gw.h) from classy: Class.gw() holds the
numbers of ./class's gw.dat, h_c and f follow from Omega_GW and k, one angle's isotropic part is 8/15 of it (the
direction average of sin^4 gamma_k), and a run without gw says so."""
import numpy as np
import pytest

from conftest import read_class_file, run_class_params

from classy import Class, CosmoSevereError

VF = {"h": 0.6736, "omega_b": 0.02237, "Omega_cdm": 0.25447, "Omega_vf": 0.01, "m_vf": 1e-18,
      "gamma_k": "1.5707963267948966", "output": "mPk, gw", "P_k_max_1/Mpc": 0.2}


def test_classy_against_the_file(class_bin, tmp_path):
    root = run_class_params(VF, tmp_path)
    f = read_class_file(root + "gw.dat")
    c = Class()
    c.set(VF)
    c.compute()
    g = c.gw()
    assert np.allclose(g["k"], f["k [1/Mpc]"], rtol=1e-12)
    assert np.allclose(g["f"], f["f [Hz]"], rtol=1e-12)
    assert np.allclose(g["Omega_GW"], f["Omega_GW"], rtol=1e-10)
    assert np.allclose(g["h_c"], f["h_c"], rtol=1e-10)
    assert np.allclose(g["Omega_GW_gamma"][0], f["Omega_GW(gamma=1.571)"], rtol=1e-10)
    assert g["note"] == ""  # 1e-18 eV, Omega_vf = 0.01: no approximation outside its range
    # the relations of the header
    H0 = c.Hubble(0)
    assert np.allclose(g["h_c"], np.sqrt(6 * g["Omega_GW"]) * H0 / g["k"], rtol=1e-12)
    assert np.allclose(g["f"], g["k"] * 299792458.0 / (2 * np.pi * 3.085677581282e22), rtol=1e-12)
    assert np.allclose(g["Omega_GW"], 8 / 15 * g["Omega_GW_gamma"][0], rtol=1e-6)
    assert np.all(g["Omega_GW"] > 0)


def test_without_gw():
    c = Class()
    c.set(dict(VF, output="mPk"))
    c.compute()
    with pytest.raises(CosmoSevereError):
        c.gw()
