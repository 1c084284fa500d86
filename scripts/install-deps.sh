#!/usr/bin/env bash
# Installs karc's Debian build and test dependencies, only those that are missing.
# Usage: scripts/install-deps.sh [--test]   (--test adds what the test suite needs: chromium
# for the viewer test, Slurm with munge for the one-node cluster test of `karc bench`, clang
# and its sanitizer/libFuzzer runtimes for the fuzz targets, pytest for tests/python)
set -euo pipefail
# libompl-dev links against boost .so files that only the boost -dev packages provide.
pkgs=(g++ cmake make pkg-config libeigen3-dev libompl-dev coinor-libipopt-dev libyaml-cpp-dev
      nlohmann-json3-dev libcli11-dev libgtest-dev libbenchmark-dev
      libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libsqlite3-dev
      python3-dev pybind11-dev python3-numpy)
if [[ "${1:-}" == "--test" ]]; then pkgs+=(chromium slurm-wlm munge clang libclang-rt-14-dev python3-pytest); fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
