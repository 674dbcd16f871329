#!/usr/bin/env bash
# Time the compilation of each scheme's generated code, one file at a time, with the flags the runtime uses
# (g++ -std=c++20 -O2 -Wall -Wextra -Werror -c). Prints a table: scheme, source bytes, best wall time of
# REPEAT runs (default 3). Usage: bench/compile_time.sh [scheme ...]   (default: every generated/*/ folder)
# Environment: CXX (default g++), CXXFLAGS (default -O2), REPEAT (default 3).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cxx="${CXX:-g++}"
flags="${CXXFLAGS:--O2}"
repeat="${REPEAT:-3}"
if [ "$#" -gt 0 ]; then schemes=("$@"); else
  schemes=()
  for d in "$root"/generated/*/; do schemes+=("$(basename "$d")"); done
fi
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
printf '%-18s %10s %10s %10s\n' scheme bytes best_s "runs"
for s in "${schemes[@]}"; do
  src="$root/generated/$s/blade_equations.cpp"
  [ -f "$src" ] || { echo "$s: no $src" >&2; exit 4; }
  best=""
  runs=""
  for _ in $(seq "$repeat"); do
    start=$(date +%s.%N)
    "$cxx" -std=c++20 $flags -Wall -Wextra -Werror -I"$root/generated" -I"$root/runtime/include" -c "$src" \
      -o "$tmp/$s.o"
    end=$(date +%s.%N)
    t=$(echo "$end - $start" | bc -l)
    runs="$runs $(printf '%.2f' "$t")"
    if [ -z "$best" ] || [ "$(echo "$t < $best" | bc -l)" = 1 ]; then best=$t; fi
  done
  printf '%-18s %10d %10.2f %s\n' "$s" "$(wc -c < "$src")" "$best" "$runs"
done
