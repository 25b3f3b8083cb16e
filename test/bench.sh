#!/bin/sh
# make bench: test/bench.py (wall and CPU seconds and peak memory per case, best of 5).
exec /usr/bin/python3 test/bench.py "${CLASS_BIN:-./class}"
