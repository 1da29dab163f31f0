#!/usr/bin/env bash
# Whole-process time of a default `graspga plan` on one 640x480 frame, an old binary and a new
# one side by side in one run: the generated benchmark (the four generated objects and the
# two YCB meshes when ../shared/data/ycb is there, VIEWS camera views each), every scene
# planned by both binaries one after the other, alternating which goes first, REPEATS
# times. Prints each binary's median and slowest scene time (the median of its repeats per
# scene), the ratio of the medians, and whether the two wrote the same grasps.json (timings
# aside, and the dotted keys in PLAN_SPEED_IGNORE, e.g. a key the old binary did not write;
# numbers to PLAN_SPEED_TOL relative).
# Usage:
#   [PLAN_SPEED_IGNORE=frames.output] [PLAN_SPEED_TOL=1e-12] bash bench/plan_speed.sh OLD_GRASPGA NEW_GRASPGA [HAND] [VIEWS] [REPEATS]
set -euo pipefail
cd "$(dirname "$0")/.."
old=$1
new=$2
hand=${3:-barrett}
views=${4:-3}
repeats=${5:-1}
gen=build/bin/graspga-make-scenes
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$gen" --out "$tmp/s" --views "$views" --no-pcd > /dev/null
ycb=../shared/data/ycb
if [ -d "$ycb" ]; then
  "$gen" --out "$tmp/s" --views "$views" --no-pcd --mesh "$ycb/mustard_bottle/textured_simple_reoriented.obj" \
    --mesh "$ycb/gelatin_box/textured_simple_reoriented.obj" > /dev/null
fi
: > "$tmp/times"
i=0
for r in $(seq "$repeats"); do
  for d in "$tmp"/s/*/; do
    name=$(basename "$d")
    order=(old new)
    [ $((i % 2)) -eq 1 ] && order=(new old)
    i=$((i + 1))
    for which in "${order[@]}"; do
      bin=$old
      [ "$which" = new ] && bin=$new
      t0=$(date +%s%N)
      "$bin" plan "$d/depth.png" --hand "$hand" --out "$tmp/o/$which/$name" -q > /dev/null 2>&1 || true
      t1=$(date +%s%N)
      echo "$which $name $(( (t1 - t0) / 1000000 ))" >> "$tmp/times"
    done
  done
done
/usr/bin/python3 - "$tmp" "$hand" <<'PY'
import json, os, statistics, sys
tmp, hand = sys.argv[1], sys.argv[2]
per = {}
for line in open(os.path.join(tmp, "times")):
    which, name, ms = line.split()
    per.setdefault(which, {}).setdefault(name, []).append(int(ms) / 1000)
summary = {}
for which in ("old", "new"):
    scene = {n: statistics.median(v) for n, v in per[which].items()}
    slow = max(scene, key=scene.get)
    summary[which] = statistics.median(scene.values())
    print("{}: {} scenes, hand {}: median {:.2f} s, slowest {:.2f} s ({})".format(
        which, len(scene), hand, summary[which], scene[slow], slow))
print("new / old median: {:.2f}".format(summary["new"] / summary["old"]))
# Numbers equal to PLAN_SPEED_TOL relative (default 0: exactly), e.g. 1e-12 for a change
# that computes the same values in another order.
tol = float(os.environ.get("PLAN_SPEED_TOL", "0"))
def same_doc(a, b):
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same_doc(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same_doc(x, y) for x, y in zip(a, b))
    if isinstance(a, float) and isinstance(b, float):
        return a == b or abs(a - b) <= tol * max(abs(a), abs(b))
    return a == b
same = differ = 0
for name in sorted(per["old"]):
    docs = []
    for which in ("old", "new"):
        path = os.path.join(tmp, "o", which, name, "grasps.json")
        if not os.path.exists(path):
            docs.append(None)
            continue
        j = json.load(open(path))
        j.pop("timings_ms", None)
        j.get("input", {}).pop("path", None)
        # Keys one of the binaries does not write at all (PLAN_SPEED_IGNORE="frames.output,...").
        for key in filter(None, os.environ.get("PLAN_SPEED_IGNORE", "").split(",")):
            *parents, last = key.split(".")
            d = j
            for p in parents:
                d = d.get(p, {}) if isinstance(d, dict) else {}
            if isinstance(d, dict):
                d.pop(last, None)
        docs.append(j)
    if same_doc(docs[0], docs[1]):
        same += 1
    else:
        differ += 1
        print("  grasps.json differs:", name)
print("grasps.json identical (timings aside) in {} of {} scenes".format(same, same + differ))
PY
