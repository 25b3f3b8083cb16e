#!/usr/bin/env python3
"""Writes test/data/cl5000_ref.dat, the reference of test/test_cl_high_l.c: CLASS v3.3.4 at its
most accurate setting to l = 5000, unlensed and lensed TT and EE.
The CLASS run (in /work/peers/class_public: ./class cl5000.ini cl_ref.pre; about 40 CPU minutes and
6.5 GB) takes the reference cosmology of test/chain.h with recombination = HyRec (CLASS's
default), omega_cdm = 0.12, output = tCl,pCl,lCl, lensing = yes, l_max_scalars = 5000 (its
unlensed spectra then reach 6000, cl_ref.pre's delta_l_max = 1000).
Usage: gen_cl5000_ref.py CLASS_CL CLASS_CL_LENSED (the run's <root>cl.dat and <root>cl_lensed.dat)"""
import sys
import numpy as np

L_MAX = 5000
cl, le = np.loadtxt(sys.argv[1]), np.loadtxt(sys.argv[2])
u = {int(r[0]): r for r in cl}
d = {int(r[0]): r for r in le}
with open("test/data/cl5000_ref.dat", "w") as f:
    f.write("# CLASS v3.3.4, cl_ref.pre, recombination = HyRec, l_max_scalars = 5000 (made by\n"
            "# test/gen_cl5000_ref.py, which says how): l(l+1)C_l/2pi, 8 significant digits\n"
            "# 1:l 2:TT 3:EE (unlensed) 4:TT 5:EE (lensed)\n")
    for l in range(2, L_MAX + 1):
        f.write("%d %.7e %.7e %.7e %.7e\n" % (l, u[l][1], u[l][2], d[l][1], d[l][2]))
