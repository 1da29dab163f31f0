#!/usr/bin/env bash
# Throughput of `graspga batch` on this machine: the six benchmark objects (the four generated
# ones and the two YCB meshes) rendered by graspga-make-scenes in 6 views each (36 scenes),
# default plans with the Barrett, one planner thread a scene; a local Dask cluster of 1, then
# 2 worker processes, side by side in one run; then the same plans as plain `graspga plan
# --threads 1` processes, one at a time and two at a time (xargs -P2): the machine's own
# ceiling for two processes, without Dask. Prints scenes per minute, the speed-ups and the
# batch's per-scene overhead (the gap between two results of one worker, less the plan's own
# time), against the median plan time.
#   bash bench/batch_throughput.sh [BUILD_DIR] [VIEWS] [SEEDS]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
VIEWS=${2:-6}
SEEDS=${3:-1}   # planner seeds a scene (1,2,3: three times the scenes)
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
YCB=../shared/data/ycb
"$BUILD/bin/graspga-make-scenes" --out "$W/scenes" --views "$VIEWS" --no-pcd > /dev/null
if [ -d "$YCB" ]; then
  "$BUILD/bin/graspga-make-scenes" --out "$W/scenes" --views "$VIEWS" --no-pcd \
    --mesh "$YCB/mustard_bottle/textured_simple_reoriented.obj" --mesh "$YCB/gelatin_box/textured_simple_reoriented.obj" > /dev/null
fi
"$BUILD/bin/graspga" manifest "$W/scenes" --out "$W/manifest.jsonl" --seeds "$SEEDS"
for workers in 1 2; do
  t0=$(date +%s.%N)
  "$BUILD/bin/graspga" batch "$W/manifest.jsonl" --out "$W/results-$workers.jsonl" --workers "$workers" -q
  t1=$(date +%s.%N)
  echo "$t0 $t1" > "$W/wall-$workers"
done
# The same plans without the batch: 1 process at a time, then 2 (the seed of the manifest's
# first seed; the scenes' time is what matters here).
ls -d "$W"/scenes/*/ > "$W/dirs"
for p in 1 2; do
  t0=$(date +%s.%N)
  xargs -P "$p" -I{} "$BUILD/bin/graspga" plan {}depth.png --threads 1 --out {}out-$p -q < "$W/dirs" || true
  t1=$(date +%s.%N)
  echo "$t0 $t1" > "$W/plain-$p"
done
/usr/bin/python3 - "$W" <<'PY'
import json, statistics, sys
w = sys.argv[1]
rows = {}
for workers in (1, 2):
    t0, t1 = map(float, open("{}/wall-{}".format(w, workers)).read().split())
    recs = [json.loads(l) for l in open("{}/results-{}.jsonl".format(w, workers))]
    n = len(recs)
    secs = [r["seconds"] for r in recs]
    status = {}
    for r in recs:
        status[r["status"]] = status.get(r["status"], 0) + 1
    done = sorted(r["written_at"] for r in recs)
    steady = (done[-1] - done[0]) / (n - 1)  # one scene's turn, start-up left out
    rows[workers] = dict(n=n, wall=t1 - t0, steady=steady, median=statistics.median(secs), status=status,
                         startup=done[0] - t0 - sorted(secs)[0], recs=recs)
for workers, r in rows.items():
    print("{} worker(s): {} scenes in {:.1f} s whole-process ({:.1f} scenes/min; steady state {:.1f} scenes/min), "
          "median plan {:.2f} s, {}".format(workers, r["n"], r["wall"], 60 * r["n"] / r["wall"], 60 / r["steady"],
                                            r["median"], r["status"]))
one, two = rows[1], rows[2]
print("speed-up with 2 workers: {:.2f}x whole-process, {:.2f}x steady state".format(one["wall"] / two["wall"],
                                                                                   one["steady"] / two["steady"]))
recs = sorted(one["recs"], key=lambda r: r["written_at"])
gaps = [b["written_at"] - a["written_at"] - b["seconds"] for a, b in zip(recs, recs[1:])]
over = statistics.median(gaps)
plain = {}
for p in (1, 2):
    t0, t1 = map(float, open("{}/plain-{}".format(w, p)).read().split())
    plain[p] = t1 - t0
scenes = len(open("{}/dirs".format(w)).read().split())
print("plain graspga plan processes ({} scenes, seed 1): 1 at a time {:.1f} s, 2 at a time {:.1f} s: the machine's "
      "ceiling {:.2f}x".format(scenes, plain[1], plain[2], plain[1] / plain[2]))
print("batch overhead a scene (1 worker: gap between results less the plan): median {:.3f} s = {:.1f}% of the "
      "median plan {:.2f} s; cluster start-up {:.1f} s".format(over, 100 * over / one["median"], one["median"],
                                                              one["startup"]))
PY
