#!/usr/bin/env bash
# KktSolver against IPOPT's plain MUMPS (docs/optimizer.md, "Measured: KktSolver against
# MUMPS"): the 200-problem optimiser comparison (karc_bench BM_RandomProblems, kkt:1 and
# kkt:0 in one build) and K-ARC on a few cases built both ways, build/ with KktSolver
# (KARC_KKT_SOLVER=ON) and build-nokkt/ without it (OFF: IPOPT's MUMPS), through
# scripts/bench-karc.sh. Configures and builds what is missing. Time it on a quiet machine.
# Usage: scripts/bench-kkt.sh [--seeds K] [--time-limit S] [CASE...]
#   CASE as for scripts/bench-karc.sh; default: the four cases of docs/optimizer.md.
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=3 limit=60
while [[ $# -gt 0 && "$1" == --* ]]; do
  case "$1" in
    --seeds) seeds=$2; shift 2 ;;
    --time-limit) limit=$2; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
cases=("$@")
if [[ ${#cases[@]} -eq 0 ]]; then
  cases=(open-cross:8:unicycle1 open-cross:8:unicycle2 cluttered-cross:8:unicycle1 quadrotor-cross:4:quadrotor)
fi
jobs=${KARC_BUILD_JOBS:-2}
for spec in "build ON" "build-nokkt OFF"; do
  read -r dir kkt <<<"$spec"
  if [[ ! -f $dir/CMakeCache.txt ]]; then
    cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DKARC_KKT_SOLVER="$kkt" >/dev/null
  fi
  grep -q "^KARC_KKT_SOLVER:BOOL=$kkt$" "$dir/CMakeCache.txt" || {
    echo "error: $dir/CMakeCache.txt: KARC_KKT_SOLVER: must be $kkt" >&2
    exit 2
  }
  cmake --build "$dir" -j"$jobs" --target karc $([[ $kkt == ON ]] && echo karc_bench) >/dev/null
done

echo "## The optimiser on 200 random problems (one build, both linear solvers)"
echo
build/karc_bench --benchmark_filter='BM_RandomProblems/kkt:[01]/problems:200$' --benchmark_counters_tabular=true
echo
for spec in "build KktSolver" "build-nokkt MUMPS"; do
  read -r dir name <<<"$spec"
  echo "## K-ARC with $name ($dir/karc), $seeds seeds, $limit s, 1 thread"
  echo
  KARC=$dir/karc scripts/bench-karc.sh --seeds "$seeds" --time-limit "$limit" --threads 1 "${cases[@]}"
  echo
done
