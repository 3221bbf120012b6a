#!/usr/bin/env bash
# Installs the Debian 12 packages the project builds and runs with; does nothing when all are present.
# Usage: scripts/install_deps.sh [--with-mpi] [--with-fuzz]
set -euo pipefail

packages=(build-essential cmake make git pkg-config
          nlohmann-json3-dev libspdlog-dev libfmt-dev catch2 libcli11-dev librandom123-dev
          libbenchmark-dev python3-matplotlib time)
for arg in "$@"; do
  case "$arg" in
    --with-mpi) packages+=(libopenmpi-dev openmpi-bin) ;;
    --with-fuzz) packages+=(clang-14 libclang-rt-14-dev libomp-14-dev) ;;  # clang's OpenMP for the engine
    *) echo "install_deps.sh: unknown option '$arg'" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install_deps.sh: installing ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
