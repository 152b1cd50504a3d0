#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs Elbow's build and run dependencies by Debian package name; a no-op when present.
set -euo pipefail
packages=(build-essential cmake ninja-build pkg-config
  libeigen3-dev libtbb-dev libhdf5-dev doctest-dev
  libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  python3 python3-matplotlib python3-numpy python3-h5py)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
