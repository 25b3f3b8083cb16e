"""d P / d ln a_* of one run (vf_dpk_dlna_star = yes, include/anisotropic/epoch_derivative.h) from classy: the same
numbers as ./class's pk_dlna_star.dat, and P the same as pk()."""
import numpy as np

from conftest import read_class_file, run_class_params

from classy import Class

VF = {"h": 0.6736, "omega_b": 0.02237, "Omega_cdm": 1e-6, "Omega_vf": 0.26447, "m_vf": 1e-25,
      "gamma_k": "0, 1.5707963267948966", "output": "mPk", "P_k_max_1/Mpc": 0.5, "vf_dpk_dlna_star": "yes"}


def test_classy_against_the_file(class_bin, tmp_path):
    root = run_class_params(VF, tmp_path)
    f = read_class_file(root + "pk_dlna_star.dat")
    c = Class()
    c.set(VF)
    c.compute()
    k, pk, dpk = c.pk_dlna_star()
    h = VF["h"]
    assert np.allclose(k / h, f["k (h/Mpc)"], rtol=1e-10)
    assert np.allclose(pk[0] * h ** 3, f["P(gamma_k=0) (Mpc/h)^3"], rtol=1e-8)
    assert np.allclose(dpk[0] * h ** 3, f["dP/dlna*(gamma_k=0)"], rtol=1e-8, atol=1e-12 * np.abs(pk[0]).max())
    # gamma_k = pi/2: no frozen mode, a_* changes nothing
    assert np.max(np.abs(dpk[1] / pk[1])) < 1e-12
    # P is the run's own linear P at the modes
    assert np.allclose(pk[0], [c.pk_lin(kk, 0.0, 0.0) for kk in k], rtol=1e-8)
    assert np.max(np.abs(dpk[0] / pk[0])) > 1e-4  # the derivative is there at gamma_k = 0
    c.struct_cleanup()
