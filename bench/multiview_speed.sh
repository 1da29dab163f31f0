#!/usr/bin/env bash
# Whole-process time of a default `graspga plan` on one view, two and three views of the
# same generated scenes (graspga-make-scenes --views-per-scene 3), side by side in one run:
# medians over the objects x REPEATS, alternating the cases. Usage:
#   bash bench/multiview_speed.sh [BUILD] [REPEATS]
set -euo pipefail
build=${1:-build}
repeats=${2:-3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
objects=(glass saucer toothpaste bottle)
"$build/bin/graspga-make-scenes" --out "$tmp/s" --objects "$(IFS=,; echo "${objects[*]}")" --views-per-scene 3 --no-pcd > /dev/null
declare -A times
for r in $(seq "$repeats"); do
  for o in "${objects[@]}"; do
    d="$tmp/s/${o}_mv3"
    for n in 1 2 3; do
      inputs=()
      for k in $(seq 0 $((n - 1))); do inputs+=("$d/view_$k/depth.png"); done
      t0=$(date +%s.%N)
      "$build/bin/graspga" plan "${inputs[@]}" --out "$tmp/o_${o}_$n" -q > /dev/null 2>&1 || true
      t1=$(date +%s.%N)
      times[$n]+="$(echo "$t1 - $t0" | bc) "
    done
  done
done
median() { tr ' ' '\n' | grep -v '^$' | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
m1=$(echo "${times[1]}" | median)
for n in 1 2 3; do
  m=$(echo "${times[$n]}" | median)
  printf "%d view(s): median %.2f s (%s runs), %.2f x one view\n" "$n" "$m" "$(echo "${times[$n]}" | wc -w)" "$(echo "$m / $m1" | bc -l)"
done
