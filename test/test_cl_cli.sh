#!/bin/sh
# The CMB outputs from the command line: bad input (l_max_scalars out of [2, 5000], lensing
# without lCl, an unknown format, cl_isotropic_nodes, cl_modulation_g_star) exits 1 naming the key; a
# vector field's run writes the isotropic part, one file per angle and the couplings; a small run
# writes cl.dat and cl_lensed.dat in CLASS's layout, and CAMB's with format = camb.
# Prints "test_cl_cli.sh: N passed, N failed".
. test/cli_lib.sh

printf 'output = tCl\nl_max_scalars = 1\n' >"$tmp/lmin.ini"
expect_error "l_max_scalars below 2" "lmin.ini:2: key 'l_max_scalars': 1 must be in [2, 5000]" "$tmp/lmin.ini"
printf 'output = tCl\nl_max_scalars = 6000\n' >"$tmp/lmax.ini"
expect_error "l_max_scalars above 5000" "lmax.ini:2: key 'l_max_scalars': 6000 must be in [2, 5000]" "$tmp/lmax.ini"
printf 'output = tCl, pCl\nlensing = yes\n' >"$tmp/lens.ini"
expect_error "lensing without lCl" "lens.ini:2: key 'lensing': lensed spectra need the lensing potential" "$tmp/lens.ini"
printf 'output = tCl\nformat = fits\n' >"$tmp/format.ini"
expect_error "unknown format" "format.ini:2: key 'format'" "$tmp/format.ini"
printf 'output = tCl\nomega_cdm = 0\nOmega_vf = 0.26\nm_vf = 1e-24\ngamma_k = 0, 1.5\nl_max_scalars = 200\ncl_isotropic_nodes = 0\n' >"$tmp/vfn.ini"
expect_error "cl_isotropic_nodes out of range" "vfn.ini:7: key 'cl_isotropic_nodes': 0 must be in [1, 16]" "$tmp/vfn.ini"
printf 'output = tCl\nomega_cdm = 0\nOmega_vf = 0.26\nm_vf = 1e-24\ngamma_k = 0, 1.5\nl_max_scalars = 200\nroot = %s/vf_\n' "$tmp" >"$tmp/vf.ini"
"$CLASS_BIN" "$tmp/vf.ini" >"$tmp/out" 2>"$tmp/err"
check "a vector field's C_l: the isotropic part, one file per angle, the couplings" "[ $? -eq 0 ] && [ -s '$tmp/vf_cl.dat' ] && [ -s '$tmp/vf_cl_g0.dat' ] && [ -s '$tmp/vf_cl_g1.dat' ] && [ ! -e '$tmp/vf_cl_g2.dat' ] && [ -s '$tmp/vf_cl_anisotropy.dat' ]"
check "cl_anisotropy.dat: l = 2 .. 200, 10 columns (TT: L, dl = 00 20 22 40 42 44 60 62 64)" "[ \"\$(grep -v '^#' '$tmp/vf_cl_anisotropy.dat' | awk 'END {print \$1, NF}')\" = '200 10' ]"
printf 'cl_anisotropy = no\ncl_isotropic_nodes = 4\nroot = %s/vfno_\n' "$tmp" >"$tmp/no.pre"
"$CLASS_BIN" "$tmp/vf.ini" "$tmp/no.pre" >"$tmp/out" 2>"$tmp/err"
check "cl_anisotropy = no: the isotropic part and the angles, no couplings file" "[ $? -eq 0 ] && [ -s '$tmp/vfno_cl.dat' ] && [ -s '$tmp/vfno_cl_g1.dat' ] && [ ! -e '$tmp/vfno_cl_anisotropy.dat' ]"
check "cl_anisotropy = no: the same isotropic part (1e-10)" "paste '$tmp/vf_cl.dat' '$tmp/vfno_cl.dat' | awk '!/^#/ {d = \$2 / \$4 - 1; if (d < 0) d = -d; if (d > m) m = d} END {exit !(m < 1e-10)}'"
printf 'output = tCl\nomega_cdm = 0\nOmega_vf = 0.26\nm_vf = 1e-24\nl_max_scalars = 6\nroot = %s/vf6_\n' "$tmp" >"$tmp/vf6.ini"
"$CLASS_BIN" "$tmp/vf6.ini" >"$tmp/out" 2>"$tmp/err"
check "couplings at the smallest l_max_scalars, 6 (l = 2 alone reaches l + 4)" "[ $? -eq 0 ] && [ \"\$(grep -v '^#' '$tmp/vf6_cl_anisotropy.dat' | awk 'END {print \$1}')\" = 6 ]"
printf 'output = tCl\nomega_cdm = 0\nOmega_vf = 0.26\nm_vf = 1e-24\nl_max_scalars = 5\n' >"$tmp/vf5.ini"
expect_error "couplings with l_max_scalars = 5" "vf5.ini:5: key 'l_max_scalars': the couplings of l to l + 4 need l_max_scalars >= 6" "$tmp/vf5.ini"
printf 'output = tCl\nl_max_scalars = 100\ncl_anisotropy = no\nroot = %s/lno_\n' "$tmp" >"$tmp/lno.ini"
"$CLASS_BIN" "$tmp/lno.ini" >"$tmp/out" 2>"$tmp/err"
check "cl_anisotropy without a vector field: a note naming it, exit 0" "[ $? -eq 0 ] && grep -q \"lno.ini:3: key 'cl_anisotropy' has no effect here\" '$tmp/err'"
printf 'output = tCl, mPk\ncl_modulation_g_star = 0.1\nl_max_scalars = 200\n' >"$tmp/gmpk.ini"
expect_error "the test modulation with mPk" "gmpk.ini:2: key 'cl_modulation_g_star': the modulation acts on the C_l only" "$tmp/gmpk.ini"
printf 'output = tCl\ncl_modulation_g_star = -1.5\nl_max_scalars = 200\n' >"$tmp/gneg.ini"
expect_error "a modulation making P_R negative" "gneg.ini:2: key 'cl_modulation_g_star': -1.5 must be in (-1, 10)" "$tmp/gneg.ini"

