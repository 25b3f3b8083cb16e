"""The background shear's CMB quadrupole (include/anisotropic/shear_quadrupole.h) of `write parameters`, against a
quadrature of our own: int sigma_A dtau = int sigma_A / (aH) d ln a over the background file's rows
(uniform in ln a), by Simpson's rule, from z_rec to today; a_20 = -sqrt(4 pi / 5) times it."""
import numpy as np

from conftest import read_class_file, run_class_params

VF = {"h": 0.6736, "omega_b": 0.02237, "Omega_cdm": 1e-6, "Omega_vf": 0.26447, "m_vf": 1e-24,
      "write background": "yes", "write parameters": "yes"}


def derived(path):
    out = {}
    for line in open(path):
        if line.startswith("# ") and " = " in line:
            key, value = line[2:].split(" = ", 1)
            out[key.strip()] = float(value.split()[0])
    return out


def lagrange4(x, xs, ys):
    return sum(ys[i] * np.prod([(x - xs[j]) / (xs[i] - xs[j]) for j in range(4) if j != i]) for i in range(4))


def test_against_the_background_file(class_bin, tmp_path):
    root = run_class_params(VF, tmp_path)
    d = derived(root + "parameters.ini")
    bg = read_class_file(root + "background.dat")
    loga = -np.log1p(bg["z"])
    f = bg["sigma_A_vf [1/Mpc]"] / (np.exp(loga) * bg["H [1/Mpc]"])
    start = -np.log1p(d["z_rec"])
    i0 = np.searchsorted(loga, start)  # first row after z_rec
    rows = len(loga) - i0
    if (rows - 1) % 2:  # Simpson needs an even number of intervals: the first one joins the partial piece
        i0 += 1
    h = loga[i0 + 1] - loga[i0]
    w = np.ones(len(loga) - i0)
    w[1:-1:2], w[2:-1:2] = 4, 2
    simpson = h / 3 * np.sum(w * f[i0:])
    # from z_rec to row i0: 4-point Lagrange through the neighbouring rows, 5-point Gauss-Legendre
    xs, ys = loga[i0 - 2:i0 + 2], f[i0 - 2:i0 + 2]
    gx, gw = np.polynomial.legendre.leggauss(5)
    mid, half = 0.5 * (loga[i0] + start), 0.5 * (loga[i0] - start)
    partial = half * sum(wk * lagrange4(mid + half * xk, xs, ys) for xk, wk in zip(gx, gw))
    ours = simpson + partial
    print("int sigma_A dtau: ours %.10e, quadrature of the file %.10e" % (d["shear_int_sigma_dtau"], ours))
    assert abs(d["shear_int_sigma_dtau"] / ours - 1) < 1e-6, (d["shear_int_sigma_dtau"], ours)
    assert abs(d["shear_a20"] / (-np.sqrt(4 * np.pi / 5) * d["shear_int_sigma_dtau"]) - 1) < 1e-12
    assert abs(d["shear_sigma_over_H0"] / f[-1] - 1) < 1e-6
    assert abs(d["shear_a20_muK"] / (d["shear_a20"] * 2.7255e6) - 1) < 1e-9


def test_no_shear_without_a_vector_field(class_bin, tmp_path):
    root = run_class_params({"h": 0.6736, "omega_cdm": 0.12, "write parameters": "yes"}, tmp_path)
    assert "shear_a20" not in derived(root + "parameters.ini")
