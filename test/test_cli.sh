#!/bin/sh
# The command line on bad input: each kind of error exits non-zero with a message naming the file,
# the line and the key. Prints "test_cli.sh: N passed, N failed".
. test/cli_lib.sh

printf 'h = 0.7\nomgea_b = 0.022\n' >"$tmp/unknown.ini"
expect_error "unknown key" "unknown.ini:2: unknown key 'omgea_b' (did you mean 'omega_b'?)" "$tmp/unknown.ini"

printf '# comment\nh = 0.7x\n' >"$tmp/number.ini"
expect_error "unparsable number" "number.ini:2: key 'h': cannot read '0.7x' as a number" "$tmp/number.ini"

printf 'h = 0.7\nH0 = 70\n' >"$tmp/twice.ini"
expect_error "given twice" "twice.ini:1: key 'h' and $tmp/twice.ini:2: key 'H0': the same quantity is given twice" "$tmp/twice.ini"

printf 'omega_b = 0.02\nomega_cdm = -0.1\n' >"$tmp/negative.ini"
expect_error "negative density" "negative.ini:2: key 'omega_cdm': omega_cdm = -0.1 must not be negative" "$tmp/negative.ini"

printf 'T_cmb = 0\n' >"$tmp/tcmb.ini"
expect_error "outside physics" "tcmb.ini:1: key 'T_cmb'" "$tmp/tcmb.ini"

printf 'Omega_k = 0.01\nOmega_vf = 0.1\nm_vf = 1e-24\n' >"$tmp/curved.ini"
expect_error "curvature in Bianchi I" "curved.ini:1: key 'Omega_k': Omega_k = 0.01 with a vector field in Bianchi I" "$tmp/curved.ini"

printf 'gauge = newtonian\n' >"$tmp/gauge.ini"
expect_error "unsupported gauge" "gauge.ini:1: key 'gauge': 'newtonian' is not computed by vfclass; available: synchronous" "$tmp/gauge.ini"

printf 'recombination = Saha\n' >"$tmp/saha.ini"
expect_error "unknown recombination" "saha.ini:1: key 'recombination': unknown recombination = Saha (use HyRec or RECFAST)" "$tmp/saha.ini"

expect_error "missing file" "cannot open input file '$tmp/absent.ini'" "$tmp/absent.ini"

printf 'write background = yes\nroot = %s/no/such/folder/run_\n' "$tmp" >"$tmp/root.ini"
expect_error "unwritable root" "root.ini:2: key 'root': cannot write output files" "$tmp/root.ini"

printf 'h = 0.7\n' >"$tmp/base.ini"
printf 'h = 0.6x\n' >"$tmp/override.pre"
expect_error "later file overrides" "override.pre:1: key 'h'" "$tmp/base.ini" "$tmp/override.pre"

printf 'write background = yes\nroot = %s/run_\n' "$tmp" >"$tmp/good.ini"
expect_ok "background only run" "$tmp/good.ini"
if [ -s "$tmp/run_background.dat" ] && grep -q "gr.fac. f" "$tmp/run_background.dat" && [ ! -e "$tmp/run_background.dat.part" ]; then
  passed=$((passed + 1))
else
  failed=$((failed + 1)); echo "FAIL background file not written or incomplete"
fi

# expect_text NAME FILE TEXT: the text is in the file (stdout or stderr of the last run)
expect_text() {
  if grep -qF -- "$3" "$2"; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1)); echo "FAIL $1: expected '$3' in:"; cat "$2"
  fi
}
expect_no_text() {
  if grep -qF -- "$3" "$2"; then
    failed=$((failed + 1)); echo "FAIL $1: unexpected '$3' in:"; cat "$2"
  else
    passed=$((passed + 1))
  fi
}

