#!/bin/sh
# Shows that two builds write the same files, byte for byte, for the main job, the benchmark inputs
# and the regression inputs: test/same_outputs.sh OLD_CLASS_BIN NEW_CLASS_BIN.
# Each binary runs every input in a folder of its own, with the same relative root, and the two
# folders are compared; a benchmark case runs on top of test/bench/cosmology.ini, as test/bench.py
# runs it. Exits non-zero on the first difference (named) or a run that fails.
set -u
old=$(realpath "$1"); new=$(realpath "$2")
here=$(pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
for ini in vfdm.ini test/bench/*.ini test/data/*.ini; do
  name=$(basename "$ini" .ini)
  base=""
  case $ini in test/bench/cosmology.ini) ;; test/bench/*) base="$here/test/bench/cosmology.ini" ;; esac
  for side in old new; do
    mkdir -p "$work/$side/out"
    printf 'root = out/%s_\n' "$name" > "$work/$side/root.ini"
    bin=$old; [ $side = new ] && bin=$new
    ( cd "$work/$side" && "$bin" $base "$here/$ini" root.ini > "out/${name}_stdout.txt" 2> "out/${name}_stderr.txt" ) \
      || { echo "FAIL: $side run of $ini"; status=1; }
  done
done
if diff -r "$work/old/out" "$work/new/out" > "$work/diff.txt"; then
  echo "same: $(ls "$work/new/out" | wc -l) files from $(ls vfdm.ini test/bench/*.ini test/data/*.ini | wc -l) inputs, byte for byte"
else
  head -n 40 "$work/diff.txt"; status=1
fi
exit $status
