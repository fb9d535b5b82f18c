#!/usr/bin/env bash
# Installs every Debian 12 package the build, the tests and the examples need.
# Idempotent: skips apt-get when all packages are already present.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libopenmesh-dev libeigen3-dev libvtk9-dev libtinygltf-dev
  catch2 nlohmann-json3-dev libcli11-dev
  xvfb xauth
  python3-dev python3-venv python3-pip
  snakemake
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