# every problem of an input in one run: unknown keys with suggestions, unsupported values, bad values
printf 'omgea_b = 0.022\nN_ur = 3\nh = 0.7x\nnon_linear = halofit\nZ_pk = 0\nwrite_parameter = yes\n' >"$tmp/many.ini"
expect_error "all problems" "the input has 5 problems" "$tmp/many.ini"
expect_text "all problems: unknown 1" "$tmp/err" "many.ini:1: unknown key 'omgea_b' (did you mean 'omega_b'?)"
expect_text "all problems: unknown 2" "$tmp/err" "many.ini:5: unknown key 'Z_pk' (did you mean 'z_pk'?)"
expect_text "all problems: unknown 3" "$tmp/err" "many.ini:6: unknown key 'write_parameter' (did you mean 'write_parameters'?)"
expect_text "all problems: number" "$tmp/err" "many.ini:3: key 'h': cannot read '0.7x' as a number"
expect_text "all problems: non_linear" "$tmp/err" "many.ini:4: key 'non_linear': a non-linear P(k) serves output mPk and the lensed C_l (lCl): add one of them to 'output'"

# non_linear: none (or empty, or CLASS's spelling) is the linear spectrum
printf 'non_linear = none\nnon linear =\n' >"$tmp/linear.ini"
expect_ok "non_linear = none" "$tmp/linear.ini"
printf 'non linear = hmcode\n' >"$tmp/hmcode.ini"
expect_error "non linear = hmcode without output" "hmcode.ini:1: key 'non linear': a non-linear P(k) serves output mPk" "$tmp/hmcode.ini"
printf 'non linear = hmcode\noutput = mPk\n' >"$tmp/hmcode.ini"
expect_ok "non linear = hmcode" "$tmp/hmcode.ini"
printf 'non_linear = HALOFIT\noutput = mPk\nhmcode_version = 2016\n' >"$tmp/halofit.ini"
expect_ok "non_linear = HALOFIT (CLASS's spellings)" "$tmp/halofit.ini"
expect_text "halofit: HMcode's keys noted" "$tmp/err" "halofit.ini:3: key 'hmcode_version': not used with non_linear = halofit"

# every value CLASS's explanatory.ini lists for output, modes, ic, gauge, format that is not computed
for kv in output=nCl output=dCl output=sCl output=dTk output=Sd output=mpk \
          modes=v ic=bi ic=cdi ic=nid ic=niv "ic=ad,bi" gauge=newtonian gauge=newt format=cmb; do
  key=${kv%%=*}
  printf '%s = %s\n' "$key" "${kv#*=}" >"$tmp/choice.ini"
  expect_error "not computed: $kv" "choice.ini:1: key '$key'" "$tmp/choice.ini"
done
printf 'modes = t\noutput = mPk\n' >"$tmp/tmpk.ini"
expect_error "modes = t with mPk" "key 'modes': mPk, mTk, vTk and lCl come from the scalar modes" "$tmp/tmpk.ini"
printf 'tensor method = massless\n' >"$tmp/tm.ini"
expect_error "tensor method = massless" "key 'tensor method': 'massless': available: photons" "$tmp/tm.ini"
printf 'output = mpk\n' >"$tmp/mpk.ini"
expect_error "output = mpk" "key 'output': unknown value 'mpk' (the names are case-sensitive); available: mPk" "$tmp/mpk.ini"

# CLASS keys whose value is what vfclass computes anyway: accepted with one note; another value an error
printf 'harmonic_verbose = 1\nwrite warnings = yes\nP_k_ini type = analytic_Pk\nDM_decay_fraction = 0.\ninput_verbose = 1\n' >"$tmp/same.ini"
expect_ok "CLASS keys computed anyway" "$tmp/same.ini"
expect_text "CLASS keys computed anyway: note" "$tmp/err" "note: accepted, their values are what vfclass computes anyway (4): harmonic_verbose ($tmp/same.ini:1), write warnings ($tmp/same.ini:2), DM_decay_fraction ($tmp/same.ini:4), input_verbose ($tmp/same.ini:5)"
printf 'DM_decay_fraction = 0.1\n' >"$tmp/decay.ini"
expect_error "CLASS key with another value" "decay.ini:1: key 'DM_decay_fraction': '0.1' is not supported: vfclass has no dark matter decay" "$tmp/decay.ini"

