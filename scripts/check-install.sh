#!/usr/bin/env bash
# karc from code: installs the build into build/install, checks that no OMPL, IPOPT or
# yaml-cpp header is installed or included, builds examples/plan_in_code against the
# installed package out of tree with -Wall -Wextra -Werror and runs it (docs/library.md),
# then runs tests/python over the installed Python module (docs/python.md).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
prefix=$root/build/install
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

module=$(find "$prefix/lib" -path '*-packages/karc*.so' -print -quit)
if [[ -z "$module" ]]; then
  echo "check-install: no Python module was built (pybind11-dev, python3-dev or python3-numpy missing)"
  exit 0
fi
python=$(sed -n 's/^_\{0,1\}Python3_EXECUTABLE:[A-Z]*=//p' build/CMakeCache.txt | head -n 1)
site=$(dirname "$module")
# From the prefix, with only the installed module on the path: not the one in build/python.
cd "$prefix"
found=$(PYTHONPATH=$site "$python" -c 'import karc; print(karc.__file__)')
[[ "$found" == "$module" ]] || { echo "error: imported $found instead of $module" >&2; exit 1; }
PYTHONPATH=$site KARC_BINARY=$prefix/bin/karc "$python" -m pytest -q -p no:cacheprovider "$root/tests/python"
