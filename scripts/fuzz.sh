#!/usr/bin/env bash
# Builds the libFuzzer targets with AddressSanitizer + UndefinedBehaviorSanitizer (clang) into
# build-fuzz/ and runs each on its corpus (build-fuzz/corpus/<target>: seeds written by fuzz_seeds
# from what the project ships, plus what libFuzzer found before).
#   scripts/fuzz.sh [RUNS=1000000] [TARGET...]    # RUNS new inputs per target
#   scripts/fuzz.sh 0                             # replay the corpus only (CI)
# A crash, a leak, undefined behaviour or an input slower than 10 s stops the run with the input
# saved as build-fuzz/crash-*, leak-*, timeout-* (exit non-zero). docs/fuzzing.md has the figures.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-1000000}
shift $(( $# > 0 ? 1 : 0 ))
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(c3d recording wire model actor natnet qtm)
need=()
command -v clang++ > /dev/null || need+=(clang)
ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a > /dev/null 2>&1 || need+=(libclang-rt-14-dev)
if [ ${#need[@]} -gt 0 ]; then
  echo "fuzz: installing ${need[*]}"
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo=sudo
  $sudo apt-get update -q > /dev/null
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${need[@]}" > /dev/null
fi
scripts/setup.sh > /dev/null
cmake -S . -B build-fuzz -DUSOLVER_FUZZ=ON -DUSOLVER_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ > /dev/null
cmake --build build-fuzz -j"$(nproc)" > build-fuzz/build.log 2>&1 || { tail -30 build-fuzz/build.log; exit 1; }
bin=build-fuzz/bin
build-fuzz/bin/fuzz_seeds build-fuzz/corpus
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for t in "${targets[@]}"; do
  max_len=65536
  [ "$t" = model ] && max_len=300000
  start=$(date +%s)
  if [ "$runs" -eq 0 ]; then
    "$bin/fuzz_$t" -runs=0 -max_len=$max_len build-fuzz/corpus/"$t" > "build-fuzz/$t.log" 2>&1 || { tail -40 "build-fuzz/$t.log"; exit 1; }
  else
    # A fixed seed (FUZZ_SEED, default 1) makes a run repeatable, CI's included.
    (cd build-fuzz && "bin/fuzz_$t" -seed="${FUZZ_SEED:-1}" -runs="$runs" -max_len=$max_len -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      corpus/"$t" > "$t.log" 2>&1) || { tail -40 "build-fuzz/$t.log"; exit 1; }
  fi
  execs=$(grep -h "stat::number_of_executed_units" "build-fuzz/$t.log" | awk '{print $2}' || true)
  echo "fuzz_$t: ${execs:-corpus} inputs, $(ls build-fuzz/corpus/"$t" | wc -l) in the corpus, $(( $(date +%s) - start )) s, no crash, leak or hang"
done
