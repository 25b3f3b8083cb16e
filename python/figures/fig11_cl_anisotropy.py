"""The statistical anisotropy of the CMB of a vector field: the bipolar spherical harmonic coefficients
A^{L0}_{l,l+dl} (Hajian & Souradeep: <a_lm a*_l'm'> = sum_LM A^{LM}_{ll'} (-1)^m' C^{LM}_{l m l' -m'},
in the frame whose z axis is the field direction; classy's Class.cl_anisotropy) against l, for TT
(left) and phiphi (right, phi the lensing potential, unlensed), one curve per mass.

Normalisation: each coefficient is divided by the isotropic ones of the same multipoles,
    A^{L0}_{l,l+dl} / N_{l,l+dl},   N_{l,l+dl} = (-1)^l sqrt(A^{00}_{ll} A^{00}_{l+dl,l+dl}),
with A^{00}_{ll} = (-1)^l sqrt(2l+1) C_l, so N_{l,l+dl} = (-1)^l [(2l+1)(2l+2dl+1)]^{1/4} sqrt(C_l C_{l+dl})
(the product under the root is positive for even dl) and N_{ll} = A^{00}_{ll}: for dl = 0 the curves are
A^{L0}_{ll} / A^{00}_{ll}. The (-1)^l takes out the sign that the Clebsch-Gordan coefficients
C^{L0}_{l m l+dl -m} carry at every l (for m = 0 it is that of (-1)^{(2l+dl+L)/2}, i.e. (-1)^l up to
a sign fixed by dl and L), so the curves are smooth in l. Rows: (L, dl) = (2, 0), (2, 2), (4, 0),
(4, 2), (4, 4). Unlensed spectra to l_max_scalars = 2500, default precision, 1e-22 to 1e-26 eV.

The coefficients come from classy (`make python` first); a run's coefficients are cached in
output/figures/fig11_<mass>.npz with its input and the module's build, so a rerun only plots. Needs Class.cl_anisotropy;
without it the script stops and says so. Run time measured: 32 s wall / 59 CPU s for the five runs on
this 2-core machine, quiet (91 s while others used it, load about 5), 1.5 s from the cache. It prints the largest
|normalised coefficient| of each mass (1e-24 eV: TT A^20_ll/A^00_ll 5.2e-4, phiphi 9.6e-3; L = 4 at
most 3.4e-5). The y axes are symmetric-logarithmic, linear within +-1e-6."""
import json
import os
import sys

import numpy as np

from common import OUT, build_stamp, mass_label, plt, save, vfdm

try:
    from classy import Class
except ImportError as e:
    sys.exit("fig11: cannot import classy (%s): run `make python` first" % e)
if not hasattr(Class, "cl_anisotropy"):
    sys.exit("fig11: this classy has no Class.cl_anisotropy (the anisotropy coefficients of SPEC 8.1): "
             "build a checkout that has it with `make python`")

MASSES = [1e-22, 1e-23, 1e-24, 1e-25, 1e-26]
L_MAX = 2500
CL = {"output": "tCl, lCl", "l_max_scalars": L_MAX}  # unlensed: the couplings are
PAIRS = ["tt", "pp"]
ROWS = [(2, 0), (2, 2), (4, 0), (4, 2), (4, 4)]
PAIR_LABEL = {"tt": "TT", "pp": r"\phi\phi"}


def _key(name):
    """'ell' or ('tt', 2, 0) from a cache file's array name 'ell' or 'tt_2_0'."""
    if name == "ell":
        return name
    pair, L, dl = name.split("_")
    return pair, int(L), int(dl)


def coefficients(m):
    """{'ell': l, (pair, L, dl): A^{L0}_{l,l+dl}} for mass m, from classy or the cache."""
    params = vfdm(m, **CL)
    path = os.path.join(OUT, "fig11_m%d.npz" % round(-np.log10(m)))
    text = json.dumps(params, sort_keys=True) + "\n" + build_stamp(sys.modules["classy"].__file__)
    if os.path.exists(path):
        cached = np.load(path)
        if str(cached["params"]) == text:
            return {_key(k): cached[k] for k in cached.files if k != "params"}
    cosmo = Class()
    cosmo.set(params)
    cosmo.compute()
    a = cosmo.cl_anisotropy(L_MAX)
    cosmo.struct_cleanup()
    out = {"ell": np.asarray(a["ell"])}
    for pair in PAIRS:
        if pair not in a:
            sys.exit("fig11: cl_anisotropy(%d) has no '%s' (keys: %s)" % (L_MAX, pair, ", ".join(map(str, a))))
        for L, dl in [(0, 0)] + ROWS:
            out[(pair, L, dl)] = np.asarray(a[pair][(L, dl)], dtype=float)
    os.makedirs(OUT, exist_ok=True)
    np.savez(path, params=text, **{k if k == "ell" else "%s_%d_%d" % k: v for k, v in out.items()})  # tt_2_0, ...
    return out


def normalised(c, pair, L, dl):
    """(l, A^{L0}_{l,l+dl} / N_{l,l+dl}) for 2 <= l <= L_MAX - dl, N as in the docstring."""
    ell, a00, a = c["ell"], c[(pair, 0, 0)], c[(pair, L, dl)]
    l = ell[2:len(ell) - dl]
    norm = (-1.0) ** l * np.sqrt(a00[l] * a00[l + dl])  # = A^{00}_{ll} for dl = 0
    return l, a[l] / norm


fig, axes = plt.subplots(len(ROWS), len(PAIRS), figsize=(10, 2.6 * len(ROWS)), sharex=True)
for i, m in enumerate(MASSES):
    c = coefficients(m)
    for col, pair in enumerate(PAIRS):
        for row, (L, dl) in enumerate(ROWS):
            l, y = normalised(c, pair, L, dl)
            axes[row, col].plot(l, y, color="C%d" % i, label=mass_label(m))
    print("%s: max |normalised A^{L0}_{l,l+dl}| %s" % (mass_label(m), ", ".join(
        "%s(%d,%d) %.3g" % (pair, L, dl, np.abs(normalised(c, pair, L, dl)[1]).max())
        for pair in PAIRS for L, dl in ROWS)))
for col, pair in enumerate(PAIRS):
    X = PAIR_LABEL[pair]
    for row, (L, dl) in enumerate(ROWS):
        ax = axes[row, col]
        ax.set_xscale("log")
        ax.set_yscale("symlog", linthresh=1e-6)  # the heavy masses' small coefficients stay visible
        ax.axhline(0, color="k", lw=0.5)
        second = r"\ell" if dl == 0 else r"\ell+%d" % dl
        if dl == 0:
            label = r"$A^{%d0,%s}_{\ell\ell} / A^{00,%s}_{\ell\ell}$" % (L, X, X)
        else:
            label = r"$A^{%d0,%s}_{\ell,%s} / N_{\ell,%s}$" % (L, X, second, second)
        ax.set_ylabel(label, fontsize=9)
    axes[-1, col].set_xlabel(r"$\ell$")
    title = r"$%s$, frame of the field direction; " % X
    title += r"$N_{\ell,\ell'} = (-1)^\ell \sqrt{A^{00}_{\ell\ell} A^{00}_{\ell'\ell'}}$"
    axes[0, col].set_title(title, fontsize=10)
axes[0, 0].legend(fontsize=8)
fig.tight_layout()
save(fig, "fig11_cl_anisotropy")
