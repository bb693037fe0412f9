#!/usr/bin/env bash
# Installs the Debian packages Canyon builds and runs with. Idempotent: installs only what
# is missing, and does nothing (no network) when everything is present.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libyaml-cpp-dev libgeographiclib-dev libcli11-dev libfmt-dev
  nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-matplotlib python3-pytest
  libembree-dev libosmium2-dev libprotozero-dev zlib1g-dev libexpat1-dev libbz2-dev libproj-dev
  libpng-dev
  libfcl-dev
  libboost-dev
)
source "$(dirname "$0")/install_missing.sh"
install_missing setup "${packages[@]}"
