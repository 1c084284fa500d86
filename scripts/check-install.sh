#!/usr/bin/env bash
# karc from code: installs the build into build/install, checks that no OMPL, IPOPT or
# yaml-cpp header is installed or included, then builds examples/plan_in_code against the
# installed package out of tree with -Wall -Wextra -Werror and runs it (docs/library.md).
set -euo pipefail
cd "$(dirname "$0")/.."
prefix=$PWD/build/install
rm -rf "$prefix" build/example
cmake --install build --prefix "$prefix" >/dev/null
if grep -rnE '#include [<"](ompl|coin|yaml-cpp|Ip)' "$prefix/include"; then
  echo "error: an installed karc header includes a private dependency" >&2
  exit 1
fi
cmake -S examples/plan_in_code -B build/example -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS="-Wall -Wextra -Werror" >/dev/null
cmake --build build/example -j 2 >/dev/null
build/example/plan_in_code