# a precision file in CLASS's layout: our keys take effect, CLASS's others are listed once as not used
printf '# CLASS precision file\ntol_perturbations_integration = 1.e-5\nk_step_sub = 0.015\nhyper_x_min = 1.e-5\nevolver = 1\n' >"$tmp/class.pre"
printf 'h = 0.7\n' >"$tmp/plain.ini"
expect_ok "CLASS precision file" "$tmp/plain.ini" "$tmp/class.pre"
expect_text "CLASS precision file: one note" "$tmp/err" "not used, CLASS parameters of options not selected here or precision parameters of CLASS algorithms vfclass does not have (3): "
expect_text "CLASS precision file: keys named" "$tmp/err" "k_step_sub (${tmp}/class.pre:3), hyper_x_min (${tmp}/class.pre:4), evolver (${tmp}/class.pre:5)"

# CLASS's precision files are written without blanks around '=' and with integers as "1000."
printf 'l_linstep=25\ndelta_l_max = 1000.\nrecfast_Nz0=100000\n' >"$tmp/class2.pre"
expect_ok "CLASS precision layout" "$tmp/plain.ini" "$tmp/class2.pre"
expect_text "CLASS precision layout: not used" "$tmp/err" "recfast_Nz0 (${tmp}/class2.pre:3)"

# CLASS reads the massive-neutrino lists only for N_ncdm > 0 (its explanatory.ini: 'N_ncdm =' and
# 'm_ncdm = 0.06'): not used, with a note; with N_ncdm > 0 a list of the wrong length is an error
printf 'N_ncdm =\nm_ncdm = 0.06\nT_ncdm = 0.71611\n' >"$tmp/ncdm0.ini"
expect_ok "m_ncdm with N_ncdm = 0" "$tmp/ncdm0.ini"
expect_text "m_ncdm with N_ncdm = 0: note" "$tmp/err" "ncdm0.ini:2: key 'm_ncdm': not used: N_ncdm = 0"
printf 'N_ncdm = 2\nm_ncdm = 0.06\n' >"$tmp/ncdm2.ini"
expect_error "m_ncdm too short" "ncdm2.ini:2: key 'm_ncdm': 1 value(s) for N_ncdm = 2 states" "$tmp/ncdm2.ini"

# a field's mass without its abundance is no field, and says so
printf 'scf_parameters = 1e-22, 1e-16\n' >"$tmp/massonly.ini"
expect_ok "mass without abundance" "$tmp/massonly.ini"
expect_text "mass without abundance: note" "$tmp/err" "massonly.ini:1: key 'scf_parameters': no scalar field: its abundance (Omega_sf, omega_sf or Omega_scf) is not given"
# and an abundance without its mass is no field either (class.SFDM's explanatory.ini has omega_vf and no
# vector-field mass, a key class.SFDM does not read): a note, and the run is the run without the line
printf 'omega_vf = 0.12\nOmega_sf = 0.1\nwrite background = yes\nroot = %s/nomass_\n' "$tmp" >"$tmp/nomass.ini"
expect_ok "abundance without mass" "$tmp/nomass.ini"
expect_text "abundance without mass: note" "$tmp/err" "nomass.ini:1: key 'omega_vf': no vector field: an abundance without a mass (m_vf, eV) is not a field"
expect_text "abundance without mass: scalar note" "$tmp/err" "nomass.ini:2: key 'Omega_sf': no scalar field: an abundance without a mass (m_sf, eV)"
printf 'write background = yes\nroot = %s/nomass0_\n' "$tmp" >"$tmp/nomass0.ini"
expect_ok "abundance without mass: the run without the lines" "$tmp/nomass0.ini"
if cmp -s "$tmp/nomass_background.dat" "$tmp/nomass0_background.dat"; then
  passed=$((passed + 1))
else
  failed=$((failed + 1)); echo "FAIL abundance without mass: background differs from the run without the lines"
fi

# the options of CLASS's own files (default.ini: HyRec; base_2015/2018: halofit, one massive
# neutrino, lensed C_l) are all computed
printf 'N_ncdm = 1
m_ncdm = 0.06
non linear = halofit
output = tCl,pCl,lCl,mPk
lensing = yes
recombination = HyRec
root = %s/planck_
' "$tmp" >"$tmp/planck.ini"
expect_ok "HyRec with halofit" "$tmp/planck.ini"
expect_no_text "HyRec with halofit: nothing unsupported" "$tmp/err" "not supported"

