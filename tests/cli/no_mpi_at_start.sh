#!/bin/sh
# A start of hybridgait outside mpirun loads none of Open MPI's libraries (libmpi, open-pal,
# open-rte, pmix, hwloc, event): study_mpi.cc opens them only under mpirun.
# Usage: no_mpi_at_start.sh HYBRIDGAIT
set -eu
cli=$1
dir=$(mktemp -d /tmp/hybridgait_no_mpi_test.XXXXXX)
trap 'rm -rf "$dir"' EXIT
# The loader's record of every library it opens (LD_DEBUG=files), on stderr.
unset OMPI_COMM_WORLD_SIZE PMIX_RANK
LD_DEBUG=files "$cli" models >/dev/null 2>"$dir/loaded"
grep -q 'file=libc\.so' "$dir/loaded" || { echo "LD_DEBUG gave no record of the libraries"; exit 1; }
if grep -E 'file=[^ ]*(libmpi|open-pal|open-rte|libpmix|libhwloc|libevent)' "$dir/loaded"; then
  echo "hybridgait loads MPI's libraries outside mpirun"
  exit 1
fi
echo "no MPI library loaded outside mpirun"
