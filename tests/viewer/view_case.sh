#!/usr/bin/env bash
# One browser test of view.html (ctest: Viewer.*): runs graspga on an input, then
# check_view.py on the page it wrote. Exit 77 (ctest: skipped) when Chromium or a shared
# recording is missing.
#   view_case.sh CASE GRASPGA_BINARY SOURCE_DIR [SHOTS_DIR]
set -euo pipefail
case_name=$1 graspga=$2 src=$3 shots=${4:-}
chromium=$(command -v chromium || true)
if [ -z "$chromium" ]; then echo "skipped: no chromium (scripts/setup.sh installs Debian's)"; exit 77; fi
shared="$src/../shared/data"
out=$(mktemp -d /tmp/graspga-view-XXXXXX)
trap 'rm -rf "$out"' EXIT
extra=()
case "$case_name" in
  plan_depth_image)   # a depth image with its camera: the page's first view is the camera's
    "$graspga" plan "$src/data/samples/glass/depth.png" --out "$out/o" -q --top 3
    extra=(--expect-k 525,525,319.5,239.5) ;;
  segment_objects)    # segment: the list is the objects, with their boxes
    "$graspga" segment "$src/data/samples/mixed/depth.png" --out "$out/o" -q
    extra=(--expect-k 525,525,319.5,239.5) ;;
  plan_mesh)          # a mesh in its own frame: no camera, a virtual view
    "$graspga" plan "$src/data/samples/glass/object_0.obj" --out "$out/o" -q --top 3 ;;
  plan_unorganized)   # an unorganized cloud of an object alone (a real recording)
    f="$shared/object_only/krylon.pcd"
    if [ ! -f "$f" ]; then echo "skipped: $f absent"; exit 77; fi
    "$graspga" plan "$f" --out "$out/o" -q --top 3 2> "$out/stderr" || { cat "$out/stderr"; exit 1; } ;;
  evaluate_pictures)  # evaluate --pictures: a page per scene, the truth beside the model
    "$graspga" evaluate --hands barrett --objects glass --poses 1 --views 1 --pictures --out "$out/e" > /dev/null
    page=$(ls "$out"/e/pictures/*.html | head -1)
    mkdir -p "$out/o" && cp "$page" "$out/o/evaluation.html" ;;
  *) echo "unknown case $case_name"; exit 2 ;;
esac
target="$out/o"
[ "$case_name" = evaluate_pictures ] && target="$out/o/evaluation.html"
args=("$target" --chromium "$chromium" "${extra[@]}")
[ -n "$shots" ] && args+=(--shots "$shots/$case_name")
python3 "$src/tests/viewer/check_view.py" "${args[@]}"
