#!/usr/bin/env bash
# tests/fuzz/run.sh — a longer libFuzzer run of one fuzz target (README.md here).
#
#   tests/fuzz/run.sh scene|obj|render SECONDS [libFuzzer options...]
#
# Configures and builds tests/fuzz/libfuzzer with clang in build/fuzz (GLINT_FUZZ_BUILD overrides; CXX=clang++
# picks the compiler), then fuzzes for SECONDS with the target's dictionary. The corpus grows across runs in
# build/fuzz/corpus/TARGET (seeded by tests/fuzz/corpus/TARGET and tests/fuzz/regressions/TARGET, which are
# only read); whatever is found lands in build/fuzz/artifacts/TARGET/ and the run stops with its exit code.
# JOBS=N runs N fuzzing processes at once (libFuzzer's -fork=N; each finding is kept and the run goes on).
set -euo pipefail

if [[ $# -lt 2 || ! $1 =~ ^(scene|obj|render)$ || ! $2 =~ ^[0-9]+$ ]]; then
  echo "usage: $0 scene|obj|render SECONDS [libFuzzer options...]" >&2
  exit 2
fi
target=$1 seconds=$2
shift 2

fuzz_dir=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$fuzz_dir/../.." && pwd)
build=${GLINT_FUZZ_BUILD:-$root/build/fuzz}
cxx=${CXX:-$(command -v clang++-14 || command -v clang++ || true)}
if [[ -z $cxx ]]; then
  echo "$0: no clang++ found (libFuzzer needs clang); set CXX" >&2
  exit 2
fi

if [[ ! -f $build/CMakeCache.txt ]]; then
  cmake -S "$fuzz_dir/libfuzzer" -B "$build" -DCMAKE_CXX_COMPILER="$cxx" > /dev/null
fi
cmake --build "$build" --parallel "$(nproc)" --target "fuzz_$target" > /dev/null

corpus=$build/corpus/$target
artifacts=$build/artifacts/$target
mkdir -p "$corpus" "$artifacts"
dict=()
[[ -f $fuzz_dir/$target.dict ]] && dict=(-dict="$fuzz_dir/$target.dict")
fork=()
[[ ${JOBS:-1} -gt 1 ]] && fork=(-fork="$JOBS" -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1)

cd "$build"
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
exec "$build/fuzz_$target" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
  -artifact_prefix="$artifacts/" "${dict[@]}" "${fork[@]}" "$@" \
  "$corpus" "$fuzz_dir/corpus/$target" "$fuzz_dir/regressions/$target"
