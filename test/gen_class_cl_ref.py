#!/usr/bin/python3
"""Writes test/data/<name>_cl_{unlensed,lensed}.dat from a CLASS v3.3.4 run of test/data/<name>.ini
with cl_ref.pre (`./class <name>.ini cl_ref.pre` in CLASS's directory, the ini's root changed to
where you want the files): l(l+1)C_l/2pi to 8 significant digits, unlensed l TT EE TE phiphi,
lensed l TT EE TE BB, 2 <= l <= 2500, as test/test_fld.c and test/test_curvature.c read them.
usage: test/gen_class_cl_ref.py <CLASS output prefix, e.g. out/fld_ppf_cl_ref_00_> <name> [cpu minutes]
       [precision, when not cl_ref.pre as shipped: e.g. "cl_ref.pre with hyper_flat_approximation_nu = 33000"]"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
from classfile import read_columns as read  # noqa: E402

L_TOP = 2500


def main():
    prefix, name = sys.argv[1], sys.argv[2]
    cost = " (%s CPU minutes here)" % sys.argv[3] if len(sys.argv) > 3 else ""
    precision = sys.argv[4] if len(sys.argv) > 4 else "cl_ref.pre"
    for kind, suffix, cols in (("unlensed", "cl.dat", ("TT", "EE", "TE", "phiphi")),
                               ("lensed", "cl_lensed.dat", ("TT", "EE", "TE", "BB"))):
        t = read(prefix + suffix)
        n = L_TOP - 1
        assert np.array_equal(t["l"][:n], np.arange(2, L_TOP + 1)), "CLASS's rows are not l = 2, 3, ..."
        out = "test/data/%s_%s.dat" % (name, kind)
        with open(out, "w") as f:
            f.write("# CLASS v3.3.4 %s C_l of test/data/%s.ini at %s%s, written by\n"
                    "# test/gen_class_cl_ref.py: l(l+1)C_l/2pi, 8 significant digits.\n"
                    "# 1:l %s\n" % (kind, name, precision, cost, " ".join("%d:%s" % (i + 2, c) for i, c in enumerate(cols))))
            for i in range(n):
                f.write("%d %s\n" % (i + 2, " ".join("%.7e" % t[c][i] for c in cols)))
        print("wrote", out)


if __name__ == "__main__":
    main()
