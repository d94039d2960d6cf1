# Sourced by the benchmark scripts: the numbers in docs/benchmarks.md are of a build optimised for
# the machine (-DFEDEM_NATIVE=ON); the default build is portable. A portable fedem still runs
# (the results are the same bits), with a note on how to make the native one.
bench_check_native() {
  local fedem=$1 cache
  cache=$(dirname "$(dirname "$fedem")")/CMakeCache.txt  # <build>/src/fedem
  if [ -f "$cache" ] && grep -q '^FEDEM_NATIVE:BOOL=OFF' "$cache"; then
    echo "note: $fedem is a portable build; benchmark with a native one:" >&2
    echo "  cmake -S . -B build-native -DCMAKE_BUILD_TYPE=Release -DFEDEM_NATIVE=ON" \
         "&& cmake --build build-native -j 2 && FEDEM=build-native/src/fedem $0 ..." >&2
  fi
}
