#!/usr/bin/env bash
# Installs every Debian package the project needs (../shared/ENGINEERING.md §1).
# Idempotent: packages already installed are skipped by apt; safe to re-run.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev nlohmann-json3-dev
  coinor-libipopt-dev libceres-dev libgflags-dev libgoogle-glog-dev
  libsuitesparse-dev libmetis-dev
  libgrpc++-dev libprotobuf-dev protobuf-compiler protobuf-compiler-grpc grpc-proto
  libsqlite3-dev libssl-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  openmpi-bin libopenmpi-dev
  python3-grpcio python3-numpy python3-matplotlib python3-protobuf
  clang-14 libclang-rt-14-dev
  auto-07p gfortran
  help2man lintian
  libcpp-httplib-dev nodejs chromium fonts-liberation fonts-dejavu-core
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# npm: part of the nodejs package where that comes from NodeSource (which provides and conflicts
# with Debian's npm), Debian's own npm package otherwise (Debian's nodejs 18 ships without it).
if [ ${#missing[@]} -eq 0 ] && command -v npm >/dev/null 2>&1; then
  echo "install_deps: all ${#packages[@]} packages already installed"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
if [ ${#missing[@]} -gt 0 ]; then
  echo "install_deps: installing ${missing[*]}"
  "${sudo_cmd[@]}" apt-get -o DPkg::Lock::Timeout=300 update -q
  "${sudo_cmd[@]}" apt-get -o DPkg::Lock::Timeout=300 install -y -q --no-install-recommends "${missing[@]}"
fi

if ! command -v npm >/dev/null 2>&1; then
  echo "install_deps: installing npm"
  "${sudo_cmd[@]}" apt-get -o DPkg::Lock::Timeout=300 install -y -q --no-install-recommends npm
fi
