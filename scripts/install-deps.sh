#!/usr/bin/env bash
# Installs the Debian packages biped needs, only those that are missing.
# Safe to run repeatedly; does nothing (and needs no network) once all are present.
set -euo pipefail
# chromium (with a font for its text) is for the tests that open the HTML report in a real
# headless browser (tests/report/browser_test.cc): about 25 packages, 124 MB, 23 s to
# install with apt-get update on this machine kind. python3 with pybind11, NumPy and pytest
# are for the Python package (python/) and its tests.
pkgs=(cmake g++ make clang libclang-rt-14-dev libsimbody-dev libceres-dev libeigen3-dev libyaml-cpp-dev
      libcli11-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev chromium fonts-dejavu-core
      python3 python3-dev python3-numpy python3-pytest pybind11-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then exit 0; fi
echo "install-deps: installing ${missing[*]}" >&2
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
export DEBIAN_FRONTEND=noninteractive
# Wait for another apt run to finish (e.g. a second build starting at the same time).
lock=(-o DPkg::Lock::Timeout=600)
$SUDO apt-get "${lock[@]}" update -qq
$SUDO apt-get "${lock[@]}" install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
