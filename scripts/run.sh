#!/usr/bin/env bash
# The main job: install what is missing, build in Release, then plan the built-in
# 8-robot open cross with K-ARC, check the plan and render it (out/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
mkdir -p out
./build/karc scenario open-cross --robots 8 -o out/open_cross_8.yaml
./build/karc plan out/open_cross_8.yaml --planner karc --seed 1 -o out/open_cross_8.solution.yaml \
  --stats out/open_cross_8.stats.json --verbose
./build/karc check out/open_cross_8.yaml out/open_cross_8.solution.yaml --quiet
./build/karc render out/open_cross_8.yaml out/open_cross_8.solution.yaml -o out/open_cross_8.svg
./build/karc render out/open_cross_8.yaml out/open_cross_8.solution.yaml -o out/open_cross_8.html
echo "wrote out/open_cross_8.{yaml,solution.yaml,stats.json,svg,html}"
