#!/usr/bin/env bash
# Installs vantage's build and notebook dependencies from Debian's packages, if missing.
# Idempotent and quick when everything is there (one dpkg query, no network).
set -euo pipefail

PACKAGES=(
  build-essential cmake git pkg-config
  libeigen3-dev libceres-dev libgoogle-glog-dev libgflags-dev libsuitesparse-dev
  libnlopt-cxx-dev liboctomap-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libembree-dev libopencv-dev libpng-dev
  clang clang-tidy libclang-rt-14-dev parallel
  python3 python3-numpy python3-pandas python3-matplotlib python3-yaml jupyter-nbconvert python3-ipykernel
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
