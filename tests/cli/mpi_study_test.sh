#!/bin/sh
# A grid study on 2 MPI ranks gives the same result files, byte for byte, as on one process.
# Usage: mpi_study_test.sh MPIEXEC HYBRIDGAIT STUDY_FILE
set -eu
mpiexec=$1 cli=$2 study=$3
dir=$(mktemp -d /tmp/hybridgait_mpi_test.XXXXXX)
trap 'rm -rf "$dir"' EXIT
# Open MPI refuses root without these (containers, CI); oversubscribe: 2 ranks on any machine.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
# Under the sanitizers: Open MPI's own allocations at exit are not this project's leaks.
export ASAN_OPTIONS="${ASAN_OPTIONS:-}:detect_leaks=0"
"$cli" study "$study" --out "$dir/one" -q --threads 1 >/dev/null
"$mpiexec" --oversubscribe -np 2 "$cli" study "$study" --out "$dir/two" -q --threads 1 >"$dir/out" 2>"$dir/err" || {
  echo "mpirun failed:"; cat "$dir/err"; exit 1; }
status=0
for f in "$dir/one"/*.json "$dir/one"/*.csv "$dir/one"/*.svg; do
  name=$(basename "$f")
  [ "$name" = summary.json ] && continue  # names its own folder
  if ! cmp -s "$f" "$dir/two/$name"; then echo "differs on 2 ranks: $name"; status=1; fi
done
[ -e "$dir/two/index.html" ] || { echo "rank 0 wrote no report"; status=1; }
ls "$dir/two"/*.checkpoint >/dev/null 2>&1 && { echo "a checkpoint is left"; status=1; }
[ $status -eq 0 ] && echo "2 ranks: every result file identical to 1 process"
exit $status
