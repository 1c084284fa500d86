#!/usr/bin/env bash
# Scripted planner benchmark over seeds (speed is measured here, never in tests).
# Usage: scripts/bench-karc.sh [--planner P] [--seeds K] [--time-limit S] [--threads T] CASE...
#   CASE is SCENARIO:N[:MODEL] (generated with `karc scenario`) or a path to an instance file.
# Prints one Markdown table row per case: solved/seeds, runtime median [min, max] (s),
# median cost, median makespan, median conflicts found. Every answer is re-checked with
# `karc check`; a plan the checker rejects counts as unsolved.
set -euo pipefail
cd "$(dirname "$0")/.."
planner=karc seeds=10 limit=600 threads=0
while [[ $# -gt 0 && "$1" == --* ]]; do
  case "$1" in
    --planner) planner=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --time-limit) limit=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
karc=${KARC:-./build/karc}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
median() { sort -g | awk '{a[NR]=$1} END {if (NR==0) {print "-"; exit} if (NR%2) print a[(NR+1)/2]; else print (a[NR/2]+a[NR/2+1])/2}'; }
json() { sed -n "s/^  \"$2\": \([^,]*\),\?$/\1/p" "$1" | head -1; }
echo "| case | planner | solved | runtime median [min, max] s | cost | makespan | conflicts |"
echo "|---|---|---|---|---|---|---|"
for c in "$@"; do
  if [[ -f "$c" ]]; then
    inst=$c
  else
    IFS=: read -r scen n model <<<"$c"
    inst=$work/instance.yaml
    $karc scenario "$scen" --robots "$n" ${model:+--model "$model"} -o "$inst" >/dev/null
  fi
  : >"$work/rt"; : >"$work/cost"; : >"$work/mk"; : >"$work/conf"
  solved=0
  for ((s = 1; s <= seeds; s++)); do
    rm -f "$work/sol.yaml" "$work/stats.json"
    if $karc plan "$inst" --planner "$planner" --seed "$s" --time-limit "$limit" --threads "$threads" \
      -o "$work/sol.yaml" --stats "$work/stats.json" >/dev/null 2>&1 &&
      $karc check "$inst" "$work/sol.yaml" --quiet >/dev/null; then
      solved=$((solved + 1))
      json "$work/stats.json" cost >>"$work/cost"
      json "$work/stats.json" makespan >>"$work/mk"
    fi
    [[ -f "$work/stats.json" ]] && json "$work/stats.json" wall_time >>"$work/rt"
    [[ -f "$work/stats.json" ]] && { json "$work/stats.json" conflicts_found >>"$work/conf" || true; }
  done
  rt=$(median <"$work/rt"); lo=$(sort -g "$work/rt" | head -1); hi=$(sort -g "$work/rt" | tail -1)
  printf "| %s | %s | %d/%d | %.2f [%.2f, %.2f] | %s | %s | %s |\n" "$c" "$planner" "$solved" "$seeds" \
    "$rt" "$lo" "$hi" "$(median <"$work/cost")" "$(median <"$work/mk")" "$(median <"$work/conf")"
done
