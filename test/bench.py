#!/usr/bin/python3
"""make bench: wall and CPU seconds and peak memory of each benchmark case, to the millisecond.

Cases: test/bench/<case>.ini on top of test/bench/cosmology.ini. Each case runs RUNS times; the
fastest run (wall) is reported with its CPU time, the median wall time beside it, and the largest
peak memory of all runs. The targets are in doc/validation.md; the ratios among them (SFDM / LCDM,
massive neutrinos / LCDM, lcdm-cl / CLASS, w0wa-cl / CLASS, vfdm-cl / twice class.VFDM, lcdm-t and
lcdm-cl-t / CLASS, curv-cl / CLASS) are printed at the end.
usage: test/bench.py [class binary] (default ./class; CLASS_BIN in the environment also works);
BENCH_CASES="vfdm-cl lcdm-cl" in the environment runs only those cases.
"""
import os
import subprocess
import sys
import tempfile
import time

CASES = ["lcdm", "lcdm-nu", "vfdm3", "vfdm-light", "sfdm", "lcdm-cl", "lcdm-cl5000", "vfdm-cl", "w0wa-cl",
         "lcdm-nu-linear", "lcdm-nu-hmcode", "lcdm-nu-halofit", "lcdm-cl-t", "lcdm-t", "curv-cl"]
# CLASS v3.3.4 on this machine kind for the lcdm-cl input (../shared/reference/README.md), wall s
# (its default HyRec, as ours): quiet, 2026-12-23; the README's 1.99 s was another day's
CLASS_LCDM_CL_WALL = 1.78
# CLASS v3.3.4 for the w0wa-cl input (its default HyRec, as ours), wall s: best of 3, quiet
# (2026-12-23). Issue 27's target is at most 0.7 x.
CLASS_W0WA_CL_WALL = 1.83
# CLASS v3.3.4 for the lcdm-cl5000 input (l_max_scalars = 5000) at its default precision, best of 3,
# wall s: measured on this machine kind under a load of 6-9, alternating with ours (7.32 s), not
# quiet (doc/validation.md): the ratio is only meaningful under a like load
CLASS_LCDM_CL5000_WALL = 9.76
# class.VFDM, the vfdm-cl input at one angle (theta_Ak = 0), same machine kind, median of 5, wall s;
# issue 14's target for vfdm-cl is at most twice that
CLASS_VFDM_CL_WALL = 4.02
# CLASS v3.3.4, the lcdm-nu-hmcode input (issue 22: quiet, median of 3), wall s; the target is 0.7 x
CLASS_LCDM_NU_HMCODE_WALL = 1.40
# CLASS v3.3.4, the lcdm-t (tensors only, l_max_tensors = 500) and lcdm-cl-t (lcdm-cl + tensors to
# l = 500) inputs, quiet, best of 3, wall s (issue 25's targets: at most 0.5 x and 0.8 x)
CLASS_LCDM_T_WALL = 0.83
CLASS_LCDM_CL_T_WALL = 2.53
# CLASS v3.3.4, the curv-cl input (Omega_k = -0.01, lensed C_l to 2500; cosmology.ini and curv-cl.ini
# in one file, nice), best of 3 alternating with ours under a load of 8-10 on 2 cores (not quiet),
# wall s (CPU 8.30-8.54 s; ours 9.40-9.58 s wall, 4.52-4.60 s CPU then); issue 27: at most 1 x
CLASS_CURV_CL_WALL = 15.93
RUNS = 5


