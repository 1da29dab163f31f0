#!/usr/bin/env bash
# A refactor's proof: the reference plans and segmentations run by an old and a new graspga,
# their JSON compared with the timings aside (`timings_ms`, `fusion_ms`, `seconds`, `*_ms`).
# The reference set: the generated scenes (one view, six objects) for the three bundled hands,
# the bundled samples, three views fused, the real recordings of ../shared/data and the PCL
# tutorial clouds (scripts/fetch-pcl-data.sh), `segment` on each real input, and a small
# `evaluate`. Prints one line per case and the count that differ; exit 1 when any differs.
# SAME_OUTPUTS_IGNORE: top-level keys left out too (e.g. params, where the echo's form changed).
# Usage: [SAME_OUTPUTS_IGNORE=params] bash bench/same_outputs.sh OLD_GRASPGA NEW_GRASPGA [OUT_DIR]
set -uo pipefail
cd "$(dirname "$0")/.."
old=$1
new=$2
tmp=${3:-$(mktemp -d)}
gen=build/bin/graspga-make-scenes
mkdir -p "$tmp"
[ -d "$tmp/s" ] || "$gen" --out "$tmp/s" --views 3 --no-pcd > /dev/null
shared=../shared/data
pcl=build/external/pcldata
cases=()
for d in "$tmp"/s/*/; do
  n=$(basename "$d")
  for hand in barrett human parallel; do cases+=("plan_${n}_$hand|plan $d/depth.png --hand $hand"); done
done
n0=$(ls "$tmp/s" | head -1)
cases+=("plan_${n0}_views|plan $tmp/s/$n0/depth.png $tmp/s/$n0/view1/depth.png $tmp/s/$n0/view2/depth.png")
cases+=("plan_glass|plan data/samples/glass/depth.png" "plan_mixed|plan data/samples/mixed/depth.png"
        "plan_mixed_paper|plan data/samples/mixed/depth.png --paper"
        "plan_glass_sa|plan data/samples/glass/depth.png --planner sa --evaluations 20000")
for f in "$shared/grabber_frame/frame_20121214T142255.814212.pcd" "$shared/object_only/krylon.pcd" \
         "$pcl/table_scene_mug_stereo_textured.pcd" "$pcl/milk_cartoon_all_small_clorox.pcd"; do
  [ -f "$f" ] || continue
  n=$(basename "$f" .pcd)
  cases+=("plan_$n|plan $f" "segment_$n|segment $f")
done
cases+=("segment_mixed|segment data/samples/mixed/depth.png")
differ=0
for c in "${cases[@]}"; do
  name=${c%%|*}
  args=${c#*|}
  for which in old new; do
    bin=$old; [ $which = new ] && bin=$new
    rm -rf "$tmp/o/$which/$name"
    # shellcheck disable=SC2086
    "$bin" $args --out "$tmp/o/$which/$name" -q > "$tmp/o_${which}_$name.txt" 2>&1
    echo $? >> "$tmp/o_${which}_$name.txt"
  done
  verdict=$(/usr/bin/python3 - "$tmp/o/old/$name" "$tmp/o/new/$name" <<'PY'
import json, os, sys
IGNORE = set(filter(None, os.environ.get("SAME_OUTPUTS_IGNORE", "").split(",")))
def clean(x, top=True):
    if isinstance(x, dict):
        return {k: clean(v, False) for k, v in x.items()
                if k not in ("timings_ms", "fusion_ms", "seconds", "search_ms", "finish_ms") and not k.endswith("_ms")
                and not (top and k in IGNORE)}
    if isinstance(x, list):
        return [clean(v, False) for v in x]
    return x
a, b = sys.argv[1], sys.argv[2]
for f in ("grasps.json", "segments.json"):
    pa, pb = os.path.join(a, f), os.path.join(b, f)
    if os.path.exists(pa) or os.path.exists(pb):
        if not (os.path.exists(pa) and os.path.exists(pb)):
            print("differ (%s only in one)" % f); sys.exit()
        ja, jb = clean(json.load(open(pa))), clean(json.load(open(pb)))
        if ja != jb:
            keys = sorted(k for k in set(ja) | set(jb) if ja.get(k) != jb.get(k))
            print("differ (%s: %s)" % (f, ", ".join(keys))); sys.exit()
print("same")
PY
)
  rc_old=$(tail -1 "$tmp/o_old_$name.txt"); rc_new=$(tail -1 "$tmp/o_new_$name.txt")
  [ "$rc_old" != "$rc_new" ] && verdict="differ (exit $rc_old -> $rc_new)"
  case $verdict in same) ;; *) differ=$((differ + 1)) ;; esac
  echo "$name: $verdict"
done
echo "${#cases[@]} cases, $differ differ (outputs in $tmp)"
[ $differ -eq 0 ]
