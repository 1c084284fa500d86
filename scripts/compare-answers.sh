#!/usr/bin/env bash
# Same answers from two karc binaries: plans a fixed set of cases with OLD and NEW (same
# seeds, 1 and 2 threads, a time limit far above the solve time so that K-ARC's wall-clock
# deadlines never decide anything) and compares the solution files byte for byte: K-ARC on
# the scenarios and db-CBS instances (a box-robot one among them), K-CBS and CB-MPC on
# open cross 4.
# For refactorings that must not change behaviour (docs/karc.md, "Checking a refactoring").
#   scripts/compare-answers.sh OLD_KARC NEW_KARC [WORKDIR]
# Exit 0 when every case gives identical files (or is unsolved by both), 1 otherwise.
# KARC_COMPARE_TIME_LIMIT overrides the time limit (default 300 s); KARC_COMPARE_ONLY=REGEX
# plans only the cases whose name matches (e.g. 'kcbs|cbmpc' for a change to the constraint tree).
set -euo pipefail

if [[ $# -lt 2 ]]; then
  echo "usage: $0 OLD_KARC NEW_KARC [WORKDIR]" >&2
  exit 2
fi
old=$(realpath "$1")
new=$(realpath "$2")
root=$(cd "$(dirname "$0")/.." && pwd)
work=${3:-$(mktemp -d)}
mkdir -p "$work"
limit=${KARC_COMPARE_TIME_LIMIT:-300}
only=${KARC_COMPARE_ONLY:-}

# A case: instance file, then the planner options (none: K-ARC).
cases=()
for spec in "open-cross 4 unicycle1" "open-cross 8 unicycle1" "open-cross 4 unicycle2" "open-cross 8 unicycle2" \
  "cluttered-cross 4 unicycle1" "quadrotor-cross 4 quadrotor"; do
  read -r name n model <<<"$spec"
  f="$work/$name-$n-$model.yaml"
  "$new" scenario "$name" -n "$n" -m "$model" -o "$f" >/dev/null
  cases+=("$f")
done
for f in swap2_unicycle_sphere swap1_double_integrator gen_p10_n4_1_unicycle_sphere gen_p10_n8_0_unicycle_sphere \
  window2_unicycle; do
  cases+=("$root/data/instances/dbcbs/$f.yaml")
done
cases+=("$work/open-cross-4-unicycle1.yaml --planner kcbs --focal 1.5" "$work/open-cross-4-unicycle1.yaml --planner cbmpc"
  "$work/open-cross-8-unicycle1.yaml --planner kcbs --focal 1.5"
  "$root/data/instances/dbcbs/swap2_unicycle_sphere.yaml --planner kcbs --kcbs-low-level rrt --merge-bound 2")

status=0
for spec in "${cases[@]}"; do
  read -r inst opts <<<"$spec"
  base=$(basename "$inst" .yaml)
  if [[ -n $opts ]]; then
    base="$base-$(sed 's/--//g; s/ /-/g' <<<"$opts")"
  fi
  if [[ -n $only && ! $base =~ $only ]]; then
    continue
  fi
  for threads in 1 2; do
    for seed in 1; do
      tag="$base-t$threads-s$seed"
      rc_old=0 rc_new=0
      # shellcheck disable=SC2086 # opts are words
      "$old" plan "$inst" $opts --seed "$seed" --threads "$threads" --time-limit "$limit" -o "$work/$tag.old.yaml" \
        >"$work/$tag.old.log" 2>&1 || rc_old=$?
      # shellcheck disable=SC2086
      "$new" plan "$inst" $opts --seed "$seed" --threads "$threads" --time-limit "$limit" -o "$work/$tag.new.yaml" \
        >"$work/$tag.new.log" 2>&1 || rc_new=$?
      if [[ $rc_old -ne $rc_new ]]; then
        echo "DIFFERENT $tag: exit $rc_old (old) vs $rc_new (new)"
        status=1
      elif [[ $rc_old -ge 2 ]]; then
        echo "ERROR     $tag: exit $rc_old: $(head -n 1 "$work/$tag.new.log")"
        status=1
      elif [[ $rc_old -ne 0 ]]; then
        echo "unsolved  $tag (both, exit $rc_old)"
      elif cmp -s "$work/$tag.old.yaml" "$work/$tag.new.yaml"; then
        echo "same      $tag ($(head -c 200 "$work/$tag.new.log" | tr '\n' ' '))"
      else
        echo "DIFFERENT $tag: solution files differ"
        status=1
      fi
    done
  done
done
exit $status
