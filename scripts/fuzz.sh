#!/usr/bin/env bash
# Fuzzes the case parser and the server's request validation (tests/fuzz) with libFuzzer, each
# for SECONDS (default 60), under ASan + UBSan. Builds into build-fuzz/ (clang, 1 job, only the
# fuzz targets). New corpus entries stay in build-fuzz/corpus/; a finding is written there as
# crash-*/timeout-*/oom-* and the script exits non-zero. Replay one: build-fuzz/tests/fuzz/fuzz_<target> FILE
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
build=${WHEELSET_FUZZ_BUILD_DIR:-$root/build-fuzz}
"$root/scripts/install_deps.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWHEELSET_FUZZ=ON -DWHEELSET_WERROR=OFF \
      -DCMAKE_CXX_COMPILER=clang++-14 >/dev/null
cmake --build "$build" -j "${WHEELSET_JOBS:-1}" --target fuzz_case_parser fuzz_request_validation
status=0
for t in case_parser request_validation; do
  work=$build/corpus/$t
  mkdir -p "$work"
  echo "fuzz: $t for ${seconds} s"
  # Seeds and past findings are read-only inputs; libFuzzer adds new entries to $work only.
  ( cd "$build" && "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -dict="$root/tests/fuzz/$t.dict" -print_final_stats=1 -artifact_prefix="$work/" \
      "$work" "$root/tests/fuzz/corpus/$t" "$root/tests/fuzz/regressions/$t" ) || status=1
done
[ $status -eq 0 ] && echo "fuzz: no findings" || echo "fuzz: FINDINGS (see $build/corpus/*/crash-* etc.)"
exit $status
