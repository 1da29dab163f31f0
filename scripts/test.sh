#!/usr/bin/env bash
# Quick start 2: set up, build, fetch the real test clouds, and run the whole test suite
# (GRASPGA_SANITIZE=1: then again under the sanitizers, with fuzzing; scripts/sanitize.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# The browser tests of view.html (tests/viewer) need a headless browser: Debian's Chromium.
bash scripts/apt-install.sh chromium
bash scripts/fetch-pcl-data.sh || echo "test: python3-pcl data unavailable; the tests that need it will skip"
JOBS=$(nproc 2>/dev/null || echo 2)
ctest --test-dir build --output-on-failure -j"$JOBS"
# CI adds the sanitizer stage (GRASPGA_SANITIZE=1, set by .ci/run): the suite under ASan +
# UBSan, the fuzz harnesses for a short fixed time, the threaded planner tests under TSan.
if [ "${GRASPGA_SANITIZE:-0}" = 1 ]; then bash scripts/sanitize.sh; fi
