#!/usr/bin/python3
"""The C_l references of test/test_curvature.c (run once, by hand, after the CLASS runs below).

CLASS v3.3.4's cl_ref.pre is not run for the curved models (26 min each on the shared machine), so
each reference is built from runs that exist:
  C_l(Omega_k, cl_ref) ~ C_l(flat, cl_ref) x C_l(Omega_k, default) / C_l(flat, default),
TE as C_l(flat, cl_ref) + C_l(Omega_k, default) - C_l(flat, default) (it crosses zero). C_l(flat,
cl_ref) is ../shared/reference/lcdm_cl_ref_cl*.dat; the default-precision runs are ./class
test/data/curv_{m,p,0}_cl.ini (0: the same input flat, so that CLASS's default-precision error
cancels in the ratio where it does not depend on the curvature). Written as curv_{m,p}_cl_*.dat:
l(l+1)C_l/2pi rounded to 8 significant digits, unlensed l TT EE TE phiphi, lensed l TT EE TE BB,
2 <= l <= 2500.
usage: test/gen_curv_cl_ref.py <shared reference dir> <CLASS output dir>"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
from classfile import read_columns as read  # noqa: E402


def main():
    ref_dir, out_dir = sys.argv[1], sys.argv[2]
    for model, omk in (("m", "-0.01"), ("p", "+0.01")):
        for kind, suffix, cols in (("unlensed", "cl.dat", ("TT", "EE", "TE", "phiphi")),
                                   ("lensed", "cl_lensed.dat", ("TT", "EE", "TE", "BB"))):
            lref = read("%s/lcdm_cl_ref_%s" % (ref_dir, suffix))
            ldef = read("%s/curv_0_cl_00_%s" % (out_dir, suffix))
            cdef = read("%s/curv_%s_cl_00_%s" % (out_dir, model, suffix))
            n = 2499
            assert all(np.array_equal(t["l"][:n], np.arange(2, 2501)) for t in (lref, ldef, cdef))
            out = "test/data/curv_%s_cl_%s.dat" % (model, kind)
            with open(out, "w") as f:
                f.write("# CLASS v3.3.4 %s C_l with Omega_k = %s (test/data/curv_%s_cl.ini) at cl_ref.pre's accuracy, built\n"
                        "# by test/gen_curv_cl_ref.py: flat at cl_ref.pre times the curved / flat ratio at CLASS's default\n"
                        "# precision (TE: plus the difference). l(l+1)C_l/2pi, 8 significant digits.\n"
                        "# 1:l %s\n" % (kind, omk, model, " ".join("%d:%s" % (i + 2, c) for i, c in enumerate(cols))))
                for i in range(n):
                    v = []
                    for c in cols:
                        if c == "TE":
                            v.append(lref[c][i] + cdef[c][i] - ldef[c][i])
                        else:
                            v.append(lref[c][i] * cdef[c][i] / ldef[c][i])
                    f.write("%d %s\n" % (i + 2, " ".join("%.7e" % x for x in v)))
            print("wrote", out)


if __name__ == "__main__":
    main()
