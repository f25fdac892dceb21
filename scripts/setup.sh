#!/usr/bin/env bash
# Installs the Debian 12 packages hibmpm needs, only those missing.
# As root it runs apt-get non-interactively; otherwise it prints the command.
set -euo pipefail

PACKAGES=(
  g++ cmake ninja-build pkg-config git
  petsc-dev libopenmpi-dev openmpi-bin
  libeigen3-dev libtoml11-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-matplotlib python3-vtk9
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

cmd="apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: missing packages: ${missing[*]}"
  echo "setup: run as root:  sudo sh -c '$cmd'"
  exit 1
fi
echo "setup: installing ${missing[*]}"
apt-get update -q
DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