printf 'output = tCl, pCl, lCl\nlensing = yes\nl_max_scalars = 300\ndelta_l_max = 300\ndelta_l_max_tp = 300\nroot = %s/run_\n' "$tmp" >"$tmp/good.ini"
"$CLASS_BIN" "$tmp/good.ini" >"$tmp/out" 2>"$tmp/err"
check "a C_l run exits 0" "[ $? -eq 0 ]"
check "cl.dat: CLASS's title line" "grep -q '^# 1:l     2:TT                     3:EE                     4:TE                     5:BB                     6:phiphi                 7:TPhi                   8:Ephi' '$tmp/run_cl.dat'"
check "cl.dat: l = 2 .. 600 (l_max + delta_l_max_tp)" "[ \"\$(grep -v '^#' '$tmp/run_cl.dat' | head -1 | awk '{print \$1}')\" = 2 ] && [ \"\$(tail -1 '$tmp/run_cl.dat' | awk '{print \$1}')\" = 600 ]"
check "cl_lensed.dat: l = 2 .. 300" "[ \"\$(tail -1 '$tmp/run_cl_lensed.dat' | awk '{print \$1}')\" = 300 ]"
check "cl_lensed.dat: lensed header" "grep -q 'dimensionless total lensed \[l(l+1)/2pi\] C_l' '$tmp/run_cl_lensed.dat'"
check "no .part files left" "! ls '$tmp'/*.part >/dev/null 2>&1"

printf 'format = camb\nroot = %s/camb_\n' "$tmp" >"$tmp/camb.pre"
"$CLASS_BIN" "$tmp/good.ini" "$tmp/camb.pre" >"$tmp/out" 2>"$tmp/err"
check "format = camb exits 0" "[ $? -eq 0 ]"
check "format = camb: CAMB's column order" "grep -q '^# 1:l     2:TT                     3:EE                     4:BB                     5:TE                     6:dd                     7:dT                     8:dE' '$tmp/camb_cl_lensed.dat'"
# TT in muK^2: the class value times (T_cmb 1e6)^2 = 7.428e12
check "format = camb: muK^2" "awk 'NR == FNR && !/^#/ && \$1 == 100 {c = \$2} NR != FNR && !/^#/ && \$1 == 100 {r = \$2 / (c * 2.7255e6 * 2.7255e6)} END {exit !(r > 0.999999 && r < 1.000001)}' '$tmp/run_cl.dat' '$tmp/camb_cl.dat'"

echo "test_cl_cli.sh: $passed passed, $failed failed"
[ $failed -eq 0 ]
