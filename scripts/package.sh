#!/usr/bin/env bash
# Builds the Debian package build/wheelset_<version>_<arch>.deb (server/packaging/package.cmake):
# installs the Debian packages the build needs (scripts/install_deps.sh, idempotent), configures
# build/ (or $WHEELSET_BUILD_DIR) when it has not been, builds it and runs CPack there.
# Then: dpkg -i build/wheelset_<version>_<arch>.deb (README, Install and package).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${WHEELSET_BUILD_DIR:-$root/build}
"$root/scripts/install_deps.sh" >&2  # stdout is the package's path
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" -j "${WHEELSET_JOBS:-2}"
cd "$build"
# CPack's progress on stderr, the package's path on stdout.
cpack -G DEB | tee cpack.log >&2
sed -n 's/^CPack: - package: \(.*\) generated\.$/\1/p' cpack.log
