#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, build-fuzz/) and runs each one over its corpus,
# seeded from data/instances/ and fuzz/seeds/ (docs/hardening.md). Exits non-zero on the
# first finding; the input that caused it is kept as build-fuzz/findings/TARGET-*.
# Usage: scripts/fuzz.sh [SECONDS]     run each target for SECONDS (default 60)
#        scripts/fuzz.sh --runs N      run each target on N inputs
set -euo pipefail
cd "$(dirname "$0")/.."
limit=(-max_total_time="${1:-60}")
if [[ "${1:-}" == "--runs" ]]; then limit=(-runs="${2:?--runs needs a count}"); fi
cmake -S . -B build-fuzz -DKARC_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build-fuzz -j "$(nproc)"
mkdir -p build-fuzz/findings
for target in instance solution checker; do
  corpus=build-fuzz/corpus/$target
  mkdir -p "$corpus"
  seeds=(data/instances/dbcbs tests/apps/extreme)
  [[ $target == solution ]] && seeds+=(fuzz/seeds/solution)
  echo "fuzz_$target: ${limit[*]}"
  # New inputs go to the first directory; the seed directories are only read.
  ASAN_OPTIONS=detect_leaks=0 build-fuzz/fuzz/fuzz_$target "${limit[@]}" -max_len=16384 -timeout=10 \
    -rss_limit_mb=2048 -dict=fuzz/yaml.dict -print_final_stats=1 \
    -artifact_prefix=build-fuzz/findings/$target- "$corpus" "${seeds[@]}" 2>&1 | grep -v '^#[0-9]' || {
    echo "fuzz_$target: finding in build-fuzz/findings/"
    exit 1
  }
done
