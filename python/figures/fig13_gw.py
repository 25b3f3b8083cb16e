"""The gravitational waves the scalar modes source through the vector field's Bianchi I background (output = gw,
doc/vfdm-gravitational-waves.md): Omega_GW h^2 today against f, the field as all the dark matter at 1e-22 ... 1e-26
eV (gamma_k = pi/4, pi/2; the isotropic part). Dashed: where the code's notes say the result is not reliable
(modes that saw the field oscillate near or inside the horizon, k tau_cut > 0.1; the whole curve when the field's
early share exceeds 0.006, where the first-order source cancels to 13 %). The modes reach 100/Mpc (1.5e-13 Hz).
Sensitivities, from published numbers:
- pulsar timing: NANOGrav 15-yr (Agazie et al. 2023, ApJL 951 L8), h_c = A (f/yr^-1)^(-2/3), A = 2.4e-15, over
  2e-9 ... 3e-8 Hz, Omega_GW h^2 = 2 pi^2 f^2 h_c^2 / (3 (100 km/s/Mpc)^2);
- CMB B modes: r_0.05 < 0.036 (BICEP/Keck 2021, PRL 127, 151301), the primordial waves' Omega_GW h^2 =
  Omega_r h^2 r A_s / 24 (radiation-era plateau), times (1 + k_eq/k)^2 for the modes that entered in the matter era
  (an approximation of the transfer function), over the frequencies l = 2 ... 200 probe (k ~ l / 14000 Mpc)."""
import numpy as np

from common import plt, read, run, save, vfdm

MASSES = [1e-22, 1e-23, 1e-24, 1e-25, 1e-26]
H100 = 100e3 / 3.085677581282e22  # 100 km/s/Mpc in 1/s
C_OVER_MPC = 299792458.0 / 3.085677581282e22  # c / Mpc in 1/s: f = k c / (2 pi)

fig, ax = plt.subplots(figsize=(7.5, 5))
h = 0.6736
for m, color in zip(MASSES, plt.cm.viridis(np.linspace(0, 0.9, len(MASSES)))):
    root = run("fig13_%.0e" % m, vfdm(m, gamma_k="0.785398163397, 1.570796326795", output="mPk, gw",
                                      **{"P_k_max_1/Mpc": 100}))
    g = read(root + "gw.dat")
    header = open(root + "gw.dat").read()
    f, om = g["f [Hz]"], g["Omega_GW"] * h ** 2
    all_unreliable = "share before it oscillates is" in header and "> 0.006" in header
    k_osc = np.inf
    for line in header.splitlines():
        if "the modes above k =" in line:
            k_osc = float(line.split("the modes above k =")[1].split()[0])
    good = (g["k [1/Mpc]"] <= k_osc) & (not all_unreliable)
    label = "%g eV" % m + (" (not reliable: early share)" if all_unreliable else "")
    ax.loglog(f, np.where(good, om, np.nan), color=color, label=label)
    ax.loglog(f, np.where(good, np.nan, om), color=color, ls="--")

# pulsar timing (NANOGrav 15-yr)
f_pta = np.geomspace(2e-9, 3e-8, 50)
hc = 2.4e-15 * (f_pta * 3.15576e7) ** (-2. / 3.)
ax.fill_between(f_pta, 2 * np.pi ** 2 * f_pta ** 2 * hc ** 2 / (3 * H100 ** 2), 1e-4, color="tab:red", alpha=0.2,
                label="NANOGrav 15-yr signal")
# CMB B modes (r < 0.036): l = 2 ... 200
k_cmb = np.geomspace(2 / 14000., 200 / 14000., 50)
k_eq = 0.0103
plateau = 4.15e-5 * 0.036 * 2.1e-9 / 24
ax.fill_between(k_cmb * C_OVER_MPC / (2 * np.pi), plateau * (1 + k_eq / k_cmb) ** 2, 1e-4, color="tab:blue",
                alpha=0.2, label="CMB B modes, r < 0.036 (excluded)")
ax.set_xlim(1e-19, 1e-7)
ax.set_ylim(1e-40, 1e-4)
ax.set_xlabel("f [Hz]")
ax.set_ylabel(r"$\Omega_{\rm GW}\, h^2$ today")
ax.set_title("Waves sourced by the scalar modes (vector field as all the dark matter)")
ax.legend(fontsize=7, loc="lower right")
save(fig, "fig13_gw")
