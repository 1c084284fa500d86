#!/usr/bin/env bash
# Install what is missing (including Chromium for the viewer test), build in Release
# and run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --test
bash scripts/build.sh
ctest --test-dir build -j "$(nproc)" --output-on-failure
