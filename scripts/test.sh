#!/usr/bin/env bash
# Install what is missing (including Chromium for the viewer test and clang for the fuzz
# targets), build in Release, run the whole test suite and a short run of each fuzz target.
# Usage: scripts/test.sh                    (the above)
#        scripts/test.sh --sanitize         the whole suite built with ASan+UBSan (build-asan/)
#        scripts/test.sh --sanitize=thread  the planner tests built with TSan (build-tsan/)
# A sanitizer run fails on any report, also one from a karc process a test started
# (docs/hardening.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --test
case "${1:-}" in
--sanitize | --sanitize=address | --sanitize=thread)
  kind=address
  [[ "$1" == --sanitize=thread ]] && kind=thread
  dir=build-${kind:0:1}san
  # -O1 -g1: fast enough to compile and run the suite, with function names and lines in reports.
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g1 -DNDEBUG" \
    -DKARC_SANITIZE=$kind -DKARC_BUILD_BENCH=OFF >/dev/null
  cmake --build "$dir" -j "$(nproc)"
  reports=$PWD/$dir/reports
  rm -rf "$reports" && mkdir -p "$reports"
  export ASAN_OPTIONS=abort_on_error=1:detect_leaks=0:log_path=$reports/asan
  export UBSAN_OPTIONS=halt_on_error=1:abort_on_error=1:print_stacktrace=1:log_path=$reports/ubsan
  export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:log_path=$reports/tsan
  filter=()
  # TSan: the planners and engines, where the threads are (docs/hardening.md).
  [[ $kind == thread ]] && filter=(-R '^(Karc[A-Za-z]*|Kcbs|KcbsRrt|ConstraintTree|Cbmpc|Improve|FreeFlow|Prioritized|PrioritizedOpt|GiveWay|Parallel|PlannerCancel|PlannerProgress|DecoupledRrt|CompositeRrt|NaiveRrt|KinoRrt|Guide|GroupGuide|Optimizer|Deadline|ReplanSlowest)\.')
  status=0
  ctest --test-dir "$dir" -j "$(nproc)" --output-on-failure "${filter[@]}" || status=$?
  if compgen -G "$reports/*" >/dev/null; then
    cat "$reports"/*
    echo "sanitizer reports in $reports"
    exit 1
  fi
  exit $status
  ;;
"") ;;
*)
  echo "usage: scripts/test.sh [--sanitize[=thread]]" >&2
  exit 2
  ;;
esac
bash scripts/build.sh
ctest --test-dir build -j "$(nproc)" --output-on-failure
bash scripts/check-install.sh
# Short fuzz runs; scripts/fuzz.sh --runs 1000000 is the long one (docs/hardening.md).
bash scripts/fuzz.sh 45
