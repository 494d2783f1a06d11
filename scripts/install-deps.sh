#!/usr/bin/env bash
# The one list of Debian packages aerobat needs (DESIGN.md §2). Idempotent: does nothing when
# every package is present. Non-interactive; run as root (or with sudo available).
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev libceres-dev liboctomap-dev libdynamicedt3d-dev libpcl-dev libopencv-dev
  libompl-dev coinor-libipopt-dev cyclonedds-dev cyclonedds-tools libyaml-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libboost-dev libreaderwriterqueue-dev rt-tests nlohmann-json3-dev libcli11-dev
  libzstd-dev liblz4-dev zlib1g-dev
  clang-format
  clang libclang-rt-14-dev   # make fuzz: clang and its libFuzzer + sanitizer runtimes (tests/fuzz/)
  slurm-wlm munge
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# Node.js for the tests' independent clients (@mcap/core, @foxglove/ws-protocol; installed
# pinned by the test scripts): Debian's nodejs and npm, unless a node with npm is there already
# (e.g. a NodeSource nodejs, which bundles npm and conflicts with Debian's npm package).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  missing+=(nodejs npm)
fi
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${#missing[@]} package(s): ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  SUDO="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
