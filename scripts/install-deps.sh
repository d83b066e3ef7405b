#!/usr/bin/env bash
# Installs every Debian 12 package wbmo builds, tests or plots with.
# Skips what is present; safe to run twice. Needs root (or sudo).
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libmujoco-dev libqhull-dev          # MuJoCo 2.2.2; its CMake config needs qhull
  libtinyxml2-dev                     # URDF import; keyframes.xml of wbmo export
  libxml2-dev                         # MVNX reader (xmlTextReader)
  libnlopt-cxx-dev                    # NLopt with AGS (nlopt_cxx only)
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libalglib-dev                       # reference QP solver, tests only
  libopenmpi-dev openmpi-bin          # optional: campaign across hosts
  libegl-dev libgl-dev libosmesa6-dev libegl-mesa0 ffmpeg  # offscreen video
  python3 python3-matplotlib python3-numpy
  pybind11-dev python3-dev python3-scipy  # the Python module (python/); scipy: examples/
  clang-14 libclang-rt-14-dev         # fuzz preset: libFuzzer (fuzz/run.sh, .ci/run)
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
