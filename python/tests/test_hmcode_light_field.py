"""Cobaya's default non_linear = hmcode on the vector field as all the dark matter at 1e-24 eV.

Cobaya asks classy for HMcode on every run, and with C_l for tCl, pCl, lCl, lensing and mPk. That run
stopped on a NaN in the non-linear stage (the spline of ln P through the merged P(k) and CMB modes
overshot beyond the field's Jeans scale: sigma_8 = 12.9). Now its linear sigma_8 is the mPk-only
run's, HMcode finds no collapsed halo at z = 0 and P_nl = P_lin there with a note (doc/nonlinear.md).
"""
import numpy as np

import classy

MODEL = {"h": 0.6736, "omega_b": 0.02237, "N_ur": 3.046, "A_s": 2.1e-9, "n_s": 0.9649, "tau_reio": 0.0544,
         "omega_cdm": 0, "Omega_vf": 0.2645, "m_vf": 1e-24, "non_linear": "hmcode"}
# Cobaya 3.6.2's classy: lensed C_l to its l_max and P(k) for the lensing and any Pk request
COBAYA_CL = {"output": "tCl pCl lCl mPk", "lensing": "yes", "l_max_scalars": 2500, "P_k_max_1/Mpc": 1.0}


def _run(extra):
    c = classy.Class()
    c.set({**MODEL, **extra})
    c.compute()
    return c


def test_cobaya_cl_request_runs_linear_with_note():
    cl_run = _run(COBAYA_CL)
    pk_run = _run({"output": "mPk", "P_k_max_1/Mpc": 1.0})
    # the linear spectrum the non-linear stage hands HMcode is the same in both runs
    assert abs(cl_run.sigma8() / pk_run.sigma8() - 1) < 2e-5, (cl_run.sigma8(), pk_run.sigma8())
    assert 0.81 < cl_run.sigma8() < 0.82
    for c in (cl_run, pk_run):
        note = c.nonlinear_note()
        assert "no non-linear scale at any redshift" in note and "non_linear = hmcode" in note, note
        for k in (1e-3, 0.05, 0.2, 0.5):
            assert c.pk(k, 0.0) == c.pk_lin(k, 0.0)
    cl = cl_run.lensed_cl(2500)
    for key in ("tt", "ee", "te", "pp"):
        assert np.all(np.isfinite(cl[key][2:]))
    assert np.all(cl["tt"][2:] > 0) and np.all(cl["pp"][2:] > 0)
    for c in (cl_run, pk_run):
        c.struct_cleanup()
