"""Tensor modes from Python as Cobaya's classy theory passes them (modes = 's,t', r, n_t = 'scc'):
raw_cl and lensed_cl carry the tensor spectra as ./class's cl.dat and cl_lensed.dat for the same
input (BB: the primordial B modes, plus the lensing B modes in lensed_cl)."""
import numpy as np

from conftest import read_class_file, run_class_params

from classy import Class

LCDM = {"h": 0.6736, "T_cmb": 2.7255, "omega_b": 0.02237, "N_ur": 3.046, "YHe": 0.245, "z_reio": 7.67,
        "A_s": 2.1e-9, "n_s": 0.9649, "k_pivot": 0.05, "omega_cdm": 0.12, "recombination": "RECFAST"}
RUN = {"output": "tCl pCl lCl", "lensing": "yes", "l_max_scalars": 300, "delta_l_max": 300, "delta_l_max_tp": 300,
       "modes": "s,t", "r": 0.1, "n_t": "scc", "l_max_tensors": 150}


def test_tensor_cl_against_the_command_line(tmp_path):
    c = Class()
    c.set(LCDM)
    c.set(RUN)
    c.compute()
    raw, lensed = c.raw_cl(), c.lensed_cl()
    c.struct_cleanup()
    root = run_class_params({**LCDM, **RUN}, tmp_path)
    for name, got in (("cl.dat", raw), ("cl_lensed.dat", lensed)):
        f = read_class_file(root + name)
        ell = f["l"].astype(int)
        for key, col in (("tt", "TT"), ("ee", "EE"), ("bb", "BB")):
            ours = ell * (ell + 1) * got[key][ell] / (2 * np.pi)
            scale = np.where(f[col] != 0, np.abs(f[col]), np.max(np.abs(f[col])))
            assert np.max(np.abs(ours - f[col]) / scale) < 1e-6, (name, key)
    # the primordial B modes: nonzero to l_max_tensors, zero beyond in the unlensed spectra
    assert raw["bb"][100] > 0 and raw["bb"][151] == 0
    assert lensed["bb"][100] > raw["bb"][100]