def run_once(binary, case, tmp):
    """(wall s, CPU s, peak MiB, first error line or None) of one run. The wall time is taken here
    (to the millisecond); CPU time and peak memory come from /usr/bin/time, whose own small process
    is the one that starts the binary (a child of this interpreter would count its pages)."""
    timing = os.path.join(tmp, "time")
    args = ["/usr/bin/time", "-f", "%U %S %M", "-o", timing, binary, "test/bench/cosmology.ini",
            "test/bench/%s.ini" % case]
    start = time.perf_counter()
    proc = subprocess.run(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    wall = time.perf_counter() - start
    user, system, peak_kib = open(timing).read().split()[-3:]
    err = proc.stderr.decode(errors="replace")
    error = next((line[7:90] for line in err.splitlines() if line.startswith("Error")), None)
    if error is None and proc.returncode != 0:
        error = "exit status %d" % proc.returncode
    return wall, float(user) + float(system), float(peak_kib) / 1024.0, error


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else os.environ.get("CLASS_BIN", "./class")
    if not os.access("/usr/bin/time", os.X_OK):
        sys.exit("make bench needs /usr/bin/time for CPU time and peak memory (Debian package 'time')")
    os.makedirs("output", exist_ok=True)
    print("%-12s %10s %10s %12s %12s  %s" % ("case", "wall [s]", "CPU [s]", "peak [MiB]", "median [s]", "status"))
    best = {}
    tmp = tempfile.mkdtemp()
    cases = os.environ.get("BENCH_CASES", "").split() or CASES
    for case in cases:
        runs = [run_once(binary, case, tmp) for _ in range(RUNS)]
        wall, cpu, _, _ = min(runs)
        peak = max(r[2] for r in runs)
        errors = [r[3] for r in runs if r[3] is not None]
        best[case] = wall
        status = "error: " + errors[0] if errors else "ok"
        median = sorted(r[0] for r in runs)[len(runs) // 2]
        print("%-12s %10.3f %10.3f %12.1f %12.3f  %s" % (case, wall, cpu, peak, median, status))
    os.remove(os.path.join(tmp, "time"))
    os.rmdir(tmp)
    ratio_lines(best)


def ratio_lines(best):
    """The ratios of the targets (doc/validation.md), of the cases that ran."""
    if "sfdm" in best and "lcdm" in best:
        print("sfdm / lcdm wall: %.2f" % (best["sfdm"] / best["lcdm"]))
    if "lcdm-nu" in best and "lcdm" in best:
        print("lcdm-nu / lcdm wall: %.2f" % (best["lcdm-nu"] / best["lcdm"]))
    if "lcdm-cl" in best:
        print("lcdm-cl / CLASS v3.3.4 (%.2f s) wall: %.2f" % (CLASS_LCDM_CL_WALL, best["lcdm-cl"] / CLASS_LCDM_CL_WALL))
    if "w0wa-cl" in best:
        print("w0wa-cl / CLASS v3.3.4 (%.2f s) wall: %.2f" % (CLASS_W0WA_CL_WALL,
                                                                      best["w0wa-cl"] / CLASS_W0WA_CL_WALL))
    if "lcdm-cl5000" in best:
        print("lcdm-cl5000 / CLASS v3.3.4 (%.2f s, loaded) wall: %.2f" % (CLASS_LCDM_CL5000_WALL,
                                                                    best["lcdm-cl5000"] / CLASS_LCDM_CL5000_WALL))
    if "vfdm-cl" in best:
        print("vfdm-cl / (2 x class.VFDM, %.2f s) wall: %.2f" % (2 * CLASS_VFDM_CL_WALL,
                                                               best["vfdm-cl"] / (2 * CLASS_VFDM_CL_WALL)))

    if "lcdm-t" in best:
        print("lcdm-t / CLASS v3.3.4 (%.2f s) wall: %.2f" % (CLASS_LCDM_T_WALL, best["lcdm-t"] / CLASS_LCDM_T_WALL))
    if "curv-cl" in best:
        print("curv-cl / CLASS v3.3.4 (%.2f s, loaded) wall: %.2f" % (CLASS_CURV_CL_WALL, best["curv-cl"] / CLASS_CURV_CL_WALL))
    if "lcdm-cl-t" in best:
        print("lcdm-cl-t / CLASS v3.3.4 (%.2f s) wall: %.2f" % (CLASS_LCDM_CL_T_WALL,
                                                             best["lcdm-cl-t"] / CLASS_LCDM_CL_T_WALL))
    if "lcdm-nu-hmcode" in best:
        print("lcdm-nu-hmcode / CLASS v3.3.4 (%.2f s) wall: %.2f" % (CLASS_LCDM_NU_HMCODE_WALL,
                                                                  best["lcdm-nu-hmcode"] / CLASS_LCDM_NU_HMCODE_WALL))
    for method in ("hmcode", "halofit"):
        case = "lcdm-nu-" + method
        if case in best and "lcdm-nu-linear" in best:
            print("%s: the non-linear stage costs %.0f %% of the linear run (%.3f s)"
                  % (method, 100 * (best[case] / best["lcdm-nu-linear"] - 1), best[case] - best["lcdm-nu-linear"]))


if __name__ == "__main__":
    main()