# values that look like mistakes
printf 'gamma_k = 0, 45, 90\n' >"$tmp/degrees.ini"
expect_error "gamma_k in degrees" "degrees.ini:1: key 'gamma_k': angle 45 is outside [0, pi]: the angles are in radians (45 degrees = 0.785398 rad)" "$tmp/degrees.ini"
printf 'Omega_vf = 0.2\nm_vf = 1e-22\ntheta_Ak = 4\n' >"$tmp/theta.ini"
expect_error "theta_Ak beyond pi" "theta.ini:3: key 'theta_Ak': angle 4 is outside [0, pi]" "$tmp/theta.ini"
printf 'h = 0.7\nomega_b = 0.022\nh = 0.7\n' >"$tmp/dup.ini"
expect_error "key twice in one file" "dup.ini:3: key 'h' is given twice in this file (first at line 1); keep one" "$tmp/dup.ini"
printf 'Omega_vf = 1.2\nm_vf = 1e-22\n' >"$tmp/budget.ini"
expect_error "negative Lambda" "the abundances add up to more than 1 (Omega_b = 0.0493, Omega_cdm = 0.2645, Omega_vf = 1.2): Omega_Lambda = -0.5139 would be negative" "$tmp/budget.ini"
printf 'z_pk = 0, 2\nz_max_pk = 1\n' >"$tmp/zmax.ini"
expect_error "z_max_pk below z_pk" "zmax.ini:2: key 'z_max_pk': z_max_pk = 1 is below z_pk = 2" "$tmp/zmax.ini"
printf '\357\273\277h = 0.7\n' >"$tmp/bom.ini"
expect_ok "UTF-8 byte-order mark" "$tmp/bom.ini"
printf 'omega_cdm = 0\n' >"$tmp/nodm.ini"
expect_ok "no dark matter" "$tmp/nodm.ini"
expect_text "no dark matter: note" "$tmp/err" "note: there is no dark matter in this run"
printf 'Omega_vf = 0.2\nm_fv = 1e-22\n' >"$tmp/mfv.ini"
expect_error "misspelled mass" "mfv.ini:2: unknown key 'm_fv' (did you mean 'm_vf'?)" "$tmp/mfv.ini"
expect_no_text "misspelled mass: not blamed on Omega_vf" "$tmp/err" "no vector field"

printf 'Omega_vf = 0.26\nm_vf = -1\nomega_cdm = 0\n' >"$tmp/badmass.ini"
expect_error "bad mass" "badmass.ini:2: key 'm_vf': the mass -1 eV must be positive" "$tmp/badmass.ini"
expect_no_text "bad mass: its consequences are not problems" "$tmp/err" "no vector field"
expect_no_text "bad mass: no notes before the error" "$tmp/err" "no dark matter"

# write primordial (CLASS's primordial_Pk.dat): with n_s = 1 the spectrum is A_s at every k
printf 'write_primordial = yes\nA_s = 2e-9\nn_s = 1\nroot = %s/prim_\n' "$tmp" >"$tmp/prim.ini"
expect_ok "write primordial" "$tmp/prim.ini"
if grep -q '2:P_scalar(k)' "$tmp/prim_primordial_Pk.dat" &&
   awk '!/^#/ { n++; if ($2 != 2e-9) bad++ } END { exit !(n > 50 && bad == 0) }' "$tmp/prim_primordial_Pk.dat"; then
  passed=$((passed + 1))
else
  failed=$((failed + 1)); echo "FAIL primordial_Pk.dat:"; head -5 "$tmp/prim_primordial_Pk.dat"
fi

# CLASS's YHe = BBN
printf 'YHe = BBN\nthermodynamics_verbose = 1\nomega_b = 0.02236\n' >"$tmp/bbn.ini"
expect_ok "YHe = BBN" "$tmp/bbn.ini"
expect_text "YHe = BBN: value" "$tmp/out" "YHe = 0.2453"

# class.VFDM files keep their meaning
printf 'Omega_vf = 0.2\nvf_parameters = 1e-22, 1e-16\n' >"$tmp/classvfdm.ini"
expect_ok "class.VFDM keys" "$tmp/classvfdm.ini"
expect_text "class.VFDM keys: geometry note" "$tmp/err" "classvfdm.ini:2: a class.VFDM input (vf_parameters) without vector_background_mode: vfclass uses Bianchi I"
printf 'Omega_vf = 0.2\nvf_parameters = 1e-22\nvector_background_mode = bianchi1\n' >"$tmp/bianchi1.ini"
expect_ok "vector_background_mode = bianchi1" "$tmp/bianchi1.ini"
expect_no_text "bianchi1: no geometry note" "$tmp/err" "without vector_background_mode"

