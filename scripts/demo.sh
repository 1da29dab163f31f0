#!/usr/bin/env bash
# Quick start 1: set up, build, and run the main job on the bundled sample (a glass on a
# table): segment it and plan a grasp with the Barrett hand.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build/bin/graspga segment data/samples/glass/depth.png --out out/glass/segment
build/bin/graspga plan data/samples/glass/depth.png --out out/glass
echo "demo: results in out/glass: open out/glass/view.html in a browser (3-D, offline); grasps.json, overlay.png,"
echo "      scene.ply, convergence.png; out/glass/segment/ for the segmentation (its own view.html)"
