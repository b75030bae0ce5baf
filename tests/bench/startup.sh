#!/bin/bash
# Start-up time of one or more executables: `BIN --version` 100 times in a row, R times (9 unless
# R is set), the binaries interleaved; prints each one's medians per start, wall clock and CPU
# (user + system of the 100 children, from bash's `times`, less sensitive to a loaded host).
# Usage: tests/bench/startup.sh build/apps/hybridgait/hybridgait [/bin/true ...]
set -eu
R=${R:-9}
for r in $(seq $R); do
  for b in "$@"; do
    out=$( { t0=$(date +%s%N); for i in $(seq 100); do $b --version >/dev/null; done; t1=$(date +%s%N)
             echo $(( (t1 - t0) / 1000 )); times; } )
    echo "$b $out" | tr '\n' ' '; echo
  done
done | /usr/bin/python3 -c '
import sys, statistics, collections, re
wall = collections.defaultdict(list); cpu = collections.defaultdict(list)
def sec(s):
    m, x = re.match(r"(\d+)m([\d.]+)s", s).groups(); return 60 * int(m) + float(x)
for line in sys.stdin:
    f = line.split()
    b, us = f[0], int(f[1])
    child_user, child_sys = sec(f[4]), sec(f[5])  # second line of `times`: the children
    wall[b].append(us / 100 / 1000); cpu[b].append((child_user + child_sys) * 1000 / 100)
for b in wall:
    print("%s: wall %.2f ms, cpu %.2f ms per start (median of %d x 100)" %
          (b, statistics.median(wall[b]), statistics.median(cpu[b]), len(wall[b])))'