# verbosity: nothing by default; each stage and every file written at *_verbose >= 1
printf 'output = mPk\nP_k_max_h/Mpc = 0.1\nroot = %s/v_\n' "$tmp" >"$tmp/quiet.ini"
expect_ok "default verbosity" "$tmp/quiet.ini"
if [ ! -s "$tmp/out" ] && [ ! -s "$tmp/err" ]; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL default verbosity prints:"; cat "$tmp/out" "$tmp/err"; fi
printf 'background_verbose = 1\nthermodynamics_verbose = 1\nperturbations_verbose = 1\nprimordial_verbose = 1\nfourier_verbose = 1\noutput_verbose = 1\nwrite background = yes\n' >"$tmp/loud.pre"
expect_ok "verbose" "$tmp/quiet.ini" "$tmp/loud.pre"
for stage in "background: age" "reionization at z" "perturbations: " "primordial: A_s" "spectra: P(k)" "wrote $tmp/v_background.dat" "wrote $tmp/v_pk.dat"; do
  expect_text "verbose: $stage" "$tmp/out" "$stage"
done

# progress of the modes: one line per 10 % of the work when stderr is not a terminal, at
# perturbations_verbose >= 1 (the default run above printed nothing)
printf 'perturbations_verbose = 1\n' >"$tmp/progress.pre"
expect_ok "progress" "$tmp/quiet.ini" "$tmp/progress.pre"
if [ "$(grep -c '^perturbations: [0-9]* % of the work on the modes$' "$tmp/err")" -eq 10 ] &&
   grep -q '^perturbations: 100 % of the work' "$tmp/err"; then
  passed=$((passed + 1))
else
  failed=$((failed + 1)); echo "FAIL progress lines:"; cat "$tmp/err"
fi

# limits that hold: the largest P_k_max runs, beyond it an error; the documented mass range of each
# field runs at default precision (class.VFDM's own example, 1e-16 eV, included), beyond it an error
# with the value to set
printf 'output = mPk\nP_k_max_1/Mpc = 100\nroot = %s/kmax_\n' "$tmp" >"$tmp/kmax.ini"
expect_ok "largest P_k_max" "$tmp/kmax.ini"
printf 'output = mPk\nP_k_max_h/Mpc = 150\n' >"$tmp/kmax2.ini"
expect_error "P_k_max beyond" "kmax2.ini:2: key 'P_k_max_h/Mpc': 150 is beyond the largest k that runs, 100 1/Mpc (148.5 h/Mpc)" "$tmp/kmax2.ini"
for field in vf sf; do
  for m in 1e-16 1e-11; do
    printf 'Omega_%s = 0.26\nm_%s = %s\nomega_cdm = 0\noutput = mPk\nP_k_max_h/Mpc = 0.5\nroot = %s/mass_\n' $field $field $m "$tmp" >"$tmp/mass.ini"
    expect_ok "$field at $m eV" "$tmp/mass.ini"
  done
done
printf 'Omega_vf = 0.26\nm_vf = 1e-10\nomega_cdm = 0\noutput = mPk\n' >"$tmp/heavy.ini"
expect_error "vf beyond the mass range" "already oscillates at a_ini = 1e-14 (theta = y = 0.00144952): start earlier: set a_ini_over_a_today_default = 8e-16" "$tmp/heavy.ini"
printf 'Omega_sf = 0.26\nm_sf = 1e-10\nomega_cdm = 0\noutput = mPk\n' >"$tmp/heavy_sf.ini"
expect_error "sf beyond the mass range" "set a_ini_over_a_today_default = 1.1e-15" "$tmp/heavy_sf.ini"
printf 'a_ini_over_a_today_default = 1.1e-15\n' >"$tmp/early.pre"
expect_ok "sf beyond the mass range, with the value set" "$tmp/heavy_sf.ini" "$tmp/early.pre"

expect_ok "--help" --help
expect_ok "--version" --version

echo "test_cli.sh: $passed passed, $failed failed"
[ $failed -eq 0 ]
