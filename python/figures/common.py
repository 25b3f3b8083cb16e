"""Shared by the figure scripts: runs ./class on an ini made from a dict (cached in output/figures/ by
content: a rerun with the same input and the same ./class build reuses the files), reads CLASS-format
files, saves PNGs.
Each figure script is one command: /usr/bin/python3 python/figures/figN_*.py (after `make`)."""
import os
import re
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CLASS_BIN = os.environ.get("CLASS_BIN", os.path.join(ROOT, "class"))
OUT = os.path.join(ROOT, "output", "figures")
sys.path.insert(0, os.path.join(ROOT, "python"))
from classfile import read_columns  # noqa: E402

# the cosmology of the paper and of ../shared/reference (Planck 2018-like)
BASE = {"h": 0.6736, "T_cmb": 2.7255, "omega_b": 0.02237, "N_ur": 3.046, "YHe": 0.245,
        "reio_parametrization": "reio_camb", "z_reio": 7.67, "A_s": 2.1e-9, "n_s": 0.9649, "k_pivot": 0.05}
OMEGA_DM = 0.26447  # omega = 0.12
PI = np.pi


def lcdm(**extra):
    return dict(BASE, omega_cdm=0.12, **extra)


def vfdm(m, **extra):
    return dict(BASE, Omega_cdm=1e-6, Omega_vf=OMEGA_DM, m_vf=m, **extra)


def sfdm(m, **extra):
    return dict(BASE, Omega_cdm=1e-6, Omega_sf=OMEGA_DM, m_sf=m, **extra)


def _value(v):
    if isinstance(v, (list, tuple)):
        return ", ".join(_value(x) for x in v)
    if isinstance(v, float):
        return repr(v)
    return str(v)


def build_stamp(path):
    """Size and modification time of a built file (./class, the classy module): a rebuild changes it,
    and the cached runs made with the previous build are made again."""
    st = os.stat(path)
    return "%s %d %d" % (path, st.st_size, st.st_mtime_ns)


def run(name, params):
    """./class on params (written to output/figures/<name>.ini); returns the root of its files."""
    os.makedirs(OUT, exist_ok=True)
    root = os.path.join(OUT, name + "_")
    text = "".join("%s = %s\n" % (k, _value(v)) for k, v in params.items()) + "root = %s\n" % root
    ini = os.path.join(OUT, name + ".ini")
    done = os.path.join(OUT, name + ".done")
    if not os.path.exists(CLASS_BIN):
        sys.exit("figures: %s not found: run `make` first" % CLASS_BIN)
    stamp = build_stamp(CLASS_BIN)
    if os.path.exists(done) and open(ini).read() == text and open(done).read() == stamp:
        return root
    with open(ini, "w") as f:
        f.write(text)
    result = subprocess.run([CLASS_BIN, ini], capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit("figures: ./class %s failed:\n%s" % (ini, result.stderr))
    with open(done, "w") as f:
        f.write(stamp)
    return root


def read(path):
    """A CLASS-format file as {column name: array} (python/classfile.py)."""
    return read_columns(path)


def derived(root):
    """The derived parameters of <root>parameters.ini (run with write parameters = yes)."""
    out = {}
    for line in open(root + "parameters.ini"):
        m = re.match(r"# (\S+) = (\S+)", line)
        if m:
            out[m.group(1)] = float(m.group(2))
    return out


def mass_label(m):
    return r"$m = 10^{%d}$ eV" % round(np.log10(m))


def save(fig, name):
    path = os.path.join(OUT, name + ".png")
    fig.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(fig)
    print(path)
    return path
