#!/usr/bin/env bash
# Installs the Debian 12 packages the project builds and runs with; does nothing when all are present.
# Usage: scripts/install_deps.sh [--with-mpi] [--with-fuzz] [--with-container] [--with-slurm]
#                                [--with-pages]
#   --with-pages      headless Chromium, its driver and Selenium: the test that opens a sweep's
#                     index.html (tests/scripts/page_test.py); about 50 s to install
#   --with-container  podman (with runc), debootstrap: scripts/ci_container.sh builds the image
#   --with-slurm      a one-node Slurm (slurmctld, slurmd, client) and munge: scripts/ci_slurm.sh
set -euo pipefail

# python3-munkres: python3-matplotlib needs python3-fonttools, which needs "python3-scipy |
# python3-munkres"; named here, apt takes the small one instead of scipy and its pythran (g++,
# Boost, the Python headers).
# pybind11-dev and python3-dev build the Python package (engine/python/); python3-pandas gives its
# frames (numpy arrays without it), python3-pytest runs its tests (tests/python/).
packages=(build-essential cmake make git pkg-config
          nlohmann-json3-dev libspdlog-dev libfmt-dev catch2 libcli11-dev librandom123-dev
          libbenchmark-dev python3-matplotlib python3-munkres time
          pybind11-dev python3-dev python3-pandas python3-pytest)
for arg in "$@"; do
  case "$arg" in
    --with-mpi) packages+=(libopenmpi-dev openmpi-bin) ;;
    --with-fuzz) packages+=(clang-14 libclang-rt-14-dev libomp-14-dev) ;;  # clang's OpenMP for the engine
    # runc: podman's default crun fails on this kind of machine's hybrid cgroups (ci_container.sh)
    --with-container) packages+=(podman runc debootstrap iptables) ;;
    --with-slurm) packages+=(slurmctld slurmd slurm-client munge) ;;
    --with-pages) packages+=(chromium chromium-driver python3-selenium) ;;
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
