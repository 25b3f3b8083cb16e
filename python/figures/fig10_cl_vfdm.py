"""The CMB of a vector field: C_l^TT and C_l^phiphi against Lambda-CDM for several masses (upper row,
the statistically isotropic part, cl.dat / cl_lensed.dat, what raw_cl() / lensed_cl() return), and
gamma_k = pi/2 against gamma_k = 0 (lower row, the per-angle spectra C_l(gamma) of cl_g<i>.dat /
cl_lensed_g<i>.dat, raw_cl(gamma_k=...) / lensed_cl(gamma_k=...): the spectra if every mode had
that angle, class.VFDM's tCl at theta_Ak = gamma). TT is lensed, phiphi unlensed; l_max_scalars = 2500,
default precision (cl_isotropic_nodes = 3). Six runs of ./class (five masses and Lambda-CDM), cached
in output/figures/ like the other figures: measured 38 s wall / 71 CPU s for all six on this 2-core
machine, quiet (69 s wall while others used it, load 3; test_figures allows 60 s), 1.5 s for a
rerun from the cache. It prints the largest
differences of each mass (1e-24 eV: lensed TT 0.29 %, phiphi 31 % at l = 2500; pi/2 against 0:
TT 0.35 %, phiphi 6.2 %). The y axes are symmetric-logarithmic, linear within +-0.01 %."""
import numpy as np

from common import PI, lcdm, mass_label, plt, read, run, save, vfdm

MASSES = [1e-22, 1e-23, 1e-24, 1e-25, 1e-26]
CL = {"output": "tCl, lCl", "lensing": "yes", "l_max_scalars": 2500, "cl_anisotropy": "no"}  # fig11 has those
L_MAX = 2500
LINTHRESH = 0.01  # [%]: the y axes are linear within +-0.01 %, logarithmic beyond


def spectra(root, suffix=""):
    """(l, lensed TT, unlensed phiphi) of <root>cl[_lensed]<suffix>.dat, l = 2..L_MAX (the files'
    l(l+1) C_l / 2pi: ratios need no conversion)."""
    lensed = read(root + "cl_lensed%s.dat" % suffix)
    raw = read(root + "cl%s.dat" % suffix)
    keep_l, keep_r = lensed["l"] <= L_MAX, raw["l"] <= L_MAX
    assert np.array_equal(lensed["l"][keep_l], raw["l"][keep_r])
    return lensed["l"][keep_l], lensed["TT"][keep_l], raw["phiphi"][keep_r]


l, tt_cdm, pp_cdm = spectra(run("fig10_lcdm", lcdm(**CL)))
fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
for i, m in enumerate(MASSES):
    root = run("fig10_m%d" % round(-np.log10(m)), vfdm(m, gamma_k=[0, PI / 2], **CL))
    l_vf, tt, pp = spectra(root)
    _, tt0, pp0 = spectra(root, "_g0")
    _, tt2, pp2 = spectra(root, "_g1")
    assert np.array_equal(l_vf, l)
    color = "C%d" % i
    largest = [100 * np.abs(x).max() for x in (tt / tt_cdm - 1, pp / pp_cdm - 1, tt2 / tt0 - 1, pp2 / pp0 - 1)]
    print("%s: max |difference| TT %.3g %%, phiphi %.3g %%; pi/2 against 0: TT %.3g %%, phiphi %.3g %%"
          % (mass_label(m), *largest))
    axes[0, 0].plot(l, 100 * (tt / tt_cdm - 1), color=color, label=mass_label(m))
    axes[0, 1].plot(l, 100 * (pp / pp_cdm - 1), color=color)
    axes[1, 0].plot(l, 100 * (tt2 / tt0 - 1), color=color)
    axes[1, 1].plot(l, 100 * (pp2 / pp0 - 1), color=color)
axes[0, 0].set_ylabel(r"$C_\ell^{TT} / C_\ell^{TT,\Lambda\mathrm{CDM}} - 1$ [%] (lensed, isotropic part)")
axes[0, 1].set_ylabel(r"$C_\ell^{\phi\phi} / C_\ell^{\phi\phi,\Lambda\mathrm{CDM}} - 1$ [%] (isotropic part)")
axes[1, 0].set_ylabel(r"$C_\ell^{TT}(\gamma_k = \pi/2) / C_\ell^{TT}(0) - 1$ [%] (lensed)")
axes[1, 1].set_ylabel(r"$C_\ell^{\phi\phi}(\gamma_k = \pi/2) / C_\ell^{\phi\phi}(0) - 1$ [%]")
for ax in axes.flat:
    ax.set_xscale("log")
    ax.set_yscale("symlog", linthresh=LINTHRESH)  # the heavy masses' tiny differences stay visible
    ax.axhline(0, color="k", lw=0.5)
for ax in axes[1]:
    ax.set_xlabel(r"$\ell$")
axes[0, 0].legend(fontsize=8)
fig.tight_layout()
save(fig, "fig10_cl_vfdm")
