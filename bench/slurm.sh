#!/usr/bin/env bash
# Runs a karc benchmark experiment on a Slurm cluster (docs/bench.md): a job array of
# TASKS jobs, task I running `karc bench EXPERIMENT -o OUTDIR --shard I/TASKS`, then one
# job that starts when every task succeeded (afterok) and merges the shards into
# OUTDIR/results.db, with the CSV, the OMPL logs and the report beside it.
#
# Usage: bench/slurm.sh EXPERIMENT OUTDIR TASKS [sbatch options...]
#   KARC  the karc executable, visible from the compute nodes (default: build/karc of
#         this checkout)
#   JOBS  trials each task runs at a time (default 1); each task asks for
#         JOBS x THREADS cpus, THREADS being the experiment's `threads` (default 1)
# OUTDIR must be on a file system every node sees. Extra arguments go to both sbatch calls
# (e.g. --partition=..., --time=...). Prints the two job ids.
set -euo pipefail
if [[ $# -lt 3 ]]; then
  sed -n '2,15p' "$0" >&2
  exit 2
fi
exp=$(realpath "$1")
out=$(realpath -m "$2")
tasks=$3
shift 3
[[ "$tasks" =~ ^[1-9][0-9]*$ ]] || { echo "error: TASKS must be a positive number, got '$tasks'" >&2; exit 2; }
karc=$(realpath "${KARC:-$(dirname "$0")/../build/karc}")
jobs=${JOBS:-1}
threads=$(sed -n 's/^threads:[[:space:]]*\([0-9]*\).*/\1/p' "$exp" | head -1)
threads=${threads:-1}
((threads > 0)) || threads=1
# Fail here, not on the nodes, when the experiment is bad.
"$karc" bench "$exp" --list >/dev/null
mkdir -p "$out"

q() { printf '%q' "$1"; }
array=$(sbatch --parsable --job-name=karc-bench --array="0-$((tasks - 1))" --cpus-per-task=$((jobs * threads)) \
  --output="$out/slurm-%A_%a.txt" "$@" \
  --wrap "$(q "$karc") bench $(q "$exp") -o $(q "$out") --jobs $jobs --shard \$SLURM_ARRAY_TASK_ID/\$SLURM_ARRAY_TASK_COUNT")
array=${array%%;*}
merge=$(sbatch --parsable --job-name=karc-merge --dependency="afterok:$array" --output="$out/slurm-merge-%j.txt" \
  "$@" --wrap "set -e; cd $(q "$out"); $(q "$karc") bench merge shard-*-of-$tasks.db -o results.db;
  $(q "$karc") bench export results.db --csv results.csv --ompl ompl; $(q "$karc") report results.db -o report.html")
merge=${merge%%;*}
echo "submitted job array $array ($tasks tasks) and merge job $merge -> $out"
